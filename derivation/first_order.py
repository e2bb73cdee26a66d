"""The governing equations as a first-order system w_s = f(s, w) + A(s) w_t (II.14, II.17).

For the rod A depends on s only (II.112); for the dynamic cable (no bending) it
depends on the state, w_s = f(s, w) + A(s, w) w_t (see :func:`to_first_order`).

:func:`build_system` is the one entry point; its stages, each a small function:

1. :func:`field_equations` (features -> list of :class:`RowEquation`): for every
   unknown the equation that fixes its s-derivative, in terms of the fields
   (functions of s, t), from the derivation modules — force and moment residuals
   (II.103-II.108 via :mod:`derivation.reduced`), Euler-angle rates (II.48-II.50,
   :mod:`derivation.rotation`), position (II.25-II.27, :mod:`derivation.kinematics`),
   compatibility (II.45-II.47, II.54-II.56, :mod:`derivation.compatibility`) and
   II.116 — with the strain from the tension-strain law of App. C and the loads
   chosen by the features.
2. :func:`reduce_fields` (equations, features -> equations): removes what the
   features switch off, symbolically (planar: the out-of-plane unknowns are zero;
   static: velocities and every t-derivative are zero; ...).
3. :func:`to_first_order` (equations -> rhs, A): replaces s- and t-derivatives by
   placeholders, solves each row for its s-derivative (each is linear in it), and
   splits the solution into f (w_t = 0) and A = d(solution)/d(w_t).
4. :class:`~derivation.variants.FirstOrderSystem` assembly: parameters collected
   from the expressions, rows labelled with their seed equations, and, where A
   depends on the state, A_jac = d(A(w) u)/dw for the time integrator.
"""
from __future__ import annotations

import dataclasses
import functools

import sympy as sp

from . import symbols as S
from .ledger import LedgerEntry
from .features import PRESETS, Features, variant_name
from .variants import FirstOrderSystem, rate_symbol

s, t = S.s, S.t

#: Unknowns that are zero in the planar case (II.120: "the remaining nine components").
PLANAR_ZERO_STATES = ("Q_eta", "Omega_zeta", "Omega_xi", "theta", "psi", "z", "v_eta", "omega_zeta", "omega_xi")
#: Loads that have no in-plane effect, zero in the planar case.
PLANAR_ZERO_LOADS = ("F_H_eta", "M_H_zeta", "M_H_xi", "Delta_eta", "Theta_zeta", "Theta_xi")
#: Unknowns that the cable model (no bending) drops: Q = 0, psi = 0 (gauge), and
#: Omega fixed algebraically by the normal force balance.
CABLE_ALGEBRAIC_STATES = ("Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta", "psi")
#: Unknowns that the dynamic cable drops: the angular velocity follows from the
#: Euler-angle rates (II.37-II.39 with psi = 0), so II.54-II.56 hold identically.
CABLE_KINEMATIC_STATES = ("omega_zeta", "omega_xi", "omega_eta")
DYNAMIC_ONLY_STATES = ("v_zeta", "v_xi", "v_eta", "omega_zeta", "omega_xi", "omega_eta")

SOURCES_3D = {
    "T": "II.103", "Q_xi": "II.104", "Q_eta": "II.105",
    "Omega_zeta": "II.106", "Omega_xi": "II.107", "Omega_eta": "II.108",
    "phi": "II.48", "theta": "II.49", "psi": "II.50b",
    "x": "II.25", "y": "II.26", "z": "II.27",
    "v_zeta": "II.45", "v_xi": "II.46", "v_eta": "II.47",
    "omega_zeta": "II.54", "omega_xi": "II.55", "omega_eta": "II.56",
    "s_star": "II.116",
}
SOURCES_2D = {
    "T": "II.121", "Q_xi": "II.122", "Omega_eta": "II.123", "phi": "II.124",
    "x": "II.125", "y": "II.126", "v_zeta": "II.127", "v_xi": "II.128",
    "omega_eta": "II.129", "s_star": "II.130",
}


@dataclasses.dataclass(frozen=True)
class RowEquation:
    """One row: ``residual = 0`` fixes ``Derivative(field(state), s)``.

    ``residual`` is an expression in the fields and their derivatives; it is
    linear in the s-derivative of its own state.
    """

    state: str
    residual: sp.Expr
    source: str


