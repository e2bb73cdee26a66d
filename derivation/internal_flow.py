"""Internal flow: force and moment of the contents on the riser, and dH_C/dt
(seed II.10-II.12: II.65-II.90, II.95, II.97-II.102).

Derivation, from first principles:

1. Kinematics of a fluid particle (II.65, II.66).  The particle with Lagrangian
   label s0 sits at s = s0 + c (t - t0) and at the riser's centreline point there,
   R_i(s0, t) = R(s0 + c (t - t0), t).  Its velocity and acceleration at fixed s0
   follow from SymPy's chain rule on the composed function (:func:`along_fluid`),
   giving the operator d/dt|_fluid = d/dt + c d/ds (II.68, II.69).
   II.65 itself neglects the strain: a particle moving at c relative to the wall
   along the *stretched* centreline moves at c / (1 + e) in the unstretched s.
2. Acceleration in body components (II.73).  With R_s = (1 + e) zeta (II.24),
   R_st and R_ss are the t- and s-rates of the body vector [(1 + e), 0, 0], by the
   rule of :func:`derivation.angular_momentum.rate_of_body_vector` (the triad turns
   with omega in t, II.71, and with Omega in s, II.41).  The exact result has
   terms in e, e_s, e_t; the seed's II.73 is its limit e -> 0 (II.70).
3. Force (II.67, II.74).  The fluid element of length ds receives -F_i ds from
   the wall and the end-face pressure forces A_i [p zeta](s) - A_i [p zeta](s + ds),
   i.e. -A_i (p zeta)_s per length (:func:`end_face_force_inertial`).  Solving the
   momentum balance II.67 for F_i with II.73 gives II.74; rho_i, A_i, c are
   constant in s so rho_i A_i c^2 zeta_s joins the pressure term.
4. Angular velocity of a fluid element (II.75-II.80).  Its Euler angles are
   phi^f(s0, t) = phi(s0 + c (t - t0), t), etc. (II.76-II.78).  Its rotation matrix
   is C(phi^f, theta^f, psi^f); omega^f is read off (C^f_t) (C^f)^T exactly as
   rotation.rate_from_rotation does for the riser, after the chain rule.  The
   result equals the Euler-angle form of omega + c Omega identically, and, with the
   angle rates replaced by II.48-II.53 (:func:`to_rate_fields`), omega + c Omega in
   the fields (II.79, II.80).
5. Angular acceleration of a fluid element (II.81, II.82).  The components'
   rate following the fluid is :func:`along_fluid` of II.80 (II.81).  The relation
   Omega_t - omega_s = Omega x omega (the content of II.54-II.56, whose ledger
   entries live in compatibility.py) is derived here from the Euler angles: the
   mixed second derivatives cancel and the first-order remainder, expressed in
   the fields, is Omega x omega (:func:`omega_s_elimination`).  Eliminating
   omega_s gives II.82.
6. Angular momentum of the fluid (II.83-II.90): H_i = diag(J_i) omega^f in the
   fluid element's principal axes, which coincide with zeta, xi, eta at the
   current s (II.76-II.78); its rate is the rule of II.61 with the material
   derivative for the components and omega^f for the turning of the axes.
7. Total (II.95, II.97-II.102): dH_C/dt = dH_R/dt + dH_i/dt with J_R = J - J_i.
"""
from __future__ import annotations

import functools

import sympy as sp
from sympy.core.function import AppliedUndef

from . import symbols as S
from .angular_momentum import (
    OMEGA_S_FIELDS, OMEGA_T_FIELDS, body_vector_derivative, dHR_dt, rate_of_body_vector,
)
from .ledger import LedgerEntry
from .rotation import euler_rates_s, euler_rates_t, rate_from_rotation, rotation_matrix, trig_reduce

s, t = S.s, S.t
c, rho_i, A_i = S.c, S.rho_i, S.A_i

