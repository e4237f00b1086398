#!/usr/bin/env python3
"""Checks the repository's text for two kinds of rot.

(a) Development-process wording in any tracked text file (code, comments, tests, benchmark
    names, scripts, docs): references to numbered work periods or tracker entries, to the
    current work period, or identifiers naming one. The software is described as it is; its history
    belongs in CHANGELOG.md, which is exempt (as is this script, which must name the patterns).

(b) Dangling references, in Markdown files and in the comments of C/C++ sources, shell and
    Python scripts and CMake files:
    - every relative Markdown link `[text](path)` (URLs and pure anchors are skipped; a link is
      resolved against the directory of the file that holds it);
    - every `docs/NAME.md`, `data/...` and `scripts/...` path mentioned, resolved against the
      repository's root;
    - any mention of `shared/reference/`, which lies outside the repository.
    A path that names a placeholder (an all-capital word such as NAME, VARIANT or N, or a
    wildcard that matches no tracked file's pattern) is skipped; a wildcard is accepted when
    some tracked file matches it.

Paths must exist among the files git tracks (or be a directory holding one), so that a clean
clone passes exactly when the working tree does.

Usage: scripts/check_docs.py [--list] [--summary]
  Prints one line per finding, "FILE:LINE: what". Exit status 1 when there is a finding,
  0 otherwise; with --list the findings are printed and the status is 0. --summary adds the
  number of findings per file (on stderr).
"""

import argparse
import fnmatch
import os
import posixpath
import re
import subprocess
import sys
from collections import Counter

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SELF = "scripts/check_docs.py"
EXEMPT_PROCESS = {"CHANGELOG.md", SELF}

# (a) Development-process wording.
PROCESS_PATTERNS = [
    (re.compile(r"\bsessions?\s+\d+\s*(?:[-–]|to|and)\s*\d+", re.I), "a range of work sessions"),
    (re.compile(r"\bsession\s+\d+", re.I), "a numbered work session"),
    (re.compile(r"\bthis\s+s(?:ession)\b", re.I), "the current work period"),
    (re.compile(r"\bissues?\s+\d+", re.I), "a numbered issue"),
    (re.compile(r"[A-Za-z_]Session_?\d+|\bsession_?\d+\b|Session\d+", re.I),
     "an identifier naming a work session"),
]


# (b) Path mentions. A mention starts where the previous character cannot belong to a path.
PATH_CHARS = r"A-Za-z0-9_.\-/*"
MENTION = re.compile(
    r"(?<![" + PATH_CHARS + r"])"
    r"((?:docs/[A-Za-z0-9_.\-*]+\.md)|(?:(?:data|scripts)/[A-Za-z0-9_.\-/*…]+))")
OUTSIDE = re.compile(r"(?:\.\./)*shared/reference/[A-Za-z0-9_.\-]*")
MD_LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
PLACEHOLDER_WORD = re.compile(r"(?:^|[-_./])[A-Z]+(?=$|[-_./])")


def git_files():
    out = subprocess.run(["git", "-C", ROOT, "ls-files", "-z"], check=True,
                         capture_output=True).stdout
    return [f for f in out.decode("utf-8", "replace").split("\0") if f]


def read_text(path):
    try:
        with open(os.path.join(ROOT, path), "rb") as f:
            data = f.read()
    except OSError:
        return None  # deleted in the working tree but still in the index
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", "replace")


class Tree:
    def __init__(self, files):
        self.files = set(files)
        self.dirs = set()
        for f in files:
            d = posixpath.dirname(f)
            while d:
                self.dirs.add(d)
                d = posixpath.dirname(d)

    def exists(self, path):
        path = path.rstrip("/")
        return path == "" or path in self.files or path in self.dirs

    def matches(self, pattern):
        return any(fnmatch.fnmatchcase(f, pattern) for f in self.files)


def is_placeholder(path):
    stem = path.split("/", 1)[1] if "/" in path else path
    # Extensions such as .md or .json are lower case; a capital word is a placeholder.
    return bool(PLACEHOLDER_WORD.search(stem)) or "…" in path or "..." in stem


def clean_mention(m):
    m = m.rstrip(".,:;")
    while m.endswith("..") or m.endswith("…"):
        m = m.rstrip(".…")
    return m


def check_mention(tree, path, where, findings):
    path = clean_mention(path)
    if not path or path.endswith("/") and tree.exists(path):
        return
    if tree.exists(path):
        return
    if "*" in path:
        if tree.matches(path) or tree.matches(path.rstrip("/") + "/*"):
            return
        if is_placeholder(path):
            return
        findings.append((where, "'%s' matches no file in the repository" % path))
        return
    if is_placeholder(path):
        return
    findings.append((where, "'%s' does not exist in the repository" % path))


