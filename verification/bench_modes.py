r"""Benchmark of :mod:`solvers.modes` (run: ``python -m verification.bench_modes``).

Measures, and prints (nothing here asserts on time):

1. the resolution needed for the first 10 modes of a long riser-like pipe to a
   relative eigenvalue accuracy of 1e-8: the degree n per segment is raised until
   max_j |λ_j(n) − λ_j(n_ref)|/|λ_j(n_ref)| < 1e-8, with n_ref = 96 (itself checked
   against n = 128);
2. on that discretisation, in one run: the time of shift-invert Arnoldi
   (sparse LU of K − σM, ARPACK, best of 3) and of a dense QZ (``scipy.linalg.eig``
   of the same pencil, every eigenvalue), and how far their 10 modes agree.

The riser (SI units): a vertical top-tensioned steel riser, L = 1000 m in four
segments, outer/inner diameter 0.50/0.45 m, E = 207 GPa, steel 7850 kg/m³, oil
contents 800 kg/m³ flowing at c = 3 m/s, sea water 1025 kg/m³; effective weight
W = (m_steel + m_oil − ρ_w A_o) g; top tension 1.3 W L.  Its static state is exact:
straight and vertical (φ = π/2), T(s) = T_bottom + W s, y(s) = s + (T_b s + W s²/2)/EA
(T_s = W sin φ, Q_s = 0, II.121–II.126).  Bottom pinned (fixed, s = 0), top
free to move along the riser with constant tension (a tensioner: x fixed, T1 = 0),
no moments.  Rotary inertia J and J_i are kept (the EB limit is not needed here).

The numbers are written as JSON to ``results/bench_modes.json``.
"""
from __future__ import annotations

import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import scipy

import generated.dynamic2d as d2
from solvers import modes as md
from solvers.problem import Segment

RESULTS = Path("results") / "bench_modes.json"
N_MODES = 10
TARGET = 1e-8
DEGREES = (8, 10, 12, 14, 16, 20, 24, 32, 48, 64)
N_REF, N_CHECK = 96, 128
SEGMENTS = 4


def riser() -> tuple[dict, dict]:
    """Parameters (SI) of the riser and the derived numbers (weight, tensions)."""
    g, E, rho_s, rho_oil, rho_w = 9.81, 207e9, 7850.0, 800.0, 1025.0
    D_o, D_i, L = 0.50, 0.45, 1000.0
    A_o, A_i = math.pi * D_o ** 2 / 4, math.pi * D_i ** 2 / 4
    A_s = A_o - A_i
    I_s = math.pi * (D_o ** 4 - D_i ** 4) / 64
    m = rho_s * A_s + rho_oil * A_i                     # II.93, contents included
    W = (m - rho_w * A_o) * g                           # effective (submerged) weight
    Ji = rho_oil * math.pi * D_i ** 4 / 64              # fluid mass inertia about eta (II.87)
    J = rho_s * I_s + Ji                                # II.99
    T_top = 1.3 * W * L
    p = dict(A_i=A_i, EA=E * A_s, EI_eta=E * I_s, J_eta=J, Ji_eta=Ji, W=W, m=m, rho_i=rho_oil, c=3.0)
    return p, dict(L=L, T_top=T_top, T_bottom=T_top - W * L)


def static_state(p: dict, T_bottom: float):
    """The exact static state of the straight vertical riser, s (M,) -> (10, M)."""
    st = d2.STATES

    def w0(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        out = np.zeros((len(st), s.size))
        out[st.index("T")] = T_bottom + p["W"] * s
        out[st.index("phi")] = math.pi / 2
        stretch = s + (T_bottom * s + 0.5 * p["W"] * s * s) / p["EA"]
        out[st.index("y")] = stretch
        out[st.index("s_star")] = stretch
        return out

    return w0


def problem() -> md.LinearProblem:
    p, d = riser()
    w0 = static_state(p, d["T_bottom"])
    L = d["L"]
    segs = [Segment(L * k / SEGMENTS, L * (k + 1) / SEGMENTS, p, name=f"segment {k}") for k in range(SEGMENTS)]
    rows = (md.support_rows(d2, "a", "pinned", w0(0.0)[:, 0], p, kinematic=True)
            + md.support_rows(d2, "b", "sliding"))
    return md.LinearProblem(d2, segs, w0, rows)


def first_modes(lam: np.ndarray) -> np.ndarray:
    """The N_MODES eigenvalues with Im λ > 0 of smallest |λ|, sorted by Im λ."""
    up = lam[lam.imag > 0]
    first = up[np.argsort(np.abs(up))[:N_MODES]]
    return first[np.argsort(first.imag)]


def rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.abs(b)))