# ----------------------------------------------------------------------------
# stage 1: the equations in field form
# ----------------------------------------------------------------------------
def strain(features: Features) -> sp.Expr:
    """Centreline strain e from the tension-strain law (II.13 / C.20 / C.21), as a field expression."""
    from .appendix_c import strain_from_tension
    return strain_from_tension(S.T, S.y, features.tension_strain)


def _loads(features: Features, C, v_body, a_body, omega_body=None):
    """Body components of (F_H, M_H, Delta, Theta) and the weight W for the features.

    The damping models of ``features.damping`` (:mod:`derivation.damping`) add the
    structural damping to Delta, Theta (II.1, II.2) and the seabed's contact damping
    to F_H; ``omega_body`` (Matrix (3, 1), II.31) is needed with ``"structural"``.
    """
    zero = sp.zeros(3, 1)
    F_H, M_H, Delta, Theta, W = zero, zero, zero, zero, S.W
    if "general" in features.loads:
        F_H = sp.Matrix([S.F_H_zeta, S.F_H_xi, S.F_H_eta])
        M_H = sp.Matrix([S.M_H_zeta, S.M_H_xi, S.M_H_eta])
        Delta = sp.Matrix([S.Delta_zeta, S.Delta_xi, S.Delta_eta])
        Theta = sp.Matrix([S.Theta_zeta, S.Theta_xi, S.Theta_eta])
    fluid_velocity = fluid_acceleration = None
    if "waves" in features.loads:
        from .wave_loads import fluid_fields
        fluid_velocity, fluid_acceleration = fluid_fields(features.planar)
    if "strip" in features.loads:
        from .loads import strip_loads
        strip = strip_loads(C, S.y, v_body, a_body, fluid_velocity)
        F_H = F_H + strip.drag + strip.added_mass
        W = strip.weight
    if fluid_acceleration is not None:
        from .wave_loads import fluid_inertia
        F_H = F_H + fluid_inertia(C, fluid_acceleration)
    if "seabed" in features.loads:
        from .loads import seabed_force
        F_H = F_H + seabed_force(C, S.y)
    if "structural" in features.damping:
        from .damping import structural_damping
        Delta_d, Theta_d = structural_damping(v_body, omega_body)
        Delta, Theta = Delta + Delta_d, Theta + Theta_d
    if "seabed" in features.damping:
        from .damping import seabed_damping_force
        F_H = F_H + seabed_damping_force(C, S.y, v_body)
    return F_H, M_H, Delta, Theta, W


def _static_part(expr):
    """Set every velocity, angular velocity and t-derivative to zero."""
    rep = {S.FIELDS[n]: 0 for n in DYNAMIC_ONLY_STATES}
    expr = expr.subs(rep)
    return expr.replace(lambda e_: isinstance(e_, sp.Derivative) and any(v == t for v, _ in e_.variable_count),
                        lambda e_: sp.S.Zero)


def field_equations(features: Features) -> list[RowEquation]:
    """Stage 1: every row of the dynamic 3-D system (II.115) in field form."""
    from .compatibility import omega_s, velocity_s
    from .internal_flow import dHC_dt
    from .kinematics import body_acceleration, position_rates
    from .reduced import force_residual, moment_residual
    from .rotation import euler_rates_s, rotation_matrix

    C = rotation_matrix()
    e = strain(features)
    v_body = sp.Matrix([S.v_zeta, S.v_xi, S.v_eta])
    a_body = body_acceleration()
    omega_body = sp.Matrix([S.omega_zeta, S.omega_xi, S.omega_eta])
    F_H, M_H, Delta, Theta, W = _loads(features, C, v_body, a_body, omega_body)
    dH = dHC_dt()
    if not features.rotary_inertia:
        # Without rotary inertia only the part of dH_C/dt that survives in statics
        # (the c^2 J_i Omega terms that make the effective rigidities) remains.
        dH = dH.applyfunc(_static_part)
    force = force_residual(a_body, F_H, Delta, W)
    moment = moment_residual(dH, M_H, Theta)
    rows: list[RowEquation] = []
    names = S.STATE_NAMES_3D
    for k, n in enumerate(names[0:3]):
        rows.append(RowEquation(n, force[k], SOURCES_3D[n]))
    for k, n in enumerate(names[3:6]):
        rows.append(RowEquation(n, moment[k], SOURCES_3D[n]))
    rates = euler_rates_s()
    for k, n in enumerate(names[6:9]):
        rows.append(RowEquation(n, S.FIELDS[n].diff(s) - rates[k], SOURCES_3D[n]))
    pos = position_rates(e)
    for k, n in enumerate(names[9:12]):
        rows.append(RowEquation(n, S.FIELDS[n].diff(s) - pos[k], SOURCES_3D[n]))
    vel = velocity_s(e)
    for k, n in enumerate(names[12:15]):
        rows.append(RowEquation(n, S.FIELDS[n].diff(s) - vel[k], SOURCES_3D[n]))
    om = omega_s()
    for k, n in enumerate(names[15:18]):
        rows.append(RowEquation(n, S.FIELDS[n].diff(s) - om[k], SOURCES_3D[n]))
    rows.append(RowEquation("s_star", S.s_star.diff(s) - (1 + e), SOURCES_3D["s_star"]))
    return rows