#: Lagrangian label of a fluid particle and the time at which it sits at s = s0 (II.65).
s0, t0 = sp.symbols("s_0 t_0", real=True)
#: Position s of the fluid particle s0 at time t (II.65).
FLUID_PATH = s0 + c * (t - t0)
#: Position vector of the centreline in i, j, k (II.21).
R_FIELDS = sp.Matrix([S.x, S.y, S.z])
#: Overpressure as a field while deriving (it may vary with s, II.67); the public
#: force function replaces it by the parameter S.p and its s-derivative by p_s.
p_field = sp.Function("p", real=True)(s, t)
ZETA_BODY = sp.Matrix([1, 0, 0])
#: Principal inertias per length: internal fluid, total (II.85-II.87, II.97-II.99).
JI_PRINCIPAL = (S.Ji_zeta, S.Ji_xi, S.Ji_eta)
J_PRINCIPAL = (S.J_zeta, S.J_xi, S.J_eta)
J_R_TOTAL_MINUS_FLUID = {S.J_R_zeta: S.J_zeta - S.Ji_zeta, S.J_R_xi: S.J_xi - S.Ji_xi,
                         S.J_R_eta: S.J_eta - S.Ji_eta}
_EULER = (S.phi, S.theta, S.psi)
_NAMES = ("zeta", "xi", "eta")


# ----------------------------------------------------------------------------
# following a fluid particle
# ----------------------------------------------------------------------------
def _at_riser_point(expr):
    """Put s0 = s - c (t - t0) back in an expression of the fluid particle (II.65).

    SymPy's chain rule leaves Subs objects at the point s0 + c (t - t0); the points
    are expanded so that they collapse to s before ``doit``.
    """
    expr = expr.subs(s0, s - c * (t - t0))
    expr = expr.replace(lambda a: isinstance(a, sp.Subs),
                        lambda a: sp.Subs(a.expr, a.variables, tuple(sp.expand(q) for q in a.point)))
    expr = expr.replace(lambda a: isinstance(a, AppliedUndef),
                        lambda a: a.func(*[sp.expand(q) for q in a.args]))
    return expr.doit()


def along_fluid(expr):
    """Rate of a field quantity following the fluid particle at s = s0 + c (t - t0).

    ``expr`` (fields of s and t, scalar or Matrix) is composed with the particle path
    (II.65), differentiated in t at fixed s0 by SymPy's chain rule, and expressed
    back at the riser point s.  For a field f this is f_t + c f_s (II.68).
    """
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(along_fluid)
    return sp.expand(_at_riser_point(sp.sympify(expr).subs(s, FLUID_PATH).diff(t)))


@functools.lru_cache(maxsize=None)
def chain_rule_coefficients() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """Coefficients (k_tt, k_st, k_ss) of f_tt, f_st, f_ss in the fluid particle's
    second rate of a generic field f (II.69): (1, 2c, c^2)."""
    f = sp.Function("f_generic", real=True)(s, t)
    second = sp.expand(along_fluid(along_fluid(f)))
    return tuple(second.coeff(d) for d in (f.diff(t, 2), f.diff(s, t), f.diff(s, 2)))


# ----------------------------------------------------------------------------
# II.10: acceleration of the fluid and the force F_i
# ----------------------------------------------------------------------------
def fluid_acceleration_exact(a_body) -> sp.Matrix:
    """Body components of R_i,tt with R_s = (1 + e) zeta (II.24) kept exact, shape (3, 1).

    R_tt + 2c R_st + c^2 R_ss (II.69) with R_tt = a (II.72), R_st the t-rate and
    R_ss the s-rate of the body vector [(1 + e), 0, 0]:
    a + 2c [e_t zeta + (1 + e) omega x zeta] + c^2 [e_s zeta + (1 + e) Omega x zeta].

    Parameters
    ----------
    a_body : Matrix (3, 1)
        Acceleration of the centroid in body components (II.32).
    """
    k_tt, k_st, k_ss = chain_rule_coefficients()
    R_s = (1 + S.e) * ZETA_BODY
    R_st = body_vector_derivative(R_s, t)
    R_ss = body_vector_derivative(R_s, s)
    return (k_tt * sp.Matrix(a_body) + k_st * R_st + k_ss * R_ss).applyfunc(sp.expand)


def fluid_acceleration(a_body) -> sp.Matrix:
    """Body components of R_i,tt = a + 2c omega x zeta + c^2 zeta_s (II.73), shape (3, 1).

    The limit e -> 0 (II.70) of :func:`fluid_acceleration_exact`.
    """
    return fluid_acceleration_exact(a_body).subs(S.e, 0).doit()


