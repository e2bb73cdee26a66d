"""The dynamic cable's first-order system, checked against independent forms.

The cable model (``Features(bending=False)``, rows from the rod's by
:func:`derivation.first_order._cable_rows`) has EI = 0, Q = 0 and the gauge
psi = 0.  In dynamics its angular velocity is not an unknown: it is made of the
Euler-angle rates, omega = [-phi_t sin(theta), theta_t, phi_t cos(theta)]
(II.37-II.39 with psi = 0), and the normal force balance (II.104, II.105 with
Q = 0) gives the curvature,

    T Omega^eta = W c_22 - F^xi - Delta^xi + m a^xi + 2 c rho_i A_i omega^eta,
    T Omega^xi  = F^eta + Delta^eta - W c_32 - m a^eta + 2 c rho_i A_i omega^xi,

with a (II.33-II.35) containing v_t and omega.  So the coefficient A of w_t in
w_s = f + A w_t (II.112) depends on the state (T, the angles, v).

Each check below is an entry in the ledger's form (``printed``: the independent
or closed form; ``derived``: from the system), decided by
:func:`derivation.ledger.compare`.  They are not seed equations, so they are not
part of the ledger itself (:data:`derivation.ledger.LEDGER_MODULES`).

1. :func:`static_part_entry`: f at rest (v = 0) on the static unknowns is the
   static cable's f_0 (II.118).
2. :func:`inertial_form_entry`: the rows against an independent derivation from
   the vector equations in inertial components: Newton's law for the cable
   (T zeta)_s - W j + F_H + Delta = m R_tt + 2 c rho_i A_i zeta_t (II.94 with
   Q = 0 and omega x zeta = zeta_t) and R_ts = R_st with R_s = (1 + e) zeta
   (II.24, II.40), with zeta and R_t = C^T v (II.29) differentiated directly from
   the rotation matrix C(phi, theta, 0) (II.15).  This checks the angular
   velocity (II.37-II.39) and the gauge's twist Omega^zeta = -Omega^eta tan(theta)
   (II.50a with psi_s = 0) that the body-frame rows use.
3. :func:`taut_string_entry`: A at a straight cable along i at rest (phi =
   theta = 0, v = 0), the closed form of the linearised wave equations.  With
   no weight and no loads the linearised system dw_s = A dw_t (J vanishes on the
   dynamic rows) splits into 2x2 blocks:

   * axial, [T, v^zeta]: T_s = m v^zeta_t, v^zeta_s = T_t / EA (II.103, II.45),
     so T_ss = (m / EA) T_tt: speed sqrt(EA / m) along s;
   * transverse, [phi, v^xi] (and [theta, v^eta] in 3-D):
     phi_s = (m_n v^xi_t + 2 c rho_i A_i phi_t) / T, v^xi_s = (1 + T/EA) phi_t
     (II.104, II.46), so with c = 0 phi_ss = m_n (1 + T/EA) / T phi_tt: speed
     sqrt(T / (m_n (1 + T/EA))) along s, i.e. sqrt(T / m_n) for an inextensible
     string; the factor 1 + e = ds*/ds (II.23) is the stretch of the unstretched
     arc length s.  m_n = m, plus the added mass C_a rho_w pi D_m^2 / 4 with the
     strip loads (on the normal acceleration only).
"""
from __future__ import annotations

import sympy as sp

from . import symbols as S
from .features import Features
from .ledger import LedgerEntry

s, t = S.s, S.t


def cable_system(planar: bool, loads=("general",), dynamic: bool = True):
    """The (dynamic) cable's :class:`~derivation.variants.FirstOrderSystem`."""
    from .first_order import build_system
    return build_system(Features(planar=planar, dynamic=dynamic, bending=False, loads=tuple(loads)))


def _label(planar: bool, loads) -> str:
    return f"{'planar' if planar else '3-D'} cable, loads {'+'.join(loads)}"


def _w_s(names) -> sp.Matrix:
    return sp.Matrix([sp.Symbol(f"{n}__s", real=True) for n in names])


def static_part_entry(planar: bool, loads=("general",)) -> LedgerEntry:
    """f of the dynamic cable at rest (v = 0) on the static unknowns = f_0 of the static cable (II.118)."""
    dyn, sta = cable_system(planar, loads), cable_system(planar, loads, dynamic=False)
    at_rest = {x: 0 for x in dyn.states if x.name.startswith("v_")}
    rows = [dyn.state_names.index(n) for n in sta.state_names]
    derived = sp.Matrix([dyn.rhs[i].subs(at_rest) for i in rows])
    w_s = _w_s(sta.state_names)
    return LedgerEntry(
        "II.118", "II.14", f"{_label(planar, loads)}: at rest the dynamic f is the static f_0", "verified",
        sp.Eq(w_s, sta.rhs), sp.Eq(w_s, derived),
        "The time derivatives, and with them the angular velocity (II.37-II.39), are all in A; "
        "what is left at v = 0 is the static cable (II.103-II.105 with Q = 0).")