# ----------------------------------------------------------------------------
# stage 2: the features' symbolic reductions
# ----------------------------------------------------------------------------
def _zero_fields(expr, names):
    rep = {S.FIELDS[n]: 0 for n in names}
    return expr.subs(rep).doit() if rep else expr


def kept_states(features: Features) -> tuple[str, ...]:
    """The unknowns of the variant, in the seed's order (II.115, II.117, II.120)."""
    f = features.normalised()
    names = list(S.STATE_NAMES_3D)
    if f.planar:
        names = [n for n in names if n not in PLANAR_ZERO_STATES]
    elif not f.torsion:
        names = [n for n in names if n != "Omega_zeta"]
    if not f.bending:
        names = [n for n in names if n not in CABLE_ALGEBRAIC_STATES + CABLE_KINEMATIC_STATES]
    if not f.dynamic:
        names = [n for n in names if n not in DYNAMIC_ONLY_STATES]
    return tuple(names)


def reduce_fields(rows: list[RowEquation], features: Features) -> list[RowEquation]:
    """Stage 2: drop the rows and terms that the features switch off."""
    f = features.normalised()
    keep = kept_states(f)
    zero_states = [n for n in S.STATE_NAMES_3D if n not in keep]
    param_zero: dict[sp.Symbol, int] = {}
    if f.planar:
        param_zero.update({getattr(S, n): 0 for n in PLANAR_ZERO_LOADS})
        from .loads import U_cz_fn
        param_zero[U_cz_fn(S.y)] = 0
    if not f.internal_flow:
        param_zero[S.c] = 0
    if not f.varying_rigidity:
        param_zero.update({S.EI_xi_s: 0, S.EI_eta_s: 0, S.GI_p_s: 0})
    if not f.bending:
        rows = _cable_rows(rows, f.dynamic)
    out = []
    for row in rows:
        if row.state not in keep:
            continue
        r = row.residual
        if not f.dynamic:
            r = _static_part(r)
        r = _zero_fields(r, zero_states)
        if param_zero:
            r = r.subs(param_zero)
        src = SOURCES_2D[row.state] if (f.planar and f.bending) else row.source
        out.append(RowEquation(row.state, r, src))
    return out


#: Seed equations behind the cable's rows that differ from the rod's.
CABLE_SOURCES = {"T": "II.103 (Q = 0)", "phi": "II.48 + II.104 (cable)", "theta": "II.49 + II.105 (cable)"}
#: The same for the dynamic cable: the angular velocity from II.37-II.39 enters the
#: accelerations (II.33-II.35) and II.46-II.47; the curvature from II.104-II.105 and
#: the twist from II.50a enter II.45-II.47.
DYNAMIC_CABLE_SOURCES = {
    "T": "II.103 (Q = 0) + II.37-II.39",
    "phi": "II.48 + II.104 + II.37-II.39 (cable)",
    "theta": "II.49 + II.105 + II.37-II.39 (cable)",
    "v_zeta": "II.45 + II.104-II.105 (cable)",
    "v_xi": "II.46 + II.104-II.105 + II.50a + II.37-II.39 (cable)",
    "v_eta": "II.47 + II.104-II.105 + II.50a + II.37-II.39 (cable)",
}


