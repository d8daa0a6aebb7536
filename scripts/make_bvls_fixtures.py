#!/usr/bin/python3
"""Writes tests/data/bvls/*.json: bounded least-squares problems solved by SciPy's
lsq_linear(method='bvls'), which tests/core/bounded_lsq_test.cpp compares against.

Run with Debian's python3 (has numpy/scipy):  /usr/bin/python3 scripts/make_bvls_fixtures.py
The ICT fixture needs ../shared/data (ICT face + the ARKit capture); it is skipped when absent.

Each file: {"name", "rows", "cols", "B" (row-major), "d", "lower", "upper", "l2", "prior",
"scipy_w", "scipy_objective"}, objective = ½‖Bw − d‖² + ½·l2·‖w − prior‖². The l2 term is given
to SciPy by stacking √l2·I under B and √l2·prior under d. Numbers are stored with 17 significant
digits after rounding the data to 9, so C++ and Python read identical doubles.
"""
import csv
import json
import os
import sys

import numpy as np
from scipy.optimize import lsq_linear

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OUT = os.path.join(ROOT, "tests", "data", "bvls")
DATA = os.path.join(os.path.dirname(ROOT), "shared", "data")


def rounded(a):
    return np.array([float("%.9g" % x) for x in np.ravel(a)]).reshape(np.shape(a))


def solve_and_write(name, B, d, lower, upper, l2=0.0, prior=None):
    B, d = rounded(B), rounded(d)
    rows, cols = B.shape
    lower = np.broadcast_to(np.asarray(lower, float), (cols,)).copy()
    upper = np.broadcast_to(np.asarray(upper, float), (cols,)).copy()
    prior = np.zeros(cols) if prior is None else rounded(prior)
    A, b = B, d
    if l2 > 0:
        A = np.vstack([B, np.sqrt(l2) * np.eye(cols)])
        b = np.concatenate([d, np.sqrt(l2) * prior])
    res = lsq_linear(A, b, bounds=(lower, upper), method="bvls", tol=1e-15, max_iter=10000)
    w = res.x
    objective = 0.5 * np.sum((B @ w - d) ** 2) + 0.5 * l2 * np.sum((w - prior) ** 2)
    doc = {
        "name": name,
        "rows": rows,
        "cols": cols,
        "B": [float(x) for x in B.ravel()],
        "d": [float(x) for x in d],
        "lower": [float(x) for x in lower],
        "upper": [float(x) for x in upper],
        "l2": l2,
        "prior": [float(x) for x in prior],
        "scipy_status": int(res.status),
        "scipy_w": [float(x) for x in w],
        "scipy_objective": float(objective),
    }
    os.makedirs(OUT, exist_ok=True)
    path = os.path.join(OUT, name + ".json")
    with open(path, "w") as f:
        json.dump(doc, f, separators=(",", ":"))
        f.write("\n")
    print("%-28s %4dx%-3d l2=%-8g objective %.17g (status %d)" %
          (name, rows, cols, l2, objective, res.status))


def random_problems(rng):
    # Well conditioned, a mix of bound types at the optimum.
    B = rng.standard_normal((40, 12))
    solve_and_write("random_40x12", B, B @ rng.uniform(-0.5, 1.5, 12) +
                    0.3 * rng.standard_normal(40), 0.0, 1.0)
    # General box [-1, 2].
    B = rng.standard_normal((30, 10))
    solve_and_write("random_box_30x10", B, 3.0 * rng.standard_normal(30), -1.0, 2.0)
    # Rank deficient (rank 8 of 20 columns), λ > 0 for a unique optimum.
    B = rng.standard_normal((30, 8)) @ rng.standard_normal((8, 20))
    solve_and_write("rank8_30x20_l2", B, rng.standard_normal(30) * 4, 0.0, 1.0, l2=1e-3,
                    prior=rng.uniform(0, 1, 20))
    # More shapes than rows.
    B = rng.standard_normal((15, 25))
    solve_and_write("wide_15x25_l2", B, rng.standard_normal(15) * 3, 0.0, 1.0, l2=1e-2)
    # Ill conditioned: nearly collinear column pairs (condition ~1e6).
    base = rng.standard_normal((50, 8))
    B = np.hstack([base, base + 1e-6 * rng.standard_normal((50, 8))])
    solve_and_write("illcond_50x16_l2", B, base @ rng.uniform(0, 1, 8) +
                    0.1 * rng.standard_normal(50), 0.0, 1.0, l2=1e-8)


def read_vertices(path, indices):
    vertices = []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                vertices.append([float(x) for x in line.split()[1:4]])
    return np.array(vertices)[indices]


def arkit_to_ict(name):
    if name.endswith("Left"):
        name = name[:-4] + "_L"
    elif name.endswith("Right"):
        name = name[:-5] + "_R"
    return name[0].lower() + name[1:]


def ict_problem():
    ict = os.path.join(DATA, "ict-face")
    capture = os.path.join(DATA, "performance", "dao_arkit_weights.csv")
    if not os.path.isdir(ict) or not os.path.exists(capture):
        print("ICT data not found under %s: ICT fixture skipped" % DATA, file=sys.stderr)
        return
    meta = json.load(open(os.path.join(ict, "landmarks.json")))
    landmarks = np.array(meta["landmarks_multipie68"])
    lower = np.r_[0:17, 48:68]  # jaw line and mouth: the lower region
    names = meta["expressions"]
    neutral = read_vertices(os.path.join(ict, "generic_neutral_mesh.obj"), landmarks)[lower]
    B = np.column_stack([
        (read_vertices(os.path.join(ict, "expressions", n + ".obj"), landmarks)[lower] -
         neutral).ravel() for n in names
    ])
    identity = read_vertices(os.path.join(ict, "identity001.obj"), landmarks)[lower] - neutral
    with open(capture) as f:
        frames = list(csv.DictReader(f))
    row = frames[90]
    w = np.zeros(len(names))
    for column, value in row.items():
        ict_name = arkit_to_ict(column)
        for target in ([ict_name] if ict_name in names else
                       [ict_name + "_L", ict_name + "_R"]):
            if target in names:
                w[names.index(target)] = float(value)
    # Source frame on another identity: residual that the rig cannot explain.
    d = B @ w + 0.2 * identity.ravel()
    solve_and_write("ict_lower_frame90_l2", B, d, 0.0, 1.0, l2=1e-4)


if __name__ == "__main__":
    random_problems(np.random.default_rng(20110411))
    ict_problem()