def end_face_force_inertial(pressure, zeta_inertial) -> sp.Matrix:
    """Net end-face pressure force per length on a fluid element, inertial components.

    The faces at s and s + ds carry +A_i p zeta and -A_i p zeta; per length the net
    force is the limit of (A_i [p zeta](s) - A_i [p zeta](s + ds)) / ds, i.e. minus
    the first Taylor coefficient: -A_i (p zeta)_s (II.67).
    """
    ds_ = sp.Symbol("delta_s", positive=True)
    face = A_i * pressure * sp.Matrix(zeta_inertial)
    return (-face.subs(s, s + ds_).diff(ds_).subs(ds_, 0)).doit()


def end_face_force_body(pressure) -> sp.Matrix:
    """-A_i (p zeta)_s in body components: -A_i [p_s zeta + p Omega x zeta] (II.41)."""
    return -A_i * body_vector_derivative(pressure * ZETA_BODY, s)


def _fluid_force(a_body, pressure, exact: bool) -> sp.Matrix:
    """F_i from the momentum balance II.67: F_i = -rho_i A_i R_i,tt - A_i (p zeta)_s."""
    acc = fluid_acceleration_exact(a_body) if exact else fluid_acceleration(a_body)
    return (-rho_i * A_i * acc + end_face_force_body(pressure)).applyfunc(sp.expand)


def internal_flow_force(a_body, p_s=0) -> sp.Matrix:
    """Force per length of the internal flow on the riser, body components (II.74).

    F_i = -rho_i A_i (a + 2c omega x zeta) - A_i [p_s zeta + (p + rho_i c^2) Omega x zeta],
    with zeta_s = Omega x zeta (II.41).

    Parameters
    ----------
    a_body : Matrix (3, 1)
        Acceleration of the centroid in body components (II.32).
    p_s : expr, optional
        s-derivative of the overpressure (0 by default: p varies little with s, II.67).

    Returns
    -------
    sympy.Matrix, shape (3, 1), in the fields, S.p and the parameters.
    """
    F = _fluid_force(a_body, p_field, exact=False)
    return F.subs(p_field.diff(s), p_s).subs(p_field, S.p).applyfunc(sp.expand)


# ----------------------------------------------------------------------------
# II.11: angular velocity and acceleration of a fluid element
# ----------------------------------------------------------------------------
#: Euler angles of the fluid element as functions of (s0, t) (II.75-II.78).
FLUID_ANGLE_FUNCTIONS = tuple(sp.Function(f"{a.func.__name__}_f", real=True)(s0, t) for a in _EULER)


def fluid_euler_angles() -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """phi^f, theta^f, psi^f (s0, t) = phi, theta, psi at (s0 + c (t - t0), t) (II.76-II.78)."""
    return tuple(a.subs(s, FLUID_PATH) for a in _EULER)


@functools.lru_cache(maxsize=None)
def fluid_angular_velocity_euler() -> sp.Matrix:
    """omega^f in body components from the fluid's rotation matrix, in Euler angles at (s, t).

    C^f = C(phi^f, theta^f, psi^f); omega^f from the skew matrix C^f_t (C^f)^T at fixed
    s0 (the construction of rotation.rate_from_rotation), then s0 -> s - c (t - t0).
    Shape (3, 1).
    """
    Cf = rotation_matrix(*fluid_euler_angles())
    Cf_t = Cf.diff(t)
    entry = lambda i, j: trig_reduce(_at_riser_point((Cf_t.row(i) * Cf.row(j).T)[0, 0]))  # noqa: E731
    return sp.Matrix([entry(1, 2), -entry(0, 2), entry(0, 1)])


def to_rate_fields(expr):
    """Replace the first derivatives of the Euler angles by Omega and omega (II.48-II.53b).

    Returns the expression reduced (together, trig_reduce of numerator and
    denominator, cancel); it is free of the Euler angles when the quantity depends
    only on the rates.
    """
    rs, rt = euler_rates_s(), euler_rates_t()
    rep = {}
    for k, a in enumerate(_EULER):
        rep[a.diff(s)] = rs[k]
        rep[a.diff(t)] = rt[k]
    num, den = sp.fraction(sp.together(sp.sympify(expr).subs(rep)))
    return sp.expand(sp.cancel(trig_reduce(num) / trig_reduce(den)))


