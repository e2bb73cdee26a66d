"""Structural damping Delta, Theta (II.1, II.2) and the seabed's contact damping (derivation/damping.py):
the feature, its derivation (ledger-style checks), the generated module's Jacobian, the scene keys, the
variant choice, ``riser modes --undamped`` and the two verification cases."""
from __future__ import annotations

import math

import numpy as np
import pytest

import analysis
from analysis.linearise import dynamic_features, linear_problem, undamped_params
from analysis.messages import SceneError
from analysis.variant_choice import choose_damping
from derivation import damping, damping_checks, ledger
from derivation.codegen import load_variant
from derivation.features import PRESETS, Features, feature_words
from derivation.first_order import build_system
from verification.cases import dynamics_damping as cases
from verification.registry import cases as registered


# --------------------------------------------------------------------------- #
# the feature                                                                 #
# --------------------------------------------------------------------------- #
def test_without_damping_the_features_are_what_they_were():
    """No damping: no ``damping`` entry in the dictionary, so the hash (on-demand variant names) and the
    generated modules' feature tables of every existing variant stay as they were."""
    for name, f in PRESETS.items():
        assert "damping" not in f.normalised().as_dict(), name
        assert Features(**{**f.__dict__, "damping": ()}).key() == f.key()
    assert set(Features().as_dict()) == {"planar", "dynamic", "torsion", "internal_flow", "rotary_inertia",
                                         "varying_rigidity", "loads", "tension_strain", "bending"}


def test_damping_is_a_dynamic_feature_and_seabed_damping_needs_the_seabed():
    static = Features(planar=True, loads=("general", "seabed"), damping=("structural", "seabed"))
    assert static.normalised().damping == ()       # no velocities in statics
    dyn = Features(planar=True, dynamic=True, loads=("general",), damping=("seabed", "structural"))
    assert dyn.normalised().damping == ("structural",)   # no contact: no contact damping
    full = Features(planar=True, dynamic=True, loads=("general", "seabed"), damping=("seabed", "structural"))
    assert full.normalised().as_dict()["damping"] == ("seabed", "structural")
    assert full.key() != Features(planar=True, dynamic=True, loads=("general", "seabed")).key()
    assert "structural damping" in feature_words(full.as_dict()) and "seabed damping" in feature_words(full.as_dict())
    with pytest.raises(ValueError, match="features.damping"):
        Features(dynamic=True, damping=("viscous",))


# --------------------------------------------------------------------------- #
# the derivation                                                              #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("planar, bending", [(True, True), (False, True), (True, False), (False, False)],
                         ids=["planar rod", "3-D rod", "planar cable", "3-D cable"])
def test_damping_enters_as_the_seeds_general_loads(planar, bending):
    result = ledger.validate_entry(damping_checks.general_form_entry(planar, bending))
    assert result.agree, result.detail


def test_the_check_sees_a_damping_without_its_moment(monkeypatch):
    """The general-load form is a check: with Theta dropped from the feature the rod's rows no longer agree."""
    from derivation import first_order
    monkeypatch.setattr(damping, "structural_damping", lambda v, omega: (-damping.c_Delta * v, 0 * omega))
    first_order.build_system.cache_clear()
    try:
        result = ledger.check_entry(damping_checks.general_form_entry(True, True))
    finally:
        first_order.build_system.cache_clear()
    assert not result.agree


def test_damping_is_in_f_not_in_A():
    """Delta, Theta and the seabed's damping are forces on the velocities (states): they enter f, and with
    it the Jacobian the integrator's Newton and the linearisation use; A (the w_t terms) is unchanged."""
    damped = build_system(damping_checks.damped_features(True))
    plain = build_system(damping_checks.damped_features(True, damping=()))
    assert damped.A == plain.A
    assert {damping.c_Delta, damping.c_Theta, damping.c_seabed} <= damped.rhs.free_symbols
    assert not {damping.c_Delta, damping.c_Theta, damping.c_seabed} & plain.rhs.free_symbols
    assert all("+ damping" in src for n, src in zip(damped.state_names, damped.sources)
               if n in ("T", "Q_xi", "Omega_eta"))


@pytest.fixture(scope="module")
def damped_module(tmp_path_factory):
    return load_variant(damping_checks.damped_features(True), directory=tmp_path_factory.mktemp("damped"))


