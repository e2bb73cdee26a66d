"""Benchmark of the code-generation layer (run: ``riser bench codegen``).

Measures, and prints (nothing here asserts on time):

(a) the time of a full regeneration of all presets (derivation + code generation)
    into a temporary directory;
(b) ``static3d`` rhs + jac at M = 1000 nodes, best of N repeats, for
    * the generated module ``generated.static3d``,
    * a hand-written NumPy implementation of the same static 3-D equations
      written here independently from the seed (II.103-II.108 static part with
      II.109-II.111, II.48-II.50a, II.25-II.27, II.116), rhs and Jacobian by hand,
    * ``sympy.lambdify`` of the unsimplified f and d f / d w (no CSE),
    and the ratios generated/hand and lambdify/generated; it also prints how
    closely the hand-written rhs and Jacobian agree with the generated ones.

The numbers are written as JSON to ``results/bench_codegen.json``.
"""
from __future__ import annotations

import platform
import subprocess
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np
import sympy as sp

from derivation import codegen
from derivation import symbols as S
from analysis.jsonio import to_json
from derivation.features import PRESETS

M_NODES = 1000
REPEATS = 15
RESULTS = Path("results") / "bench_codegen.json"

STATES_3D_STATIC = ("T", "Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta",
                    "phi", "theta", "psi", "x", "y", "z", "s_star")

#: Parameters of a uniform-ish steel riser segment with internal flow; every term
#: of the static equations is switched on (non-zero loads, rigidity gradients,
#: flow speed) so that the hand-written and generated codes do the same work.
PARAMS_3D_STATIC = {
    "EA": 5.0e8, "EI_xi": 2.0e6, "EI_eta": 2.2e6, "GI_p": 1.5e6,
    "EI_xi_s": 1.0e3, "EI_eta_s": -2.0e3, "GI_p_s": 5.0e2,
    "W": 800.0, "c": 3.0,
    "Ji_zeta": 10.0, "Ji_xi": 5.0, "Ji_eta": 5.5,
    "F_H_zeta": 10.0, "F_H_xi": 150.0, "F_H_eta": -40.0,
    "M_H_zeta": 5.0, "M_H_xi": -3.0, "M_H_eta": 2.0,
    "Theta_zeta": 1.0, "Theta_xi": -0.5, "Theta_eta": 0.2,
    "Delta_zeta": 0.5, "Delta_xi": 1.0, "Delta_eta": -1.0,
}


# --------------------------------------------------------------------------- #
# hand-written static 3-D equations                                           #
# --------------------------------------------------------------------------- #
def _hand_common(w, p):
    """Trig values, strain factor and effective rigidities shared by rhs and jac.

    Parameters
    ----------
    w : ndarray, shape (13, M)
    p : mapping of str -> float or ndarray (M,)
    """
    phi, theta, psi = w[6], w[7], w[8]
    sf, cf = np.sin(phi), np.cos(phi)
    st, ct = np.sin(theta), np.cos(theta)
    sp_, cp = np.sin(psi), np.cos(psi)
    c2 = p["c"] ** 2
    # II.109-II.111, with GI_e from J_i^zetazeta (the c^2 J_i Omega_s term of II.100
    # in the zeta direction multiplies Omega^zeta_s).
    GIe = p["GI_p"] - c2 * p["Ji_zeta"]
    EIx = p["EI_xi"] - c2 * p["Ji_xi"]
    EIe = p["EI_eta"] - c2 * p["Ji_eta"]
    return sf, cf, st, ct, sp_, cp, GIe, EIx, EIe