@functools.lru_cache(maxsize=None)
def fluid_angular_velocity() -> sp.Matrix:
    """omega^f = omega + c Omega in body components (II.79, II.80), shape (3, 1).

    Derived from the fluid element's Euler angles (:func:`fluid_angular_velocity_euler`)
    with the angle rates replaced by the fields omega, Omega.
    """
    return fluid_angular_velocity_euler().applyfunc(to_rate_fields)


@functools.lru_cache(maxsize=None)
def omega_s_elimination() -> dict:
    """omega^k_s in terms of Omega_t, Omega and omega: {omega^k_s: Omega^k_t - (Omega x omega)_k}.

    Derived from the Euler angles: Omega_t - omega_s computed from II.18-II.20 and
    II.37-II.39 has no second derivatives (they cancel), and its first-order
    remainder, in the fields, is Omega x omega (the content of II.54-II.56).
    """
    difference = (rate_from_rotation(s).diff(t) - rate_from_rotation(t).diff(s)).applyfunc(trig_reduce)
    in_fields = difference.applyfunc(to_rate_fields)
    return {OMEGA_T_FIELDS[k].diff(s): OMEGA_S_FIELDS[k].diff(t) - in_fields[k] for k in range(3)}


@functools.lru_cache(maxsize=None)
def fluid_angular_acceleration_unreduced() -> sp.Matrix:
    """Rate of omega^f following the fluid, with omega_s kept (II.81), shape (3, 1)."""
    return along_fluid(fluid_angular_velocity())


@functools.lru_cache(maxsize=None)
def fluid_angular_acceleration() -> sp.Matrix:
    """Rate of omega^f following the fluid, omega_s eliminated (II.82), shape (3, 1).

    omega_t + 2c Omega_t - c Omega x omega + c^2 Omega_s.
    """
    return fluid_angular_acceleration_unreduced().subs(omega_s_elimination()).applyfunc(sp.expand)


# ----------------------------------------------------------------------------
# angular momentum of the fluid and the total
# ----------------------------------------------------------------------------
def fluid_angular_momentum_rate(omega_f, omega_f_rate) -> sp.Matrix:
    """Body components of dH_i,C/dt for H_i = diag(J_i) omega^f (II.85-II.90), shape (3, 1).

    The rule of II.61 following the fluid: components' rate J_i omega^f_t (material
    derivative, J_i constant), axes turning with omega^f.
    """
    Ji = sp.diag(*JI_PRINCIPAL)
    return rate_of_body_vector(Ji * sp.Matrix(omega_f), Ji * sp.Matrix(omega_f_rate), sp.Matrix(omega_f))


@functools.lru_cache(maxsize=None)
def dHi_dt() -> sp.Matrix:
    """dH_i,C/dt in body components, in omega, Omega and their derivatives (II.88-II.90
    with II.80, II.82), shape (3, 1)."""
    rate = fluid_angular_momentum_rate(fluid_angular_velocity(), fluid_angular_acceleration())
    return rate.applyfunc(sp.expand)


@functools.lru_cache(maxsize=None)
def dHC_dt() -> sp.Matrix:
    """dH_C/dt = dH_R,C/dt + dH_i,C/dt with J_R = J - J_i (II.95, II.97-II.102), shape (3, 1).

    In the total inertias J_zeta, J_xi, J_eta and the fluid's Ji_zeta, Ji_xi, Ji_eta.
    """
    riser = dHR_dt().subs(J_R_TOTAL_MINUS_FLUID)
    return (riser + dHi_dt()).applyfunc(sp.expand)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def _vec(stem: str) -> sp.Matrix:
    return sp.Matrix([sp.Symbol(f"{stem}_{k}", real=True) for k in _NAMES])


def _inertial_vec(stem: str) -> sp.Matrix:
    return sp.Matrix([sp.Symbol(f"{stem}_{k}", real=True) for k in ("i", "j", "k")])


