"""The first-order systems (II.112-II.133) and the feature mechanism."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

from derivation import symbols as S
from derivation.first_order import (
    PLANAR_ZERO_LOADS, PLANAR_ZERO_STATES, RowEquation, build_system, field_equations, kept_states, preset,
    to_first_order,
    reduce_fields,
)
from derivation.features import PRESETS, FeatureError, Features, variant_name

W_ = S.STATE_SYMBOLS
T, Qx, Qe = W_["T"], W_["Q_xi"], W_["Q_eta"]
Oz, Ox, Oe = W_["Omega_zeta"], W_["Omega_xi"], W_["Omega_eta"]
ph, th, ps = W_["phi"], W_["theta"], W_["psi"]


@pytest.mark.parametrize("name,expected", [
    ("dynamic3d", S.STATE_NAMES_3D),
    ("static3d", ("T", "Q_xi", "Q_eta", "Omega_zeta", "Omega_xi", "Omega_eta", "phi", "theta", "psi",
                  "x", "y", "z", "s_star")),
    ("dynamic2d", ("T", "Q_xi", "Omega_eta", "phi", "x", "y", "v_zeta", "v_xi", "omega_eta", "s_star")),
    ("static2d", ("T", "Q_xi", "Omega_eta", "phi", "x", "y", "s_star")),
])
def test_state_order_is_the_seeds(name, expected):
    """II.115, II.117, II.120 (and II.120 without velocities)."""
    assert preset(name).state_names == expected


def _static3d_by_hand():
    """II.103-II.108 (static, as corrected in the ledger), II.48-II.50, II.25-II.27, II.116,
    typed independently of the derivation, with loads and flow zero and uniform rigidities."""
    c12 = sp.cos(th) * sp.sin(ph)
    c22 = sp.sin(th) * sp.sin(ps) * sp.sin(ph) + sp.cos(ps) * sp.cos(ph)
    c32 = sp.sin(th) * sp.cos(ps) * sp.sin(ph) - sp.sin(ps) * sp.cos(ph)
    e = T / S.EA
    phi_s = (Ox * sp.sin(ps) + Oe * sp.cos(ps)) / sp.cos(th)
    return [
        Qx * Oe - Qe * Ox + S.W * c12,                                  # II.103
        -T * Oe + Qe * Oz + S.W * c22,                                  # II.104
        T * Ox - Qx * Oz + S.W * c32,                                   # II.105
        -(S.EI_eta - S.EI_xi) * Oe * Ox / S.GI_p,                       # II.106
        (-(S.GI_p - S.EI_eta) * Oz * Oe + Qe) / S.EI_xi,                # II.107
        ((S.GI_p - S.EI_xi) * Ox * Oz - Qx) / S.EI_eta,                 # II.108
        phi_s,                                                          # II.48
        Ox * sp.cos(ps) - Oe * sp.sin(ps),                              # II.49
        Oz + phi_s * sp.sin(th),                                        # II.50a
        (1 + e) * sp.cos(th) * sp.cos(ph),                              # II.25
        (1 + e) * sp.cos(th) * sp.sin(ph),                              # II.26
        -(1 + e) * sp.sin(th),                                          # II.27
        1 + e,                                                          # II.116
    ]


def test_static3d_is_the_seeds_statics_with_loads_and_flow_zero():
    sys3 = preset("static3d")
    zero = {p_: 0 for p_ in sys3.params if p_.name.startswith(("F_H", "M_H", "Delta", "Theta"))}
    zero.update({S.c: 0, S.EI_xi_s: 0, S.EI_eta_s: 0, S.GI_p_s: 0})
    for k, (got, want) in enumerate(zip(sys3.rhs, _static3d_by_hand())):
        diff = sp.simplify(sp.expand_trig(got.subs(zero) - want))
        assert diff == 0, f"row {sys3.state_names[k]}: {diff}"


def test_planar_rows_removed_from_3d_vanish_on_the_plane():
    """The nine unknowns II.120 drops are consistent: their equations hold identically
    on the plane theta = psi = 0 with in-plane loads (II.17)."""
    f = PRESETS["dynamic3d"]
    rows = field_equations(f)
    zero_fields = {S.FIELDS[n]: 0 for n in PLANAR_ZERO_STATES}
    zero_loads = {getattr(S, n): 0 for n in PLANAR_ZERO_LOADS}
    for row in rows:
        if row.state in PLANAR_ZERO_STATES:
            r = row.residual.subs(zero_fields).doit().subs(zero_loads)
            assert sp.simplify(r) == 0, f"{row.state} ({row.source}) does not vanish on the plane: {r}"


@pytest.mark.parametrize("dynamic", [False, True])
def test_planar_variant_equals_3d_variant_on_the_plane(dynamic):
    sys2 = preset("dynamic2d" if dynamic else "static2d")
    sys3 = preset("dynamic3d" if dynamic else "static3d")
    on_plane = {W_[n]: 0 for n in PLANAR_ZERO_STATES}
    on_plane.update({getattr(S, n): 0 for n in PLANAR_ZERO_LOADS})
    for k, n in enumerate(sys2.state_names):
        k3 = sys3.state_names.index(n)
        assert sp.simplify(sys3.rhs[k3].subs(on_plane) - sys2.rhs[k]) == 0, n
        if dynamic:
            for j, m_ in enumerate(sys2.state_names):
                j3 = sys3.state_names.index(m_)
                assert sp.simplify(sys3.A[k3, j3].subs(on_plane) - sys2.A[k, j]) == 0, (n, m_)


def test_dynamic3d_A_is_the_seeds():
    """The w_t coefficients: m a (II.103-II.105), J omega_t and 2 c J_i Omega_t (II.106-II.108),
    e_t = T_t/EA (II.45) and Omega_t (II.54-II.56)."""
    sysd = preset("dynamic3d")
    n = sysd.state_names
    A = sysd.A
    expect = {
        ("T", "v_zeta"): S.m, ("Q_xi", "v_xi"): S.m, ("Q_eta", "v_eta"): S.m,
        ("Omega_zeta", "omega_zeta"): S.J_zeta / (S.GI_p - S.c ** 2 * S.Ji_zeta),
        ("Omega_zeta", "Omega_zeta"): 2 * S.c * S.Ji_zeta / (S.GI_p - S.c ** 2 * S.Ji_zeta),
        ("Omega_xi", "omega_xi"): S.J_xi / (S.EI_xi - S.c ** 2 * S.Ji_xi),
        ("Omega_xi", "Omega_xi"): 2 * S.c * S.Ji_xi / (S.EI_xi - S.c ** 2 * S.Ji_xi),
        ("Omega_eta", "omega_eta"): S.J_eta / (S.EI_eta - S.c ** 2 * S.Ji_eta),
        ("Omega_eta", "Omega_eta"): 2 * S.c * S.Ji_eta / (S.EI_eta - S.c ** 2 * S.Ji_eta),
        ("v_zeta", "T"): 1 / S.EA,
        ("omega_zeta", "Omega_zeta"): 1, ("omega_xi", "Omega_xi"): 1, ("omega_eta", "Omega_eta"): 1,
    }
    for i in range(A.rows):
        for j in range(A.cols):
            want = expect.get((n[i], n[j]), 0)
            assert sp.simplify(A[i, j] - want) == 0, (n[i], n[j], A[i, j])


@pytest.mark.parametrize("flag,absent", [
    ("internal_flow", {"c", "Ji_zeta", "Ji_xi", "Ji_eta", "rho_i", "A_i"}),
    ("rotary_inertia", {"J_zeta", "J_xi", "J_eta"}),
    ("varying_rigidity", {"EI_xi_s", "EI_eta_s", "GI_p_s"}),
])
def test_switching_a_feature_off_removes_its_terms(flag, absent):
    full = build_system(Features(dynamic=True))
    off = build_system(Features(dynamic=True, **{flag: False}))
    assert absent & set(full.param_names), "the full model must contain the terms"
    assert not absent & set(off.param_names)
    assert off.state_names == full.state_names


def test_torsion_off_drops_the_twist():
    sys_ = build_system(Features(torsion=False))
    assert "Omega_zeta" not in sys_.state_names and "GI_p" not in sys_.param_names
    assert len(sys_.states) == 12


def test_strip_loads_replace_general_loads_and_keep_the_chain_rule():
    sys_ = build_system(Features(planar=True, loads=("strip",)))
    names = set(sys_.param_names)
    assert {"C_Dn", "C_Dt", "D_h", "U_cx", "U_cx_y", "rho_w"} <= names
    assert not names & {"F_H_zeta", "F_H_xi", "W", "U_cz"}
    J = sys_.jacobian()
    iT, iy = sys_.state_names.index("T"), sys_.state_names.index("y")
    # Drag depends on y through the current profile: dT_s/dy carries U_cx_y.
    assert J[iT, iy].has(sp.Symbol("U_cx_y", real=True))


def test_general_poisson_law_C20_changes_the_strain():
    """C.20 in place of C.21: the strain gains (1 - 2 nu)(p_o A_o - p_i A_i)/EA, y-dependent."""
    sys21 = build_system(Features(planar=True))
    sys20 = build_system(Features(planar=True, tension_strain="C.20"))
    ix = sys20.state_names.index("s_star")
    e20 = sys20.rhs[ix] - 1
    po = S.rho_w * S.g * (S.h_w - W_["y"])
    pi_ = S.p + S.rho_i * S.g * (S.h_i - W_["y"])
    assert sp.simplify(e20 - (T - (1 - 2 * S.nu) * (po * S.A_o - pi_ * S.A_i)) / S.EA) == 0
    assert sp.simplify((sys21.rhs[ix] - 1) - T / S.EA) == 0
    assert sp.simplify(e20.subs(S.nu, sp.Rational(1, 2)) - T / S.EA) == 0


def test_a_non_explicit_row_is_refused():
    """A model edit that breaks the solvability of a row names the row."""
    f = PRESETS["static2d"]
    rows = reduce_fields(field_equations(f), f)
    broken = [rows[0].__class__(r.state, r.residual.subs(S.FIELDS[r.state].diff(S.s), 0), r.source)
              if r.state == "T" else r for r in rows]
    with pytest.raises(ValueError, match="row T"):
        to_first_order(broken, f)


def test_a_row_without_its_own_derivative_is_refused_as_singular():
    """An edit that drops T_s from the T row: said to be singular in dT/ds, not 'not linear'."""
    row = RowEquation("T", S.FIELDS["Q_xi"] * S.FIELDS["Omega_eta"] - S.W, "II.121")
    with pytest.raises(ValueError, match=r"row T \(II.121\) has no dT/ds term: the system cannot be solved for w_s"):
        to_first_order([row], Features(planar=True))


@pytest.mark.parametrize("options, message", [
    (dict(tension_strian="C.20"), "unknown option 'tension_strian' (did you mean 'tension_strain'?)"),
    (dict(lods=("strip",)), "unknown option 'lods' (did you mean 'loads'?)"),
    (dict(loads="strip"), "features.loads: expected a tuple of names from ('general', 'strip', 'seabed', 'waves'), "
                          "got 'strip' (write ('strip',))"),
    (dict(damping="structural"), "features.damping: expected a tuple of names"),
    (dict(planar="yes"), "features.planar: expected True or False, got 'yes'"),
    (dict(bending=0), "features.bending: expected True or False, got 0"),
    (dict(loads=("strp",)), "features.loads: unknown load model 'strp'"),
    (dict(tension_strain="C20"), "features.tension_strain: 'C20'"),
])
def test_a_feature_set_that_does_not_exist_is_one_line(options, message):
    # A ValueError (the command line prints it in one line) that is also the TypeError Python
    # raises for an unknown keyword.
    with pytest.raises(FeatureError) as err:
        Features(**options)
    assert isinstance(err.value, ValueError) and isinstance(err.value, TypeError)
    assert message in str(err.value) and "\n" not in str(err.value)


def test_features_given_as_a_list_or_numpy_bool_are_the_preset():
    assert Features(planar=np.bool_(True), loads=["general"]) == PRESETS["static2d"]
    assert variant_name(Features(planar=np.bool_(True), loads=["general"])) == "static2d"


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_kept_states_match_built_systems(name):
    assert kept_states(PRESETS[name]) == preset(name).state_names
    assert np.all([src.startswith("II.") for src in preset(name).sources])


def test_cable_model_is_the_extensible_catenary_ode():
    """EI = 0: T_s = W sin(phi), T phi_s = W cos(phi) (Irvine's cable), x_s, y_s from II.25-II.26."""
    sys_ = build_system(Features(planar=True, bending=False))
    assert sys_.state_names == ("T", "phi", "x", "y", "s_star")
    zero = {p_: 0 for p_ in sys_.params if p_.name.startswith(("F_H", "Delta"))}
    rhs = dict(zip(sys_.state_names, (r.subs(zero) for r in sys_.rhs)))
    assert sp.simplify(rhs["T"] - S.W * sp.sin(ph)) == 0
    assert sp.simplify(rhs["phi"] - S.W * sp.cos(ph) / T) == 0


def test_cable_3d_keeps_the_angles_and_drops_moments():
    sys_ = build_system(Features(bending=False))
    assert sys_.state_names == ("T", "phi", "theta", "x", "y", "z", "s_star")
    assert not {"EI_xi", "EI_eta", "GI_p", "c"} & set(sys_.param_names)


def test_seabed_contact_pushes_up_only_below_the_seabed():
    sys_ = build_system(Features(planar=True, bending=False, loads=("seabed",)))
    yb, kb = sp.Symbol("y_seabed", real=True), sp.Symbol("k_seabed", real=True)
    iphi = sys_.state_names.index("phi")
    # A horizontal cable (phi = 0) on the seabed: T phi_s = W - k (y_b - y) below, W above:
    # the reaction acts as a negative weight.
    below = sys_.rhs[iphi].subs({ph: 0, W_["y"]: yb - 1, S.W: 0})
    above = sys_.rhs[iphi].subs({ph: 0, W_["y"]: yb + 1, S.W: 0})
    assert sp.simplify(below + kb / T) == 0
    assert above == 0
