"""The dynamic cable (``Features(bending=False, dynamic=True)``): its derivation and
its generated module, w_s = f(s, w) + A(s, w) w_t with A depending on the state.

The ledger-style checks of derivation/cable.py (the static part, the inertial
vector form, the taut string's A and J) are decided by derivation.ledger; the
generated modules are checked against the SymPy system, against central
differences (jac, A_jac), against the static cable's module, for a uniformly
translating cable, and for the dispersion of waves on a taut string (axial
sqrt(EA/m), transverse sqrt(T/(m_n (1 + T/EA))), with the Coriolis force of the
internal flow, the added mass and the drag of the strip loads).
"""
from __future__ import annotations

import importlib
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from derivation import cable, codegen, ledger
from derivation.features import PRESETS, Features, variant_name
from derivation.first_order import build_system, kept_states
from examples import ROOT
from verification.cases.ledger import stack_entries

PLANAR_STATES = ("T", "phi", "x", "y", "v_zeta", "v_xi", "s_star")
STATES_3D = ("T", "phi", "theta", "x", "y", "z", "v_zeta", "v_xi", "v_eta", "s_star")
LOADS = {"general": ("general",), "strip+seabed": ("seabed", "strip")}
VARIANTS = {f"{'planar' if planar else '3-D'} {lname}": (planar, loads)
            for planar in (True, False) for lname, loads in LOADS.items()}


def features(planar: bool, loads=("general",), dynamic: bool = True) -> Features:
    return Features(planar=planar, dynamic=dynamic, bending=False, loads=tuple(loads))


# --------------------------------------------------------------------------- #
# features and unknowns                                                       #
# --------------------------------------------------------------------------- #
def test_dynamic_cable_features_are_accepted_without_rotary_inertia():
    f = Features(bending=False, dynamic=True).normalised()
    # no moment equations: no rotary inertia, torsion or rigidity terms; the Coriolis force stays
    assert (f.rotary_inertia, f.torsion, f.varying_rigidity, f.internal_flow) == (False, False, False, True)
    assert variant_name(f) not in PRESETS and variant_name(f).startswith("variant_")
    # the static cable is what it was
    assert Features(bending=False).normalised().internal_flow is False


@pytest.mark.parametrize("planar, expected", [(True, PLANAR_STATES), (False, STATES_3D)])
def test_the_unknowns_are_tension_angles_position_velocity_and_s_star(planar, expected):
    """Q, Omega, psi are algebraic (II.104, II.105, gauge) and omega follows from the
    Euler-angle rates (II.37-II.39), so only v joins the static cable's unknowns."""
    assert kept_states(features(planar)) == expected
    system = build_system(features(planar))
    assert system.state_names == expected
    assert system.a_depends_on_state and system.A_jac is not None
    assert not {"EI_xi", "EI_eta", "GI_p", "J_zeta", "J_xi", "J_eta"} & set(system.param_names)
    assert not {x.name for x in system.rates} & set(system.param_names)


@pytest.mark.parametrize("planar", [True, False], ids=["planar", "3-D"])
def test_strip_loads_enter_A_by_the_added_mass_only(planar):
    """The drag reads the relative velocity C U_c - v (states, so f), the seabed the
    position (f); only the added mass C_a rho_w pi D_m^2/4 on a^xi, a^eta enters A (D_m the
    displaced volume's diameter; the drag's D_h stays in f)."""
    from derivation import loads
    system = build_system(features(planar, ("seabed", "strip")))
    A_syms = system.A.free_symbols
    assert not {loads.C_Dn, loads.C_Dt, loads.u_reg, loads.k_seabed, loads.y_seabed,
                loads.U_cx, loads.U_cz, loads.U_cx_y, loads.D_h} & A_syms
    assert {loads.C_a, loads.D_m} <= A_syms
    assert {loads.C_Dn, loads.C_Dt, loads.k_seabed, loads.D_h} <= system.rhs.free_symbols


def test_the_rod_keeps_A_of_s_only():
    for name in ("dynamic2d", "dynamic3d"):
        system = build_system(PRESETS[name], name)
        assert not system.a_depends_on_state and system.A_jac is None
        module = importlib.import_module(f"generated.{name}")
        assert not hasattr(module, "A_DEPENDS_ON_STATE") and not hasattr(module, "A_jac")


