#!/usr/bin/env python3
"""Paired ratios of two arguments of a Google Benchmark, from its JSON output.

A run with --benchmark_repetitions=N --benchmark_enable_random_interleaving=true runs every
benchmark once per round, in a random order, N rounds. On a machine whose speed drifts over
minutes, the two arguments of one round ran seconds apart: the ratio within each round is
steadier than the ratio of the two medians. This prints, for each counter, the median of the N
per-round ratios B/A and a distribution-free 95 % interval of that median (order statistics of
the binomial(N, 1/2) distribution).

    ./build/bench/live_bench --benchmark_repetitions=20 \\
        --benchmark_enable_random_interleaving=true --benchmark_format=json \\
        --benchmark_out=live.json --benchmark_out_format=json
    python3 bench/paired_ratio.py live.json --arg clients --a 0 --b 4
"""
import argparse
import json
import math
import re
import sys


def median_interval(values):
    """The median and the ranks' 95 % interval of it (at least 95 % coverage)."""
    v = sorted(values)
    n = len(v)
    med = v[n // 2] if n % 2 else 0.5 * (v[n // 2 - 1] + v[n // 2])
    # The largest k with P(Binomial(n, 1/2) < k) <= 2.5 %: [v[k-1], v[n-k]] covers the median.
    k, tail = 0, 0.0
    while True:
        p = math.comb(n, k) / 2**n
        if tail + p > 0.025:
            break
        tail += p
        k += 1
    if k == 0:
        return med, None, None
    return med, v[k - 1], v[n - k]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("json", help="Google Benchmark JSON output (--benchmark_out)")
    ap.add_argument("--arg", default="clients", help="the argument's name (ArgName)")
    ap.add_argument("--a", default="0", help="the baseline value of the argument")
    ap.add_argument("--b", default="4", help="the compared value of the argument")
    args = ap.parse_args()
    try:
        with open(args.json) as f:
            runs = json.load(f)["benchmarks"]
    except (OSError, ValueError, KeyError) as e:
        sys.exit(f"{args.json}: not a Google Benchmark JSON output ({e})")
    key = re.compile(r"/%s:([^/]+)" % re.escape(args.arg))
    rounds = {}  # (family, round) -> {value: run}
    for r in runs:
        if r.get("run_type") != "iteration" or "error_occurred" in r:
            continue
        m = key.search(r["run_name"])
        if not m or m.group(1) not in (args.a, args.b):
            continue
        family = key.sub("", r["run_name"])
        rounds.setdefault((family, r.get("repetition_index", 0)), {})[m.group(1)] = r
    families = sorted({f for f, _ in rounds})
    if not families:
        sys.exit(f"{args.json}: no runs with {args.arg}:{args.a} and {args.arg}:{args.b}")
    for family in families:
        pairs = [p for (f, _), p in sorted(rounds.items()) if f == family and len(p) == 2]
        counters = [k for k, v in pairs[0][args.a].items()
                    if isinstance(v, (int, float)) and k not in
                    ("family_index", "per_family_instance_index", "repetitions",
                     "repetition_index", "threads", "iterations")]
        print(f"{family}: {len(pairs)} rounds, {args.arg} {args.b} against {args.a}")
        for c in counters:
            ratios = [p[args.b][c] / p[args.a][c] for p in pairs
                      if p[args.a].get(c) and isinstance(p[args.b].get(c), (int, float))]
            if not ratios:
                continue
            med, lo, hi = median_interval(ratios)
            ci = f" (95 %: {100 * (lo - 1):+.1f} % .. {100 * (hi - 1):+.1f} %)" if lo else ""
            print(f"  {c:>16}: {100 * (med - 1):+6.1f} %{ci}")


if __name__ == "__main__":
    main()
