"""Compiles every ```c and ```cpp block of the given Markdown files.

  check_snippets.py CC CXX INCLUDE_DIRS(;-separated) OUT_DIR DOC...

A C block is compiled as C99 (-std=c99 -pedantic-errors), a C++ block as
C++20 (-std=c++20), both with -fsyntax-only against the SDK's headers. Its
#include lines go to file scope; a block that defines a function at column 0
(or has main) is a translation unit as it stands, anything else becomes the
body of a function. Exit 1 naming the file and line of each block that does
not compile.
"""
import os
import re
import subprocess
import sys

C_PRELUDE = "#include <math.h>\n#include <stdio.h>\n#include <stdlib.h>\n#include <string.h>\n#include \"gait.h\"\n"
CXX_PRELUDE = "".join("#include <%s>\n" % h for h in (
    "cmath", "cstdio", "cstring", "memory", "memory_resource", "span", "vector",
    "gait/offline/bake.h", "gait/offline/cycle_analysis.h", "gait/offline/import.h",
    "gait/offline/leg_map_detect.h", "gait/runtime/asset_file.h", "gait/runtime/batch.h",
    "gait/runtime/controller.h", "gait/runtime/path_follower.h"))
FUNCTION = re.compile(
    r"^(?!(if|for|while|switch|do|else)\b)[A-Za-z_][\w \t\*:<>,&]*\([^;{]*\)\s*(const\s*)?\{", re.M)


def blocks(path):
    lang, start, lines = None, 0, []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            m = re.match(r"^```(\w*)\s*$", line)
            if m and lang is None:
                if m.group(1) in ("c", "cpp"):
                    lang, start, lines = m.group(1), n + 1, []
                else:
                    lang = ""  # another language's block: skip to its end
                continue
            if m and lang is not None:
                if lang:
                    yield lang, start, lines
                lang = None
                continue
            if lang:
                lines.append(line)


def unit(lang, lines):
    includes = [l for l in lines if l.startswith("#include")]
    rest = [l for l in lines if not l.startswith("#include")]
    body = "".join(rest)
    prelude = C_PRELUDE if lang == "c" else CXX_PRELUDE
    if FUNCTION.search(body) or "main(" in body:
        return prelude + "".join(includes) + body
    return prelude + "".join(includes) + "void snippet(void) {\n" + body + "\n}\n"


def main():
    cc, cxx, includes, out = sys.argv[1:5]
    docs = sys.argv[5:]
    flags = ["-I" + d for d in includes.split(";") if d]
    failures = count = 0
    os.makedirs(out, exist_ok=True)
    for doc in docs:
        for lang, line, lines in blocks(doc):
            count += 1
            src = os.path.join(out, "%s_%d.%s" % (os.path.basename(doc).replace(".", "_"), line,
                                                  "c" if lang == "c" else "cpp"))
            with open(src, "w") as f:
                f.write(unit(lang, lines))
            cmd = ([cc, "-std=c99", "-pedantic-errors", "-Werror=implicit-function-declaration"]
                   if lang == "c" else [cxx, "-std=c++20"]) + ["-fsyntax-only"] + flags + [src]
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                failures += 1
                print("%s:%d: the %s block does not compile (%s):\n%s" % (doc, line, lang, src,
                                                                         r.stderr[:3000]))
    print("%d passed, %d failed" % (count - failures, failures))
    return 1 if failures or count == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
