#!/usr/bin/env python3
"""A plain numpy/OpenBLAS implementation of the workbench's sweep cells, as a yardstick.

It is what a researcher would write from METHOD.md without the workbench: scaling to
[-1, 1] with the training extremes (§2), delay embedding (§3), the five bases (§4), the
lifted state (§5), KLM/KBM/KNM fitted by numpy.linalg.lstsq with the singular values below
1e-7·σ_max discarded (§6, the paper's Ψ_b Ψ_a^†), the free run on every train and test
part and its NRMSE (§7). One fit per cell on all training data (the workbench fits every
cell twice: the hold-out fit of Algorithm 1, then the refit).

It is a yardstick for docs/performance.md, not a dependency and not an oracle: the Gaussian
and sparse-Fourier draws are numpy's, so those numbers differ from the workbench's; the
work per cell (K, N, the solve, the free run) is the same.

    python3 tests/bench/numpy_yardstick.py SESSION --bases monomial,hermite,... \
        --models linear,bilinear,nonlinear --degrees 1-3 --delays 1 \
        [--max-columns N | --cells-of SWEEP_RESULTS.json]

Prints one line per cell and the total wall time; --json FILE writes them too.
"""
import argparse
import csv
import itertools
import json
import math
import os
import sys
import time

import numpy as np


def load_session(folder):
    with open(os.path.join(folder, "session.json")) as f:
        s = json.load(f)
    m, n = len(s["inputs"]), len(s["outputs"])
    train, test = [], []
    for run in s["runs"]:
        with open(os.path.join(folder, run["file"])) as f:
            rows = list(csv.reader(f))
        data = np.array(rows[1:], dtype=float)
        u, y = data[:, 1:1 + m], data[:, 1 + m:1 + m + n]
        cuts = [0] + [g + 1 for g in run.get("gaps", [])] + [len(data)]
        pieces = [(u[a:b], y[a:b]) for a, b in zip(cuts[:-1], cuts[1:])]
        for pu, py in pieces:
            if "split" in run:
                k = run["split"]
                train.append((pu[:k], py[:k]))
                test.append((pu[k:], py[k:]))
            elif run.get("role") == "test":
                test.append((pu, py))
            else:
                train.append((pu, py))
    return m, n, train, test


def scaling(parts):
    u = np.vstack([p[0] for p in parts])
    y = np.vstack([p[1] for p in parts])
    def of(v):
        lo, hi = v.min(axis=0), v.max(axis=0)
        return (hi + lo) / 2, (hi - lo) / 2
    return of(u), of(y)


def embed(u, y, d):
    """ζ_k = [y_k … y_{k−d}; u_{k−1} … u_{k−d}] for k = d … K−1."""
    k = len(y)
    cols = [y[d - j:k - j] for j in range(d + 1)] + [u[d - j:k - j] for j in range(1, d + 1)]
    return np.hstack(cols)


def bounded_indices(variables, lo, hi):
    """Every s ∈ N^variables with lo ≤ Σ s ≤ hi (the monomial and sparse-Fourier index sets),
    without enumerating the (hi+1)^variables box."""
    out = []
    def rec(prefix, left):
        if len(prefix) == variables:
            if sum(prefix) >= lo:
                out.append(tuple(prefix))
            return
        for e in range(left + 1):
            rec(prefix + [e], left - e)
    rec([], hi)
    return out


def basis_count(family, degree, p):
    """h̃'s size (§4, §5) without building the basis."""
    if family in ("monomial", "hermite"):
        return math.comb(p + degree, degree) - 1 - p
    if family == "fourier":
        return (2 * degree + 1) ** p - 1
    if family == "sparse-fourier":
        return math.comb(2 * p + degree, degree) - 1
    return degree