def cable_angular_velocity() -> dict:
    """The cable's angular velocity: omega field -> Euler-angle form (II.37-II.39 with psi = 0).

    omega^zeta = -phi_t sin(theta), omega^xi = theta_t, omega^eta = phi_t cos(theta).
    """
    from .rotation import OMEGA_T_FIELDS, rate_from_rotation
    rates = rate_from_rotation(t)
    return {OMEGA_T_FIELDS[k]: rates[k].subs(S.psi, 0).doit() for k in range(3)}


def _cable_rows(rows: list[RowEquation], dynamic: bool = False) -> list[RowEquation]:
    """The cable model: Q = 0 and psi = 0 in every row; Omega^eta and Omega^xi solved
    from the normal force balance (II.104, II.105 with Q = 0: T Omega^eta = W c_22 - F^xi
    + m a^xi, T Omega^xi = F^eta - W c_32 - m a^eta) and substituted in the Euler-angle
    rates (II.48, II.49).

    Dynamic: the angular velocity is not an unknown; it follows from the Euler-angle
    rates (:func:`cable_angular_velocity`, II.37-II.39 with psi = 0), so the
    accelerations a^xi, a^eta (II.34, II.35) and the Coriolis force (II.94) carry
    phi_t, theta_t and the curvature carries w_t divided by T.  The frame's twist in
    the gauge psi = 0, Omega^zeta = -Omega^eta tan(theta) (II.50a with psi_s = 0 and
    II.48), is kept in the velocity compatibility II.45-II.47 (in statics nothing
    reads it).  The omega_s rows II.54-II.56 hold identically for rates derived from
    one set of angles (:func:`derivation.compatibility.mixed_partial_residual_euler`)
    and are dropped with the moment rows.
    """
    by_state = {r.state: r for r in rows}
    gauge = {S.Q_xi: 0, S.Q_eta: 0, S.psi: 0}
    spin = cable_angular_velocity() if dynamic else {}

    def reduce(expr):
        expr = expr.subs(gauge).doit()
        return expr.subs(spin) if dynamic else _static_part(expr)

    def solve_linear(state, unknown):
        res = reduce(by_state[state].residual)
        coeff = sp.diff(res, unknown)
        if coeff == 0 or sp.diff(coeff, unknown) != 0:
            raise ValueError(f"cable model: the {state} row is not linear in {unknown}")
        return -res.subs(unknown, 0) / coeff

    curvature = {S.Omega_eta: solve_linear("Q_xi", S.Omega_eta), S.Omega_xi: solve_linear("Q_eta", S.Omega_xi)}
    if dynamic:
        # The psi row (II.50b) with psi = 0 is the gauge condition that fixes the twist.
        curvature[S.Omega_zeta] = solve_linear("psi", S.Omega_zeta).subs(curvature)
    sources = DYNAMIC_CABLE_SOURCES if dynamic else CABLE_SOURCES
    out = []
    for r in rows:
        if r.state in CABLE_ALGEBRAIC_STATES + CABLE_KINEMATIC_STATES:
            continue
        res = reduce(r.residual).subs(curvature)
        out.append(RowEquation(r.state, res, sources.get(r.state, r.source)))
    return out


# ----------------------------------------------------------------------------
# stage 3: first-order form
# ----------------------------------------------------------------------------
def _placeholders(names):
    ds = {n: sp.Symbol(f"{n}__s", real=True) for n in names}
    dt = {n: sp.Symbol(f"{n}__t", real=True) for n in names}
    return ds, dt


