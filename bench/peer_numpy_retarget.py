#!/usr/bin/python3
"""Peer for `facegraph retarget`: the same method (Kim et al. 2011 with facegraph's defaults for a
mesh source) written with numpy and SciPy, run on the same case folder, for an end-to-end ratio.

    /usr/bin/python3 bench/peer_numpy_retarget.py CASE_DIR [--out DIR] [--markers]
    /usr/bin/python3 bench/peer_numpy_retarget.py CASE_DIR --vs [--facegraph build/cli/facegraph]
                                                  [--runs 3] [--markers]

CASE_DIR is a case folder as facegraph reads it (core/retarget_case.hpp): OBJ meshes and frames,
markers.json, regions.json (optional), truth/ (optional). `bench_write_ict_case DIR` writes the
ICT-FaceKit case. What is computed is that of
`facegraph retarget CASE --residuals dense --strategy per_frame` with every other option at its
default (core/retarget.hpp, core/retarget_stages.cpp):

  1. TPS proportion match (U(r) = r, λ = 0) of the target neutral's markers onto the source's, the
     target rig warped by it, vertex regions by nearest marker;
  2. per region PCA of the deformed target at the markers (95% variance), source frames projected,
     problematic frames (per-axis extremes outside the target's range);
  3. bounded per-frame solve (0 ≤ w ≤ 1, λ = 1e-6·mean diag BᵀB) of every frame at the markers,
     each shape masked to its regions;
  4. mirror images of shapes the rig lacks (plane by ICP on the surface), each kept only if the
     5-fold leave-markers-out error falls; dense residuals of every problematic frame and region
     that needs a shape, brought back by the inverse TPS (Newton) and spread by the linear shell
     (cotangent L, ks·L + kb·L·M⁻¹·L, one sparse factorisation per region, scipy.sparse.linalg);
  5. the dense fit of every frame on the augmented rig, limited to the marker fit's marker error;
     per-frame marker, surface (vs truth) and held-out errors; weights, report.json and the rig as
     OBJs written to --out (facegraph also writes rig.glb and rig.fbx, which this peer does not).

Bounded solves use scipy.optimize.lsq_linear(method='bvls') frame by frame (SciPy has no batched
bounded solver) on the K×K Cholesky square root of BᵀB + λI, formed once per basis.
--markers: the marker-only default instead (`facegraph retarget CASE --residuals markers`:
no sculpted shapes, mirror images only, marker fit).

--vs: runs `facegraph retarget` and this script as whole processes, alternating A B A B, and prints
the median wall and CPU (user + sys, children included) times and their ratios.
"""
import argparse
import glob
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy
import scipy.sparse as sp
from scipy.linalg import cho_factor, solve_triangular
from scipy.optimize import lsq_linear
from scipy.sparse.csgraph import connected_components
from scipy.sparse.linalg import splu
from scipy.spatial import cKDTree
from scipy.spatial.distance import cdist

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FOLDS = 5

# --------------------------------------------------------------------------------------------
# Case folder


def read_obj(path, faces=False):
    """Vertices (#V×3) and, when asked, the polygon faces (list of index arrays) of an OBJ."""
    data = open(path, "rb").read()
    start = data.find(b"\nv ") + 1 if not data.startswith(b"v ") else 0
    end = data.find(b"\nf ")
    end = len(data) if end < 0 else end + 1
    V = np.loadtxt(data[start:end].splitlines(), usecols=(1, 2, 3), ndmin=2)
    if not faces:
        return V
    F = [np.array([int(t.split(b"/")[0]) - 1 for t in line.split()[1:]])
         for line in data[end:].splitlines() if line.startswith(b"f ")]
    return V, F


def read_sequence(folder):
    files = sorted(glob.glob(os.path.join(folder, "*.obj")))
    numbers = [int("".join(ch for ch in os.path.basename(f) if ch.isdigit())) for f in files]
    return numbers, np.stack([read_obj(f) for f in files])


def read_case(folder):
    if os.path.exists(os.path.join(folder, "target", "rig.json")):
        sys.exit("peer: rig.json (limits, relations) is not supported; default limits only")
    if not os.path.isdir(os.path.join(folder, "source", "frames")):
        sys.exit("peer: only an OBJ sequence source (source/frames/) is supported")
    c = {}
    c["source_neutral"], c["source_faces"] = read_obj(
        os.path.join(folder, "source", "neutral.obj"), faces=True)
    c["frame_numbers"], c["frames"] = read_sequence(os.path.join(folder, "source", "frames"))
    c["neutral"], c["faces"] = read_obj(os.path.join(folder, "target", "neutral.obj"), faces=True)
    shape_files = sorted(glob.glob(os.path.join(folder, "target", "shapes", "*.obj")))
    c["shape_names"] = [os.path.basename(f)[:-4] for f in shape_files]
    c["deltas"] = [read_obj(f) - c["neutral"] for f in shape_files]
    c["markers"] = json.load(open(os.path.join(folder, "markers.json")))["markers"]
    regions = os.path.join(folder, "regions.json")
    c["regions"] = json.load(open(regions)) if os.path.exists(regions) else None
    truth = os.path.join(folder, "truth")
    c["truth"] = read_sequence(truth)[1] if os.path.isdir(truth) else None
    return c


# --------------------------------------------------------------------------------------------
# Thin plate spline (core/tps.cpp)


