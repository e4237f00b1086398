#!/usr/bin/env python3
"""The build's module graph, read from CMake itself (cmake --graphviz).

  target_graph.py BUILD_DIR --svg OUT.svg     draw the modules and apps (graphviz `dot`)
  target_graph.py BUILD_DIR --check-svg F     fail unless F shows the graph as it is
  target_graph.py BUILD_DIR --free A:B ...    fail if target A links target B, directly or not

Nodes are the project's libraries (sonarvision_MODULE, drawn as MODULE) and executables; edges
are CMake's link dependencies, public and private, drawn after a transitive reduction so the
picture shows the layering. The SVG carries the edge list in a comment, which --check-svg
compares with the build's, so the committed picture cannot go stale.
"""
import argparse
import pathlib
import re
import subprocess
import sys
import tempfile

APPS = {"sonarvision": "sonarvision", "sonarvision_ros_node": "sonarvision_ros_node"}
MARK = "sonarvision-module-graph:"


def read_graph(build_dir):
    """{target: set(direct dependencies)} for the project's libraries and apps."""
    with tempfile.TemporaryDirectory() as tmp:
        dot = pathlib.Path(tmp) / "g.dot"
        subprocess.run(["cmake", f"--graphviz={dot}", "."], cwd=build_dir, check=True,
                       stdout=subprocess.DEVNULL)
        text = dot.read_text()
    names = dict(re.findall(r'"(node\d+)" \[ label = "([^"\\]+)', text))
    deps = {}
    for a, b in re.findall(r'"(node\d+)" -> "(node\d+)"', text):
        deps.setdefault(names[a], set()).add(names[b])
    for n in names.values():
        deps.setdefault(n, set())
    keep = {n for n in deps if n.startswith("sonarvision_") or n in APPS}
    keep = {n for n in keep if not n.endswith("_test") and "fuzz" not in n}
    return {n: {d for d in deps[n] if d in keep} for n in keep}


def closure(graph, start):
    seen, todo = set(), [start]
    while todo:
        for d in graph.get(todo.pop(), ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def reduced_edges(graph):
    """Edges a -> b not implied by a longer path."""
    edges = []
    for a in sorted(graph):
        for b in sorted(graph[a]):
            if not any(b in closure(graph, c) for c in graph[a] if c != b):
                edges.append((a, b))
    return edges


def label(n):
    return APPS.get(n, n.removeprefix("sonarvision_"))


def edge_list(graph):
    return ";".join(f"{label(a)}->{label(b)}" for a, b in reduced_edges(graph))


def write_svg(graph, out):
    lines = ["digraph modules {", "  rankdir=BT; node [shape=box, fontname=Helvetica];"]
    for n in sorted(graph):
        style = ", style=filled, fillcolor=lightyellow" if n in APPS else ""
        lines.append(f'  "{label(n)}" [label="{label(n)}"{style}];')
    for a, b in reduced_edges(graph):
        lines.append(f'  "{label(a)}" -> "{label(b)}";')
    lines.append("}")
    svg = subprocess.run(["dot", "-Tsvg"], input="\n".join(lines), text=True, check=True,
                         capture_output=True).stdout
    svg = svg.replace("<svg", f"<!-- {MARK} {edge_list(graph)} -->\n<svg", 1)
    tmp = pathlib.Path(str(out) + ".tmp")
    tmp.write_text(svg)
    tmp.replace(out)


def check_svg(graph, path):
    """The picture's edges among the targets this build has (an optional module such as the
    ROS port may be off) must be the build's."""
    text = pathlib.Path(path).read_text()
    m = re.search(re.escape(MARK) + r" (\S*) -->", text)
    present = {label(n) for n in graph}
    drawn = [e for e in (m.group(1).split(";") if m else []) if e]
    drawn = ";".join(e for e in drawn if set(e.split("->")) <= present)
    if not m or drawn != edge_list(graph):
        print(f"{path}: the picture differs from the build's module graph; redraw it with "
              f"scripts/target_graph.py BUILD --svg {path}", file=sys.stderr)
        return 1
    return 0


def check_free(graph, pairs):
    bad = 0
    for pair in pairs:
        a, b = pair.split(":")
        if a not in graph:
            print(f"--free {pair}: no target {a}", file=sys.stderr)
            bad += 1
        elif b in closure(graph, a):
            print(f"{a} links {b} (it must not)", file=sys.stderr)
            bad += 1
    return bad


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("build_dir")
    p.add_argument("--svg")
    p.add_argument("--check-svg")
    p.add_argument("--free", nargs="*", default=[])
    a = p.parse_args()
    graph = read_graph(a.build_dir)
    if a.svg:
        write_svg(graph, a.svg)
    bad = check_free(graph, a.free)
    if a.check_svg:
        bad += check_svg(graph, a.check_svg)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