def test_generation_refuses_a_state_dependent_A_for_the_rod():
    import dataclasses
    system = build_system(features(True))
    rod = dataclasses.replace(system, features=dataclasses.replace(system.features, bending=True))
    with pytest.raises(ValueError, match="II.112"):
        codegen.generate_source(rod)


# --------------------------------------------------------------------------- #
# ledger-style checks (derivation/cable.py)                                   #
# --------------------------------------------------------------------------- #
CHECKS = [(fn, planar, loads) for planar in (True, False) for loads in LOADS.values()
          for fn in ("static_part_entry", "inertial_form_entry", "taut_string_entry")]
CHECKS += [("taut_string_jacobian_entry", planar, None) for planar in (True, False)]


def _check_marks(fn, planar, loads):
    # the 3-D strip-load system against its inertial form takes about 20 s (SymPy's canonical
    # forms of the drag terms before the numeric comparison decides)
    slow = fn == "inertial_form_entry" and not planar and loads and "strip" in loads
    return [pytest.mark.slow] if slow else []


@pytest.mark.parametrize("fn, planar, loads", [pytest.param(*c, marks=_check_marks(*c)) for c in CHECKS],
                         ids=[f"{fn}-{'planar' if pl else '3d'}-{'+'.join(ld or ('general',))}"
                              for fn, pl, ld in CHECKS])
def test_ledger_style_check(fn, planar, loads):
    make = getattr(cable, fn)
    entry = make(planar) if loads is None else make(planar, loads)
    result = ledger.validate_entry(entry)   # raises when printed and derived disagree
    assert result.agree, result.detail


def test_the_inertial_check_sees_a_wrong_angular_velocity(monkeypatch):
    """The inertial form is an independent check: with omega^zeta of II.37 dropped the
    3-D rows no longer agree with it."""
    from derivation import first_order, rotation
    good = first_order.cable_angular_velocity()
    wrong = {k: (0 if k == rotation.OMEGA_T_FIELDS[0] else v) for k, v in good.items()}
    monkeypatch.setattr(first_order, "cable_angular_velocity", lambda: wrong)
    first_order.build_system.cache_clear()
    try:
        result = ledger.check_entry(cable.inertial_form_entry(False))
    finally:
        first_order.build_system.cache_clear()
    assert not result.agree


# --------------------------------------------------------------------------- #
# the generated module                                                        #
# --------------------------------------------------------------------------- #
@pytest.fixture(scope="module")
def variant_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("cable_variants")


@pytest.fixture(scope="module", params=sorted(VARIANTS), ids=sorted(VARIANTS))
def variant(request, variant_dir):
    planar, loads = VARIANTS[request.param]
    f = features(planar, loads)
    return build_system(f), codegen.load_variant(f, directory=variant_dir)


def random_inputs(module, M, seed):
    """(s, w, u, p) at M nodes: T in [5, 10] (the curvature divides by T), |angles| < 0.8
    (away from theta = pi/2, II.48), submerged above the seabed (off the kinks of the
    sea surface and contact); parameters of order one, EA = 1e3."""
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 3.0, M)
    w = rng.uniform(-0.8, 0.8, (module.N, M))
    w[module.STATE_INDEX["T"]] = rng.uniform(5.0, 10.0, M)
    w[module.STATE_INDEX["y"]] = rng.uniform(-4.0, -1.0, M)
    u = rng.uniform(-1.0, 1.0, (module.N, M))
    p = {name: rng.uniform(0.5, 1.5, M) for name in module.PARAMS}
    p.update({k: v for k, v in {"EA": 1e3, "h_w": 0.0, "y_seabed": -5.0, "u_reg": 1e-3}.items()
              if k in module.PARAMS})
    return s, w, u, p


