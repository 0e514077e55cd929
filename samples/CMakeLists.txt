# Samples: see issue 6.