def comment_spans(text, lang):
    """Yields (line number, comment text) for each comment line of a source file."""
    if lang == "hash":
        for n, line in enumerate(text.splitlines(), 1):
            i = hash_comment_start(line)
            if i >= 0:
                yield n, line[i + 1:]
        return
    # C and C++: a small scanner that knows string, character and raw string literals.
    i, n, line = 0, len(text), 1
    buf, buf_line = [], 1
    state = "code"
    raw_end = None
    while i < n:
        c = text[i]
        if state == "code":
            if text.startswith("//", i):
                state, buf, buf_line = "line", [], line
                i += 2
                continue
            if text.startswith("/*", i):
                state, buf, buf_line = "block", [], line
                i += 2
                continue
            m = re.match(r'(?:u8|u|U|L)?R"([^()\\\s]{0,16})\(', text[i:i + 24])
            if m and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
                raw_end = ")" + m.group(1) + '"'
                state = "raw"
                i += m.end()
                continue
            if c == '"':
                state = "string"
            elif c == "'" and not (i > 0 and text[i - 1].isalnum()):
                state = "char"  # digit separators (1'000) are not literals
        elif state == "line":
            if c == "\n":
                yield buf_line, "".join(buf)
                state = "code"
            else:
                buf.append(c)
        elif state == "block":
            if text.startswith("*/", i):
                yield from block_lines(buf_line, "".join(buf))
                state = "code"
                i += 2
                continue
            buf.append(c)
        elif state == "string" or state == "char":
            if c == "\\":
                if text.startswith("\n", i + 1):
                    line += 1
                i += 2
                continue
            if (state == "string" and c == '"') or (state == "char" and c == "'") or c == "\n":
                state = "code"
        elif state == "raw":
            if text.startswith(raw_end, i):
                for ch in raw_end:
                    if ch == "\n":
                        line += 1
                i += len(raw_end)
                state = "code"
                continue
        if c == "\n":
            line += 1
        i += 1
    if state == "line":
        yield buf_line, "".join(buf)
    elif state == "block":
        yield from block_lines(buf_line, "".join(buf))


def block_lines(first_line, body):
    for k, part in enumerate(body.split("\n")):
        yield first_line + k, part


def hash_comment_start(line):
    """Index of a '#' comment in a shell, Python or CMake line, or -1 (quotes respected)."""
    quote = None
    k = 0
    while k < len(line):
        c = line[k]
        if quote:
            if c == "\\" and quote != "'":
                k += 2
                continue
            if c == quote:
                quote = None
        elif c in "'\"":
            quote = c
        elif c == "#" and (k == 0 or line[k - 1] in " \t;(") and not line.startswith("#!"):
            return k
        k += 1
    return -1


def source_kind(path):
    base = posixpath.basename(path)
    ext = posixpath.splitext(base)[1]
    if ext in (".h", ".hpp", ".cc", ".cpp", ".c", ".cxx", ".mjs", ".js"):
        return "c"
    if ext in (".sh", ".py", ".cmake", ".yaml", ".yml") or base == "CMakeLists.txt":
        return "hash"
    return None


def check_markdown(tree, path, text, findings):
    in_fence = False
    for n, line in enumerate(text.splitlines(), 1):
        where = "%s:%d" % (path, n)
        if line.lstrip().startswith("```"):
            in_fence = not in_fence
        if not in_fence:
            for m in MD_LINK.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-zA-Z][a-zA-Z0-9+.\-]*:", target) or target.startswith("#"):
                    continue  # a URL (http:, mailto:, ...) or an anchor in this page
                target = target.split("#", 1)[0]
                if not target:
                    continue
                resolved = posixpath.normpath(posixpath.join(posixpath.dirname(path), target))
                if resolved.startswith("..") or not tree.exists(resolved):
                    if is_placeholder(target):
                        continue
                    findings.append((where, "link to '%s', which does not exist" % target))
        scan_mentions(tree, line, where, findings)


def scan_mentions(tree, text, where, findings):
    if OUTSIDE.search(text):
        findings.append((where, "'%s' lies outside the repository" % OUTSIDE.search(text).group(0)))
    for m in MENTION.finditer(text):
        check_mention(tree, m.group(1), where, findings)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--list", action="store_true", help="print the findings, exit 0")
    ap.add_argument("--summary", action="store_true", help="findings per file, on stderr")
    args = ap.parse_args()

    files = git_files()
    tree = Tree(files)
    findings = []
    for path in files:
        text = read_text(path)
        if text is None:
            continue
        if path not in EXEMPT_PROCESS:
            for n, line in enumerate(text.splitlines(), 1):
                for pattern, what in PROCESS_PATTERNS:
                    m = pattern.search(line)
                    if m:
                        findings.append(("%s:%d" % (path, n),
                                         "development-process wording: %s ('%s')" %
                                         (what, m.group(0))))
                        break
        if path == SELF:
            continue
        if path.endswith(".md"):
            check_markdown(tree, path, text, findings)
            continue
        kind = source_kind(path)
        if kind:
            for n, comment in comment_spans(text, kind):
                scan_mentions(tree, comment, "%s:%d" % (path, n), findings)

    for where, what in findings:
        print("%s: %s" % (where, what))
    if args.summary:
        per_file = Counter(w.rsplit(":", 1)[0] for w, _ in findings)
        for f, k in sorted(per_file.items()):
            print("%5d %s" % (k, f), file=sys.stderr)
        print("%5d findings in %d files" % (len(findings), len(per_file)), file=sys.stderr)
    return 0 if args.list or not findings else 1


if __name__ == "__main__":
    sys.exit(main())