def to_first_order(rows: list[RowEquation], features: Features) -> tuple[sp.Matrix, sp.Matrix | None]:
    """Stage 3: solve each row for its s-derivative; split into f and A.

    Each row's solution is affine in the time derivatives w_t: f is its value at
    w_t = 0 and A = d(solution)/d(w_t).  For the rod A depends on s and the
    parameters only (II.112), which is checked.  For the dynamic cable it depends
    on the state: the curvature T Omega = ... + m a (II.104, II.105) carries w_t
    divided by T, and the angular velocity in a (II.33-II.35) and in II.46-II.47 is
    phi_t, theta_t times functions of the angles (II.37-II.39).

    Returns
    -------
    rhs : Matrix (N, 1)
    A : Matrix (N, N) or None (static variants)
    """
    names = [r.state for r in rows]
    ds, dt = _placeholders(S.STATE_NAMES_3D)
    rep = {}
    for n in S.STATE_NAMES_3D:
        rep[S.FIELDS[n].diff(s)] = ds[n]
        rep[S.FIELDS[n].diff(t)] = dt[n]
    sol = []
    for row in rows:
        r = row.residual.doit().xreplace(rep)
        # Expanded so that terms cancelling between modules (J_R + J_i = J) cancel here.
        r = sp.expand(S.fields_to_symbols(r))
        leftover = [d for d in r.atoms(sp.Derivative)]
        if leftover:
            raise ValueError(f"row {row.state} ({row.source}): derivatives left after elimination: {leftover[:3]}")
        # Each row is linear in its own s-derivative: residual = coeff * ds + rest.
        d_own = ds[row.state]
        coeff = sp.factor_terms(r.diff(d_own))
        if coeff == 0:
            raise ValueError(f"row {row.state} ({row.source}) has no d{row.state}/ds term: the system cannot be "
                             f"solved for w_s (singular in d{row.state}/ds)")
        if coeff.has(d_own):
            raise ValueError(f"row {row.state} ({row.source}) is not linear in d{row.state}/ds")
        rest = r.subs(d_own, 0)
        others = [ds[n] for n in S.STATE_NAMES_3D if rest.has(ds[n])]
        if others:
            raise ValueError(f"row {row.state} ({row.source}) also contains {others}: not explicit")
        sol.append(-rest / coeff)
    dt_used = [dt[n] for n in names]
    rhs = sp.Matrix([sp.factor_terms(x.subs({d: 0 for d in dt.values()})) for x in sol])
    if not features.normalised().dynamic:
        return rhs, None
    A = sp.zeros(len(names), len(names))
    for i, x in enumerate(sol):
        xe = x
        for j, d in enumerate(dt_used):
            a = sp.simplify(sp.cancel(sp.expand(xe.diff(d))))  # entries are small: simplify is cheap
            if a.has(*dt.values()):
                raise ValueError(f"row {names[i]}: not linear in w_t")
            A[i, j] = a
        stray = [d for d in dt.values() if d not in dt_used and xe.has(d)]
        if stray:
            raise ValueError(f"row {names[i]}: t-derivative of a removed unknown {stray}")
    if not features.normalised().bending:
        return rhs, A
    state_syms = [S.STATE_SYMBOLS[n] for n in names]
    for i in range(A.rows):
        for j in range(A.cols):
            if A[i, j].has(*state_syms):
                raise ValueError(f"A[{names[i]}, {names[j]}] depends on the state; II.112 needs A(s) only")
    return rhs, A


# ----------------------------------------------------------------------------
# stage 4: the system
# ----------------------------------------------------------------------------
@functools.lru_cache(maxsize=None)
def build_system(features: Features, name: str | None = None) -> FirstOrderSystem:
    """Derive the first-order system of a variant (II.112, II.118, II.120).

    Parameters
    ----------
    features : Features
        What the model contains (see :class:`~derivation.features.Features`).
    name : str, optional
        Variant name; default the preset name or ``variant_<hash>``.

    Returns
    -------
    FirstOrderSystem
        states (N,), params, rhs (N, 1), A (N, N) for dynamic variants, sources (N,);
        for the dynamic cable also A_jac (N, N) = d(A(w) u)/dw.
    """
    f = features.normalised()
    rows = reduce_fields(field_equations(f), f)
    rhs, A = to_first_order(rows, f)
    states = tuple(S.STATE_SYMBOLS[r.state] for r in rows)
    A_jac = None
    if A is not None and A.free_symbols & set(states):
        A_jac = state_dependent_A_jacobian(A, states)
    jac = None
    if "strip" in f.loads:
        from .loads import profile_function_map
        fmap = profile_function_map(S.STATE_SYMBOLS["y"])
        jac = rhs.jacobian(sp.Matrix(states)).subs(fmap)
        rhs = rhs.subs(fmap)
        A = A.subs(fmap) if A is not None else None
        A_jac = A_jac.subs(fmap) if A_jac is not None else None
    if "waves" in f.loads:
        # the fluid's functions of (x, y, z) and their position slopes become parameters
        from .wave_loads import fluid_function_map
        wmap = fluid_function_map(rhs, A, jac, A_jac)
        rhs, jac = rhs.xreplace(wmap), jac.xreplace(wmap)
        A = A.xreplace(wmap) if A is not None else None
        A_jac = A_jac.xreplace(wmap) if A_jac is not None else None
    free = set(rhs.free_symbols)
    for extra in (A, jac, A_jac):
        if extra is not None:
            free |= extra.free_symbols
    rates = {rate_symbol(x) for x in states} if A_jac is not None else set()
    params = tuple(sorted((x for x in free if x not in states and x not in rates and x != s), key=lambda x: x.name))
    # The rows the strip loads enter: the force balances (II.103-II.105), which for the
    # cable are T and the curvature's phi, theta.  The static cable's sources stay as
    # they were first generated: the cache of on-demand modules is keyed by the
    # derivation hash, which does not see the sources.
    strip_rows = ("T", "Q_xi", "Q_eta") + (("phi", "theta") if f.dynamic and not f.bending else ())
    # The damping enters the force balances (Delta, the seabed's damping) and the moment
    # balances (Theta, II.106-II.108).
    damped_rows = strip_rows + (("Omega_zeta", "Omega_xi", "Omega_eta") if "structural" in f.damping else ())
    sources = tuple(r.source + (" + strip loads" if "strip" in f.loads and r.state in strip_rows else "")
                    + (" + wave loads" if "waves" in f.loads and r.state in strip_rows else "")
                    + (" + damping" if f.damping and r.state in damped_rows else "")
                    for r in rows)
    return FirstOrderSystem(name=name or variant_name(f), features=f, states=states, params=params,
                            rhs=rhs, A=A, sources=sources, jac_override=jac, A_jac=A_jac)