def hand_rhs(s, w, p):
    """w_s of the static 3-D system (II.117, II.118), written from the seed.

    Parameters
    ----------
    s : ndarray, shape (M,)
    w : ndarray, shape (13, M)
        [T, Q_xi, Q_eta, Omega_zeta, Omega_xi, Omega_eta, phi, theta, psi, x, y, z, s_star].
    p : mapping of str -> float or ndarray (M,)

    Returns
    -------
    ndarray, shape (13, M)
    """
    T, Qx, Qe, Oz, Ox, Oe = w[0], w[1], w[2], w[3], w[4], w[5]
    sf, cf, st, ct, sp_, cp, GIe, EIx, EIe = _hand_common(w, p)
    W = p["W"]
    c12 = ct * sf                       # II.15.2
    c22 = st * sp_ * sf + cp * cf       # II.15.5
    c32 = st * cp * sf - sp_ * cf       # II.15.8
    k = 1.0 + T / p["EA"]               # 1 + e, e = T/EA (II.13, C.21)
    out = np.empty((13, w.shape[1]))
    # II.103-II.105 with a = 0, omega = 0 (statics), solved for T_s, Q_s.
    out[0] = Qx * Oe - Qe * Ox + W * c12 - p["F_H_zeta"] - p["Delta_zeta"]
    out[1] = Qe * Oz - T * Oe + W * c22 - p["F_H_xi"] - p["Delta_xi"]
    out[2] = T * Ox - Qx * Oz + W * c32 - p["F_H_eta"] - p["Delta_eta"]
    # II.106-II.108 with omega = 0, (EI Omega)_s = EI Omega_s + EI_s Omega.
    out[3] = -(p["GI_p_s"] * Oz + (EIe - EIx) * Oe * Ox + p["M_H_zeta"] + p["Theta_zeta"]) / GIe
    out[4] = (Qe - (GIe - EIe) * Oz * Oe - p["EI_xi_s"] * Ox - p["M_H_xi"] - p["Theta_xi"]) / EIx
    out[5] = ((GIe - EIx) * Ox * Oz - Qx - p["EI_eta_s"] * Oe - p["M_H_eta"] - p["Theta_eta"]) / EIe
    # II.48-II.50a.
    phi_s = (Ox * sp_ + Oe * cp) / ct
    out[6] = phi_s
    out[7] = Ox * cp - Oe * sp_
    out[8] = Oz + phi_s * st
    # II.25-II.27 and II.116.
    out[9] = k * ct * cf
    out[10] = k * ct * sf
    out[11] = -k * st
    out[12] = k
    return out


def hand_jac(s, w, p):
    """d f / d w of :func:`hand_rhs`, differentiated by hand.

    Returns
    -------
    ndarray, shape (13, 13, M)
    """
    T, Qx, Qe, Oz, Ox, Oe = w[0], w[1], w[2], w[3], w[4], w[5]
    sf, cf, st, ct, sp_, cp, GIe, EIx, EIe = _hand_common(w, p)
    W, EA = p["W"], p["EA"]
    k = 1.0 + T / EA
    tt = st / ct
    phi_s = (Ox * sp_ + Oe * cp) / ct
    theta_s = Ox * cp - Oe * sp_
    c21 = st * sp_ * cf - cp * sf       # II.15.4
    c22 = st * sp_ * sf + cp * cf
    c31 = st * cp * cf + sp_ * sf       # II.15.7
    c32 = st * cp * sf - sp_ * cf
    J = np.zeros((13, 13, w.shape[1]))
    iT, iQx, iQe, iOz, iOx, iOe, iphi, ith, ipsi = range(9)
    J[0, iQx], J[0, iQe], J[0, iOx], J[0, iOe] = Oe, -Ox, -Qe, Qx
    J[0, iphi], J[0, ith] = W * ct * cf, -W * st * sf
    J[1, iT], J[1, iQe], J[1, iOz], J[1, iOe] = -Oe, Oz, Qe, -T
    J[1, iphi], J[1, ith], J[1, ipsi] = W * c21, W * ct * sp_ * sf, W * c32
    J[2, iT], J[2, iQx], J[2, iOz], J[2, iOx] = Ox, -Oz, -Qx, T
    J[2, iphi], J[2, ith], J[2, ipsi] = W * c31, W * ct * cp * sf, -W * c22
    J[3, iOz] = -p["GI_p_s"] / GIe
    J[3, iOx], J[3, iOe] = -(EIe - EIx) * Oe / GIe, -(EIe - EIx) * Ox / GIe
    J[4, iQe] = 1.0 / EIx
    J[4, iOz], J[4, iOe] = -(GIe - EIe) * Oe / EIx, -(GIe - EIe) * Oz / EIx
    J[4, iOx] = -p["EI_xi_s"] / EIx
    J[5, iQx] = -1.0 / EIe
    J[5, iOx], J[5, iOz] = (GIe - EIx) * Oz / EIe, (GIe - EIx) * Ox / EIe
    J[5, iOe] = -p["EI_eta_s"] / EIe
    J[6, iOx], J[6, iOe] = sp_ / ct, cp / ct
    J[6, ith], J[6, ipsi] = phi_s * tt, theta_s / ct
    J[7, iOx], J[7, iOe], J[7, ipsi] = cp, -sp_, -phi_s * ct
    J[8, iOz], J[8, iOx], J[8, iOe] = 1.0, sp_ * tt, cp * tt
    J[8, ith], J[8, ipsi] = phi_s / ct, theta_s * tt
    J[9, iT], J[9, iphi], J[9, ith] = ct * cf / EA, -k * ct * sf, -k * st * cf
    J[10, iT], J[10, iphi], J[10, ith] = ct * sf / EA, k * ct * cf, -k * st * sf
    J[11, iT], J[11, ith] = -st / EA, -k * ct
    J[12, iT] = 1.0 / EA
    return J