def _entries_force() -> list[LedgerEntry]:
    """II.65-II.74 (section II.10)."""
    sec = "II.10"
    out: list[LedgerEntry] = []
    tau = sp.Symbol("tau", real=True)
    s_f = sp.Function("s_f", real=True)
    # II.65: integrate ds_f/dt = c with s_f(t0) = s0.
    path = sp.dsolve(sp.Eq(s_f(t).diff(t), c), s_f(t), ics={s_f(t0): s0})
    strain_on_path = S.e.func(s_f(tau), tau)
    out.append(LedgerEntry(
        "II.65", sec, "position of a fluid particle", "approximation",
        sp.Eq(s_f(t), s0 + c * (t - t0)), path,
        "Neglects the strain: moving at c = V_i/A_i relative to the wall along the stretched "
        "centreline, the particle moves at ds/dt = c/(1 + e) in the unstretched s; the factor "
        "1/(1 + e) is dropped (e << 1, assumption 3).",
        exact=sp.Eq(s_f(t), s0 + sp.Integral(c / (1 + strain_on_path), (tau, t0, t))),
        limit={strain_on_path: 0}))

    Ri = sp.Matrix([sp.Function(f"R_i_{k}", real=True)(s0, t) for k in ("i", "j", "k")])
    out.append(LedgerEntry(
        "II.66", sec, "the fluid particle is on the centreline", "definition",
        sp.Eq(Ri, sp.Matrix([S.x.func(FLUID_PATH, t), S.y.func(FLUID_PATH, t), S.z.func(FLUID_PATH, t)])),
        sp.Eq(Ri, R_FIELDS.subs(s, FLUID_PATH)),
        "Compatibility of the internal flow and the riser motion, with s from II.65."))

    zeta_in = rotation_matrix().row(0).T
    Ritt_in = _inertial_vec("R_i_tt")
    Fi_in = _inertial_vec("F_i")
    z_vec = sp.Matrix([sp.Function(f"zvec_{k}", real=True)(s, t) for k in ("i", "j", "k")])
    out.append(LedgerEntry(
        "II.67", sec, "momentum balance of a fluid element", "corrected",
        sp.Eq(rho_i * A_i * Ritt_in, -Fi_in - A_i * (p_field * z_vec).diff(s)),
        sp.Eq(rho_i * A_i * Ritt_in, -Fi_in + end_face_force_inertial(p_field, zeta_in)),
        "OCR slip: printed (p z-vec)_s; no vector z is defined. The end faces are normal to zeta, "
        "the net face force per length is -A_i (p zeta)_s (the text at II.83 uses -zeta x p A_i zeta). "
        "zeta in i, j, k is the first row of C (II.15)."))

    Rit, Ritt = _inertial_vec("R_i_t"), _inertial_vec("R_i_tt")
    R = R_FIELDS
    out.append(LedgerEntry(
        "II.68", sec, "fluid particle velocity", "verified",
        sp.Eq(Rit, R.diff(t) + c * R.diff(s)), sp.Eq(Rit, along_fluid(R)),
        "Chain rule on R(s0 + c(t - t0), t) at fixed s0, by SymPy."))
    out.append(LedgerEntry(
        "II.69", sec, "fluid particle acceleration", "verified",
        sp.Eq(Ritt, R.diff(t, 2) + 2 * c * R.diff(s, t) + c ** 2 * R.diff(s, 2)),
        sp.Eq(Ritt, along_fluid(along_fluid(R))),
        "Chain rule applied twice; the mixed derivatives R_st and R_ts are one."))

    exact70 = sp.Eq(zeta_in, R.diff(s) / (1 + S.e))
    out.append(LedgerEntry(
        "II.70", sec, "zeta approximated by R_s", "approximation",
        sp.Eq(zeta_in, R.diff(s)), exact70.subs(S.e, 0),
        "Neglects the strain e in R_s = (1 + e) zeta (II.24).", exact=exact70, limit={S.e: 0}))

    zeta_t = _inertial_vec("zeta_t")
    omega_in = rotation_matrix().T * rate_from_rotation(t)
    out.append(LedgerEntry(
        "II.71", sec, "rate of zeta", "verified",
        sp.Eq(zeta_t, omega_in.cross(zeta_in).applyfunc(trig_reduce)),
        sp.Eq(zeta_t, zeta_in.diff(t).applyfunc(trig_reduce)),
        "zeta (first row of C) differentiated in t, against omega x zeta with omega from "
        "II.37-II.39 in i, j, k."))
    a_in = _inertial_vec("a")
    out.append(LedgerEntry(
        "II.72", sec, "acceleration of the centroid", "definition",
        sp.Eq(a_in, R.diff(t, 2)), sp.Eq(a_in, R.diff(t, 2)), "a = R_tt, as II.28."))

    a_body = _vec("a")
    w, W = OMEGA_T_FIELDS, OMEGA_S_FIELDS
    Ritt_b = _vec("R_i_tt")
    printed73 = a_body + 2 * c * w.cross(ZETA_BODY) + c ** 2 * W.cross(ZETA_BODY)
    out.append(LedgerEntry(
        "II.73", sec, "fluid particle acceleration in body components", "approximation",
        sp.Eq(Ritt_b, printed73), sp.Eq(Ritt_b, fluid_acceleration(a_body)),
        "II.69 with R_s = (1 + e) zeta; neglected: 2c[e_t zeta + e omega x zeta] + "
        "c^2[e_s zeta + e zeta_s] (terms in e, e_s, e_t), with zeta_s = Omega x zeta (II.41).",
        exact=sp.Eq(Ritt_b, fluid_acceleration_exact(a_body)), limit={S.e: 0}))

    Fi_b = _vec("F_i")
    printed74 = (-rho_i * A_i * (a_body + 2 * c * w.cross(ZETA_BODY))
                 - A_i * body_vector_derivative((p_field + rho_i * c ** 2) * ZETA_BODY, s))
    out.append(LedgerEntry(
        "II.74", sec, "force of the internal flow on the riser", "approximation",
        sp.Eq(Fi_b, printed74), sp.Eq(Fi_b, _fluid_force(a_body, p_field, exact=False)),
        "II.67 solved for F_i with II.73 (rho_i, A_i, c constant in s; p may vary); inherits the "
        "neglect of the strain terms of II.73: -rho_i A_i {2c[e_t zeta + e omega x zeta] + "
        "c^2[e_s zeta + e zeta_s]}.",
        exact=sp.Eq(Fi_b, _fluid_force(a_body, p_field, exact=True)), limit={S.e: 0}))
    return out


