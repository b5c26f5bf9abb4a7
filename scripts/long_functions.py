#!/usr/bin/env python3
"""Functions longer than N lines in C++ sources (a brace-matching scan, no compiler needed).

    /usr/bin/python3 scripts/long_functions.py [--max 120] [ROOT ...]   (default ROOT: src)

Scans ROOT/**/*.cpp and *.hpp: comments, string and character literals are blanked, then every
`{` outside a function body whose header (the text since the previous `;`, `{` or `}` of its
scope) has a parameter list and is not a namespace, class, struct, enum, union or an
initializer (`= {`) opens a function body — free functions, member functions defined in a
class, constructors with initializer lists. A function's length is the number of lines from
the line its name is on to its closing brace, both included; lambdas and local classes count
toward the function that contains them. Prints `FILE:LINE: NAME: N lines` for each function
over --max, longest first, and exits 1 if there is any (0 otherwise), so that a test can run it.
"""
import argparse
import os
import re
import sys

SCOPE_WORDS = re.compile(r"\b(namespace|class|struct|enum|union|extern)\b")


def blank(text):
    """The text with comments and literals replaced by spaces (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i)
            delim = ")" + text[i + 2:k] + '"'
            j = text.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum() and i + 1 < n and text[i + 1].isalnum():
                out.append(c)  # a digit separator: 1'000
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            j = min(n, j + 1)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else c)
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def function_name(header):
    """The name before the parameter list of a function header, or None if it has none."""
    h = re.sub(r"\s+", " ", header).strip()
    if h.startswith("#"):
        return None
    depth_angle, i = 0, 0
    while i < len(h):
        c = h[i]
        if h.startswith("operator", i):
            m = re.match(r"operator\s*(\(\)|[^\s(]+)\s*\(", h[i:])
            if m:
                return h[:i].split()[-1] + "operator" + m.group(1) if h[:i].strip() else "operator" + m.group(1)
        if c == "<":
            depth_angle += 1
        elif c == ">" and depth_angle > 0:
            depth_angle -= 1
        elif c == "(" and depth_angle == 0:
            m = re.search(r"([A-Za-z_~][\w:~]*)\s*$", h[:i])
            return m.group(1) if m else None
        elif c == "=" and depth_angle == 0 and not h.startswith("==", i):
            return None  # an initializer: `T x = {…}`, `auto f = [](…) {…}`
        i += 1
    return None


def scan(path):
    text = blank(open(path, encoding="utf-8", errors="replace").read())
    found = []
    depth, header_start = 0, 0
    scope_is_function = []  # per open brace: True if it opened a function body
    fn_depth, fn_name, fn_line = None, None, 0
    for i, c in enumerate(text):
        if c == "{":
            if fn_depth is None:
                header = text[header_start:i]
                if re.search(r"\)\s*$", header) and header.count("(") == header.count(")") and \
                        SCOPE_WORDS.search(header.split("(")[0]) is None:
                    # `if (…) {`-like headers do not occur outside functions; `T x{f()}` would
                    # need `=`-less brace initialisation of a namespace-scope variable.
                    pass
                name = None
                if SCOPE_WORDS.search(header.split("(")[0]) is None:
                    name = function_name(header)
                if name:
                    fn_depth, fn_name = depth, name
                    stripped = len(header) - len(header.lstrip())
                    pos = header_start + stripped + header.strip().find(name.split("::")[0])
                    fn_line = text.count("\n", 0, pos) + 1
            depth += 1
            header_start = i + 1
        elif c == "}":
            depth -= 1
            if fn_depth is not None and depth == fn_depth:
                end_line = text.count("\n", 0, i) + 1
                found.append((fn_line, fn_name, end_line - fn_line + 1))
                fn_depth = None
            header_start = i + 1
        elif c == ";" and fn_depth is None:
            header_start = i + 1
        elif c == ":" and fn_depth is None and re.search(r"\b(public|private|protected)\s*$", text[header_start:i]):
            header_start = i + 1
    return found


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("roots", nargs="*", default=["src"])
    ap.add_argument("--max", type=int, default=120, help="longest allowed function, lines")
    a = ap.parse_args()
    long_ones = []
    for root in a.roots:
        for d, _, files in os.walk(root):
            for f in sorted(files):
                if f.endswith((".cpp", ".hpp", ".h", ".cc")):
                    p = os.path.join(d, f)
                    for line, name, n in scan(p):
                        if n > a.max:
                            long_ones.append((n, p, line, name))
    for n, p, line, name in sorted(long_ones, key=lambda t: (-t[0], t[1])):
        print("%s:%d: %s: %d lines" % (p, line, name, n))
    print("long_functions: %d function(s) over %d lines in %s" % (len(long_ones), a.max, " ".join(a.roots)))
    return 1 if long_ones else 0


if __name__ == "__main__":
    sys.exit(main())
