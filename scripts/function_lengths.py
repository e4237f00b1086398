#!/usr/bin/env python3
"""Lists the C++ functions longer than a limit (default 80 lines) under the given folders.

A function is a definition whose body opens with "{" at the end of its signature line and
closes with a "}" at the signature's indentation (the layout .clang-format gives every file);
lambdas and local classes count toward the function they are in. Exit status 1 when any
function is longer than the limit, so the test suite can run it as a check.

With --allow N it fails only when more than N functions are over the limit (a ratchet: lower N
as functions are split, never raise it). --max-file-lines DIR=N also fails on any file
directly in DIR longer than N lines.

usage: function_lengths.py [--limit N] [--allow N] [--max-file-lines DIR=N] [--list] DIR...
"""
import pathlib
import re
import sys

SIGNATURE = re.compile(r"^(\s*)(?!(?:if|for|while|switch|catch|do|else|namespace|struct|class|"
                       r"enum|union|extern|return)\b)[^;#/{}]*\)\s*(?:const\s*)?(?:noexcept\s*)?"
                       r"(?:override\s*)?(?:->\s*[^{]+)?\{\s*$")


def functions(path):
    lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    i = 0
    while i < len(lines):
        m = SIGNATURE.match(lines[i])
        if not m or "=" in lines[i].split("(")[0]:
            i += 1
            continue
        # The signature may start on earlier lines (wrapped parameters).
        start = i
        while start > 0 and lines[start - 1].strip() and not lines[start - 1].rstrip().endswith(
                (";", "{", "}", ":")) and not lines[start - 1].lstrip().startswith(("//", "#")):
            start -= 1
        indent = re.match(r"\s*", lines[start]).group(0)
        if len(indent) > 2 or re.match(r"\s*(if|for|while|switch|catch|do|else|return)\b",
                                       lines[start]):
            i += 1  # a block or lambda inside a function: counted with it
            continue
        end = i + 1
        while end < len(lines) and lines[end] != indent + "}" and not lines[end].startswith(
                indent + "};"):
            if lines[end].strip() and not lines[end].startswith(indent) and indent:
                break
            end += 1
        name = lines[start].strip().split("(")[0].split()[-1] if "(" in lines[start] else "?"
        yield name, start + 1, end - start + 1
        i = end + 1


def main(argv):
    limit, allow, show_all, dirs, file_limits = 80, 0, False, [], []
    args = iter(argv)
    for a in args:
        if a == "--limit":
            limit = int(next(args))
        elif a == "--allow":
            allow = int(next(args))
        elif a == "--max-file-lines":
            d, n = next(args).rsplit("=", 1)
            file_limits.append((pathlib.Path(d), int(n)))
        elif a == "--list":
            show_all = True
        else:
            dirs.append(pathlib.Path(a))
    long = []
    for d in dirs:
        for p in sorted(list(d.rglob("*.cc")) + list(d.rglob("*.h"))):
            for name, line, n in functions(p):
                if n > limit or show_all:
                    long.append((n, f"{p}:{line}", name))
    for n, where, name in sorted(long, reverse=True):
        print(f"{n:5d} {where} {name}")
    over = [x for x in long if x[0] > limit]
    print(f"{len(over)} functions over {limit} lines (allowed: {allow})", file=sys.stderr)
    bad = len(over) > allow
    for d, n in file_limits:
        for p in sorted(list(d.glob("*.cc")) + list(d.glob("*.h"))):
            lines = len(p.read_text(encoding="utf-8", errors="replace").splitlines())
            if lines > n:
                print(f"{p}: {lines} lines, over {n}")
                bad = True
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