def _entries_moment() -> list[LedgerEntry]:
    """II.75-II.90 (section II.11)."""
    sec = "II.11"
    out: list[LedgerEntry] = []
    composed = fluid_euler_angles()
    out.append(LedgerEntry(
        "II.75", sec, "fluid element Euler angles at t0", "definition",
        tuple(sp.Eq(f.subs(t, t0), a.subs(t, t0).subs(s, s0)) for f, a in zip(FLUID_ANGLE_FUNCTIONS, _EULER)),
        tuple(sp.Eq(f.subs(t, t0), g.subs(t, t0)) for f, g in zip(FLUID_ANGLE_FUNCTIONS, composed)),
        "Initial condition; II.76-II.78 at t = t0 (s = s0) give it."))
    for k in range(3):
        name = _EULER[k].func.__name__
        out.append(LedgerEntry(
            f"II.{76 + k}", sec, f"{name}^f follows the riser", "definition",
            sp.Eq(FLUID_ANGLE_FUNCTIONS[k], _EULER[k].func(FLUID_PATH, t)),
            sp.Eq(FLUID_ANGLE_FUNCTIONS[k], composed[k]),
            "Compatibility of the fluid element's orientation with the riser at s = s0 + c(t - t0)."
            + (" For a single circular tube this is an assumption that removes a degree of freedom."
               if name == "psi" else "")))

    wf_sym = _vec("omega_f")
    wf = fluid_angular_velocity()
    w, W = OMEGA_T_FIELDS, OMEGA_S_FIELDS
    out.append(LedgerEntry(
        "II.79", sec, "angular velocity of a fluid element", "verified",
        sp.Eq(wf_sym, w + c * W), sp.Eq(wf_sym, wf),
        "omega^f read off C^f_t (C^f)^T for C^f = C(phi^f, theta^f, psi^f) with the chain rule; "
        "equals (II.37-II.39) + c (II.18-II.20) identically; angle rates replaced by II.48-II.53b."))
    out.append(LedgerEntry(
        "II.80", sec, "components of omega^f", "verified",
        sp.Eq(wf_sym, w + c * W), sp.Eq(wf_sym, wf), "II.79 in components."))
    for k in range(3):
        out.append(LedgerEntry(
            f"II.80.{k + 1}", sec, f"omega^f,{_NAMES[k]}", "verified",
            sp.Eq(wf_sym[k], w[k] + c * W[k]), sp.Eq(wf_sym[k], wf[k]), "Component of II.79."))

    wft_sym = _vec("omega_f_t")
    raw = fluid_angular_acceleration_unreduced()
    printed81 = sp.Matrix([w[k].diff(t) + c * w[k].diff(s) + c * W[k].diff(t) + c ** 2 * W[k].diff(s)
                           for k in range(3)])
    out.append(LedgerEntry(
        "II.81", sec, "angular acceleration of a fluid element", "verified",
        sp.Eq(wft_sym, printed81), sp.Eq(wft_sym, raw),
        "Rate of II.80 following the particle (chain rule at fixed s0)."))
    for k in range(3):
        out.append(LedgerEntry(
            f"II.81.{k + 1}", sec, f"omega^f,{_NAMES[k]}_t", "verified",
            sp.Eq(wft_sym[k], printed81[k]), sp.Eq(wft_sym[k], raw[k]), "Component of II.81."))

    red = fluid_angular_acceleration()
    Oz, Ox, Oe = W
    wz, wx, we = w
    coupling = [Oe * wx - Ox * we, Oz * we - Oe * wz, Ox * wz - Oz * wx]
    printed82 = sp.Matrix([w[k].diff(t) + 2 * c * W[k].diff(t) + c * coupling[k] + c ** 2 * W[k].diff(s)
                           for k in range(3)])
    out.append(LedgerEntry(
        "II.82", sec, "fluid angular acceleration with omega_s eliminated", "verified",
        sp.Eq(wft_sym, printed82), sp.Eq(wft_sym, red),
        "II.81 with omega_s = Omega_t - Omega x omega, derived from the Euler angles (the "
        "relation of II.54-II.56)."))
    for k in range(3):
        out.append(LedgerEntry(
            f"II.82.{k + 1}", sec, f"omega^f,{_NAMES[k]}_t without omega_s", "verified",
            sp.Eq(wft_sym[k], printed82[k]), sp.Eq(wft_sym[k], red[k]), "Component of II.82."))

    dHi_sym, Mi_sym = _vec("dHiC_dt"), _vec("M_i")
    out.append(LedgerEntry(
        "II.83", sec, "moment balance of a fluid element", "definition",
        sp.Eq(dHi_sym, -Mi_sym), sp.Eq(dHi_sym, -Mi_sym),
        "Defines M_i, the moment of the internal flow on the riser (II.2); the end-face pressure "
        "forces p A_i zeta are along zeta and have no moment about C."))
    Hi_vec, Hi = sp.Symbol("H_iC_vec"), _vec("H_iC")
    U_body = sp.Matrix(sp.symbols("zeta_vec xi_vec eta_vec"))
    out.append(LedgerEntry(
        "II.84", sec, "fluid angular momentum in the body triad", "definition",
        sp.Eq(Hi_vec, (Hi.T * U_body)[0, 0]), sp.Eq(Hi_vec, (Hi.T * U_body)[0, 0]),
        "Components along zeta, xi, eta (U''), the fluid element's principal axes."))
    Hi_derived = sp.diag(*JI_PRINCIPAL) * wf_sym
    for k in range(3):
        out.append(LedgerEntry(
            f"II.{85 + k}", sec, f"H_i,C^{_NAMES[k]}", "definition",
            sp.Eq(Hi[k], JI_PRINCIPAL[k] * wf_sym[k]), sp.Eq(Hi[k], Hi_derived[k]),
            "diag(J_i) omega^f in the principal axes of the fluid element."))
    rate_sym = fluid_angular_momentum_rate(wf_sym, wft_sym)
    Jz, Jx, Je = JI_PRINCIPAL
    fz, fx, fe = wf_sym
    printed88 = [Jz * wft_sym[0] + (Je - Jx) * fx * fe,
                 Jx * wft_sym[1] + (Jz - Je) * fe * fz,
                 Je * wft_sym[2] + (Jx - Jz) * fz * fx]
    for k in range(3):
        out.append(LedgerEntry(
            f"II.{88 + k}", sec, f"dH_i,C^{_NAMES[k]}/dt", "verified",
            sp.Eq(dHi_sym[k], printed88[k]), sp.Eq(dHi_sym[k], rate_sym[k]),
            "The rule of II.61 following the fluid: components' material rate J_i omega^f_t, "
            "axes turning with omega^f."))
    return out


