#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The functions of driftlab's C++ sources and their lengths, for keeping them short.

Usage: function_lengths.py SOURCE_DIR [--over N] [--check]

Lists every function longer than N lines (80 by default) in estimators/,
sim/, tools/ and tests/, longest first, and counts them all. A function may
be long for a reason: a comment line starting `// Long:` in the comment just
above it says which. With --check it exits 1 when a function over N lines
has no such reason.

Functions are found by their braces, not by a compiler: a block opened at
namespace or class scope after a parameter list is a function (lambdas and
local classes count as part of the function around them). Comments, string
and character literals are blanked first, so their braces do not count.
"""
import os
import re
import sys

TOP = ("estimators", "sim", "tools", "tests")
SCOPE = re.compile(r"\b(namespace|class|struct|union|enum)\b[^()]*$")
FUNCTION_END = re.compile(r"\)\s*(const\s*)?(noexcept\s*)?(override\s*)?(final\s*)?(->\s*[\w:<>,\s*&]+)?$")
INITIALIZERS = re.compile(r"\)\s*:\s*\w")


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
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = text.find(")" + m.group(1) + '"', i) if m else -1
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "'" and i > 0 and text[i - 1].isalnum():
            out.append(" ")  # a digit separator (10'000), not a character literal
            i += 1
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            end = j + 1 if j < n and text[j] == c else j  # an unclosed literal keeps its line's end
            out.append(" " * (end - i))
            i = end
        else:
            out.append(c)
            i += 1
    return "".join(out)


def functions(path):
    """(first line, last line, name) of each function defined in the file."""
    with open(path, encoding="utf-8") as f:
        raw = f.read()
    text = blank(raw)
    found = []
    stack = []  # one entry an open brace: "scope" (namespace, class) or "function" or "block"
    header_start = 0  # where the text since the last statement began
    line = 1
    function_start = None
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        if c in ";{}" and (not stack or stack[-1] == "scope"):
            header = text[header_start:i]
            if c == "{":
                compact = " ".join(header.split())
                is_function = (FUNCTION_END.search(compact) or INITIALIZERS.search(compact)) and not SCOPE.search(compact) \
                    and not compact.startswith(("=", "return")) and "(" in compact
                if is_function:
                    stack.append("function")
                    name = re.findall(r"([~\w:]+)\s*\(", compact)
                    function_start = (first_line_of(text, header_start), name[0] if name else "?")
                else:
                    stack.append("scope")
            elif c == "}" and stack:
                stack.pop()
            header_start = i + 1
            continue
        if c == "{":
            stack.append("block")
        elif c == "}" and stack:
            kind = stack.pop()
            if not stack or stack[-1] == "scope":
                if kind == "function" and function_start:
                    found.append((function_start[0], line, function_start[1]))
                    function_start = None
                header_start = i + 1
    return found


def first_line_of(text, start):
    """The line of the first non-blank character at or after `start`."""
    j = start
    while j < len(text) and text[j].isspace():
        j += 1
    return text.count("\n", 0, j) + 1


def has_reason(lines, first):
    """A `// Long:` line in the comment block just above line `first` (1-based)."""
    k = first - 2
    while k >= 0 and lines[k].strip().startswith("//"):
        if lines[k].strip().startswith("// Long:"):
            return True
        k -= 1
    return False


def main():
    args = sys.argv[1:]
    if not args:
        print(__doc__)
        return 2
    source_dir = args[0]
    over = int(args[args.index("--over") + 1]) if "--over" in args else 80
    check = "--check" in args
    rows, total = [], 0
    for top in TOP:
        for root, _, names in os.walk(os.path.join(source_dir, top)):
            for name in sorted(names):
                if not name.endswith((".cpp", ".h")):
                    continue
                path = os.path.join(root, name)
                relative = os.path.relpath(path, source_dir)
                with open(path, encoding="utf-8") as f:
                    lines = f.read().split("\n")
                for first, last, function in functions(path):
                    total += 1
                    length = last - first + 1
                    if length > over:
                        rows.append((length, relative, first, function, has_reason(lines, first)))
    rows.sort(reverse=True)
    unexplained = [r for r in rows if not r[4]]
    for length, relative, first, function, reason in rows:
        print(f"{length:5d}  {relative}:{first}  {function}{'' if reason else '  (no reason given)'}")
    print(f"{len(rows)} of {total} functions are over {over} lines; {len(unexplained)} without a `// Long:` reason")
    return 1 if check and unexplained else 0


if __name__ == "__main__":
    sys.exit(main())