def _entry_symbols(matrix: str, rows, cols) -> sp.Matrix:
    """A matrix of plain symbols ``<matrix>[<row>,<col>]`` naming the entries compared."""
    return sp.Matrix([[sp.Symbol(f"{matrix}[{r},{c}]", real=True) for c in cols] for r in rows])


def _system_rows(system) -> dict[str, sp.Expr]:
    """name -> f_i + sum_j A_ij u_j with u_j the rate symbols (w_s of each row)."""
    u = sp.Matrix(system.rates)
    full = system.rhs + system.A * u
    return dict(zip(system.state_names, full))


def inertial_form_entry(planar: bool, loads=("general",)) -> LedgerEntry:
    """The rows T, phi, theta, v against Newton's law and R_ts = R_st in inertial components.

    Independent of the body-frame machinery: C(phi, theta, 0) (II.15) is
    differentiated directly; R_t = C^T v (II.29) and R_s = (1 + T/EA) zeta (II.24,
    C.21).  The force balance (T zeta)_s - W j + C^T (F_H + Delta) = m R_tt +
    2 c rho_i A_i zeta_t (II.94, Q = 0; the loads in body components, the
    strip loads from :func:`derivation.loads.strip_loads` with the acceleration
    C R_tt) is solved for T_s, phi_s, theta_s; the compatibility v_s =
    C ((1 + e) zeta)_t - C (C^T)_s v (II.40, II.42) then uses those phi_s, theta_s.

    The unknowns are plain symbols and the derivatives total derivatives along
    s and t (chain rule through T, the angles and v), so that nothing here is a
    SymPy function of (s, t).
    """
    from .loads import U_cz_fn, profile_function_map, seabed_force, strip_loads
    from .rotation import rotation_matrix

    system = cable_system(planar, loads)
    f = system.features
    sym = S.STATE_SYMBOLS
    zero = sp.S.Zero
    T, phi, y = sym["T"], sym["phi"], sym["y"]
    theta = zero if planar else sym["theta"]
    v_body = sp.Matrix([sym["v_zeta"], sym["v_xi"], zero if planar else sym["v_eta"]])
    # s-derivatives: unknowns of the force balance; t-derivatives: the rates u of A_jac
    ds = {T: sp.Symbol("T__s", real=True), phi: sp.Symbol("phi__s", real=True)}
    if not planar:
        ds[theta] = sp.Symbol("theta__s", real=True)
    dt = {x: u for x, u in zip(system.states, system.rates) if x.name in ("T", "phi", "theta", "v_zeta", "v_xi", "v_eta")}

    def total(expr, rates):
        return expr.applyfunc(lambda e_: sum((e_.diff(q) * dq for q, dq in rates.items()), zero))

    C = rotation_matrix(phi, theta, 0)
    zeta = C.row(0).T
    R_tt = total(C.T * v_body, dt)
    F = sp.zeros(3, 1)
    W = S.W
    if "general" in f.loads:
        F += sp.Matrix([S.F_H_zeta + S.Delta_zeta, S.F_H_xi + S.Delta_xi,
                        zero if planar else S.F_H_eta + S.Delta_eta])
    if "strip" in f.loads:
        strip = strip_loads(C, y, v_body, C * R_tt)
        F += strip.drag + strip.added_mass
        W = strip.weight
    if "seabed" in f.loads:
        F += seabed_force(C, y)
    flow = 2 * S.c * S.rho_i * S.A_i if f.internal_flow else 0
    newton = total(T * zeta, ds) - W * sp.Matrix([0, 1, 0]) + C.T * F - S.m * R_tt - flow * total(zeta, dt)
    unknowns = list(ds.values())
    # body components zeta, xi (, eta): on the plane the eta component vanishes identically
    coeffs, rest = sp.linear_eq_to_matrix(list(C * newton)[:len(unknowns)], unknowns)
    sol = dict(zip(unknowns, coeffs.LUsolve(rest)))
    v_s = C * total((1 + T / S.EA) * zeta, dt) - C * total(C.T, ds) * v_body
    fmap = profile_function_map(y)
    if planar:
        fmap = {**fmap, U_cz_fn(y): 0}
    printed = {"T": sol[ds[T]], "phi": sol[ds[phi]], "v_zeta": v_s[0], "v_xi": v_s[1]}
    if not planar:
        printed.update(theta=sol[ds[theta]], v_eta=v_s[2])
    printed = {n: e_.subs(sol).subs(fmap) for n, e_ in printed.items()}
    kept = [n for n in system.state_names if n in printed]
    derived_rows = _system_rows(system)
    w_s = _w_s(kept)
    return LedgerEntry(
        "II.112", "II.14", f"{_label(planar, loads)}: rows T, angles, v from the inertial vector equations",
        "verified",
        sp.Eq(w_s, sp.Matrix([printed[n] for n in kept])),
        sp.Eq(w_s, sp.Matrix([derived_rows[n] for n in kept])),
        "Printed: Newton's law and R_ts = R_st in i, j, k with C(phi, theta, 0) differentiated directly; "
        "derived: the body-frame rows with omega from II.37-II.39 and the gauge twist from II.50a.")