# --------------------------------------------------------------------------- #
# lambdify baseline                                                           #
# --------------------------------------------------------------------------- #
def lambdify_pair(system):
    """(rhs, jac) callables from ``sympy.lambdify`` of the raw f and d f / d w.

    The entries are lambdified as flat lists (no CSE) and copied into
    preallocated arrays: a lambdified Matrix cannot stack constant and (M,) entries.
    """
    n = len(system.states)
    args = [S.s, *system.states, *system.params]
    f_flat = sp.lambdify(args, list(system.rhs), modules="numpy", cse=False)
    jac_matrix = system.jacobian()
    nonzero = [k for k, e in enumerate(jac_matrix) if e != 0]
    J_flat = sp.lambdify(args, [jac_matrix[k] for k in nonzero], modules="numpy", cse=False)
    names = system.param_names

    def rhs(s, w, p):
        out = np.empty((n, w.shape[1]))
        out[:] = np.array([np.broadcast_to(v, (w.shape[1],))
                           for v in f_flat(s, *w, *(p[q] for q in names))])
        return out

    def jac(s, w, p):
        out = np.zeros((n * n, w.shape[1]))
        for k, v in zip(nonzero, J_flat(s, *w, *(p[q] for q in names))):
            out[k] = v
        return out.reshape(n, n, w.shape[1])

    return rhs, jac


# --------------------------------------------------------------------------- #
# measurements                                                                #
# --------------------------------------------------------------------------- #
def static3d_inputs(M: int):
    """Seeded states of a mildly 3-D riser configuration, theta far from +-pi/2."""
    rng = np.random.default_rng(20240601)
    s = np.linspace(0.0, 500.0, M)
    w = np.empty((13, M))
    w[0] = rng.uniform(1e5, 1e6, M)            # T
    w[1:3] = rng.uniform(-2e3, 2e3, (2, M))    # Q_xi, Q_eta
    w[3:6] = rng.uniform(-2e-3, 2e-3, (3, M))  # Omega
    w[6] = rng.uniform(0.2, 1.4, M)            # phi
    w[7] = rng.uniform(-0.3, 0.3, M)           # theta
    w[8] = rng.uniform(-0.3, 0.3, M)           # psi
    w[9:12] = rng.uniform(-200.0, 200.0, (3, M))
    w[12] = s * (1 + 1e-3)
    return s, w


def best_times(fns: dict, numbers: dict) -> dict:
    """Best of REPEATS of the mean time of ``numbers[key]`` calls of each ``fns[key]`` [s].

    The candidates are timed in turn within every repeat (not one after the
    other), so that a change of machine load affects them alike.
    """
    best = {key: float("inf") for key in fns}
    for _ in range(REPEATS):
        for key, fn in fns.items():
            best[key] = min(best[key], timeit.timeit(fn, number=numbers[key]) / numbers[key])
    return best