class Tps:
    def __init__(self, frm, to, lam=0.0):
        self.targets, self.lam = to, lam
        self.centroid = frm.mean(0)
        self.scale = np.sqrt(((frm - self.centroid) ** 2).sum(1).mean())
        self.centers = (frm - self.centroid) / self.scale
        C = len(frm)
        A = np.zeros((C + 4, C + 4))
        A[:C, :C] = cdist(self.centers, self.centers) + lam * np.eye(C)
        A[:C, C] = A[C, :C] = 1.0
        A[:C, C + 1:] = self.centers
        A[C + 1:, :C] = self.centers.T
        rhs = np.zeros((C + 4, 3))
        rhs[:C] = to
        sol = np.linalg.solve(A, rhs)
        self.kernel, self.affine = sol[:C], sol[C:]

    def sources(self):
        return self.centers * self.scale + self.centroid

    def swapped(self):
        return Tps(self.targets, self.sources(), self.lam)

    def __call__(self, P):
        x = (P - self.centroid) / self.scale
        return self.affine[0] + x @ self.affine[1:] + cdist(x, self.centers) @ self.kernel

    def jacobian(self, P):
        """#P×3×3, J[a, b] = ∂T_a/∂x_b."""
        diff = ((P - self.centroid) / self.scale)[:, None, :] - self.centers[None]
        r = np.linalg.norm(diff, axis=2)
        unit = np.divide(diff, r[..., None], out=np.zeros_like(diff), where=r[..., None] > 0)
        J = self.affine[1:].T[None] + np.einsum("ca,pcb->pab", self.kernel, unit)
        return J / self.scale


def rms_spread(P):
    return np.sqrt(((P - P.mean(0)) ** 2).sum(1).mean())


def inverse_tps_displacement(warp, swapped, p, r, max_iterations=30, tolerance=1e-12):
    """e with T(p + e) = T(p) + r: swapped-fit guess, then damped Newton, all points at once."""
    goal = warp(p) + r
    x = swapped(goal)
    f = warp(x) - goal
    norm = np.linalg.norm(f, axis=1)
    tol = tolerance * rms_spread(warp.targets)
    active = np.flatnonzero(norm > tol)
    for _ in range(max_iterations):
        if active.size == 0:
            break
        J = warp.jacobian(x[active])
        det = np.linalg.det(J)
        ok = np.abs(det) > 1e-300
        step = np.empty((active.size, 3))
        if ok.any():
            step[ok] = -np.linalg.solve(J[ok], f[active[ok]][..., None])[..., 0]
        if (~ok).any():
            y = goal[active[~ok]]
            step[~ok] = swapped(y) - swapped(y + f[active[~ok]])
        improved = np.zeros(active.size, bool)
        for _halving in range(30):
            todo = np.flatnonzero(~improved)
            if todo.size == 0:
                break
            idx = active[todo]
            x_new = x[idx] + step[todo]
            f_new = warp(x_new) - goal[idx]
            n_new = np.linalg.norm(f_new, axis=1)
            better = n_new < norm[idx]
            x[idx[better]], f[idx[better]], norm[idx[better]] = (x_new[better], f_new[better],
                                                                 n_new[better])
            improved[todo[better]] = True
            step[todo[~better]] *= 0.5
        active = active[improved & (norm[active] > tol)]
    return x - p


def warp_delta(warp, neutral, warped_neutral, delta):
    out = np.zeros_like(delta)
    moving = np.flatnonzero((delta ** 2).sum(1) > 0)
    out[moving] = warp(neutral[moving] + delta[moving]) - warped_neutral[moving]
    return out


# --------------------------------------------------------------------------------------------
# Bounded solves (core/shape_weights.cpp, plain case: limits [0, 1], λ relative to mean diag BᵀB)

SOLVES = {"frames": 0}


def solve_gram(G, C, l2=1e-6):
    """min ½wᵀGw − wᵀc + ½λ‖w‖², 0 ≤ w ≤ 1, for every column c of C (#K×#F) → #F×#K."""
    K, F = G.shape[0], C.shape[1]
    W = np.zeros((F, K))
    live = np.flatnonzero(np.diag(G) > 0)
    if live.size == 0:
        return W
    H = G[np.ix_(live, live)].copy()
    H[np.diag_indices_from(H)] += l2 * np.diag(H).mean()
    U = cho_factor(H, lower=False)[0]
    U = np.triu(U)
    E = solve_triangular(U, C[live], trans="T", lower=False)  # Uᵀ E = C
    bounds = (np.zeros(live.size), np.ones(live.size))
    for f in range(F):
        W[f, live] = lsq_linear(U, E[:, f], bounds=bounds, method="bvls").x
    SOLVES["frames"] += F
    return W


def solve_weights(B, D, l2=1e-6):
    return solve_gram(B.T @ B, B.T @ D, l2)


def limit_marker_error(B, D, W_anchor, W_fit, slack=0.0):
    """core/supplemental.cpp limit_marker_error, every frame at once."""
    step = W_fit - W_anchor
    r0 = D - B @ W_anchor.T
    delta = B @ step.T
    a = (delta ** 2).sum(0)
    b = (r0 * delta).sum(0)
    c = ((1 + slack) ** 2 - 1) * (r0 ** 2).sum(0)
    over = a - 2 * b - c > 0
    t = np.ones(len(a))
    t[over] = np.clip((b[over] + np.sqrt(np.maximum(0, b[over] ** 2 + a[over] * c[over])))
                      / a[over], 0, 1)
    return W_anchor + t[:, None] * step


