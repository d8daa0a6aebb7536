#!/usr/bin/python3
"""Peer comparison for bench_linear_shell: the linear shell system of the ICT face factored by
SciPy (scipy.sparse.linalg; SciPy has no sparse Cholesky) side by side with facegraph's LinearShell,
in one run.

    /usr/bin/python3 bench/peer_scipy_shell.py [--bench build/bench/bench_linear_shell]
                                               [--repeats 7]

Runs the bench program with --export=TMP (it writes each ICT system there: the free vertices'
matrix A_ff in CSC, a right-hand side and LinearShell's solution for it), then its ICT benchmarks,
then times SciPy on the same matrices:
  splu             splu(A) with its defaults (COLAMD ordering, partial pivoting)
  splu symmetric   splu(A, permc_spec='MMD_AT_PLUS_A', diag_pivot_thresh=0, SymmetricMode):
                   SuperLU used as an LDLᵀ-like factor of an SPD matrix
  factorized       scipy.sparse.linalg.factorized(A) (UMFPACK when scikit-umfpack is installed,
                   else SuperLU)
against facegraph's factor of the same matrix (ShellCholmod: core/sparse_cholesky, what LinearShell
uses; Eigen's SimplicialLDLT, ShellLdlt, which it replaced, is printed too), and, as a whole, the system
built from the mesh in numpy (bench/peer_numpy_retarget.py's shell_system: cotangent Laplacian,
lumped mass, roles, restriction) plus splu symmetric against LinearShell's constructor
(ShellFactor). Times are CPU times on both sides (the machine may be shared), SciPy's the median of
--repeats, facegraph's the median of 3 repetitions. The last column checks that each factor solves the exported system as LinearShell did.
"""
import argparse
import glob
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy
import scipy.sparse as sp
from scipy.sparse.linalg import factorized, splu

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import peer_numpy_retarget as peer  # noqa: E402  (the pipeline peer's shell system)


def find_bench():
    candidates = sorted(glob.glob(os.path.join(ROOT, "build*", "bench", "bench_linear_shell")),
                        key=os.path.getmtime)
    return candidates[-1] if candidates else None


def cpu_ms(fn, repeats):
    """Median CPU milliseconds of fn() over `repeats` calls, and its last result."""
    times, result = [], None
    for _ in range(repeats):
        start = time.process_time()
        result = fn()
        times.append((time.process_time() - start) * 1e3)
    return statistics.median(times), result


def load_system(folder, name, free):
    def read(suffix, dtype):
        return np.fromfile(os.path.join(folder, "%s_%s.bin" % (name, suffix)), dtype=dtype)
    A = sp.csc_matrix((read("data", np.float64), read("indices", np.int32),
                       read("indptr", np.int32)), shape=(free, free))
    rhs = read("rhs", np.float64).reshape((free, 3), order="F")
    x = read("x", np.float64).reshape((free, 3), order="F")
    return A, rhs, x


def ict_mesh_case(lower):
    """The bench's ICT cases (bench/linear_shell_bench.cpp ict_case) from the OBJ."""
    ict = os.path.join(peer.ROOT, "..", "shared", "data", "ict-face")
    V, faces = peer.read_obj(os.path.join(ict, "generic_neutral_mesh.obj"), faces=True)
    landmarks = json.load(open(os.path.join(ict, "landmarks.json")))["landmarks_multipie68"]
    nose_tip_y = V[landmarks[30], 1]
    region = np.flatnonzero(V[:, 1] < nose_tip_y) if lower else np.arange(len(V))
    constraints = np.array([landmarks[k] for k in range(68) if not lower or k <= 16 or k >= 48])
    return V, faces, region, constraints


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--bench", default=find_bench(), help="path to bench_linear_shell")
    parser.add_argument("--repeats", type=int, default=7, help="SciPy timings per variant")
    args = parser.parse_args()
    if not args.bench or not os.path.exists(args.bench):
        sys.exit("bench_linear_shell not found; build it or pass --bench")

    folder = tempfile.mkdtemp(prefix="fg_shell_")
    run = subprocess.run([args.bench, "--export=" + folder, "--benchmark_filter=Ict",
                          "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true",
                          "--benchmark_format=json"], check=True, capture_output=True, text=True)
    if not os.path.exists(os.path.join(folder, "systems.json")):
        sys.exit("bench_linear_shell exported nothing: " + run.stderr.strip())
    fg = {}
    for b in json.loads(run.stdout)["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        kind, case = b["run_name"].split("_", 2)[1:]
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
        fg[(kind, case)] = b["cpu_time"] * scale

    print("CPU ms (SciPy %s, numpy %s); ratios are SciPy / facegraph" % (scipy.__version__,
                                                                      np.__version__))
    print("%-26s %9s %9s %8s %9s %9s %8s %11s" % (
        "system / SciPy variant", "factor", "fg", "ratio", "solve", "fg", "ratio", "rel. error"))
    cases = {"ict_face": ("IctFace", False), "ict_lower_face": ("IctLowerFace", True)}
    for system in json.load(open(os.path.join(folder, "systems.json"))):
        name, free = system["name"], system["free"]
        case, lower = cases[name]
        A, rhs, x = load_system(folder, name, free)
        variants = {
            "splu": lambda: splu(A),
            "splu symmetric": lambda: splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                                           options={"SymmetricMode": True}),
            "factorized": lambda: factorized(A),
        }
        print("%s (%d free vertices, %d nonzeros)" % (name, free, A.nnz))
        for variant, make in variants.items():
            t_factor, factor = cpu_ms(make, args.repeats)
            solve = factor.solve if hasattr(factor, "solve") else (
                lambda b: np.column_stack([factor(b[:, j]) for j in range(b.shape[1])]))
            t_solve, y = cpu_ms(lambda: solve(rhs), 5 * args.repeats)
            error = np.linalg.norm(y - x) / np.linalg.norm(x)
            print("  %-24s %9.1f %9.1f %7.1fx %9.2f %9.2f %7.1fx %11.1e" % (
                variant, t_factor, fg[("ShellCholmod", case)],
                t_factor / fg[("ShellCholmod", case)], t_solve, fg[("ShellSolve", case)],
                t_solve / fg[("ShellSolve", case)], error))
        print("  %-24s %9.1f %9.1f %7.1fx" % (
            "(fg: Eigen SimplicialLDLT)", fg[("ShellLdlt", case)], fg[("ShellCholmod", case)],
            fg[("ShellLdlt", case)] / fg[("ShellCholmod", case)]))
        # The whole constructor: the system from the mesh, then the factor.
        V, faces, region, constraints = ict_mesh_case(lower)

        def build_and_factor():
            A_ff, _, free_vertices = peer.shell_system(V, faces, region, constraints)
            return splu(A_ff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                        options={"SymmetricMode": True}), free_vertices

        t_whole, (factor, free_vertices) = cpu_ms(build_and_factor, args.repeats)
        error = np.linalg.norm(factor.solve(rhs) - x) / np.linalg.norm(x)
        print("  %-24s %9.1f %9.1f %7.1fx %9s %9s %8s %11.1e" % (
            "system + splu symmetric", t_whole, fg[("ShellFactor", case)],
            t_whole / fg[("ShellFactor", case)], "", "", "", error))
        if len(free_vertices) != free:
            sys.exit("%s: numpy's system has %d free vertices, LinearShell's %d" % (
                name, len(free_vertices), free))
    print("(factor: fg = SparseCholesky (CHOLMOD) of the same matrix; system + factor: fg = the LinearShell "
          "constructor; solve: 3 right-hand sides, fg = LinearShell::solve)")


if __name__ == "__main__":
    main()
