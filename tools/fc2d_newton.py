#!/usr/bin/python3
"""Semismooth Newton on the Alart-Curnier function of an FC2D problem: the measuring prototype of
docs/performance.md, "A mill step as an FC2D problem".

    fc2d_newton.py FILE.dat [START.txt] [--tol 1e-6] [--max 60] [--rho 1] [--prox 0] [--verbose]

For each contact c (file order: index 2c normal, 2c+1 tangential), u = W r + q, and with
rho_n = rho / W_nn, rho_t = rho / W_tt,
    tau = r_n - rho_n u_n,   sigma = r_t - rho_t u_t,
    F_n = r_n - max(0, tau),  F_t = r_t - proj_[-mu tau+, mu tau+](sigma).
Each iteration solves J d = -F with a generalised Jacobian J (open: identity rows; closed: rho_n
W_n; stick: rho_t W_t; slide: e_t - s mu (e_n - rho_n W_n)) by a sparse LU (SuperLU, COLAMD),
with an Armijo backtracking on |F|^2 / 2. --prox P replaces W by W + sigma I and q by q - sigma r_k
(sigma = P times the mean diagonal of W), a proximal point step per Newton step, which keeps J
invertible on hyperstatic sets. The error is the natural-map error relative to |q| of
../shared/tools/fc2d_check.py. START.txt holds 2 nc impulses, normal then tangent per contact.
Prints one line: iterations, natural-map error, seconds (Python; not a timing of a solver).
"""
import argparse
import os
import sys
import time

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "shared", "tools"))
from fc2d_check import natural_map_error, read_dat  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("file")
    ap.add_argument("start", nargs="?")
    ap.add_argument("--tol", type=float, default=1e-6, help="natural-map error to reach, relative to |q|")
    ap.add_argument("--max", type=int, default=60, help="most Newton iterations")
    ap.add_argument("--rho", type=float, default=1.0, help="rho times 1/W_cc per contact and component")
    ap.add_argument("--reg", type=float, default=1e-8, help="J + reg I is factored")
    ap.add_argument("--prox", type=float, default=0.0, help="proximal weight over the mean diagonal of W")
    ap.add_argument("--verbose", action="store_true")
    a = ap.parse_args()

    d = read_dat(a.file)
    W, q, mu, nc = d["W"].tocsr(), d["q"], d["mu"], d["nc"]
    n = 2 * nc
    i_n = np.arange(nc) * 2
    i_t = i_n + 1
    diag = W.diagonal()
    rho_n, rho_t = a.rho / diag[i_n], a.rho / diag[i_t]
    r = np.zeros(n)
    if a.start:
        r = np.loadtxt(a.start).reshape(-1)
        if r.size != n:
            sys.exit("%s: %d values, the problem needs 2 nc = %d" % (a.start, r.size, n))
    sigma = a.prox * diag.mean()
    Wp = (W + sigma * sp.identity(n)).tocsr()
    WN, WT = Wp[i_n, :], Wp[i_t, :]
    e_n = sp.csr_matrix((np.ones(nc), (np.arange(nc), i_n)), shape=(nc, n))
    e_t = sp.csr_matrix((np.ones(nc), (np.arange(nc), i_t)), shape=(nc, n))
    order = np.empty(n, dtype=int)
    order[i_n], order[i_t] = np.arange(nc), nc + np.arange(nc)

    def residual(r, center):
        u = Wp @ r + q - sigma * center
        tau = r[i_n] - rho_n * u[i_n]
        closed = tau > 0
        s = r[i_t] - rho_t * u[i_t]
        bound = mu * np.maximum(tau, 0)
        stick = closed & (np.abs(s) <= bound)
        slide = closed & ~stick
        F = np.empty(n)
        F[i_n] = np.where(closed, rho_n * u[i_n], r[i_n])
        F[i_t] = np.where(stick, rho_t * u[i_t], np.where(slide, r[i_t] - np.sign(s) * bound, r[i_t]))
        return F, closed, stick, slide, np.sign(s)

    def jacobian(closed, stick, slide, sign):
        Jn = sp.diags(np.where(closed, rho_n, 0.0)) @ WN + sp.diags(np.where(closed, 0.0, 1.0)) @ e_n
        smu = np.where(slide, sign * mu, 0.0)
        Jt = (sp.diags(np.where(stick, rho_t, 0.0)) @ WT + sp.diags(np.where(stick, 0.0, 1.0)) @ e_t
              - sp.diags(smu) @ (e_n - sp.diags(rho_n) @ WN))
        return sp.vstack([Jn, Jt]).tocsr()[order, :]

    t0 = time.time()
    center = r.copy()
    it = 0
    for it in range(a.max + 1):
        F, closed, stick, slide, sign = residual(r, center)
        err = natural_map_error(W, q, mu, r)[0]
        if a.verbose:
            print("it %3d  error %.3e  |F|^2/2 %.3e  closed %d stick %d slide %d"
                  % (it, err, 0.5 * F @ F, closed.sum(), stick.sum(), slide.sum()), flush=True)
        if err <= a.tol or it == a.max:
            break
        J = jacobian(closed, stick, slide, sign)
        dr = spla.splu((J + a.reg * sp.identity(n)).tocsc(), permc_spec="COLAMD").solve(-F)
        phi, slope = 0.5 * F @ F, min(F @ (J @ dr), 0.0)
        alpha = 1.0
        for _ in range(30):
            Fa = residual(r + alpha * dr, center)[0]
            if 0.5 * Fa @ Fa <= phi + 1e-4 * alpha * slope:
                break
            alpha *= 0.5
        r = r + alpha * dr
        center = r.copy()
    print("%s: %d iterations, natural-map error %.3e, %.2f s" % (os.path.basename(a.file), it, err,
                                                                  time.time() - t0))
    return 0 if err <= a.tol else 1


if __name__ == "__main__":
    sys.exit(main())