# --------------------------------------------------------------------------------------------
# Markers, regions, bases (core/supplemental.cpp)


class Match:
    """Stage 1 and what every later stage shares."""

    def __init__(self, c):
        ms = c["markers"]
        self.names = []
        for m in ms:
            if m["region"] not in self.names:
                self.names.append(m["region"])
        self.marker_region = np.array([self.names.index(m["region"]) for m in ms])
        self.region_markers = [np.flatnonzero(self.marker_region == r)
                               for r in range(len(self.names))]
        self.tv = np.array([m["target_vertex"] for m in ms])
        sv = np.array([m["source_vertex"] for m in ms])
        self.M = len(ms)
        self.source_neutral = c["source_neutral"]
        self.source_markers = c["source_neutral"][sv]
        self.D = (c["frames"][:, sv] - self.source_markers).reshape(len(c["frames"]), -1).T
        self.warp = Tps(c["neutral"][self.tv], self.source_markers)
        self.swapped = self.warp.swapped()
        N = c["neutral"]
        if c["regions"] is None:
            self.vertex_region = self.marker_region[
                np.argmin(cdist(N, N[self.tv], "sqeuclidean"), axis=1)]
        else:
            theirs = c["regions"]["regions"]
            to_ours = np.array([self.names.index(n) if n in self.names else -1 for n in theirs])
            self.vertex_region = to_ours[np.array(c["regions"]["target_vertex_region"])]

    def rows(self, r):
        return (3 * self.region_markers[r][:, None] + np.arange(3)).ravel()

    def shape_regions(self, delta, fraction=0.25):
        e = np.bincount(self.marker_region, (delta[self.tv] ** 2).sum(1),
                        minlength=len(self.names))
        most = e.max()
        if not most > 0:
            return []
        return [r for r in range(len(e)) if e[r] >= fraction * most or e[r] == most]

    def column(self, delta, regions=None):
        col = delta[self.tv].copy()
        if regions is not None:
            col[~np.isin(self.marker_region, regions)] = 0
        return col.ravel()

    def basis(self, deltas, regions=None):
        return np.stack([self.column(d, None if regions is None else regions[k])
                         for k, d in enumerate(deltas)], axis=1)

    def region_rms(self, R, r):
        """#F marker RMS of region r for marker-matrix columns R (#3M×#F)."""
        rows = R.reshape(self.M, 3, -1)[self.region_markers[r]]
        return np.sqrt((rows ** 2).sum(1).mean(0))


def held_out_distances(match, B, D, l2=1e-6):
    """#M×#F error at each marker from the solve of its fold without it (interleaved folds)."""
    fold_of = np.zeros(match.M, int)
    for markers in match.region_markers:
        fold_of[markers] = np.arange(len(markers)) % FOLDS
    out = np.zeros((match.M, D.shape[1]))
    for k in range(FOLDS):
        held = np.flatnonzero(fold_of == k)
        rows = (3 * held[:, None] + np.arange(3)).ravel()
        B_kept, D_kept = B.copy(), D.copy()
        B_kept[rows], D_kept[rows] = 0, 0
        W = solve_weights(B_kept, D_kept, l2)
        E = (D[rows] - B[rows] @ W.T).reshape(len(held), 3, -1)
        out[held] = np.sqrt((E ** 2).sum(1))
    return out


def held_out_rms(match, B, D):
    return np.sqrt((held_out_distances(match, B, D) ** 2).mean(0))


# --------------------------------------------------------------------------------------------
# PCA compare (core/expression_space.cpp)


def compare_space(target_data, source_data, variance_kept=0.95):
    K = target_data.shape[0]
    X = np.vstack([np.zeros(target_data.shape[1]), target_data])
    mean = X.mean(0)
    centred = X - mean
    _, sigma, vt = np.linalg.svd(centred, full_matrices=False)
    rank = int(np.sum(sigma > 1e-10 * sigma[0])) if sigma[0] > 0 else 0
    variance = sigma[:rank] ** 2 / K
    total = variance.sum()
    kept, cumulative = 0, 0.0
    while kept < rank and cumulative < variance_kept * total * (1 - 1e-12):
        cumulative += variance[kept]
        kept += 1
    axes = vt[:kept].T.copy()
    for a in range(kept):
        if axes[np.argmax(np.abs(axes[:, a])), a] < 0:
            axes[:, a] *= -1
    tp = centred @ axes
    spj = source_data @ axes - mean @ axes
    tmin, tmax = tp.min(0), tp.max(0)
    slack = 1e-9 * np.abs(tp).max() if kept else 0
    problematic = {}  # frame → reasons (axis, value, limit), insertion order = appearance
    for a in range(kept):
        top, bottom = int(np.argmax(spj[:, a])), int(np.argmin(spj[:, a]))
        if spj[top, a] > tmax[a] + slack:
            problematic.setdefault(top, []).append((a, spj[top, a], tmax[a]))
        if spj[bottom, a] < tmin[a] - slack:
            problematic.setdefault(bottom, []).append((a, spj[bottom, a], tmin[a]))
    excursion = {}
    for f, reasons in problematic.items():
        worst = 0.0
        for a, value, limit in reasons:
            reach, beyond = abs(limit - tp[0, a]), abs(value - limit)
            worst = max(worst, beyond / reach if reach > 0 else (np.inf if beyond > 0 else 0))
        excursion[f] = worst
    return {"axes": kept, "fraction": cumulative / total if total > 0 else 0,
            "problematic": list(problematic), "excursion": excursion}