def _entries_total() -> list[LedgerEntry]:
    """II.95, II.97-II.102 (section II.12)."""
    sec = "II.12"
    out: list[LedgerEntry] = []
    HC, HR, Hi = _vec("H_C"), _vec("H_RC"), _vec("H_iC")
    out.append(LedgerEntry(
        "II.95", sec, "total angular momentum per length", "definition",
        sp.Eq(HC, HR + Hi), sp.Eq(HC, HR + Hi), "Riser material plus contents, about C."))
    J_R = (S.J_R_zeta, S.J_R_xi, S.J_R_eta)
    for k in range(3):
        out.append(LedgerEntry(
            f"II.{97 + k}", sec, f"total inertia J^{_NAMES[k]}{_NAMES[k]}", "definition",
            sp.Eq(J_PRINCIPAL[k], J_R[k] + JI_PRINCIPAL[k]), sp.Eq(J_PRINCIPAL[k], J_R[k] + JI_PRINCIPAL[k]),
            "Riser material plus internal fluid; dH_C/dt uses J_R = J - J_i."))

    dHC = dHC_dt()
    dHC_sym = _vec("dHC_dt")
    w, W = OMEGA_T_FIELDS, OMEGA_S_FIELDS
    Jz, Jx, Je = J_PRINCIPAL
    iz, ix, ie = JI_PRINCIPAL
    wz, wx, we = w
    Oz, Ox, Oe = W
    d = sp.Derivative
    printed = [  # typed term by term from the OCR of II.100, II.101, II.102
        c ** 2 * (iz * d(Oz, s) + (ie - ix) * Ox * Oe)
        + Jz * d(wz, t) + (Je - Jx) * wx * we
        + c * (iz * (2 * d(Oz, t) + Oe * wx - Ox * we) + (ie - ix) * (Oe * wx + Ox * we)),
        c ** 2 * (ix * d(Ox, s) + (iz - ie) * Oe * Oz)
        + Jx * d(wx, t) + (Jz - Je) * we * wz
        + c * (ix * (2 * d(Ox, t) + Oz * we - Oe * wz) + (iz - ie) * (Oz * we + Oe * wz)),
        c ** 2 * (ie * d(Oe, s) + (ix - iz) * Ox * Oz)
        + Je * d(we, t) + (Jx - Jz) * wx * wz
        + c * (ie * (2 * d(Oe, t) + Ox * wz - Oz * wx) + (ix - iz) * (Ox * wz + Oz * wx)),
    ]
    for k in range(3):
        out.append(LedgerEntry(
            f"II.{100 + k}", sec, f"dH_C^{_NAMES[k]}/dt", "verified",
            sp.Eq(dHC_sym[k], printed[k]), sp.Eq(dHC_sym[k], dHC[k]),
            "II.62-II.64 with J_R = J - J_i plus II.88-II.90 with II.80 and II.82, expanded."
            + (" Printed in full." if k == 0 else " Obtained 'cyclically' (zeta -> xi -> eta) in the seed.")))
    return out


def ledger_entries() -> list[LedgerEntry]:
    """Entries II.65-II.90, II.95, II.97-II.102 (sections II.10-II.12)."""
    return _entries_force() + _entries_moment() + _entries_total()
