#!/usr/bin/python3
"""Peer comparison for bench_bounded_lsq: SciPy's lsq_linear(method='bvls') and nnls on the SAME
problems, side by side with facegraph's per-frame times.

    /usr/bin/python3 bench/peer_scipy_bvls.py [--bench build-solve/bench/bench_bounded_lsq]
                                              [--frames 200]

Runs the bench program with --export=TMP (it writes each problem's B, frames D, λ and its own
batch solution W there), then its SolveWarm/SolveCold benchmarks, then times SciPy frame by frame.
Times are CPU times on both sides (the machine may be shared). λ > 0 is given to SciPy by stacking
√λ·I under B. nnls has no upper bound: it solves w ≥ 0 only (a lower bound on what a bounded
solve costs in SciPy). The last column checks that fg reaches SciPy's objective.
"""
import argparse
import glob
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.optimize import lsq_linear, nnls

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def find_bench():
    candidates = sorted(glob.glob(os.path.join(ROOT, "build*", "bench", "bench_bounded_lsq")),
                        key=os.path.getmtime)
    return candidates[-1] if candidates else None


def load(folder, name, suffix, shape):
    return np.fromfile(os.path.join(folder, "%s_%s.bin" % (name, suffix))).reshape(shape,
                                                                                    order="F")


def cpu_time_per_call(fn, calls):
    start = time.process_time()
    for c in calls:
        fn(c)
    return (time.process_time() - start) / len(calls) * 1e6


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bench", default=find_bench(), help="path to bench_bounded_lsq")
    parser.add_argument("--frames", type=int, default=200, help="frames per problem for SciPy")
    args = parser.parse_args()
    if not args.bench or not os.path.exists(args.bench):
        sys.exit("bench_bounded_lsq not found; build it or pass --bench")

    folder = tempfile.mkdtemp(prefix="fg_bvls_")
    run = subprocess.run([args.bench, "--export=" + folder, "--benchmark_filter=Solve",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True)
    fg_times = {}
    for b in json.loads(run.stdout)["benchmarks"]:
        kind, problem = b["name"].split("/")[:2]
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
        fg_times[(kind, problem)] = b["cpu_time"] * scale

    problems = json.load(open(os.path.join(folder, "problems.json")))
    header = ("problem", "fg warm", "fg cold", "bvls", "nnls", "bvls/warm", "nnls/warm",
              "bvls/cold", "objective fg-bvls")
    print("CPU µs per frame (SciPy %s, numpy %s)" % (__import__("scipy").__version__,
                                                     np.__version__))
    print("%-20s %8s %8s %9s %9s %10s %10s %10s %18s" % header)
    for p in problems:
        name, rows, cols, frames, l2 = p["name"], p["rows"], p["cols"], p["frames"], p["l2"]
        B = load(folder, name, "B", (rows, cols))
        D = load(folder, name, "D", (rows, frames))
        W = load(folder, name, "W", (cols, frames))
        A = np.vstack([B, np.sqrt(l2) * np.eye(cols)]) if l2 > 0 else B
        pad = np.zeros(cols) if l2 > 0 else np.zeros(0)
        used = range(min(args.frames, frames))
        rhs = [np.concatenate([D[:, f], pad]) for f in used]
        bounds = (np.full(cols, p["lower"]), np.full(cols, p["upper"]))
        solutions = []
        t_bvls = cpu_time_per_call(
            lambda b: solutions.append(lsq_linear(A, b, bounds=bounds, method="bvls",
                                                  tol=1e-12).x), rhs)
        t_nnls = cpu_time_per_call(lambda b: nnls(A, b, maxiter=50 * cols), rhs)

        def objective(w, f):
            return 0.5 * np.sum((B @ w - D[:, f]) ** 2) + 0.5 * l2 * np.sum(w ** 2)

        worst = max((objective(W[:, f], f) - objective(solutions[i], f)) /
                    max(objective(solutions[i], f), 1e-300) for i, f in enumerate(used))
        warm, cold = fg_times[("SolveWarm", name)], fg_times[("SolveCold", name)]
        print("%-20s %8.2f %8.2f %9.1f %9.1f %9.0fx %9.0fx %9.0fx %18.2e" %
              (name, warm, cold, t_bvls, t_nnls, t_bvls / warm, t_nnls / warm, t_bvls / cold,
               worst))
    print("(objective fg-bvls: the largest relative excess of fg's objective over SciPy's;"
          " negative means fg is lower)")


if __name__ == "__main__":
    main()