def test_module_interface(variant):
    system, module = variant
    n, M = len(system.states), 4
    assert module.DYNAMIC is True and module.A_DEPENDS_ON_STATE is True
    assert module.STATES == system.state_names and module.N == n
    assert module.PARAMS == system.param_names
    assert module.DERIVATION_HASH == system.signature()
    assert module.FEATURES["bending"] is False and module.FEATURES["dynamic"] is True
    assert all(src.startswith("II.") for src in module.SOURCES)
    assert set(module.PARAM_UNITS) == set(module.PARAMS) and set(module.STATE_UNITS) == set(module.STATES)
    s, w, u, p = random_inputs(module, M, 3)
    assert module.rhs(s, w, p).shape == (n, M)
    f, J = module.rhs_jac(s, w, p)
    assert f.shape == (n, M) and J.shape == (n, n, M)
    assert module.A(s, w, p).shape == (n, n, M)
    assert module.A_jac(s, w, u, p).shape == (n, n, M)
    with pytest.raises(ValueError, match="shape of w"):
        module.A_jac(s, w, u[:, :2], p)
    text = open(module.__file__, encoding="utf-8").read()
    assert "# DO NOT EDIT" in text and f"# derivation-hash: {system.signature()}" in text


def _lambdified(system):
    """rhs, A and A_jac lambdified entry by entry (flat lists, as verification.cases.ledger does)."""
    from derivation.symbols import s as s_sym
    args = [s_sym, *system.states, *system.rates, *system.params]
    return tuple(sp.lambdify(args, list(matrix), modules="numpy", cse=False)
                 for matrix in (system.rhs, system.A, system.A_jac))


def test_generated_equals_the_sympy_system(variant):
    """rhs, A and A_jac of the generated module against the lambdified SymPy matrices:
    the same expressions (CSE and collection only reorder sums), so round-off only,
    relative 1e-10 of each entry's scale."""
    system, module = variant
    n, M = len(system.states), 5
    s, w, u, p = random_inputs(module, M, 5)
    full = {**module.PARAM_DEFAULTS, **p}
    args = [s, *w, *u, *(full[q.name] for q in system.params)]
    f, A, Aj = _lambdified(system)
    pairs = {"rhs": (module.rhs(s, w, p), stack_entries(f(*args), (n, M))),
             "A": (module.A(s, w, p), stack_entries(A(*args), (n, n, M))),
             "A_jac": (module.A_jac(s, w, u, p), stack_entries(Aj(*args), (n, n, M)))}
    for part, (gen, ref) in pairs.items():
        scale = np.abs(ref).max() + 1.0
        assert np.abs(gen - ref).max() <= 1e-10 * scale, part


def _central_difference(fun, w, h=1e-6):
    """d fun / d w_j by central differences, shape (N_out..., N, M)."""
    cols = []
    for j in range(w.shape[0]):
        dw = np.zeros_like(w)
        dw[j] = h
        cols.append((fun(w + dw) - fun(w - dw)) / (2 * h))
    return np.stack(cols, axis=1)


def test_jac_and_A_jac_are_the_derivatives(variant):
    """jac = d rhs/dw and A_jac = d(A(w) u)/dw against central differences, with a
    uniform current (U_c independent of y, so rhs alone carries the y-dependence).

    Central differences err by O(h^2 |f'''|) + O(eps |f| / h): with h = 1e-6 and
    derivatives of order one, ~1e-10; 1e-7 of the scale leaves a wide margin while a
    wrong entry (an error of order one) cannot pass.
    """
    system, module = variant
    M = 4
    s, w, u, p = random_inputs(module, M, 7)
    p.update({k: np.zeros(M) for k in ("U_cx_y", "U_cz_y") if k in p})
    checks = {
        "jac": (module.jac(s, w, p), _central_difference(lambda w_: module.rhs(s, w_, p), w)),
        "A_jac": (module.A_jac(s, w, u, p),
                  _central_difference(lambda w_: np.einsum("ijm,jm->im", module.A(s, w_, p), u), w)),
    }
    for part, (analytic, fd) in checks.items():
        scale = np.abs(fd).max() + np.abs(analytic).max() + 1.0
        assert np.abs(analytic - fd).max() <= 1e-7 * scale, part


def test_A_depends_on_the_state(variant):
    system, module = variant
    s, w, u, p = random_inputs(module, 3, 9)
    w2 = w.copy()
    w2[module.STATE_INDEX["T"]] *= 2.0
    assert np.abs(module.A(s, w2, p) - module.A(s, w, p)).max() > 1e-3