def time_regeneration() -> dict:
    """Derive every preset and generate its module into a temporary directory.

    Timed twice: as ``write_variants`` in a fresh interpreter (what ``riser derive``
    costs, imports included), and stage by stage in this process.
    """
    with tempfile.TemporaryDirectory() as tmp:
        fresh = regenerate(tmp)
    print(f"  write_variants in a fresh interpreter: {fresh:.2f} s")
    build = gen = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        for name, features in PRESETS.items():
            t0 = time.perf_counter()
            system = codegen.derive_system(features, name)
            t1 = time.perf_counter()
            text = codegen.generate_source(system)
            (Path(tmp) / f"{name}.py").write_text(text, encoding="utf-8")
            t2 = time.perf_counter()
            build += t1 - t0
            gen += t2 - t1
            print(f"  {name:10s} derive {t1 - t0:6.2f} s   codegen {t2 - t1:6.2f} s")
    return {"fresh_interpreter_s": fresh, "derive_s": build, "codegen_s": gen,
            "total_s": build + gen}


def rel_diff(a, b) -> float:
    """max |a - b| / max |b| row by row (entries that cancel are judged by their row)."""
    axes = tuple(range(1, b.ndim))
    scale = np.max(np.abs(b), axis=axes, keepdims=True)
    return float(np.max(np.abs(a - b) / np.where(scale > 0, scale, 1.0)))


