#!/usr/bin/env python3
"""Runs the golden cases (tests/golden/cases.txt) with a sonarvision binary and writes, or checks,
what each produced: tests/golden/cases/NAME.txt lists every output file with its SHA-256, JSON
files after removing their wall-clock keys ("wall_..."), so that a refactoring can show that no
default result changed.

usage: golden.py BIN write|check [NAME ...]
"""
import hashlib
import json
import pathlib
import shlex
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "golden"


def cases():
    for line in (GOLDEN / "cases.txt").read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            name, args = (x.strip() for x in line.split("|", 1))
            yield name, args


def without_wall(v):
    if isinstance(v, dict):
        return {k: without_wall(x) for k, x in v.items() if not k.startswith("wall_")}
    if isinstance(v, list):
        return [without_wall(x) for x in v]
    return v


def digest(path, out):
    data = path.read_bytes()
    if path.suffix in (".json", ".md", ".txt", ".csv", ".arff", ".xml"):
        data = data.replace(str(out).encode(), b"{out}")  # paths printed into the results
        data = data.replace(str(ROOT).encode(), b"{root}")  # the checkout's, e.g. data files
    if path.suffix == ".json":
        data = json.dumps(without_wall(json.loads(data)), sort_keys=True).encode()
    return hashlib.sha256(data).hexdigest()


def run(binary, args, out):
    out.mkdir(parents=True, exist_ok=True)
    for segment in args.split(" && "):
        segment = segment.replace("{out}", str(out)).replace("{data}", str(ROOT / "data"))
        stdout = subprocess.DEVNULL
        if " > " in segment:
            segment, target = segment.split(" > ")
            stdout = open(target.strip(), "wb")
        subprocess.run([binary] + shlex.split(segment), check=True, stdout=stdout,
                       stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL, cwd=out)
    return "".join(f"{digest(p, out)}  {p.relative_to(out)}\n"
                   for p in sorted(out.rglob("*")) if p.is_file())


def main(argv):
    binary, mode, names = str(pathlib.Path(argv[0]).resolve()), argv[1], set(argv[2:])
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for name, args in cases():
            if names and name not in names:
                continue
            listing = run(binary, args, pathlib.Path(tmp) / name)
            golden = GOLDEN / "cases" / f"{name}.txt"
            if mode == "write":
                golden.write_text(listing)
            elif listing != golden.read_text():
                bad += 1
                print(f"{name}: differs from {golden}")
                theirs = dict(l.split("  ", 1)[::-1] for l in golden.read_text().splitlines())
                for line in listing.splitlines():
                    h, f = line.split("  ", 1)
                    if theirs.get(f) != h:
                        print(f"  {f}")
            else:
                print(f"{name}: same")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