# --------------------------------------------------------------------------------------------
# Mesh operators: triangulation, adjacency, rings, cotangent Laplacian, linear shell


def triangulate(faces):
    return np.array([(f[0], f[k], f[k + 1]) for f in faces for k in range(1, len(f) - 1)])


def adjacency(faces, n):
    a = np.concatenate(faces)
    b = np.concatenate([np.roll(f, -1) for f in faces])
    A = sp.coo_matrix((np.ones(len(a)), (a, b)), shape=(n, n)).tocsr()
    A = ((A + A.T) > 0).astype(np.int8)
    return A


def ring_distance(A, seeds, max_rings):
    dist = np.full(A.shape[0], -1)
    dist[seeds] = 0
    frontier = np.zeros(A.shape[0], bool)
    frontier[seeds] = True
    for ring in range(1, max_rings + 1):
        reached = (A @ frontier.astype(np.int8)) > 0
        new = reached & (dist < 0)
        dist[new] = ring
        frontier = new
    return dist


def cotangent_laplacian(V, T, max_cot=1e3, degenerate=1e-12):
    a, b, c = V[T[:, 0]], V[T[:, 1]], V[T[:, 2]]
    doubled = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    longest = np.maximum.reduce([((b - a) ** 2).sum(1), ((c - b) ** 2).sum(1),
                                 ((a - c) ** 2).sum(1)])
    doubled = np.where(0.5 * doubled > degenerate * longest, doubled, 0.0)
    good = doubled > 0
    I, J, W = [], [], []
    for corner in range(3):
        o, i, j = T[:, corner], T[:, (corner + 1) % 3], T[:, (corner + 2) % 3]
        dot = ((V[i] - V[o]) * (V[j] - V[o])).sum(1)
        w = 0.5 * np.clip(dot[good] / doubled[good], -max_cot, max_cot)
        i, j = i[good], j[good]
        I += [i, j, i, j]
        J += [j, i, i, j]
        W += [-w, -w, w, w]
    n = len(V)
    L = sp.coo_matrix((np.concatenate(W), (np.concatenate(I), np.concatenate(J))),
                      shape=(n, n)).tocsc()
    mass = np.bincount(T.ravel(), np.repeat(doubled / 6.0, 3), minlength=n)
    return L, mass


def shell_system(V, faces, region, constrained, ks=0.01, kb=1.0, A=None):
    """The restricted shell system of core/linear_shell.cpp: (A_ff, A_fc, free vertices)."""
    n = len(V)
    role = np.zeros(n, np.int8)  # 0 zero, 1 free, 2 prescribed
    role[region] = 1
    role[constrained] = 2
    T = triangulate(faces)
    L, mass = cotangent_laplacian(V, T)
    role[(role == 1) & ~(mass > 0)] = 0
    if A is None:
        A = adjacency(faces, n)
    free_mask = role == 1
    sub = A[free_mask][:, free_mask]
    count, label = connected_components(sub, directed=False)
    anchored = np.zeros(count, bool)
    touches = (A[free_mask] @ (~free_mask).astype(np.int8)) > 0
    anchored[label[touches]] = True
    free_idx = np.flatnonzero(free_mask)
    role[free_idx[~anchored[label]]] = 0
    free = np.flatnonzero(role == 1)
    inv_mass = np.where(mass > 0, mass[mass > 0].mean() / np.where(mass > 0, mass, 1), 0.0)
    L_free, L_con = L[:, free], L[:, constrained]
    weighted = sp.diags(inv_mass) @ L_free
    A_ff = ks * L_free[free] + kb * (weighted.T @ L_free)
    A_fc = ks * L_con[free] + kb * (weighted.T @ L_con)
    return A_ff.tocsc(), A_fc.tocsc(), free


class Shell:
    """Factored once per region (splu in its symmetric mode), solved once per new shape."""

    def __init__(self, V, faces, region, constrained, A=None):
        self.n, self.constrained = len(V), constrained
        A_ff, self.A_fc, self.free = shell_system(V, faces, region, constrained, A=A)
        self.lu = splu(A_ff, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True}) if len(self.free) else None

    def solve(self, prescribed):
        d = np.zeros((self.n, 3))
        d[self.constrained] = prescribed
        if self.lu is not None:
            d[self.free] = self.lu.solve(-(self.A_fc @ prescribed))
        return d


# --------------------------------------------------------------------------------------------
# Closest points on a triangle mesh and its mirror symmetry (core/mesh_symmetry.cpp)