def state_dependent_A_jacobian(A: sp.Matrix, states) -> sp.Matrix:
    """d(A(w) u)/dw, shape (N, N): entry (i, j) = sum_l d A_il / d w_j u_l.

    u_l is the :func:`~derivation.variants.rate_symbol` of state l (u = w_t).  The
    time integrator of w_s = f(s, w) + A(s, w) w_t linearises the product A(w) w_t
    in w with it (the rod's A(s) of II.112 needs none).
    """
    u = sp.Matrix([rate_symbol(x) for x in states])
    Au = A * u
    return Au.jacobian(sp.Matrix(states))


def preset(name: str) -> FirstOrderSystem:
    """The committed variant ``name`` (one of :data:`~derivation.features.PRESETS`)."""
    if name not in PRESETS:
        raise KeyError(f"unknown variant {name!r}; expected one of {sorted(PRESETS)}")
    return build_system(PRESETS[name], name)


# ----------------------------------------------------------------------------
# ledger
# ----------------------------------------------------------------------------
def ledger_entries() -> list[LedgerEntry]:
    """Entries II.112-II.133."""
    return _ledger_entries()


@functools.lru_cache(maxsize=1)
def _ledger_entries() -> list[LedgerEntry]:
    from .rotation import rotation_matrix
    out: list[LedgerEntry] = []
    w_s, f_, Aw = sp.symbols("w_s f A_w_t")
    out.append(LedgerEntry("II.112", "II.14", "first-order form w_s = f(s,t,w) + A(s) w_t", "definition",
                           sp.Eq(w_s, f_ + Aw), sp.Eq(w_s, f_ + Aw),
                           "The form of every dynamic variant; f is `rhs`, A is `A` in generated/."))
    wcomp = sp.Matrix(sp.symbols("w_1 w_2 w_N"))
    fcomp = sp.Matrix(sp.symbols("f_1 f_2 f_N"))
    wvec, fvec = sp.Symbol("w"), sp.Symbol("f")
    out.append(LedgerEntry("II.113", "II.14", "solution vector w = [w_1 ... w_N]^T", "definition",
                           sp.Eq(wvec, wcomp.T[0] + wcomp.T[1] + wcomp.T[2], evaluate=False),
                           sp.Eq(wvec, wcomp.T[0] + wcomp.T[1] + wcomp.T[2], evaluate=False),
                           "w has N = 19 (3-D dynamic), 13 (3-D static), 10 (planar dynamic), 7 (planar static) "
                           "components (shown schematically)."))
    out.append(LedgerEntry("II.114", "II.14", "right-hand side f = [f_1 ... f_N]^T", "definition",
                           sp.Eq(fvec, fcomp.T[0] + fcomp.T[1] + fcomp.T[2], evaluate=False),
                           sp.Eq(fvec, fcomp.T[0] + fcomp.T[1] + fcomp.T[2], evaluate=False),
                           "f is a nonlinear vector function of s, t and w (shown schematically)."))
    dyn3 = kept_states(PRESETS["dynamic3d"])
    printed115 = ("T Q_xi Q_eta Omega_zeta Omega_xi Omega_eta phi theta psi x y z v_zeta v_xi v_eta "
                  "omega_zeta omega_xi omega_eta s_star").split()
    out.append(LedgerEntry("II.115", "II.14", "the 19 unknowns of the 3-D dynamic problem", "definition",
                           sp.Eq(sp.Matrix(sp.symbols(printed115)), sp.Matrix(sp.symbols(printed115)), evaluate=False),
                           sp.Eq(sp.Matrix(sp.symbols(printed115)), sp.Matrix(sp.symbols(dyn3)), evaluate=False),
                           "The state order of `dynamic3d`."))
    # II.116 from the derivation: row s_star of the static 3-D system (C.21).
    sys3 = preset("static3d")
    i_s = sys3.state_names.index("s_star")
    sst = sp.Symbol("s_star__s")
    out.append(LedgerEntry("II.116", "II.14", "stretched arc length", "verified",
                           sp.Eq(sst, 1 + S.STATE_SYMBOLS["T"] / S.EA), sp.Eq(sst, sys3.rhs[i_s]),
                           "II.13 (C.21) in II.23."))
    st3 = kept_states(PRESETS["static3d"])
    printed117 = "T Q_xi Q_eta Omega_zeta Omega_xi Omega_eta phi theta psi x y z s_star".split()
    out.append(LedgerEntry("II.117", "II.14", "the 13 unknowns of the 3-D static problem", "definition",
                           sp.Eq(sp.Matrix(sp.symbols(printed117)), sp.Matrix(sp.symbols(printed117)), evaluate=False),
                           sp.Eq(sp.Matrix(sp.symbols(printed117)), sp.Matrix(sp.symbols(st3)), evaluate=False),
                           "The state order of `static3d`."))
    out.append(LedgerEntry("II.118", "II.14", "static first-order form w0_s = f0(s, w0)", "definition",
                           sp.Eq(w_s, f_), sp.Eq(w_s, f_), "The form of every static variant (A absent)."))
    # II.119: body velocity from the inertial one.
    C = rotation_matrix()
    xt = sp.Matrix([S.x.diff(t), S.y.diff(t), S.z.diff(t)])
    vb = sp.Matrix([S.v_zeta, S.v_xi, S.v_eta])
    out.append(LedgerEntry("II.119", "II.15", "body velocity components from x_t, y_t, z_t", "verified",
                           sp.Eq(vb, C * xt), sp.Eq(vb, C * xt),
                           "v = v^k e_k with e_k the rows of C (II.14), so v^k = e_k . R_t."))
    printed120 = "T Q_xi Omega_eta phi x y v_zeta v_xi omega_eta s_star".split()
    dyn2 = kept_states(PRESETS["dynamic2d"])
    out.append(LedgerEntry("II.120", "II.17", "the 10 unknowns of the planar problem", "definition",
                           sp.Eq(sp.Matrix(sp.symbols(printed120)), sp.Matrix(sp.symbols(printed120)), evaluate=False),
                           sp.Eq(sp.Matrix(sp.symbols(printed120)), sp.Matrix(sp.symbols(dyn2)), evaluate=False),
                           "The state order of `dynamic2d`; the other nine unknowns of II.115 vanish."))
    out.extend(_planar_entries())
    return out