def main() -> int:
    """``riser bench codegen``: print (a) and (b), write results/bench_codegen.json; exit code 0."""
    print("(a) full regeneration of all presets")
    regen = time_regeneration()
    print(f"  in process: total {regen['total_s']:.2f} s (derive {regen['derive_s']:.2f} s, "
          f"codegen {regen['codegen_s']:.2f} s)")

    import generated.static3d as gen
    system = codegen.derive_system(PRESETS["static3d"], "static3d")
    if gen.STATES != STATES_3D_STATIC:
        print(f"  WARNING: generated states {gen.STATES} differ from {STATES_3D_STATIC}")
    unknown = sorted(set(gen.PARAMS) - set(PARAMS_3D_STATIC))
    unused = sorted(set(PARAMS_3D_STATIC) - set(gen.PARAMS))
    if unknown:
        print(f"  WARNING: parameters without a benchmark value (set to 0): {unknown}")
    if unused:
        print(f"  note: benchmark parameters the static3d preset does not use: {unused}")
    p = {name: PARAMS_3D_STATIC.get(name, 0.0) for name in gen.PARAMS}
    p_hand = dict(PARAMS_3D_STATIC, **p)
    s, w = static3d_inputs(M_NODES)

    print(f"(b) static3d rhs + jac at M = {M_NODES} nodes (best of {REPEATS})")
    f_gen, J_gen = gen.rhs(s, w, p), gen.jac(s, w, p)
    f_hand, J_hand = hand_rhs(s, w, p_hand), hand_jac(s, w, p_hand)
    lam_rhs, lam_jac = lambdify_pair(system)
    f_lam, J_lam = lam_rhs(s, w, p), lam_jac(s, w, p)
    agreement = {
        "rhs_hand_vs_generated": rel_diff(f_hand, f_gen),
        "jac_hand_vs_generated": rel_diff(J_hand, J_gen),
        "rhs_lambdify_vs_generated": rel_diff(f_lam, f_gen),
        "jac_lambdify_vs_generated": rel_diff(J_lam, J_gen),
    }
    for key, val in agreement.items():
        print(f"  agreement {key:28s} max rel diff {val:.2e}")

    fns = {
        "generated_rhs_plus_jac_s": lambda: (gen.rhs(s, w, p), gen.jac(s, w, p)),
        "generated_rhs_jac_joint_s": lambda: gen.rhs_jac(s, w, p),
        "hand_rhs_plus_jac_s": lambda: (hand_rhs(s, w, p_hand), hand_jac(s, w, p_hand)),
        "lambdify_rhs_plus_jac_s": lambda: (lam_rhs(s, w, p), lam_jac(s, w, p)),
        "generated_rhs_s": lambda: gen.rhs(s, w, p),
        "generated_jac_s": lambda: gen.jac(s, w, p),
        "hand_rhs_s": lambda: hand_rhs(s, w, p_hand),
        "hand_jac_s": lambda: hand_jac(s, w, p_hand),
    }
    numbers = {key: (25 if key.startswith("lambdify") else 100) for key in fns}
    times = best_times(fns, numbers)
    for key, val in times.items():
        print(f"  {key:28s} {val * 1e6:9.1f} us")
    ratios = {
        "generated_over_hand": times["generated_rhs_plus_jac_s"] / times["hand_rhs_plus_jac_s"],
        "generated_joint_over_hand": times["generated_rhs_jac_joint_s"] / times["hand_rhs_plus_jac_s"],
        "lambdify_over_generated": times["lambdify_rhs_plus_jac_s"] / times["generated_rhs_plus_jac_s"],
    }
    for key, val in ratios.items():
        print(f"  ratio {key:28s} {val:6.2f}")

    result = {
        "M": M_NODES, "repeats": REPEATS, "regeneration": regen, "static3d_times": times,
        "ratios": ratios, "agreement": agreement,
        "versions": {"python": platform.python_version(), "numpy": np.__version__,
                     "sympy": sp.__version__, "generator": codegen.GENERATOR_VERSION},
    }
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(to_json(result, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    print(f"wrote {RESULTS}")
    return 0



# --------------------------------------------------------------------------- #
# what the cases measure (cases.ledger, cases.speed)                         #
# --------------------------------------------------------------------------- #
#: The target: generated / hand-written time for static3d rhs + jac at most this.
GENERATED_OVER_HAND_LIMIT = 2.0


def regenerate(out_dir: str) -> float:
    """``generated_tree.write_variants(out_dir)`` in a fresh interpreter; its wall time [s].

    Raises
    ------
    RuntimeError
        When the interpreter fails (its stderr in the message).
    """
    code = f"from derivation import generated_tree; generated_tree.write_variants({out_dir!r})"
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if res.returncode != 0:
        raise RuntimeError(f"write_variants failed (exit {res.returncode}): {res.stderr.strip()[-500:]}")
    return wall


def differing_files(a: Path, b: Path) -> list[str]:
    """Names of the ``*.py`` files present in either folder whose bytes differ (or that one lacks)."""
    names = sorted({p.name for p in a.glob("*.py")} | {p.name for p in b.glob("*.py")})
    return [n for n in names if not ((a / n).is_file() and (b / n).is_file()
                                     and (a / n).read_bytes() == (b / n).read_bytes())]


def generated_over_hand() -> dict:
    """Best-of times of static3d rhs + jac at M_NODES: generated, hand-written, lambdify; their ratios."""
    import generated.static3d as gen
    p = {name: PARAMS_3D_STATIC.get(name, 0.0) for name in gen.PARAMS}
    p_hand = dict(PARAMS_3D_STATIC, **p)
    s, w = static3d_inputs(M_NODES)
    agreement = max(rel_diff(hand_rhs(s, w, p_hand), gen.rhs(s, w, p)),
                    rel_diff(hand_jac(s, w, p_hand), gen.jac(s, w, p)))
    fns = {"generated": lambda: (gen.rhs(s, w, p), gen.jac(s, w, p)),
           "generated_joint": lambda: gen.rhs_jac(s, w, p),
           "hand": lambda: (hand_rhs(s, w, p_hand), hand_jac(s, w, p_hand))}
    times = best_times(fns, {key: 50 for key in fns})
    return {"times_s": times, "agreement": agreement, "M": M_NODES,
            "ratio": times["generated"] / times["hand"], "ratio_joint": times["generated_joint"] / times["hand"]}