def closest_on_triangles(p, a, b, c):
    """Barycentric closest points (Ericson 5.1.5) of p[i] on triangles (a[i], b[i], c[i])."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
    bp = p - b
    d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
    cp = p - c
    d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
    vc, vb, va = d1 * d4 - d3 * d2, d5 * d2 - d1 * d6, d3 * d6 - d5 * d4
    denom = va + vb + vc
    with np.errstate(divide="ignore", invalid="ignore"):
        v, w = vb / denom, vc / denom
        out = np.stack([1 - v - w, v, w], -1)
        edge_ab = d1 / (d1 - d3)
        edge_ac = d2 / (d2 - d6)
        edge_bc = (d4 - d3) / ((d4 - d3) + (d5 - d6))
    cases = [  # later cases are tested first in Ericson; apply in reverse precedence
        ((va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0), lambda: np.stack(
            [0 * edge_bc, 1 - edge_bc, edge_bc], -1)),
        ((vb <= 0) & (d2 >= 0) & (d6 <= 0), lambda: np.stack(
            [1 - edge_ac, 0 * edge_ac, edge_ac], -1)),
        ((d6 >= 0) & (d5 <= d6), lambda: np.broadcast_to([0.0, 0, 1], out.shape)),
        ((vc <= 0) & (d1 >= 0) & (d3 <= 0), lambda: np.stack(
            [1 - edge_ab, edge_ab, 0 * edge_ab], -1)),
        ((d3 >= 0) & (d4 <= d3), lambda: np.broadcast_to([0.0, 1, 0], out.shape)),
        ((d1 <= 0) & (d2 <= 0), lambda: np.broadcast_to([1.0, 0, 0], out.shape)),
    ]
    out = np.where(~(denom > 0)[..., None], np.array([1.0, 0, 0]), out)
    for mask, value in cases:
        out = np.where(mask[..., None], value(), out)
    return out


class Surface:
    """Closest points on a mesh: the k triangles of nearest centroid, each tested exactly."""

    def __init__(self, V, faces, k=12):
        self.V, self.T, self.k = V, triangulate(faces), k
        self.tree = cKDTree(V[self.T].mean(1))

    def find(self, Q):
        _, cand = self.tree.query(Q, self.k)
        tri = self.T[cand]  # #Q×k×3
        a, b, c = self.V[tri[..., 0]], self.V[tri[..., 1]], self.V[tri[..., 2]]
        bary = closest_on_triangles(Q[:, None], a, b, c)
        points = bary[..., :1] * a + bary[..., 1:2] * b + bary[..., 2:] * c
        dist = np.linalg.norm(points - Q[:, None], axis=-1)
        best = np.argmin(dist, axis=1)
        rows = np.arange(len(Q))
        return tri[rows, best], bary[rows, best], dist[rows, best]


def interpolate(corr, values):
    corners, bary, _ = corr
    return (bary[..., None] * values[corners]).sum(1)


def reflect(P, normal, offset):
    return P - 2.0 * (P @ normal - offset)[:, None] * normal


def find_mesh_symmetry(V, faces, iterations=10):
    centroid = V.mean(0)
    _, axes = np.linalg.eigh((V - centroid).T @ (V - centroid))
    surface = Surface(V, faces)
    tree = cKDTree(V)

    def sample(count):
        return V[::max(1, len(V) // count)]

    def rms(x):
        return np.sqrt(np.mean(x ** 2)) if len(x) else 0.0

    coarse, fine = sample(128), sample(1500)
    best, best_coarse = None, np.inf
    for a in range(3):
        plane = (axes[:, a], axes[:, a] @ centroid)
        e = rms(tree.query(reflect(coarse, *plane))[0])
        if e < best_coarse:
            best, best_coarse = plane, e
    scale = np.linalg.norm(V.max(0) - V.min(0))
    match = surface.find(reflect(fine, *best))
    best_rms = rms(match[2])
    for _ in range(iterations):
        S = interpolate(match, V)
        d = match[2]
        trim = 3.0 * np.partition(d, len(d) // 2)[len(d) // 2]
        kept = d <= trim
        u = fine[kept] - S[kept]
        values, vectors = np.linalg.eigh(u.T @ u)
        if not kept.any() or not values[2] > 0:
            break
        n = vectors[:, 2] * (1 if vectors[:, 2] @ best[0] >= 0 else -1)
        nxt = (n, np.mean((0.5 * (fine[kept] + S[kept])) @ n))
        c = surface.find(reflect(fine, *nxt))
        e = rms(c[2])
        moved = np.linalg.norm(nxt[0] - best[0]) > 1e-9 or abs(nxt[1] - best[1]) > 1e-9 * scale
        if not e <= best_rms:
            break
        best_rms, best, match = e, nxt, c
        if not moved:
            break
    return best, surface.find(reflect(V, *best))


def mirrored_shape_name(name):
    """core/mesh_symmetry.cpp's side conventions (Left/Right words, L/R letters)."""
    lower, best = name.lower(), None

    def consider(pos, length, replacement):
        nonlocal best
        if best is None or pos > best[0]:
            best = (pos, length, replacement)

    for word, other in (("left", "right"), ("right", "left")):
        pos = lower.find(word)
        while pos >= 0:
            end = pos + len(word)
            starts = pos == 0 or name[pos - 1] in "_.- :" or name[pos - 1].isdigit() or (
                name[pos].isupper() and name[pos - 1].islower())
            ends = end == len(name) or name[end] in "_.- :" or name[end].isdigit() or (
                name[end].isupper() and not name[pos + 1].isupper())
            if starts and ends:
                like = name[pos:end]
                rep = other.upper() if like.isupper() else (
                    other.capitalize() if like[0].isupper() else other)
                consider(pos, len(word), rep)
            pos = lower.find(word, pos + 1)
    for pos, ch in enumerate(name):
        if ch.lower() not in "lr":
            continue
        before = pos == 0 or name[pos - 1] in "_.- :"
        after = pos + 1 == len(name) or name[pos + 1] in "_.- :"
        camel_end = pos + 1 == len(name) and pos > 0 and ch.isupper() and name[pos - 1].islower()
        if (before and after and len(name) > 1) or camel_end:
            swapped = "r" if ch.lower() == "l" else "l"
            consider(pos, 1, swapped.upper() if ch.isupper() else swapped)
    if best is None:
        return ""
    return name[:best[0]] + best[2] + name[best[0] + best[1]:]