class Basis:
    """h̃ of §4/§5 on a batch of rows."""

    def __init__(self, family, degree, p, rng):
        self.family, self.degree, self.p = family, degree, p
        if family in ("monomial", "hermite"):
            idx = bounded_indices(p, 2, degree)  # degree-one terms are v itself
            self.exponents = np.array(idx, dtype=int).reshape(-1, p)
        elif family == "fourier":
            idx = [s for s in itertools.product(range(2 * degree + 1), repeat=p) if any(s)]
            self.exponents = np.array(idx, dtype=int).reshape(-1, p)
        elif family == "sparse-fourier":
            idx = bounded_indices(2 * p, 1, degree)
            self.exponents = np.array(idx, dtype=int).reshape(-1, 2 * p)
        elif family == "gaussian":
            self.centers = -1 + 2 * rng.random((degree, p))
        else:
            raise SystemExit("unknown basis " + family)

    def count(self):
        return len(self.centers) if self.family == "gaussian" else len(self.exponents)

    def _table(self, v):
        if self.family == "monomial":
            return np.stack([v ** e for e in range(self.degree + 1)], axis=2)
        if self.family == "hermite":
            h = [np.ones_like(v), 2 * v]
            for k in range(1, self.degree):
                h.append(2 * v * h[k] - 2 * k * h[k - 1])
            return np.stack(h[:self.degree + 1], axis=2)
        w = 2 * np.pi * v
        if self.family == "fourier":
            t = [np.ones_like(v)]
            for j in range(1, self.degree + 1):
                t += [np.sin(j * w), np.cos(j * w)]
            return np.stack(t, axis=2)
        s = [np.sin(j * w) if j else np.ones_like(v) for j in range(self.degree + 1)]
        c = [np.cos(j * w) if j else np.ones_like(v) for j in range(self.degree + 1)]
        return np.concatenate([np.stack(s, axis=2), np.stack(c, axis=2)], axis=1)

    def lift(self, v):
        if self.family == "gaussian":
            d2 = ((v[:, None, :] - self.centers[None, :, :]) ** 2).sum(axis=2)
            return np.exp(-d2)
        out = np.empty((len(v), self.count()))
        cols = np.arange(self.exponents.shape[1])
        step = max(1, 4_000_000 // max(1, self.exponents.size))
        for a in range(0, len(v), step):
            t = self._table(v[a:a + step])                 # rows × vars × exponent
            out[a:a + step] = np.prod(t[:, cols, self.exponents], axis=2)
        return out


def psi(basis, v):
    h = basis.lift(v)
    return np.hstack([v, h, np.ones((len(v), 1))])


def nrmse(y, yhat):
    rng = y.max(axis=0) - y.min(axis=0)
    per = np.sqrt(((y - yhat) ** 2).mean(axis=0)) / rng
    return float(np.sqrt((per ** 2).sum()))


class Cell:
    def __init__(self, model, basis, m, n, d):
        self.model, self.basis, self.m, self.n, self.d = model, basis, m, n, d
        self.q = n * (d + 1) + m * d

    def lifted_dim(self):
        p = self.q + (self.m if self.model == "nonlinear" else 0)
        return p + self.basis.count() + 1

    def regressor_dim(self):
        nz = self.lifted_dim()
        if self.model == "linear":
            return nz + self.m
        if self.model == "bilinear":
            return nz + self.m * (nz - 1) + self.m
        return nz

    def _rows(self, z, u):
        if self.model == "linear":
            return np.hstack([z, u])
        zbar = z[:, :-1]
        return np.hstack([z] + [u[:, [i]] * zbar for i in range(self.m)] + [u])

    def fit(self, parts):
        reg, tgt = [], []
        for u, y in parts:
            zeta = embed(u, y, self.d)            # rows k = d … K−1
            if self.model == "nonlinear":
                reg.append(psi(self.basis, np.hstack([zeta[:-1], u[self.d:-1]])))
                tgt.append(y[self.d + 1:])
            else:
                z = psi(self.basis, zeta)
                reg.append(self._rows(z[:-1], u[self.d:-1]))
                # fitted rows: y_{k+1} and h̃(ζ_{k+1}); delays and the constant are set
                tgt.append(np.hstack([z[1:, :self.n], z[1:, self.q:-1]]))
        r, t = np.vstack(reg), np.vstack(tgt)
        self.w = np.linalg.lstsq(r, t, rcond=1e-7)[0].T

    def free_run(self, u, y):
        d, n, q = self.d, self.n, self.q
        zeta = embed(u, y, d)[0].copy()
        out = np.empty((len(y) - d - 1, n))
        z = psi(self.basis, zeta[None, :])[0] if self.model != "nonlinear" else None
        for k in range(d, len(y) - 1):
            uk = u[k]
            if self.model == "nonlinear":
                ynext = self.w @ psi(self.basis, np.concatenate([zeta, uk])[None, :])[0]
            else:
                fitted = self.w @ self._rows(z[None, :], uk[None, :])[0]
                ynext = fitted[:n]
                znext = np.empty_like(z)
                znext[:n] = ynext
                znext[n:n * (d + 1)] = z[:n * d]                    # delayed outputs
                znext[n * (d + 1):q] = np.concatenate([uk, z[n * (d + 1):q - self.m]])
                znext[q:-1] = fitted[n:]
                znext[-1] = 1.0
                z = znext
            if not np.all(np.isfinite(ynext)) or np.abs(ynext).max() > 1e6:
                return None
            if self.model == "nonlinear":
                zeta = np.concatenate([ynext, zeta[:n * d], uk, zeta[n * (d + 1):q - self.m]])
            out[k - d] = ynext
        return out

    def score(self, parts):
        ys, yh = [], []
        for u, y in parts:
            pred = self.free_run(u, y)
            if pred is None:
                return None
            ys.append(y[self.d + 1:])
            yh.append(pred)
        return nrmse(np.vstack(ys), np.vstack(yh))


def main():
    a = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    a.add_argument("session")
    a.add_argument("--bases", default="monomial,hermite,gaussian,sparse-fourier,fourier")
    a.add_argument("--models", default="linear,bilinear,nonlinear")
    a.add_argument("--degrees", default="1-3")
    a.add_argument("--delays", type=int, default=1)
    a.add_argument("--max-columns", type=int, default=9000,
                   help="skip cells with a wider regressor (numpy holds R whole)")
    a.add_argument("--cells-of", metavar="RESULTS_JSON",
                   help="run exactly the cells a workbench sweep fitted (its `sweep --json` "
                        "output): the ones it refused are skipped here too")
    a.add_argument("--json")
    args = a.parse_args()
    fitted, kernel = None, set()
    if args.cells_of:
        with open(args.cells_of) as f:
            # Kernel-route cells (docs/kernel-route.md) have millions of features: a numpy
            # that holds R whole cannot take them, so they are counted apart.
            results = json.load(f)["results"]
            fitted = {(r["basis"], r["model"], r["degree"]) for r in results
                      if r.get("basis") and r["status"] != "refused"
                      and r.get("route") != "kernel"}
            kernel = {(r["basis"], r["model"], r["degree"]) for r in results
                      if r.get("route") == "kernel" and r["status"] != "refused"}
    lo, hi = (int(x) for x in args.degrees.split("-"))
    m, n, train, test = load_session(args.session)
    (uc, uh), (yc, yh) = scaling(train)
    sc = lambda parts: [((u - uc) / uh, (y - yc) / yh) for u, y in parts]
    train, test = sc(train), sc(test)
    print("numpy", np.__version__, file=sys.stderr)
    cells, started = [], time.perf_counter()
    for model in args.models.split(","):
        for family in args.bases.split(","):
            for rho in range(lo, hi + 1):
                p = n * (args.delays + 1) + m * args.delays + (m if model == "nonlinear" else 0)
                t0 = time.perf_counter()
                nh = basis_count(family, rho, p)
                nz = p + nh + 1
                columns = {"linear": nz + m, "bilinear": nz + m * (nz - 1) + m}.get(model, nz)
                rec = {"basis": family, "model": model, "degree": rho, "columns": columns}
                if fitted is not None and (family, model, rho) in kernel:
                    rec["status"] = "skipped (kernel route)"
                elif fitted is not None and (family, model, rho) not in fitted:
                    rec["status"] = "skipped"
                elif fitted is None and columns > args.max_columns:
                    rec["status"] = "skipped"
                else:
                    basis = Basis(family, rho, p, np.random.default_rng(0))
                    cell = Cell(model, basis, m, n, args.delays)
                    assert cell.regressor_dim() == columns
                    cell.fit(train)
                    fit_s = time.perf_counter() - t0
                    tr, te = cell.score(train), cell.score(test)
                    rec.update(status="ok" if tr is not None and te is not None else "diverged",
                               train_nrmse=tr, test_nrmse=te, fit_seconds=fit_s)
                rec["seconds"] = time.perf_counter() - t0
                cells.append(rec)
                print(json.dumps(rec), flush=True)
    total = time.perf_counter() - started
    print(json.dumps({"total_seconds": total, "cells": len(cells)}))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"cells": cells, "total_seconds": total}, f, indent=1)


if __name__ == "__main__":
    main()