def taut_string_state(system) -> dict:
    """A straight cable along i at rest: phi = theta = 0, v = 0 (T, x, y, z, s* free)."""
    return {x: 0 for x in system.states if x.name in ("phi", "theta", "v_zeta", "v_xi", "v_eta")}


def normal_mass(loads) -> sp.Expr:
    """m_n, the mass per length on the normal acceleration: m, plus C_a rho_w pi D_m^2/4 with strip loads."""
    from .loads import C_a, D_m
    return S.m + (C_a * S.rho_w * sp.pi * D_m ** 2 / 4 if "strip" in loads else 0)


def taut_string_A(system) -> sp.Matrix:
    """The closed form of A at :func:`taut_string_state` (module docstring, check 3), shape (N, N)."""
    names = system.state_names
    n = len(names)
    i = {nm: k for k, nm in enumerate(names)}
    T, EA = S.STATE_SYMBOLS["T"], S.EA
    m_n = normal_mass(system.features.loads)
    flow = 2 * S.c * S.rho_i * S.A_i if system.features.internal_flow else 0
    A = sp.zeros(n, n)
    A[i["T"], i["v_zeta"]] = S.m            # T_s = m v^zeta_t        (II.103)
    A[i["v_zeta"], i["T"]] = 1 / EA         # v^zeta_s = T_t / EA     (II.45)
    A[i["phi"], i["v_xi"]] = m_n / T        # T phi_s = m_n v^xi_t + flow phi_t  (II.104)
    A[i["phi"], i["phi"]] = flow / T
    A[i["v_xi"], i["phi"]] = 1 + T / EA     # v^xi_s = (1 + e) phi_t  (II.46)
    if "theta" in i:
        A[i["theta"], i["v_eta"]] = -m_n / T    # T theta_s = -m_n v^eta_t + flow theta_t  (II.105)
        A[i["theta"], i["theta"]] = flow / T
        A[i["v_eta"], i["theta"]] = -(1 + T / EA)   # v^eta_s = -(1 + e) theta_t  (II.47)
    return A


def taut_string_entry(planar: bool, loads=("general",)) -> LedgerEntry:
    """A of the dynamic cable at a straight cable at rest = the wave equations' closed form.

    The closed form gives the speeds sqrt(EA/m) (axial) and sqrt(T/(m_n (1 + T/EA)))
    (transverse, c = 0) along s (module docstring, check 3).
    """
    system = cable_system(planar, loads)
    at = taut_string_state(system)
    name_A = _entry_symbols("A", system.state_names, system.state_names)
    return LedgerEntry(
        "II.112", "II.14", f"{_label(planar, loads)}: A of the straight cable at rest (wave equations)", "verified",
        sp.Eq(name_A, taut_string_A(system)), sp.Eq(name_A, system.A.subs(at)),
        "Axial speed sqrt(EA/m), transverse sqrt(T/(m_n (1 + T/EA))) along s, m_n = m (+ added mass "
        "with strip loads); the Coriolis force of the internal flow, 2 c rho_i A_i phi_t / T.")


def taut_string_jacobian_entry(planar: bool) -> LedgerEntry:
    """d f / d w of the dynamic rows vanishes at the straight cable at rest without weight and loads.

    So the linearised system there is dw_s = A dw_t on T, the angles and v: the
    wave equations of :func:`taut_string_entry`, with nothing else.
    """
    system = cable_system(planar)
    at = taut_string_state(system)
    no_loads = {q: 0 for q in system.params if q.name.startswith(("F_H", "Delta")) or q.name == "W"}
    names = system.state_names
    dynamic_rows = [k for k, n in enumerate(names) if n in ("T", "phi", "theta", "v_zeta", "v_xi", "v_eta")]
    J = system.jacobian()
    derived = sp.Matrix([[J[i, j].subs(no_loads).subs(at) for j in range(len(names))] for i in dynamic_rows])
    name_J = _entry_symbols("J", [names[i] for i in dynamic_rows], names)
    return LedgerEntry(
        "II.112", "II.14", f"{_label(planar, ('general',))}: d f / d w of the dynamic rows at the straight cable",
        "verified", sp.Eq(name_J, sp.zeros(len(dynamic_rows), len(names))), sp.Eq(name_J, derived),
        "No weight, no loads: f of the rows T, phi, theta, v is zero to first order about the straight cable.")


def entries() -> list[LedgerEntry]:
    """Every check above, planar and 3-D; with the general loads and with strip and seabed loads."""
    out = []
    for planar in (True, False):
        for loads in (("general",), ("seabed", "strip")):
            out.append(static_part_entry(planar, loads))
            out.append(inertial_form_entry(planar, loads))
            out.append(taut_string_entry(planar, loads))
        out.append(taut_string_jacobian_entry(planar))
    return out