def missing_mirror_shapes(names, deltas, plane, mirror, same_fraction=0.5):
    normal = plane[0]
    out = []
    for k, delta in enumerate(deltas):
        size = np.linalg.norm(delta)
        if not size > 0:
            continue
        named = mirrored_shape_name(names[k])
        if named and named in names:
            continue
        image = interpolate(mirror, delta)
        image = image - 2.0 * (image @ normal)[:, None] * normal
        if any(np.linalg.norm(image - d) <= same_fraction * size for d in deltas):
            continue
        base = named or names[k] + "_mirror"
        name, n = base, 2
        while name in names:
            name, n = "%s_%d" % (base, n), n + 1
        out.append((k, name, image))
    return out


# --------------------------------------------------------------------------------------------
# The pipeline (core/retarget.cpp)


class Rigs:
    """The target rig and its warped twin, growing together, with each shape's regions."""

    def __init__(self, match, c):
        self.neutral = c["neutral"]
        self.warped_neutral = match.warp(c["neutral"])
        self.names = list(c["shape_names"])
        self.deltas = list(c["deltas"])
        self.twins = [warp_delta(match.warp, self.neutral, self.warped_neutral, d)
                      for d in self.deltas]
        self.regions = [match.shape_regions(t) for t in self.twins]

    def add(self, match, name, delta, twin):
        self.names.append(name)
        self.deltas.append(delta)
        self.twins.append(twin)
        self.regions.append(match.shape_regions(twin))


def dense_basis(twins):
    return np.stack([t.ravel() for t in twins], axis=1)


def marker_fit(match, rigs):
    return solve_weights(match.basis(rigs.twins, rigs.regions), match.D)


def fit(match, rigs, dense_D, dense):
    """The solve after the base one: dense fit limited to the marker fit's error, or markers."""
    W_marker = marker_fit(match, rigs)
    if not dense:
        return W_marker
    Bd = dense_basis(rigs.twins)
    W_dense = solve_gram(Bd.T @ Bd, Bd.T @ dense_D)
    return limit_marker_error(match.basis(rigs.twins), match.D, W_marker, W_dense, 0.0)


def add_mirror_shapes(match, rigs, faces):
    plane, mirror = find_mesh_symmetry(rigs.neutral, faces)
    candidates = missing_mirror_shapes(rigs.names, rigs.deltas, plane, mirror)
    if not candidates:
        return []
    B = match.basis(rigs.twins, rigs.regions)

    def error(basis):
        return (held_out_distances(match, basis, match.D) ** 2).sum()

    current = error(B)
    scored = []
    for k, name, image in candidates:
        twin = warp_delta(match.warp, rigs.neutral, rigs.warped_neutral, image)
        col = match.column(twin, match.shape_regions(twin))
        if not (col ** 2).sum() > 0:
            continue
        e = error(np.column_stack([B, col]))
        if e < current:
            scored.append((e, k, name, image, twin, col))
    added = []
    for _, k, name, image, twin, col in sorted(scored, key=lambda s: s[0]):
        trial = np.column_stack([B, col])
        e = error(trial)
        if not e < current:
            continue
        current, B = e, trial
        rigs.add(match, name, image, twin)
        added.append({"name": name, "mirror_of": rigs.names[k]})
    return added


def region_sculptor(match, rigs, faces, A, r, dense):
    region = np.flatnonzero(match.vertex_region == r)
    markers = match.tv[match.region_markers[r]]
    if dense:
        hops = ring_distance(A, np.flatnonzero(match.vertex_region != r), 2)
        constrained = np.union1d(region[hops[region] < 0], markers)
    else:
        constrained = markers
    return constrained, Shell(rigs.neutral, faces, region, constrained, A)