def test_at_rest_the_rhs_is_the_static_cables(variant, variant_dir):
    """With v = 0 the rows T, angles, x, y, z, s* are the static cable's module (II.118):
    expressions derived and printed separately, so round-off only (relative 1e-12)."""
    system, module = variant
    planar = system.features.planar
    static = codegen.load_variant(features(planar, system.features.loads, dynamic=False), directory=variant_dir)
    s, w, _, p = random_inputs(module, 6, 11)
    for name in module.STATES:
        if name.startswith("v_"):
            w[module.STATE_INDEX[name]] = 0.0
    rows = [module.STATE_INDEX[n] for n in static.STATES]
    got = module.rhs(s, w, p)[rows]
    ref = static.rhs(s, w[rows], {k: v for k, v in p.items() if k in static.PARAMS})
    assert np.abs(got - ref).max() <= 1e-12 * (np.abs(ref).max() + 1.0)


@pytest.mark.parametrize("planar", [True, False], ids=["planar", "3-D"])
def test_a_uniformly_translating_cable_satisfies_the_velocity_rows(planar, variant_dir):
    """Galilean check: any static shape moving with a constant inertial velocity U has
    w_t = 0 except x_t, y_t, z_t (no row reads them) and v = C U (II.29); the v rows of
    f must then equal d(C U)/ds through phi_s, theta_s of the same module.

    C's column for i with psi = 0 is [cos(theta) cos(phi), -sin(phi), sin(theta) cos(phi)]
    (II.15); the comparison is of two evaluations of the same derivative (round-off,
    relative 1e-12)."""
    module = codegen.load_variant(features(planar), directory=variant_dir)
    ix = module.STATE_INDEX
    s, w, _, p = random_inputs(module, 5, 13)
    phi = w[ix["phi"]]
    theta = w[ix["theta"]] if not planar else np.zeros_like(phi)
    U = np.array([0.7, -0.4, 0.3]) if not planar else np.array([0.7, -0.4, 0.0])
    C = np.array([[np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi), -np.sin(theta)],
                  [-np.sin(phi), np.cos(phi), np.zeros_like(phi)],
                  [np.sin(theta) * np.cos(phi), np.sin(theta) * np.sin(phi), np.cos(theta)]])
    v = np.einsum("ijm,j->im", C, U)
    for k, name in enumerate(("v_zeta", "v_xi", "v_eta")):
        if name in ix:
            w[ix[name]] = v[k]
    f = module.rhs(s, w, p)
    dC_dphi = np.array([[-np.cos(theta) * np.sin(phi), np.cos(theta) * np.cos(phi), np.zeros_like(phi)],
                        [-np.cos(phi), -np.sin(phi), np.zeros_like(phi)],
                        [-np.sin(theta) * np.sin(phi), np.sin(theta) * np.cos(phi), np.zeros_like(phi)]])
    dC_dtheta = np.array([[-np.sin(theta) * np.cos(phi), -np.sin(theta) * np.sin(phi), -np.cos(theta)],
                          [np.zeros_like(phi)] * 3,
                          [np.cos(theta) * np.cos(phi), np.cos(theta) * np.sin(phi), -np.sin(theta)]])
    dv = np.einsum("ijm,j->im", dC_dphi, U) * f[ix["phi"]]
    if not planar:
        dv += np.einsum("ijm,j->im", dC_dtheta, U) * f[ix["theta"]]
    for k, name in enumerate(("v_zeta", "v_xi", "v_eta")):
        if name in ix:
            assert np.abs(f[ix[name]] - dv[k]).max() <= 1e-12 * (np.abs(dv[k]).max() + 1.0), name


# --------------------------------------------------------------------------- #
# waves on a taut string: the linearised generated module                     #
# --------------------------------------------------------------------------- #
T0, M_CABLE, EA_SOFT = 50.0, 2.0, 1.0e3     # e0 = T0/EA = 0.05: the stretch factor is visible
OMEGAS = (0.5, 2.0, 7.0)