def main() -> int:
    prob = problem()
    p, d = riser()
    print(f"riser: L = {d['L']:.0f} m, EI = {p['EI_eta']:.3e} N m^2, EA = {p['EA']:.3e} N, m = {p['m']:.1f} kg/m, "
          f"W = {p['W']:.1f} N/m, T = {d['T_bottom']:.3e} .. {d['T_top']:.3e} N, c = {p['c']} m/s")
    k = 2 * N_MODES + 4
    ref = first_modes(md.solve_modes(prob, n=N_REF, k=k).eigenvalues)
    check = first_modes(md.solve_modes(prob, n=N_CHECK, k=k).eigenvalues)
    ref_err = rel_diff(ref, check)
    print(f"reference n = {N_REF}: max rel. change to n = {N_CHECK}: {ref_err:.1e}")
    print("first 10 omega [rad/s]:", np.array2string(ref.imag, precision=6, max_line_width=200))
    print("growth Re lambda [1/s]: ", np.array2string(ref.real, precision=2, max_line_width=200))
    conv = []
    chosen = None
    for n in DEGREES:
        err = rel_diff(first_modes(md.solve_modes(prob, n=n, k=k).eigenvalues), ref)
        conv.append({"n": n, "max_rel_error": err})
        print(f"  n = {n:3d} per segment ({md.discretize(prob, n).size:5d} unknowns): max rel. error {err:.2e}")
        if err < TARGET:
            chosen = n
            break
    if chosen is None:
        raise SystemExit(f"no degree in {DEGREES} reaches {TARGET}")
    disc = md.discretize(prob, chosen)
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        si = md.solve_modes(disc, k=k)
        times.append(time.perf_counter() - t0)
    t_si = min(times)
    t0 = time.perf_counter()
    de = md.solve_modes(disc, k=k, method="dense")
    t_de = time.perf_counter() - t0
    lam_si, lam_de = first_modes(si.eigenvalues), first_modes(de.eigenvalues)
    agree = rel_diff(lam_si, lam_de)
    print(f"chosen n = {chosen}: {disc.size} unknowns, nnz(K) = {disc.K.nnz}, nnz(M) = {disc.M.nnz}")
    print(f"  shift-invert (sigma = 0, k = {k}): {t_si:.3f} s (best of 3)")
    print(f"  dense QZ (all {disc.size} eigenvalues): {t_de:.3f} s")
    print(f"  ratio dense/shift-invert: {t_de / t_si:.1f}")
    print(f"  agreement of the 10 modes: {agree:.1e}; error of both vs n = {N_REF}: "
          f"{rel_diff(lam_si, ref):.1e}, {rel_diff(lam_de, ref):.1e}")
    result = {
        "riser": {**{k_: float(v) for k_, v in p.items()}, **d, "segments": SEGMENTS},
        "target_rel_accuracy": TARGET, "n_ref": N_REF, "ref_vs_n_check": ref_err,
        "omega_rad_s": ref.imag.tolist(), "growth_1_s": ref.real.tolist(),
        "convergence": conv, "chosen_n": chosen, "unknowns": disc.size,
        "nnz_K": int(disc.K.nnz), "nnz_M": int(disc.M.nnz),
        "time_shift_invert_s": t_si, "time_dense_s": t_de, "ratio_dense_over_shift_invert": t_de / t_si,
        "agreement_shift_invert_dense": agree,
        "environment": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                        "cpus": os.cpu_count(), "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS")},
    }
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(result, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {RESULTS}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
