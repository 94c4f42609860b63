"""A NumPy/SciPy implementation of screwkit's screw algorithm, the peer screwkit is timed against.

It reads the numeric model of `screwkit export FILE --json` (freedoms with their unit screws at the
reference, loops as signed factor lists in product order, the spanning tree, points, inputs and the
conditioning centre and length scale) and computes, as screwkit does:

* mobility at the reference: freedoms - rank of the stacked 6*loops x freedoms screw matrix, each
  screw conditioned (re-expressed about the joints' centroid, linear part over their RMS radius),
  the rank by SVD with relative tolerance 1e-9 (crates/kinematics/src/constraint.rs, mobility.rs);
* position: Newton on the loop residuals r_l = log(prod_k exp(s_k q_k S_k)) (loop-local frame,
  conditioned), with the exact Jacobian dexp^-1(r_l) [Ad(P_<k) s_k S_k] and least-squares steps,
  to a conditioned residual of 1e-12 (closure.rs, position.rs);
* velocity: the constraint sum_k s_k S_k(q) qd_k = 0 per loop with the loop terms' current
  screws, inputs given, passive rates by least squares; acceleration: the same matrix with the
  Lie-bracket bias sum_{i<j} [qd_i S_i, qd_j S_j] over each loop's terms in product order
  (motion.rs). The screws are taken in each loop's own frame (that of the body it starts from),
  as the residual's Jacobian has them: the world-frame system of motion.rs with each loop's six
  rows mapped by one invertible matrix, so the same rates and accelerations.

How it is organised (vectorised over freedoms, loops and loop terms; no Python loop over any of
them in the solvers):

* Every loop's running products P_<=k, for all loops at once, by a segmented parallel-prefix scan
  (Hillis-Steele): ceil(log2(longest loop)) rounds of batched 4x4 products over all loop terms, so
  the one long loop round a ring costs 10 rounds, not 800 sequential products.
* Body poses for the points by the spanning tree, composed by pointer jumping (log2(depth)
  batched products).
* Least squares by corrected semi-normal equations: a sparse LU (SuperLU, symmetric
  minimum-degree ordering) of J^T J and one refinement step with the true residual, the rows of
  long loops (the loop round a ring) kept out of J^T J as a quasi-definite bordered system (the
  passive Jacobian has full column rank for a mechanism its inputs drive; a rank-deficient one
  falls back to dense minimum-norm lstsq). `--dense`: LAPACK QR with column pivoting instead.

Run `python numpy_peer.py --help`. The driver (peers.py) imports it.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

RANK_TOLERANCE = 1e-9
NEWTON_TOLERANCE = 1e-12

# ---------------------------------------------------------------------------------------------
# SE(3), batched over leading axes. Twists are (w; v) 6-vectors, transforms 4x4 matrices.


def hat(w):
    z = np.zeros(w.shape[:-1] + (3, 3))
    z[..., 0, 1] = -w[..., 2]
    z[..., 0, 2] = w[..., 1]
    z[..., 1, 0] = w[..., 2]
    z[..., 1, 2] = -w[..., 0]
    z[..., 2, 0] = -w[..., 1]
    z[..., 2, 1] = w[..., 0]
    return z


def _series_or(t2, closed, series, small=1e-2):
    """closed(t2) where t2 >= small, the Taylor series elsewhere (t2 = theta^2)."""
    out = np.empty_like(t2)
    big = t2 >= small
    if big.any():
        out[big] = closed(t2[big])
    if (~big).any():
        s = t2[~big]
        out[~big] = sum(c * s**i for i, c in enumerate(series))
    return out


def _sin_over(t2):  # sin(t)/t
    return _series_or(t2, lambda s: np.sin(np.sqrt(s)) / np.sqrt(s), [1, -1 / 6, 1 / 120, -1 / 5040])


def _one_minus_cos_over2(t2):  # (1 - cos t)/t^2
    return _series_or(t2, lambda s: (1 - np.cos(np.sqrt(s))) / s, [1 / 2, -1 / 24, 1 / 720, -1 / 40320])


def _t_minus_sin_over3(t2):  # (t - sin t)/t^3
    def closed(s):
        t = np.sqrt(s)
        return (t - np.sin(t)) / (s * t)

    return _series_or(t2, closed, [1 / 6, -1 / 120, 1 / 5040, -1 / 362880])


def _q2(t2):  # (t^2 + 2 cos t - 2) / (2 t^4)
    return _series_or(
        t2, lambda s: (s + 2 * np.cos(np.sqrt(s)) - 2) / (2 * s * s), [1 / 24, -1 / 720, 1 / 40320, -1 / 3628800]
    )


def _q3(t2):  # (2 t - 3 sin t + t cos t) / (2 t^5)
    def closed(s):
        t = np.sqrt(s)
        return (2 * t - 3 * np.sin(t) + t * np.cos(t)) / (2 * s * s * t)

    return _series_or(t2, closed, [1 / 120, -1 / 2520, 1 / 120960, -1 / 9979200])


def _jl_inv(t2):  # 1/t^2 - (1 + cos t) / (2 t sin t)
    def closed(s):
        t = np.sqrt(s)
        return 1 / s - (1 + np.cos(t)) / (2 * t * np.sin(t))

    return _series_or(t2, closed, [1 / 12, 1 / 720, 1 / 30240, 1 / 1209600])


def exp_se3(xi):
    """exp of twists xi (..., 6) -> (..., 4, 4)."""
    w, v = xi[..., :3], xi[..., 3:]
    t2 = np.einsum("...i,...i->...", w, w)
    k = hat(w)
    kk = k @ k
    a, b, c = _sin_over(t2), _one_minus_cos_over2(t2), _t_minus_sin_over3(t2)
    eye = np.eye(3)
    g = np.zeros(xi.shape[:-1] + (4, 4))
    g[..., :3, :3] = eye + a[..., None, None] * k + b[..., None, None] * kk
    jl = eye + b[..., None, None] * k + c[..., None, None] * kk
    g[..., :3, 3] = np.einsum("...ij,...j->...i", jl, v)
    g[..., 3, 3] = 1.0
    return g


def log_so3(r):
    """log of rotations (..., 3, 3) -> (..., 3), |w| in [0, pi]."""
    vee = np.stack([r[..., 2, 1] - r[..., 1, 2], r[..., 0, 2] - r[..., 2, 0], r[..., 1, 0] - r[..., 0, 1]], -1)
    s = 0.5 * np.linalg.norm(vee, axis=-1)
    c = 0.5 * (np.trace(r, axis1=-2, axis2=-1) - 1.0)
    theta = np.arctan2(s, c)
    t2 = theta * theta
    f = np.where(t2 < 1e-2, 1 + t2 / 6 + 7 * t2 * t2 / 360, theta / np.where(s > 0, s, 1.0))
    w = 0.5 * f[..., None] * vee
    near_pi = c < -0.99
    if near_pi.any():  # axis from the symmetric part; sign from the skew part
        rs = r[near_pi]
        th = theta[near_pi]
        m = 0.5 * (rs + np.swapaxes(rs, -1, -2)) - np.cos(th)[:, None, None] * np.eye(3)
        m = m / (1 - np.cos(th))[:, None, None]  # = n n^T
        col = np.argmax(np.diagonal(m, axis1=-2, axis2=-1), axis=-1)
        n = m[np.arange(len(col)), :, col]
        n = n / np.linalg.norm(n, axis=-1, keepdims=True)
        sign = np.sign(np.einsum("ij,ij->i", n, vee[near_pi]))
        sign[sign == 0] = 1.0
        w[near_pi] = n * (sign * th)[:, None]
    return w


def jl_so3_inv(w):
    t2 = np.einsum("...i,...i->...", w, w)
    k = hat(w)
    return np.eye(3) - 0.5 * k + _jl_inv(t2)[..., None, None] * (k @ k)


def log_se3(g):
    w = log_so3(g[..., :3, :3])
    v = np.einsum("...ij,...j->...i", jl_so3_inv(w), g[..., :3, 3])
    return np.concatenate([w, v], -1)


def act(g, xi):
    """Ad(g) xi, batched: g (..., 4, 4), xi (..., 6)."""
    r, p = g[..., :3, :3], g[..., :3, 3]
    w = np.einsum("...ij,...j->...i", r, xi[..., :3])
    v = np.cross(p, w) + np.einsum("...ij,...j->...i", r, xi[..., 3:])
    return np.concatenate([w, v], -1)


def bracket(a, b):
    """[a, b] = (wa x wb; wa x vb + va x wb)."""
    wa, va, wb, vb = a[..., :3], a[..., 3:], b[..., :3], b[..., 3:]
    return np.concatenate([np.cross(wa, wb), np.cross(wa, vb) + np.cross(va, wb)], -1)


def dexp_inv(xi):
    """Inverse left Jacobian of SE(3): [[J^-1, 0], [-J^-1 Q J^-1, J^-1]] (Barfoot's Q)."""
    w, v = xi[..., :3], xi[..., 3:]
    t2 = np.einsum("...i,...i->...", w, w)
    ww, vv = hat(w), hat(v)
    wv = ww @ vv
    wvw = wv @ ww
    www = ww @ ww
    c1, c2, c3 = (x[..., None, None] for x in (_t_minus_sin_over3(t2), _q2(t2), _q3(t2)))
    q = 0.5 * vv + c1 * (wv + vv @ ww + wvw) + c2 * (www @ vv + vv @ www - 3 * wvw) + c3 * (wvw @ ww + ww @ wvw)
    ji = jl_so3_inv(w)
    out = np.zeros(xi.shape[:-1] + (6, 6))
    out[..., :3, :3] = ji
    out[..., 3:, 3:] = ji
    out[..., 3:, :3] = -ji @ q @ ji
    return out


# ---------------------------------------------------------------------------------------------
# The model


class Model:
    """The exported model, arranged for batched evaluation."""

    def __init__(self, ex: dict):
        self.name = ex["mechanism"]
        fr = ex["freedoms"]
        self.n = len(fr)
        self.S = np.array([f["screw"] for f in fr], dtype=float).reshape(-1, 6)
        self.labels = [f["label"] for f in fr]
        self.index = {lab: i for i, lab in enumerate(self.labels)}
        self.inputs = np.array([self.index[i] for i in ex["inputs"]], dtype=int)
        self.passive = np.setdiff1d(np.arange(self.n), self.inputs)
        c = np.array(ex["conditioning"]["center"], dtype=float)
        scale = float(ex["conditioning"]["length_scale"])
        self.C = np.eye(6)
        self.C[3:, :3] = -hat(c) / scale
        self.C[3:, 3:] /= scale

        # Loops: all terms in one flat array, loop after loop, each in product order.
        loops = ex["loops"]
        self.L = len(loops)
        self.pair_loop = np.array([li for li, l in enumerate(loops) for _ in l], dtype=int)
        self.pair_f = np.array([t["freedom"] for l in loops for t in l], dtype=int)
        self.pair_sign = np.array([t["sign"] for l in loops for t in l], dtype=float)
        self.T = len(self.pair_f)
        lens = np.array([len(l) for l in loops], dtype=int)
        assert (lens > 0).all(), "a loop has terms"
        self.loop_start = np.r_[0, np.cumsum(lens)[:-1]].astype(int)
        self.loop_last = self.loop_start + lens - 1
        pos = np.arange(self.T) - self.loop_start[self.pair_loop]  # position within the loop
        self.pair_first = pos == 0
        # Scan rounds: in round d, term k takes the product of terms k-d..k when k-d is in its loop.
        self.scan = []
        d = 1
        while d < (lens.max() if self.L else 0):
            k = np.flatnonzero(pos >= d)
            self.scan.append((k, k - d))
            d *= 2
        # Long loops, whose rows the least squares keeps out of J^T J (see LeastSquares): more
        # than 32 terms and 4 times the median, when their blocks would hold > 1e5 entries.
        long_ = (lens > max(32, 4 * np.median(lens))) if self.L else lens.astype(bool)
        if (lens[long_] ** 2).sum() <= 1e5:
            long_[:] = False
        self.dense_rows = np.repeat(long_, 6)
        self._patterns = {}

        # The spanning tree, for the points: each body's parent and the factors to it.
        names = ex["bodies"]
        self.B = len(names)
        bidx = {b: i for i, b in enumerate(names)}
        ground = bidx[ex["ground"]]
        self.parent = np.full(self.B, ground)
        depth = np.zeros(self.B, dtype=int)
        self.tree_body = np.array([bidx[t["body"]] for t in ex["tree"]], dtype=int)
        self.tree_f = np.full((len(ex["tree"]), 3), -1)
        self.tree_sign = np.zeros((len(ex["tree"]), 3))
        for i, t in enumerate(ex["tree"]):  # breadth-first: parents first
            b, p = bidx[t["body"]], bidx[t["parent"]]
            self.parent[b] = p
            depth[b] = depth[p] + 1
            for k, fac in enumerate(t["factors"]):
                self.tree_f[i, k], self.tree_sign[i, k] = fac["freedom"], fac["sign"]
        self.jumps = max(1, math.ceil(math.log2(depth.max() + 1))) if self.B else 0
        self.point_ids = [p["id"] for p in ex["points"]]
        self.point_body = np.array([bidx[p["body"]] for p in ex["points"]], dtype=int)
        self.point_ref = np.array([p["position"] for p in ex["points"]], dtype=float).reshape(-1, 3)

    def condition(self, twists):
        """Conditioned coordinates of twists (..., 6): about the centre, linear part over the
        length scale. (einsum, not BLAS: a threaded GEMM of a tall (n, 6) x (6, 6) product
        costs more in thread start-up than it computes.)"""
        return np.einsum("ij,...j->...i", self.C, twists)

    # -- kinematics --------------------------------------------------------------------------

    def evaluate(self, q):
        """Loop products, residuals and the loop terms' current screws at q."""
        xi = (self.pair_sign * q[self.pair_f])[:, None] * self.S[self.pair_f]
        x = exp_se3(xi)  # every loop term's factor
        inc = x.copy()
        for k, j in self.scan:  # inclusive prefix products within each loop
            inc[k] = inc[j] @ inc[k]
        exc = np.empty_like(inc)  # products of the terms before each term
        exc[1:] = inc[:-1]
        exc[self.pair_first] = np.eye(4)
        r = log_se3(inc[self.loop_last])
        # current screw of every loop term, in its loop's frame: Ad(P_<k) (s_k S_k)
        tw = act(exc, self.pair_sign[:, None] * self.S[self.pair_f])
        return {"q": q, "r": r, "rc": self.condition(r), "tw": tw}

    def residual_norm(self, ev):
        return float(np.abs(ev["rc"]).max()) if self.L else 0.0

    def _pattern(self, columns):
        """The fixed CSC structure of the loop-term entries in `columns` (cached): the loop
        terms kept, and the permutation of their 6 values each into CSC order."""
        key = columns.tobytes()
        if key not in self._patterns:
            col_of = np.full(self.n, -1)
            col_of[columns] = np.arange(len(columns))
            keep = np.flatnonzero(col_of[self.pair_f] >= 0)
            rows = (6 * self.pair_loop[keep][:, None] + np.arange(6)).ravel()
            cols = np.repeat(col_of[self.pair_f[keep]], 6)
            order = np.lexsort((rows, cols))
            # a freedom enters a loop at most once, so (row, col) pairs are distinct
            indptr = np.zeros(len(columns) + 1, dtype=np.int64)
            np.cumsum(np.bincount(cols, minlength=len(columns)), out=indptr[1:])
            self._patterns[key] = (keep, order, rows[order], indptr)
        return self._patterns[key]

    def _assemble(self, vals, pattern, ncols):
        keep, order, indices, indptr = pattern
        return sp.csc_matrix((vals.ravel()[order], indices, indptr), shape=(6 * self.L, ncols))

    def jacobian(self, ev, columns):
        """Sparse conditioned Jacobian of the loop residuals with respect to q[columns]:
        C dexp^-1(r_l) Ad(P_<k) (s_k S_k) for every term k of loop l."""
        pattern = self._pattern(columns)
        keep = pattern[0]
        m = np.einsum("ij,ljk->lik", self.C, dexp_inv(ev["r"]))
        vals = np.einsum("tij,tj->ti", m[self.pair_loop[keep]], ev["tw"][keep])
        return self._assemble(vals, pattern, len(columns))

    def screw_matrix(self, ev, columns):
        """The conditioned matrix of the loop terms' current screws (velocity, acceleration)."""
        pattern = self._pattern(columns)
        return self._assemble(self.condition(ev["tw"][pattern[0]]), pattern, len(columns))

    def lie_bias(self, ev, qd):
        """sum_{i<j} [qd_i S_i, qd_j S_j] per loop, in product order, conditioned (6L,)."""
        V = ev["tw"] * qd[self.pair_f][:, None]
        cs = np.cumsum(V, axis=0)  # each loop's terms sum to ~0 at closure: no growth across loops
        before = cs - V
        before -= np.repeat(before[self.loop_start], np.diff(np.r_[self.loop_start, self.T]), axis=0)
        bias = np.add.reduceat(bracket(before, V), self.loop_start, axis=0)
        return self.condition(bias).ravel()

    def body_poses(self, q):
        """E_b(q) of every body by the tree, composed by pointer jumping."""
        f = self.tree_f
        xi = np.where(f[..., None] >= 0, (self.tree_sign * q[np.maximum(f, 0)])[..., None] * self.S[np.maximum(f, 0)], 0.0)
        x = exp_se3(xi)  # (entries, 3, 4, 4); empty slots are exp(0) = I
        acc = np.broadcast_to(np.eye(4), (self.B, 4, 4)).copy()
        acc[self.tree_body] = x[:, 0] @ x[:, 1] @ x[:, 2]
        anc = self.parent.copy()
        for _ in range(self.jumps):
            acc = acc[anc] @ acc
            anc = anc[anc]
        return acc

    def points(self, q):
        g = self.body_poses(q)[self.point_body]
        return np.einsum("pij,pj->pi", g[:, :3, :3], self.point_ref) + g[:, :3, 3]

    def reference_matrix(self):
        """Dense conditioned screw matrix at the reference (6L x n)."""
        a = np.zeros((6 * self.L, self.n))
        e = self.condition(self.pair_sign[:, None] * self.S[self.pair_f])
        rows = (6 * self.pair_loop[:, None] + np.arange(6)).ravel()
        np.add.at(a, (rows, np.repeat(self.pair_f, 6)), e.ravel())
        return a


# ---------------------------------------------------------------------------------------------
# Linear algebra


class LeastSquares:
    """Least-squares solves with one matrix: x = argmin |J x - b|.

    Sparse (default): corrected semi-normal equations (Bjorck): a sparse LU (SuperLU, symmetric
    minimum-degree ordering, diagonal pivots) of J^T J, x = (J^T J)^-1 J^T b, then one
    refinement step with the true residual b - J x, which recovers the accuracy of a QR solve.
    Rows of long loops (`dense_rows`: a ring's closing loops run all the way round it) would
    fill J^T J with a dense block of their length squared; they are kept out of it, as the
    quasi-definite system [[Js^T Js, Jd^T], [Jd, -I]] [x; y] = [J^T b; 0], whose Schur
    complement is J^T J. If the refined normal equations are not met (J column-rank deficient,
    e.g. idle freedoms), the solve falls back to dense minimum-norm lstsq (SVD, relative
    tolerance 1e-9, as screwkit). Dense (--dense): LAPACK QR with column pivoting.
    """

    def __init__(self, j, dense=False, dense_rows=None):
        self.j = j.tocsr()
        self.m, self.n = j.shape
        self.dense = dense
        self.fallback = None
        self.extra = 0
        if self.n == 0:
            return
        if dense:
            jd = self.j.toarray()
            self.q, self.r, self.perm = sla.qr(jd, mode="economic", pivoting=True, check_finite=False)
            d = np.abs(np.diag(self.r))
            if int((d > RANK_TOLERANCE * d[0]).sum()) < self.n:
                self.fallback = jd
            return
        self.jt = self.j.T.tocsr()
        if dense_rows is not None and dense_rows.any():
            js, jd = self.j[~dense_rows], self.j[dense_rows]
            self.extra = jd.shape[0]
            a = sp.bmat([[js.T @ js, jd.T], [jd, -sp.identity(self.extra)]], format="csc")
        else:
            a = (self.jt @ self.j).tocsc()
        self.a = a
        self._factor(0.0)

    def _factor(self, pivot_threshold):
        try:
            self.lu = spla.splu(self.a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=pivot_threshold,
                                options={"SymmetricMode": True})
        except RuntimeError:  # exactly singular
            self.fallback = self.j.toarray()

    def _normal(self, r):
        """(J^T J)^-1 r."""
        if self.extra:
            return self.lu.solve(np.concatenate([r, np.zeros(self.extra)]))[: self.n]
        return self.lu.solve(r)

    def solve(self, b):
        if self.n == 0:
            return np.zeros(0)
        scale = max(np.abs(b).max(), 1e-300)
        for retry in (0.1, None):
            if self.fallback is not None or self.dense:
                break
            x = self._normal(self.jt @ b)
            x += self._normal(self.jt @ (b - self.j @ x))
            g = self.jt @ (b - self.j @ x)  # the normal equations' residual
            if np.isfinite(x).all() and np.abs(g).max() <= 1e-9 * scale:
                return x
            if retry is None:
                self.fallback = self.j.toarray()
            else:
                self._factor(retry)  # allow off-diagonal pivots
        if self.fallback is not None:  # minimum-norm, SVD-based
            return sla.lstsq(self.fallback, b, cond=RANK_TOLERANCE, check_finite=False)[0]
        y = self.q.T @ b
        x = np.zeros(self.n)
        x[self.perm] = sla.solve_triangular(self.r, y, check_finite=False)
        return x


# ---------------------------------------------------------------------------------------------
# Tasks


def mobility(model: Model):
    a = model.reference_matrix()
    s = sla.svd(a, compute_uv=False, lapack_driver="gesdd", check_finite=False, overwrite_a=True)
    rank = int((s > RANK_TOLERANCE * s[0]).sum()) if s.size else 0
    return {"freedoms": model.n, "rank": rank, "mobility": model.n - rank}


def newton(model: Model, q, dense=False, tol=NEWTON_TOLERANCE, max_iterations=25):
    """Newton with the inputs held; returns (q, iterations, evaluation at q)."""
    q = q.copy()
    for it in range(max_iterations + 1):
        ev = model.evaluate(q)
        norm = model.residual_norm(ev)
        if norm <= tol:
            return q, it, ev
        if not np.isfinite(norm) or it == max_iterations:
            raise RuntimeError(f"Newton stalled at residual {norm:.3e} after {it} iterations")
        jac = model.jacobian(ev, model.passive)
        q[model.passive] += LeastSquares(jac, dense, model.dense_rows).solve(-ev["rc"].ravel())
    raise AssertionError("unreachable")


def rates(model: Model, ev, input_rates, input_accels, dense=False):
    """Velocity and Lie-bracket acceleration at an assembled configuration."""
    ap = model.screw_matrix(ev, model.passive)
    ai = model.screw_matrix(ev, model.inputs)
    ls = LeastSquares(ap, dense, model.dense_rows)
    qd = np.zeros(model.n)
    qd[model.inputs] = input_rates
    qd[model.passive] = ls.solve(-(ai @ input_rates))
    bias = model.lie_bias(ev, qd)
    qdd = np.zeros(model.n)
    qdd[model.inputs] = input_accels
    qdd[model.passive] = ls.solve(-bias - ai @ input_accels)
    return qd, qdd


def position(model: Model, value, dense=False):
    """One Newton corrector from the reference with the inputs moved to `value`."""
    q = np.zeros(model.n)
    q[model.inputs] = value
    q, its, ev = newton(model, q, dense)
    return q, its, ev


def quintic(t, T, delta):
    tau = t / T
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    ds = (30 * tau**2 - 60 * tau**3 + 30 * tau**4) / T
    dds = (60 * tau - 180 * tau**2 + 120 * tau**3) / T**2
    return delta * s, delta * ds, delta * dds


def trajectory(model: Model, to=0.3, duration=1.0, steps=1000, dense=False):
    """The input follows the quintic from 0 to `to` over `duration`, sampled at steps + 1
    instants; each sample: Newton from the previous configuration with a second-order predictor,
    then velocity, then acceleration."""
    q = np.zeros(model.n)
    qd = np.zeros(model.n)
    qdd = np.zeros(model.n)
    h = duration / steps
    iterations = 0
    for k in range(steps + 1):
        x, xd, xdd = quintic(k * h, duration, to)
        if k > 0:
            q = q + h * qd + 0.5 * h * h * qdd
        q[model.inputs] = x
        q, its, ev = newton(model, q, dense)
        iterations += its
        qd, qdd = rates(model, ev, np.full(len(model.inputs), xd), np.full(len(model.inputs), xdd), dense)
    return q, qd, qdd, ev, iterations


# ---------------------------------------------------------------------------------------------
# Self-checks (not timed): the tree-based loops against the plain products, the Jacobian against
# finite differences, the velocity against the residual's derivative.


def selfcheck(model: Model, ex: dict, seed=1):
    rng = np.random.default_rng(seed)
    q = 0.3 * rng.standard_normal(model.n)
    ev = model.evaluate(q)
    worst = 0.0
    for li, factors in enumerate(ex["loops"]):
        g = np.eye(4)
        for fac in factors:
            g = g @ exp_se3(fac["sign"] * q[fac["freedom"]] * model.S[fac["freedom"]])
        worst = max(worst, np.abs(log_se3(g) - ev["r"][li]).max())
    assert worst < 1e-9, f"scanned loop residuals differ from sequential products by {worst:.2e}"
    jac = model.jacobian(ev, np.arange(model.n)).toarray()
    eps = 1e-6
    for i in rng.choice(model.n, size=min(model.n, 12), replace=False):
        dq = np.zeros(model.n)
        dq[i] = eps
        fd = (model.evaluate(q + dq)["rc"].ravel() - model.evaluate(q - dq)["rc"].ravel()) / (2 * eps)
        err = np.abs(fd - jac[:, i]).max()
        assert err < 1e-6, f"Jacobian column {i} differs from central differences by {err:.2e}"
    # At an assembled configuration the rates keep the loops closed to second order: along
    # q(t) = q + t qd + t^2/2 qdd the residual's second difference vanishes (and does not
    # without qdd, so the bias is really being checked).
    q0, _, ev0 = position(model, 0.05)
    qd, qdd = rates(model, ev0, np.ones(len(model.inputs)), np.zeros(len(model.inputs)))
    h = 1e-4

    def second(acc):
        rp = model.evaluate(q0 + h * qd + 0.5 * h * h * acc)["rc"]
        rm = model.evaluate(q0 - h * qd + 0.5 * h * h * acc)["rc"]
        return np.abs(rp + rm - 2 * ev0["rc"]).max() / h**2

    with_qdd, without = second(qdd), second(np.zeros(model.n))
    assert with_qdd < 1e-5 * max(without, 1.0), f"second derivative {with_qdd:.2e} (without qdd {without:.2e})"
    # exp/log round trip over a range of angles, including the series branches and near pi
    xi = rng.standard_normal((64, 6))
    xi[:, :3] *= (np.linspace(1e-9, 3.1, 64) / np.linalg.norm(xi[:, :3], axis=1))[:, None]
    assert np.abs(log_se3(exp_se3(xi)) - xi).max() < 1e-9
    return {"loop_products": worst, "jacobian": "ok", "acceleration_second_difference": with_qdd,
            "without_acceleration": without}


# ---------------------------------------------------------------------------------------------


def timed(fn, min_time=1.0, max_reps=20, min_reps=3, once=False):
    """Mean and min wall time of fn() over repetitions (after one untimed warm-up unless once)."""
    if once:
        t0 = time.perf_counter()
        out = fn()
        return out, {"mean_s": time.perf_counter() - t0, "min_s": time.perf_counter() - t0, "reps": 1}
    out = fn()
    times = []
    while len(times) < min_reps or (sum(times) < min_time and len(times) < max_reps):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, {"mean_s": float(np.mean(times)), "min_s": float(np.min(times)), "reps": len(times)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("model", help="the output of `screwkit export FILE --json` (a file, or - for stdin)")
    ap.add_argument("--tasks", default="mobility,position,trajectory1000",
                    help="comma-separated: mobility, position, trajectory1000 (default: all)")
    ap.add_argument("--dense", action="store_true",
                    help="dense LAPACK QR least squares instead of sparse semi-normal equations")
    ap.add_argument("--position-value", type=float, default=0.01,
                    help="the input's value for `position` (default 0.01)")
    ap.add_argument("--trajectory-to", type=float, default=0.3,
                    help="the input's final value for `trajectory1000` (default 0.3)")
    ap.add_argument("--once", action="store_true", help="time every task once (no warm-up, no repetitions)")
    ap.add_argument("--selfcheck", action="store_true",
                    help="check the loop products, the Jacobian and the accelerations first (not timed)")
    a = ap.parse_args(argv)
    ex = json.load(sys.stdin if a.model == "-" else open(a.model))
    model = Model(ex)
    out = {"mechanism": model.name, "freedoms": model.n, "loops": model.L, "loop_terms": model.T,
           "linear_algebra": "dense QR (LAPACK)" if a.dense else "sparse semi-normal equations (SuperLU)"}
    if a.selfcheck:
        out["selfcheck"] = selfcheck(model, ex)
    tasks = a.tasks.split(",")
    if "mobility" in tasks:
        res, t = timed(lambda: mobility(model), once=a.once or model.n > 2000)
        out["mobility"] = {**res, **t}
    if "position" in tasks:
        (q, its, ev), t = timed(lambda: position(model, a.position_value, a.dense), once=a.once)
        out["position"] = {"iterations": its, "residual": model.residual_norm(ev),
                           "points": dict(zip(model.point_ids, model.points(ev["q"]).tolist())), **t}
    if "trajectory1000" in tasks:
        (q, qd, qdd, ev, its), t = timed(lambda: trajectory(model, a.trajectory_to, dense=a.dense),
                                         once=a.once or model.n > 1000, min_reps=1, min_time=0.0)
        out["trajectory1000"] = {"newton_iterations": its, "residual": model.residual_norm(ev),
                                 "q": dict(zip(model.labels, q.tolist())),
                                 "points": dict(zip(model.point_ids, model.points(ev["q"]).tolist())), **t}
    json.dump(out, sys.stdout)
    print()


if __name__ == "__main__":
    main()