def retarget(c, dense=True):
    timings = {}
    clock = time.perf_counter()

    def lap(stage):
        nonlocal clock
        now = time.perf_counter()
        timings[stage] = (now - clock) * 1e3
        clock = now

    match = Match(c)
    rigs = Rigs(match, c)
    lap("tps_match")
    spaces = []
    for r in range(len(match.names)):
        rows = match.rows(r)
        target = np.stack([t[match.tv[match.region_markers[r]]].ravel() for t in rigs.twins])
        spaces.append(compare_space(target, match.D[rows].T))
    lap("pca_compare")
    W_base = marker_fit(match, rigs)
    K_base = len(rigs.names)
    R_base = match.D - match.basis(rigs.twins) @ W_base.T
    lap("base_solve")

    dense_D = None
    if dense:
        if len(c["source_neutral"]) != len(c["neutral"]) or any(
                len(a) != len(b) or (a != b).any() for a, b in zip(c["source_faces"], c["faces"])):
            sys.exit("peer: dense residuals need the source and target to share their topology")
        dense_D = (c["frames"] - c["source_neutral"]).reshape(len(c["frames"]), -1).T
    added = add_mirror_shapes(match, rigs, c["faces"])
    W_start = fit(match, rigs, dense_D, dense) if added else W_base
    R_start = match.D - match.basis(rigs.twins) @ W_start.T
    if dense:  # per_frame strategy on dense residuals
        A = adjacency(c["faces"], len(c["neutral"]))
        sculptors = {}
        motion = [match.region_rms(match.D, r) for r in range(len(match.names))]
        residual_rms = [match.region_rms(R_start, r) for r in range(len(match.names))]
        K_start = W_start.shape[1]
        for r, space in enumerate(spaces):
            for f in space["problematic"]:
                if not (space["excursion"][f] > 0.1 and
                        residual_rms[r][f] > max(0.0, 0.1 * motion[r][f])):
                    continue
                if r not in sculptors:
                    sculptors[r] = region_sculptor(match, rigs, c["faces"], A, r, dense)
                constrained, shell = sculptors[r]
                predicted = sum(W_start[f, k] * rigs.twins[k][constrained]
                                for k in range(K_start) if W_start[f, k] != 0)
                residual = (c["frames"][f] - c["source_neutral"])[constrained] - predicted
                rest = inverse_tps_displacement(match.warp, match.swapped,
                                                rigs.neutral[constrained], residual)
                delta = shell.solve(rest)
                twin = warp_delta(match.warp, rigs.neutral, rigs.warped_neutral, delta)
                name = "supp_%s_f%04d" % (match.names[r], c["frame_numbers"][f])
                rigs.add(match, name, delta, twin)
                added.append({"name": name, "region": match.names[r], "frame": f,
                              "residual_rms": residual_rms[r][f]})
    lap("supplemental")
    W = fit(match, rigs, dense_D, dense) if (added or dense) else W_base
    R_final = match.D - match.basis(rigs.twins) @ W.T
    lap("final_solve")

    report = {"marker_base": np.sqrt((R_base.reshape(match.M, 3, -1) ** 2).sum(1).mean(0)),
              "marker_final": np.sqrt((R_final.reshape(match.M, 3, -1) ** 2).sum(1).mean(0))}
    if c["truth"] is not None:
        deltas = np.stack([d.ravel() for d in rigs.deltas])  # #K×3V
        for key, weights in (("surface_base", W_base), ("surface_final", W)):
            Wk = np.zeros((len(W), len(rigs.names)))
            Wk[:, :weights.shape[1]] = weights
            err = (Wk @ deltas).reshape(len(W), -1, 3) + rigs.neutral - c["truth"]
            report[key] = np.sqrt((err ** 2).sum(2).mean(1))
    B = match.basis(rigs.twins, rigs.regions)
    report["held_out_base"] = held_out_rms(match, B[:, :K_base], match.D)
    report["held_out_final"] = held_out_rms(match, B, match.D) if B.shape[1] > K_base else \
        report["held_out_base"]
    lap("report")
    problematic = sorted({f for s in spaces for f in s["problematic"]})
    return {"match": match, "rigs": rigs, "W_base": W_base, "W": W, "added": added,
            "spaces": spaces, "report": report, "timings_ms": timings, "problematic": problematic}


# --------------------------------------------------------------------------------------------
# Outputs


def write_obj(path, V, faces_text):
    with open(path, "w") as f:
        f.write("# peer_numpy_retarget\n")
        np.savetxt(f, V, fmt="v %.17g %.17g %.17g")
        f.write(faces_text)


def write_outputs(out, c, res):
    os.makedirs(os.path.join(out, "rig", "shapes"), exist_ok=True)
    faces_text = "".join("f " + " ".join(str(i + 1) for i in face) + "\n" for face in c["faces"])
    rigs = res["rigs"]
    write_obj(os.path.join(out, "rig", "neutral.obj"), rigs.neutral, faces_text)
    for name, delta in zip(rigs.names, rigs.deltas):
        write_obj(os.path.join(out, "rig", "shapes", name + ".obj"), rigs.neutral + delta,
                  faces_text)
    for file, names, W in (("weights.csv", rigs.names, res["W"]),
                           ("weights_base.csv", rigs.names[:res["W_base"].shape[1]],
                            res["W_base"])):
        table = np.column_stack([c["frame_numbers"], W])
        np.savetxt(os.path.join(out, file), table, delimiter=",", comments="",
                   header="frame," + ",".join(names), fmt=["%d"] + ["%.17g"] * W.shape[1])
    rep = res["report"]
    summary = {key: {"mean": float(v.mean()), "worst": float(v.max()),
                     "worst_frame": int(c["frame_numbers"][int(np.argmax(v))])}
               for key, v in rep.items()}
    frames = [{"frame": int(n), **{key: float(v[f]) for key, v in rep.items()}}
              for f, n in enumerate(c["frame_numbers"])]
    regions = [{"name": res["match"].names[r], "axes": s["axes"],
                "variance_fraction_kept": s["fraction"], "problematic": s["problematic"]}
               for r, s in enumerate(res["spaces"])]
    added = [{k: (float(v) if isinstance(v, np.floating) else v) for k, v in a.items()}
             for a in res["added"]]
    with open(os.path.join(out, "report.json"), "w") as f:
        json.dump({"summary": summary, "added_shapes": added, "regions": regions,
                   "timings_ms": res["timings_ms"], "frames": frames}, f, indent=1)


# --------------------------------------------------------------------------------------------
# Runs