@pytest.mark.parametrize("side", ["in contact", "off the seabed"])
def test_generated_jacobian_is_the_derivative_of_rhs(damped_module, side):
    """jac against central differences of rhs, the velocities included (Newton needs every state
    dependence in jac).  h = 1e-6 on O(1) states: truncation ~1e-12, round-off ~1e-10; 1e-7 of the
    column's scale fails a missing damping entry, which is O(c) = O(1) here."""
    mod = damped_module
    rng = np.random.default_rng(3)
    M = 5
    p = {name: rng.uniform(0.5, 1.5, M) for name in mod.PARAMS}
    p.update(EA=1e3 * np.ones(M), y_seabed=np.zeros(M))
    w = rng.uniform(-0.8, 0.8, (mod.N, M))
    w[mod.STATE_INDEX["T"]] = rng.uniform(5.0, 10.0, M)
    w[mod.STATE_INDEX["y"]] = rng.uniform(-0.5, -0.1, M) if side == "in contact" else rng.uniform(0.1, 0.5, M)
    s = np.zeros(M)
    J = mod.jac(s, w, p)
    for j in range(mod.N):
        dw = np.zeros_like(w)
        dw[j] = 1e-6
        fd = (mod.rhs(s, w + dw, p) - mod.rhs(s, w - dw, p)) / 2e-6
        scale = np.abs(fd).max() + np.abs(J[:, j]).max() + 1.0
        assert np.abs(J[:, j] - fd).max() <= 1e-7 * scale, mod.STATES[j]
    # the seabed's damping acts in contact only: d(rhs)/d(c_seabed) vanishes off the seabed
    q = {**p, "c_seabed": p["c_seabed"] + 1.0}
    changed = np.abs(mod.rhs(s, w, q) - mod.rhs(s, w, p)).max()
    assert (changed > 1e-3) if side == "in contact" else (changed == 0.0)


# --------------------------------------------------------------------------- #
# scenes                                                                      #
# --------------------------------------------------------------------------- #
def test_scene_keys_are_read_and_choose_the_damping():
    scene = analysis.parse_scene(cases.pipe_on_seabed_text(), "pipe.toml")
    assert scene.environment.seabed_damping == cases.SEABED_C
    assert choose_damping(scene)[0] == ("seabed",)
    beam = analysis.parse_scene(cases.damped_beam_text(), "beam.toml")
    seg = beam.segments[0]
    assert seg.damping_translational == pytest.approx(cases.BEAM_ALPHA * 5.0)
    assert seg.damping_rotational > 0.0 and seg.structurally_damped
    assert choose_damping(beam)[0] == ("structural",)


def test_zero_damping_keeps_the_undamped_variant():
    """Damping 0 (the default) is no damping: the same dynamic variant as a scene without the keys."""
    plain = analysis.parse_scene(cases.pipe_on_seabed_text().replace("damping = 1.0\n", ""), "plain.toml")
    zero = analysis.parse_scene(cases.pipe_on_seabed_text(damping=0.0), "zero.toml")
    assert choose_damping(plain)[0] == choose_damping(zero)[0] == ()
    features, _ = analysis.choose_features(zero)
    assert dynamic_features(features, choose_damping(zero)[0]) == dynamic_features(features)


@pytest.mark.parametrize("text, key", [
    ("[segments.damping]\ntranslational = -1.0\n", "segments[0].damping.translational"),
    ("[segments.damping]\nrotational = \"lots\"\n", "segments[0].damping.rotational"),
    ("[segments.damping]\ntranslational = 1e12\n", "segments[0].damping.translational"),
])
def test_bad_damping_is_a_one_line_error_naming_the_key(text, key):
    source = cases.pipe_on_seabed_text().replace("[environment]", text + "[environment]", 1)
    with pytest.raises(SceneError) as info:
        analysis.parse_scene(source, "bad.toml")
    assert key in str(info.value) and "\n" not in str(info.value)


def test_undamped_modes_drop_the_damping():
    """``riser modes --undamped``: the damping coefficients are zero, and the beam's modes are undamped."""
    assert undamped_params({"c_Delta": 1.0, "c_Theta": 2.0, "c_seabed": 3.0, "m": 4.0}) == \
        {"c_Delta": 0.0, "c_Theta": 0.0, "c_seabed": 0.0, "m": 4.0}
    scene = analysis.parse_scene(cases.damped_beam_text(), "beam.toml")
    statics = analysis.solve_scene(scene)
    problem, info = linear_problem(statics, undamped=True)
    assert "c_Delta" in problem.module.PARAMS and info["undamped"]
    assert all(seg.params["c_Delta"] == 0.0 and seg.params["c_Theta"] == 0.0 for seg in problem.segments)
    damped = analysis.scene_modes(scene, n_modes=2, static=statics)
    # Re lambda = -a/2 of mass-proportional damping (dynamics.time.structural_damping has the tolerance)
    assert damped.modes[0].eigenvalue.real == pytest.approx(-cases.BEAM_ALPHA / 2, rel=1e-8)