def taut_string(module, **params):
    """J and A of ``module`` at a straight cable along i at rest, one node (no weight, no loads)."""
    ix = module.STATE_INDEX
    w = np.zeros((module.N, 1))
    w[ix["T"]] = T0
    p = {name: 0.0 for name in module.PARAMS if name not in module.PARAM_DEFAULTS}
    p.update(m=M_CABLE, EA=EA_SOFT)
    p.update({k: v for k, v in params.items()})
    dyn = [ix[n] for n in ("T", "phi", "theta", "v_zeta", "v_xi", "v_eta") if n in ix]
    J = module.jac(np.zeros(1), w, p)[:, :, 0]
    A = module.A(np.zeros(1), w, p)[:, :, 0]
    # nothing on the dynamic rows reads x, y, z or s*: the wave problem is closed on them
    others = [j for j in range(module.N) if j not in dyn]
    assert np.all(J[np.ix_(dyn, others)] == 0.0) and np.all(A[np.ix_(dyn, others)] == 0.0)
    return J[np.ix_(dyn, dyn)], A[np.ix_(dyn, dyn)]


def wavenumbers_squared(J, A, omega):
    """k^2 of the plane waves dw = w_hat exp(i (k s - omega t)) of dw_s = J dw + A dw_t.

    i k w_hat = (J - i omega A) w_hat, so k are the eigenvalues of -i J - omega A.
    """
    k = np.linalg.eigvals(-1j * J - omega * A)
    return np.sort_complex(k ** 2)


def closed_form_k2(omega, planar, m_n=M_CABLE, b_n=0.0, b_t=0.0):
    """k^2 of the axial and transverse waves (each twice: +-k; transverse twice more in 3-D).

    axial:      EA k^2 = m omega^2 + i b_t omega            (T_ss = (m T_tt + b_t T_t)/EA)
    transverse: T k^2/(1 + e) = m_n omega^2 + i b_n omega   (m_n y_tt + b_n y_t = T y_ss/(1 + e))
    with b the linear drag coefficients (zero without strip loads).
    """
    e0 = T0 / EA_SOFT
    axial = (M_CABLE * omega ** 2 + 1j * b_t * omega) / EA_SOFT
    transverse = (1 + e0) * (m_n * omega ** 2 + 1j * b_n * omega) / T0
    return np.sort_complex(np.array([axial] * 2 + [transverse] * (2 if planar else 4)))


# eigenvalues of a 4x4 (6x6) matrix of entries between 1e-3 and 1e2: round-off amplified by
# their condition (the blocks are 2x2 and well separated) stays below 1e-12; the effects
# checked (the stretch 1 + e = 1.05, the added mass, the drag) are 1e-2 or more.
WAVE_RTOL = 1e-9


@pytest.mark.parametrize("planar", [True, False], ids=["planar", "3-D"])
def test_taut_string_waves_have_the_string_and_rod_speeds(planar, variant_dir):
    """Axial speed sqrt(EA/m), transverse sqrt(T/(m (1 + T/EA))) along s
    (sqrt(T/m) for an inextensible string), no flow."""
    module = codegen.load_variant(features(planar), directory=variant_dir)
    J, A = taut_string(module, c=0.0)
    assert np.all(J == 0.0)
    for omega in OMEGAS:
        got, ref = wavenumbers_squared(J, A, omega), closed_form_k2(omega, planar)
        assert np.allclose(got, ref, rtol=WAVE_RTOL, atol=0.0), (omega, got, ref)
    # the speeds themselves
    c_axial = OMEGAS[0] / np.sqrt(closed_form_k2(OMEGAS[0], planar)[0].real)
    assert c_axial == pytest.approx(np.sqrt(EA_SOFT / M_CABLE), rel=1e-14)