def run_peer(args):
    start = time.perf_counter()
    c = read_case(args.case)
    read_ms = (time.perf_counter() - start) * 1e3
    res = retarget(c, dense=not args.markers)
    write_start = time.perf_counter()
    out = args.out or tempfile.mkdtemp(prefix="peer_retarget_")
    write_outputs(out, c, res)
    write_ms = (time.perf_counter() - write_start) * 1e3
    rep = res["report"]
    print("peer_numpy_retarget (numpy %s, SciPy %s): %s" % (np.__version__, scipy.__version__,
                                                            "markers" if args.markers else
                                                            "dense per_frame"))
    print("%-14s %12s %12s %14s %13s %13s" % ("", "marker mean", "marker worst", "held-out mean",
                                             "surface mean", "surface worst"))
    for label, suffix in (("base", "base"), ("supplemental", "final")):
        m, h = rep["marker_" + suffix], rep["held_out_" + suffix]
        s = rep.get("surface_" + suffix)
        print("%-14s %12.6g %12.6g %14.6g %13s %13s" % (
            label, m.mean(), m.max(), h.mean(), "%.6g" % s.mean() if s is not None else "-",
            "%.6g" % s.max() if s is not None else "-"))
    names = ", ".join(a["name"] + (" (mirror of %s)" % a["mirror_of"] if "mirror_of" in a else "")
                      for a in res["added"])
    print("%d of %d frames problematic; %d shapes added: %s" % (
        len(res["problematic"]), len(c["frames"]), len(res["added"]), names))
    stages = dict(read=read_ms, **res["timings_ms"], write=write_ms)
    print("stages (ms): " + ", ".join("%s %.0f" % kv for kv in stages.items()) +
          "; %d bounded frame solves" % SOLVES["frames"])
    print("wrote %s; done in %.2f s" % (out, time.perf_counter() - start))


def find_facegraph():
    candidates = sorted(glob.glob(os.path.join(ROOT, "build*", "cli", "facegraph")),
                        key=os.path.getmtime)
    return candidates[-1] if candidates else None


def timed(command):
    """Wall and CPU (user + sys of the child) seconds of one whole process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    run = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:
        sys.exit("%s failed (%d):\n%s" % (command[0], run.returncode, run.stderr))
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def run_versus(args):
    fg = args.facegraph or find_facegraph()
    if not fg or not os.path.exists(fg):
        sys.exit("facegraph not found; build cli/facegraph or pass --facegraph")
    out = tempfile.mkdtemp(prefix="peer_vs_")
    mode = ["--residuals", "markers"] if args.markers else ["--residuals", "dense", "--strategy",
                                                           "per_frame"]
    commands = {
        "facegraph": [fg, "retarget", args.case, "--out", os.path.join(out, "fg")] + mode,
        "numpy": [sys.executable, os.path.abspath(__file__), args.case, "--out",
                  os.path.join(out, "peer")] + (["--markers"] if args.markers else []),
    }
    times = {name: [] for name in commands}
    for run in range(args.runs):
        for name, command in commands.items():  # A B A B
            times[name].append(timed(command))
            print("run %d %-9s wall %6.2f s  cpu %6.2f s" % ((run + 1, name) + times[name][-1]),
                  flush=True)
    med = {name: (statistics.median(t[0] for t in v), statistics.median(t[1] for t in v))
           for name, v in times.items()}
    print("median of %d (%s): facegraph wall %.2f s cpu %.2f s; numpy wall %.2f s cpu %.2f s; "
          "numpy/facegraph wall %.1fx, cpu %.1fx" % (
              args.runs, " ".join(mode), med["facegraph"][0], med["facegraph"][1],
              med["numpy"][0], med["numpy"][1], med["numpy"][0] / med["facegraph"][0],
              med["numpy"][1] / med["facegraph"][1]))
    fg_rep = json.load(open(os.path.join(out, "fg", "report.json")))["summary"]
    peer_rep = json.load(open(os.path.join(out, "peer", "report.json")))["summary"]
    print("%-22s %12s %12s" % ("mean over frames", "facegraph", "numpy"))
    for fg_key, peer_key in (("marker_rms_base", "marker_base"),
                             ("marker_rms_final", "marker_final"),
                             ("held_out_marker_rms_base", "held_out_base"),
                             ("held_out_marker_rms_final", "held_out_final"),
                             ("surface_rms_base", "surface_base"),
                             ("surface_rms_final", "surface_final")):
        if fg_key in fg_rep and peer_key in peer_rep:
            print("%-22s %12.6g %12.6g" % (peer_key, fg_rep[fg_key]["mean"],
                                           peer_rep[peer_key]["mean"]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("case", help="case folder (bench_write_ict_case writes the ICT one)")
    parser.add_argument("--out", help="output folder (default: a new temporary folder)")
    parser.add_argument("--markers", action="store_true",
                        help="the marker-only default (--residuals markers) instead of dense")
    parser.add_argument("--vs", action="store_true",
                        help="time facegraph retarget and this peer side by side")
    parser.add_argument("--facegraph", help="path to the facegraph binary (with --vs)")
    parser.add_argument("--runs", type=int, default=3, help="alternating runs of each (with --vs)")
    args = parser.parse_args()
    if not os.path.isdir(args.case):
        sys.exit("%s: no such case folder (bench_write_ict_case DIR writes the ICT case)"
                 % args.case)
    if args.vs:
        run_versus(args)
    else:
        run_peer(args)


if __name__ == "__main__":
    main()