# --------------------------------------------------------------------------- #
# the verification cases                                                      #
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("name", ["dynamics.time.structural_damping", "dynamics.time.seabed_damping"])
def test_damping_cases_pass(name):
    case = next(c for c in registered(area="dynamics") if c.name == name)
    records = case.run()
    assert records and all(r.passed for r in records), [(r.metric, r.value, r.reference) for r in records]
    decay = next(r for r in records if r.metric.startswith("damping ratio"))
    assert "damping" in decay.details["features"]     # the run's variant carries the damping
    assert decay.value > 0.02                           # a damping that is there: 1/e in < 8 periods


def test_seabed_closed_form_is_the_damped_oscillator():
    """Mode n of the pipe on the damped seabed: Re lambda = -c / (2 (m + J k^2)), J = m D^2/16."""
    m, D, L = cases.PIPE["mass"], cases.PIPE["diameter"], cases.PIPE["L"]
    assert cases.seabed_decay_rate(1) == pytest.approx(cases.SEABED_C / (2 * m * (1 + (D * math.pi / L) ** 2 / 16)))


def test_simulate_runs_the_damped_scene_from_its_file(tmp_path):
    """The scene file's damping reaches ``riser simulate``'s model (the API it runs): a short run of the
    pipe on the damped seabed, started at rest, stays at rest and carries c_seabed in its variant."""
    path = tmp_path / "pipe_on_seabed.toml"
    path.write_text(cases.pipe_on_seabed_text() + "\n[dynamics]\nduration = 0.2\ntol = 1e-4\n", encoding="utf-8")
    run = analysis.simulate_scene(analysis.load_scene(path))
    assert run.success, run.message
    assert "c_seabed" in run.module.PARAMS and "c_Delta" not in run.module.PARAMS
    iy = run.module.STATE_INDEX["y"]
    # at rest: the static state is an equilibrium of the damped model too (damping acts on velocities)
    assert np.abs(run.states[-1][iy] - run.states[0][iy]).max() < 1e-9


@pytest.mark.parametrize("which", ["structural", "seabed"])
def test_the_energy_the_damping_takes_closes_the_balance(which):
    """d/dt E = end power - P_e - D (analysis.energy): on the midpoint rule (rho_inf = 1) the balance with the
    damping's D closes to the scheme's second order -- measured 1.2e-3 -> 3.0e-4 of the dissipated energy
    (beam) and 3.7e-4 -> 9.5e-5 (pipe on the seabed) from 100 to 200 steps per period; an order within 0.1
    of 2 and a remainder below 2e-3 of it at 100 steps fail a D off by any factor (its error would be O(1)
    of the dissipated energy at every step size)."""
    text, amplitude = ((cases.damped_beam_text(), 1e-3) if which == "structural"
                       else (cases.pipe_on_seabed_text(), cases.PIPE_AMPLITUDE))
    coarse, lost = cases.energy_remainder(text, amplitude, 100)
    fine, _ = cases.energy_remainder(text, amplitude, 200)
    assert lost > 0.0
    assert coarse < 2e-3
    assert abs(math.log2(coarse / fine) - 2.0) < 0.1


def test_damped_variant_is_generated_reproducibly_with_its_banner():
    """The same bytes twice in this process and once under another hash seed, with the banner that
    records the derivation hash (``riser derive`` / ``load_variant`` write exactly this)."""
    import subprocess
    import sys
    from pathlib import Path

    from derivation import codegen
    from derivation.banner import split_banner

    root = Path(__file__).resolve().parents[1]
    system = build_system(damping_checks.damped_features(True))
    first = codegen.generate_source(system)
    assert codegen.generate_source(system) == first
    fields, _ = split_banner(first)
    assert fields is not None and fields["derivation-hash"] == system.signature()
    code = ("import sys; from derivation import codegen, damping_checks; "
            "from derivation.first_order import build_system; "
            "sys.stdout.write(codegen.generate_source(build_system(damping_checks.damped_features(True))))")
    out = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, check=True,
                         env={"PYTHONHASHSEED": "4321", "PATH": "", "PYTHONPATH": str(root)}).stdout
    assert out.decode("utf-8") == first
