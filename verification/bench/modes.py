r"""Benchmark of the modes of the 1000 m steel-catenary scene (``riser bench modes``).

Measures, and prints (nothing here asserts on time):

1. the statics of ``scenes/steel_catenary_riser.toml`` solved to 1e-10 (so that the
   static state is far more accurate than the eigenvalue target, which is then a
   property of the eigen-discretisation about that state), and the linear problem
   about it (:func:`analysis.linear_problem`: the generated planar
   dynamic variant with strip loads and seabed, added mass, a join at touchdown);
2. a resolution study of the first 10 modes (one of each conjugate pair, by |lambda|):
   the Chebyshev degree n per segment is raised until
   max_j |lambda_j(n) - lambda_j(n_ref)| / |lambda_j(n_ref)| < 1e-8, with n_ref = 96,
   itself checked against n = 128;
3. on the chosen discretisation, in one run: the time of assembly plus shift-invert
   Arnoldi (sparse LU of K - sigma M, ARPACK, best of 3) and of a dense QZ
   (``scipy.linalg.eig`` of the same pencil, every eigenvalue, best of 3), their
   ratio, and how far their 10 modes agree.

:func:`measure` returns the numbers (used by the ``speed`` records of
:mod:`verification.cases.speed`); :func:`main` prints them and writes
``results/bench_modes.json``.
"""
from __future__ import annotations

import os
import platform
import time
from pathlib import Path

import numpy as np
import scipy

import analysis
from analysis.jsonio import to_json
from solvers import modes as md

from ..records import ROOT

RESULTS = Path("results") / "bench_modes.json"
SCENE = ROOT / "scenes" / "steel_catenary_riser.toml"
N_MODES = 10
TARGET = 1e-8
#: Statics tolerance: 1e-10 (the static state enters J(s); its error moves the eigenvalues
#: by about as much, so it is kept two orders below the target).
STATIC_TOL = 1e-10
DEGREES = (12, 16, 20, 24, 28, 32, 40, 48, 64)
N_REF, N_CHECK = 96, 128
REPEATS = 3


def scene_problem():
    """(LinearProblem, info, statics seconds) of the steel-catenary scene, statics to STATIC_TOL."""
    t0 = time.perf_counter()
    sol = analysis.solve_scene(analysis.load_scene(SCENE), tol=STATIC_TOL)
    if not sol.result.success:
        raise RuntimeError(f"statics of {SCENE.name} failed: {sol.result.message}")
    t_static = time.perf_counter() - t0
    prob, info = analysis.linear_problem(sol)
    return prob, info, t_static


def first_modes(lam: np.ndarray) -> np.ndarray:
    """The N_MODES eigenvalues with Im lambda > 0 of smallest |lambda|, sorted by Im lambda."""
    up = lam[lam.imag > 0]
    first = up[np.argsort(np.abs(up))[:N_MODES]]
    return first[np.argsort(first.imag)]


def rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.abs(b)))


def _best(fn, repeats: int = REPEATS):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return min(times), out