def _planar_entries() -> list[LedgerEntry]:
    """II.121-II.133: the planar equations, derived by reducing the 3-D ones."""
    f = PRESETS["dynamic2d"]
    rows = {r.state: r for r in reduce_fields(field_equations(f), f)}
    d = lambda q, v=s: sp.Derivative(q, v)  # noqa: E731
    T, Qx, Oe, ph, x, y = S.T, S.Q_xi, S.Omega_eta, S.phi, S.x, S.y
    vz, vx, we, ss = S.v_zeta, S.v_xi, S.omega_eta, S.s_star
    cor = 2 * S.c * S.rho_i * S.A_i
    e = T / S.EA
    pr = {
        "T": (sp.Eq(d(T) - Qx * Oe - S.W * sp.sin(ph) + S.F_H_xi + S.Delta_xi, S.m * (d(vz, t) - we * vx)),
              "corrected", "OCR slip: F_H^xi + Delta^xi printed for F_H^zeta + Delta^zeta (the zeta equation).",
              sp.Eq(d(T) - Qx * Oe - S.W * sp.sin(ph) + S.F_H_zeta + S.Delta_zeta, S.m * (d(vz, t) - we * vx))),
        "Q_xi": (sp.Eq(d(Qx) + T * Oe - S.W * sp.cos(ph) + S.F_H_xi + S.Delta_xi,
                       S.m * (d(vx, t) + we * vz) + cor * we), "verified", "II.104 on the plane (theta = psi = 0)."),
        "Omega_eta": (sp.Eq(d((S.EI_eta - S.c ** 2 * S.Ji_eta) * Oe) + Qx + S.Theta_eta,
                            S.J_eta * d(we, t) + 2 * S.c * S.Ji_eta * d(Oe, t)),
                      "corrected", "The printed equation has no external moment; II.108 with a general M_H gives "
                      "+ M_H^eta (the paper keeps only the torsional external moment). Uniform rigidity.",
                      sp.Eq(d((S.EI_eta - S.c ** 2 * S.Ji_eta) * Oe) + Qx + S.M_H_eta + S.Theta_eta,
                            S.J_eta * d(we, t) + 2 * S.c * S.Ji_eta * d(Oe, t))),
        "phi": (sp.Eq(d(ph), Oe), "verified", "II.48 with theta = psi = 0."),
        "x": (sp.Eq(d(x), (1 + e) * sp.cos(ph)), "verified", "II.25 with theta = 0, e = T/EA."),
        "y": (sp.Eq(d(y), (1 + e) * sp.sin(ph)), "verified", "II.26 with theta = 0, e = T/EA."),
        "v_zeta": (sp.Eq(d(vz) - Oe * d(vx), d(T, t) / S.EA), "corrected",
                   "OCR slip or typo: v_s^xi printed for v^xi. II.45 on the plane gives v^zeta_s - Omega^eta v^xi "
                   "= T_t/EA.", sp.Eq(d(vz) - Oe * vx, d(T, t) / S.EA)),
        "v_xi": (sp.Eq(d(vx) + Oe * d(vz), (1 + e) * we), "corrected",
                 "OCR slip or typo: v_s^zeta printed for v^zeta. II.46 on the plane gives v^xi_s + Omega^eta v^zeta "
                 "= (1 + T/EA) omega^eta.", sp.Eq(d(vx) + Oe * vz, (1 + e) * we)),
        "omega_eta": (sp.Eq(d(we), d(Oe, t)), "verified", "II.56 on the plane."),
        "s_star": (sp.Eq(d(ss), 1 + e), "verified", "II.116."),
    }
    out = []
    # Each corrected entry also carries its reading: the printed equation with the note's correction made.
    for n, (printed, status, note, *reading) in pr.items():
        residual = rows[n].residual.subs({S.EI_eta_s: 0})
        out.append(LedgerEntry(SOURCES_2D[n], "II.17", f"planar equation for {n}", status,
                               printed, sp.Eq(residual, 0), note, reading=reading[0] if reading else None))
    from .rotation import rotation_matrix
    C2 = rotation_matrix(S.phi, 0, 0)
    c12, c22, om = sp.symbols("c_12 c_22 omega_planar")
    out.append(LedgerEntry("II.131", "II.17", "c_12 on the plane", "verified",
                           sp.Eq(c12, sp.sin(S.phi)), sp.Eq(c12, C2[0, 1]), "II.15.2 with theta = 0."))
    out.append(LedgerEntry("II.132", "II.17", "c_22 on the plane", "verified",
                           sp.Eq(c22, sp.cos(S.phi)), sp.Eq(c22, C2[1, 1]), "II.15.5 with theta = psi = 0."))
    from .rotation import rate_from_rotation
    w_planar = rate_from_rotation(t)[2].subs({S.theta: 0, S.psi: 0}).doit()
    out.append(LedgerEntry("II.133", "II.17", "omega^eta = phi_t on the plane", "verified",
                           sp.Eq(S.omega_eta, S.phi.diff(t)), sp.Eq(S.omega_eta, w_planar),
                           "II.39 with theta = psi = 0 (equivalently II.124 with II.129)."))
    return out
