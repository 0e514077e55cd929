# C API: see issue 5.