def measure(progress=None) -> dict:
    """Every number of the benchmark (JSON-ready)."""
    say = progress or (lambda text: None)
    prob, info, t_static = scene_problem()
    k = 2 * N_MODES + 4
    ref = first_modes(md.solve_modes(prob, n=N_REF, k=k).eigenvalues)
    check = first_modes(md.solve_modes(prob, n=N_CHECK, k=k).eigenvalues)
    ref_err = rel_diff(ref, check)
    say(f"reference n = {N_REF}: max rel. change to n = {N_CHECK}: {ref_err:.1e}")
    conv, chosen = [], None
    for n in DEGREES:
        t, lam = _best(lambda: md.solve_modes(md.discretize(prob, n), k=k).eigenvalues, 1)
        err = rel_diff(first_modes(lam), ref)
        size = len(prob.segments) * len(prob.module.STATES) * (n + 1)
        conv.append({"n": n, "unknowns": size, "max_rel_error": err, "time_s": t})
        say(f"  n = {n:3d} per segment ({size:5d} unknowns): max rel. error {err:.2e}  ({t:.3f} s)")
        if err < TARGET and chosen is None:
            chosen = n
    if chosen is None:
        raise RuntimeError(f"no degree in {DEGREES} reaches {TARGET}")
    disc = md.discretize(prob, chosen)
    t_si, si = _best(lambda: md.solve_modes(md.discretize(prob, chosen), k=k))
    t_de, de = _best(lambda: md.solve_modes(disc, k=k, method="dense"))
    lam_si, lam_de = first_modes(si.eigenvalues), first_modes(de.eigenvalues)
    dense_points = []
    for row in conv:
        if row["n"] > chosen:
            break
        t, lam = _best(lambda n=row["n"]: md.solve_modes(md.discretize(prob, n), k=k, method="dense").eigenvalues, 1)
        dense_points.append({"n": row["n"], "unknowns": row["unknowns"], "time_s": t,
                             "max_rel_error": rel_diff(first_modes(lam), ref)})
    return {
        "scene": str(SCENE.name), "variant": info["variant"], "segments": info["segments"],
        "touchdown_s": info["touchdown_s"], "static_tol": STATIC_TOL, "time_statics_s": t_static,
        "target_rel_accuracy": TARGET, "n_ref": N_REF, "n_check": N_CHECK, "ref_vs_n_check": ref_err,
        "omega_rad_s": ref.imag.tolist(), "periods_s": (2 * np.pi / ref.imag).tolist(), "growth_1_s": ref.real.tolist(),
        "convergence": conv, "dense_convergence": dense_points, "chosen_n": chosen, "unknowns": disc.size,
        "nnz_K": int(disc.K.nnz), "nnz_M": int(disc.M.nnz),
        "time_shift_invert_s": t_si, "time_dense_s": t_de, "ratio_dense_over_shift_invert": t_de / t_si,
        "error_shift_invert": rel_diff(lam_si, ref), "error_dense": rel_diff(lam_de, ref),
        "agreement_shift_invert_dense": rel_diff(lam_si, lam_de),
        "environment": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
                        "cpus": os.cpu_count(), "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS")},
    }


def main() -> int:
    """``riser bench modes``: print the study, write results/bench_modes.json; exit code 0."""
    print(f"scene {SCENE.name}: first {N_MODES} modes to relative eigenvalue accuracy {TARGET:g}")
    r = measure(progress=print)
    print(f"statics to {STATIC_TOL:g}: {r['time_statics_s']:.2f} s; variant {r['variant']}, segments "
          f"{r['segments']} (touchdown at s = {', '.join(f'{s:.3f}' for s in r['touchdown_s'])} m)")
    print("first 10 periods [s]:", np.array2string(np.array(r["periods_s"]), precision=6, max_line_width=200))
    print(f"chosen n = {r['chosen_n']}: {r['unknowns']} unknowns, nnz(K) = {r['nnz_K']}, nnz(M) = {r['nnz_M']}")
    print(f"  assembly + shift-invert (sigma = 0, k = {2 * N_MODES + 4}): {r['time_shift_invert_s']:.4f} s "
          f"(best of {REPEATS}), max rel. error {r['error_shift_invert']:.1e}")
    print(f"  dense QZ scipy.linalg.eig (all {r['unknowns']} eigenvalues): {r['time_dense_s']:.4f} s "
          f"(best of {REPEATS}), max rel. error {r['error_dense']:.1e}")
    print(f"  ratio dense / shift-invert: {r['ratio_dense_over_shift_invert']:.1f}")
    print(f"  agreement of the 10 modes, shift-invert vs dense: {r['agreement_shift_invert_dense']:.1e}")
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(to_json(r, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {RESULTS}")
    return 0