@pytest.mark.parametrize("planar", [True, False], ids=["planar", "3-D"])
def test_taut_string_waves_with_internal_flow(planar, variant_dir):
    """With flow c the Coriolis force 2 c rho_i A_i omega x zeta (II.94) gives the string
    conveying fluid: m y_tt + 2 M c y_st/(1 + e) = T y_ss/(1 + e), M = rho_i A_i, i.e.
    T k^2 + 2 M c omega k - (1 + e) m omega^2 = 0 for each transverse direction (T is
    the effective tension of II.91, which holds the M c^2 term)."""
    module = codegen.load_variant(features(planar), directory=variant_dir)
    flow = dict(c=3.0, rho_i=1.2, A_i=0.5)
    Mc = flow["rho_i"] * flow["A_i"] * flow["c"]
    J, A = taut_string(module, **flow)
    e0 = T0 / EA_SOFT
    for omega in OMEGAS:
        k = np.linalg.eigvals(-1j * J - omega * A)
        transverse = np.roots([T0, 2 * Mc * omega, -(1 + e0) * M_CABLE * omega ** 2])
        axial = omega * np.sqrt(M_CABLE / EA_SOFT) * np.array([1.0, -1.0])
        ref = np.sort_complex(np.concatenate([axial, np.tile(transverse, 1 if planar else 2)]))
        assert np.allclose(np.sort_complex(k), ref, rtol=WAVE_RTOL, atol=0.0), (omega, k, ref)
        # the flow splits the transverse speeds: downstream faster than upstream
        assert abs(transverse[0] + transverse[1]) > 1e-3 * abs(transverse[0])


@pytest.mark.parametrize("planar", [True, False], ids=["planar", "3-D"])
def test_taut_string_waves_with_strip_loads(planar, variant_dir):
    """Strip loads (seabed far below): the added mass C_a rho_w pi D_m^2/4 joins m on the
    normal acceleration only (so only the transverse speed drops), and the linearised drag
    of the relative velocity C U_c - v (no current) damps: with the regularised |u|,
    b_n = rho_w C_Dn D_h u_reg / 2, b_t = rho_w C_Dt pi D_h u_reg / 2 (derivation/loads.py)."""
    module = codegen.load_variant(features(planar, ("seabed", "strip")), directory=variant_dir)
    # D_m (the added mass's) apart from D_h (the drag's), so that each is seen where it acts
    params = dict(rho_w=1025.0, D_h=0.1, D_m=0.14, C_a=1.0, g=0.0, W_R=0.0, W_b=0.0, B_b=0.0, rho_i=0.0, A_i=0.0,
                  A_o=0.01, h_w=10.0, y_seabed=-100.0, k_seabed=1e3, U_cx=0.0, U_cz=0.0)
    m_a = params["C_a"] * params["rho_w"] * np.pi * params["D_m"] ** 2 / 4
    J, A = taut_string(module, C_Dn=0.0, C_Dt=0.0, **params)
    assert np.all(J == 0.0)
    for omega in OMEGAS:
        got, ref = wavenumbers_squared(J, A, omega), closed_form_k2(omega, planar, m_n=M_CABLE + m_a)
        assert np.allclose(got, ref, rtol=WAVE_RTOL, atol=0.0), (omega, got, ref)
    drag = dict(C_Dn=1.2, C_Dt=0.05, u_reg=0.3)
    J, A = taut_string(module, **drag, **params)
    b_n = 0.5 * params["rho_w"] * drag["C_Dn"] * params["D_h"] * drag["u_reg"]
    b_t = 0.5 * params["rho_w"] * drag["C_Dt"] * np.pi * params["D_h"] * drag["u_reg"]
    for omega in OMEGAS:
        got = wavenumbers_squared(J, A, omega)
        ref = closed_form_k2(omega, planar, m_n=M_CABLE + m_a, b_n=b_n, b_t=b_t)
        assert np.allclose(got, ref, rtol=WAVE_RTOL, atol=0.0), (omega, got, ref)


# --------------------------------------------------------------------------- #
# determinism                                                                 #
# --------------------------------------------------------------------------- #
@pytest.mark.slow
def test_generation_is_deterministic_across_hash_seeds():
    """The same bytes twice in this process and once under another hash seed."""
    f = features(True, ("seabed", "strip"))
    system = build_system(f)
    first = codegen.generate_source(system)
    assert codegen.generate_source(system) == first
    code = ("import sys; from derivation import codegen; from derivation.features import Features; "
            "from derivation.first_order import build_system; "
            "sys.stdout.write(codegen.generate_source(build_system(Features(planar=True, dynamic=True, "
            "bending=False, loads=('seabed', 'strip')))))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, check=True,
                         env={"PYTHONHASHSEED": "4321", "PATH": "", "PYTHONPATH": str(ROOT)}).stdout
    assert out.decode("utf-8") == first
