"""Tests of the code-generation layer derivation/codegen.py -> generated/.

Two kinds of system are used:

* a small hand-made planar system (``toy_system``: trig terms, an ``s`` term, a
  parameter named ``p`` that collides with the argument name, an A matrix) for
  the fast unit tests of the pipeline itself;
* the committed presets (``generated/<name>.py`` against
  ``derivation.first_order.build_system``) for the numerical checks.

All randomness is hypothesis with ``derandomize=True`` or seeded NumPy generators.
"""
from __future__ import annotations

import dataclasses
import functools
import importlib
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings, strategies as st
from hypothesis.extra import numpy as hnp

from derivation import banner, codegen, generated_tree
from examples import ROOT
from derivation import symbols as S
from derivation.features import PRESETS, Features
from derivation.variants import FirstOrderSystem

GENERATED = ROOT / "generated"
PRESET_NAMES = sorted(PRESETS)

DETERMINISTIC = settings(derandomize=True, deadline=None, max_examples=25,
                         database=None)

# Euler angles (phi, theta, psi) are drawn in (-1, 1) rad: far from the
# singularity theta = +-pi/2 of II.48/II.50 (1/cos(theta)).
STATE_BOUND = 1.0


# --------------------------------------------------------------------------- #
# the hand-made system                                                        #
# --------------------------------------------------------------------------- #
TOY_STATES = ("T", "Q_xi", "Omega_eta", "phi", "x", "y", "s_star")
TOY_SOURCES = ("II.121", "II.122", "II.123", "II.124", "II.25", "II.26", "II.116")


def toy_system(dynamic: bool = True, extra_term=0, extra_row: int = 0,
               states=TOY_STATES, extra_params=()) -> FirstOrderSystem:
    """A planar elastica-like system (II.121-II.124 statics, II.25-26, II.116 shape).

    ``extra_term`` is added to row ``extra_row``; ``extra_params`` are listed as
    parameters even if unused; ``states`` may rename the states.
    """
    st_ = tuple(S.STATE_SYMBOLS.get(n, sp.Symbol(n, real=True)) for n in states)
    T, Q, Om, phi, x, y, ss = st_
    EA, EI, W, Fz, Fx, m, pp = S.EA, S.EI_eta, S.W, S.F_H_zeta, S.F_H_xi, S.m, S.p
    e = T / EA
    rhs = sp.Matrix([Q * Om + W * sp.sin(phi) - Fz,
                     -T * Om + W * sp.cos(phi) - Fx + pp * S.s,
                     -Q / EI + Om ** 3 / 7,
                     Om,
                     (1 + e) * sp.cos(phi),
                     (1 + e) * sp.sin(phi),
                     1 + e])
    rhs[extra_row, 0] += extra_term
    A = None
    if dynamic:
        A = sp.zeros(7, 7)
        A[0, 4] = m
        A[1, 5] = m * EI / EA
    used = rhs.free_symbols | (A.free_symbols if A is not None else set())
    params = tuple(sorted((used - set(st_) - {S.s}) | set(extra_params), key=lambda q: q.name))
    return FirstOrderSystem("toy", Features(planar=True, dynamic=dynamic), st_, params,
                            rhs, A, TOY_SOURCES)


def import_source(text: str, tmp_path: Path, module_name: str):
    """Import generated source text from a file (as the cache loader does)."""
    path = tmp_path / f"{module_name}.py"
    path.write_text(text, encoding="utf-8")
    return codegen._import_file(module_name, path)


@pytest.fixture(scope="module")
def toy_module(tmp_path_factory):
    return import_source(codegen.generate_source(toy_system()),
                         tmp_path_factory.mktemp("toy"), "toy_generated")


# --------------------------------------------------------------------------- #
# determinism and signatures                                                  #
# --------------------------------------------------------------------------- #
def test_generating_twice_gives_identical_bytes():
    first = codegen.generate_source(toy_system()).encode()
    second = codegen.generate_source(toy_system()).encode()
    assert first == second
    assert generated_tree.generate_registry().encode() == generated_tree.generate_registry().encode()


def test_generation_does_not_depend_on_hash_seed():
    # Set and dict iteration of strings changes with PYTHONHASHSEED; the output must not.
    code = ("import sys; sys.path.insert(0, 'tests'); import test_codegen as t; "
            "from derivation import codegen; "
            "sys.stdout.write(codegen.generate_source(t.toy_system()))")
    outs = [subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                           check=True, env={"PYTHONHASHSEED": seed, "PATH": ""}).stdout
            for seed in ("0", "12345")]
    assert outs[0] == outs[1]
    assert outs[0].decode() == codegen.generate_source(toy_system())


def test_banner_records_versions_and_hashes():
    text = codegen.generate_source(toy_system())
    fields, body = banner.split_banner(text)
    assert fields["generator"] == f"{codegen.GENERATOR_NAME} {codegen.GENERATOR_VERSION}"
    assert fields["sympy"] == sp.__version__
    assert fields["derivation-hash"] == toy_system().signature()
    assert fields["content-hash"] == banner.content_hash(body)
    assert text.splitlines()[banner.BANNER_LINES - 1].startswith("# DO NOT EDIT")
    assert str(ROOT) not in text  # no absolute paths


TERMS = [sp.Integer(1), sp.sin(S.STATE_SYMBOLS["phi"]), S.W * S.STATE_SYMBOLS["T"] ** 2,
         sp.Rational(1, 3) * S.STATE_SYMBOLS["Q_xi"], S.EA * 1e-9]


@DETERMINISTIC
@given(row=st.integers(0, 6), term=st.sampled_from(TERMS))
def test_signature_changes_with_an_expression(row, term):
    assert toy_system().signature() == toy_system().signature()
    assert toy_system(extra_term=term, extra_row=row).signature() != toy_system().signature()


@DETERMINISTIC
@given(index=st.integers(0, 6), suffix=st.sampled_from(["_a", "2", "_new"]))
def test_signature_changes_with_a_state(index, suffix):
    renamed = list(TOY_STATES)
    renamed[index] += suffix
    assert toy_system(states=tuple(renamed)).signature() != toy_system().signature()


@DETERMINISTIC
@given(name=st.sampled_from(["GI_p", "c", "rho_i", "nu", "g"]))
def test_signature_changes_with_a_parameter(name):
    extra = sp.Symbol(name, positive=True) if name == "g" else sp.Symbol(name, real=True)
    assert toy_system(extra_params=(extra,)).signature() != toy_system().signature()


def test_signature_changes_with_A_and_only_with_inputs():
    static, dynamic = toy_system(dynamic=False), toy_system(dynamic=True)
    assert static.signature() != dynamic.signature()
    # Same inputs built afresh (new Matrix objects): same signature, same bytes.
    assert toy_system().signature() == dynamic.signature()
    # The name and the features are not inputs of the symbolic system.
    import dataclasses
    renamed = dataclasses.replace(dynamic, name="other", features=Features())
    assert renamed.signature() == dynamic.signature()


# --------------------------------------------------------------------------- #
# the pipeline on the hand-made system                                        #
# --------------------------------------------------------------------------- #
def test_cse_is_shared_between_rhs_and_jac():
    parts = codegen.symbolic_parts(toy_system())
    reduced = codegen.common_subexpressions(parts)
    assert all(sym.name.startswith("_x") for sym, _ in reduced.replacements)
    bodies = codegen.function_bodies(toy_system())
    rhs_tmp = {t for t, _ in bodies["rhs"].statements}
    jac_tmp = {t for t, _ in bodies["jac"].statements}
    joint = [t for t, _ in bodies["rhs_jac"].statements]
    assert rhs_tmp & jac_tmp, "sin/cos(phi) and 1/EA are shared"
    assert sorted(joint) == sorted(rhs_tmp | jac_tmp) and len(joint) == len(set(joint))


def test_parameter_named_like_an_argument_gets_a_safe_local_name(toy_module):
    names = codegen.local_names(toy_system())
    assert names[S.p] == "p_"
    assert "p" in toy_module.PARAMS


def toy_params(rng, M=None):
    vals = {"EA": 2.5, "EI_eta": 1.5, "F_H_xi": 0.3, "F_H_zeta": -0.2, "W": 0.7,
            "m": 1.1, "p": 0.4}
    if M is None:
        return vals
    return {k: v * (1 + 0.1 * rng.standard_normal(M)) for k, v in vals.items()}


def test_toy_module_matches_lambdify(toy_module):
    rng = np.random.default_rng(0)
    M = 6
    system = toy_system()
    w = rng.uniform(-STATE_BOUND, STATE_BOUND, (7, M))
    s = np.linspace(0.0, 1.0, M)
    p = toy_params(rng, M)
    ref_f, ref_J, ref_A = reference_values(system, s, w, p)
    np.testing.assert_allclose(toy_module.rhs(s, w, p), ref_f, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(toy_module.jac(s, w, p), ref_J, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(toy_module.A(s, p), ref_A, rtol=1e-12, atol=1e-14)
    f, J = toy_module.rhs_jac(s, w, p)
    np.testing.assert_array_equal(f, toy_module.rhs(s, w, p))
    np.testing.assert_array_equal(J, toy_module.jac(s, w, p))


def test_toy_file_problems(tmp_path):
    system = toy_system()
    text = codegen.generate_source(system)
    path = tmp_path / "toy.py"
    path.write_text(text, encoding="utf-8")
    assert generated_tree.file_problems("toy", path, text, system.signature()) == []

    path.write_text(text.replace("out[3] = Omega_eta", "out[3] = 2*Omega_eta"), encoding="utf-8")
    (problem,) = generated_tree.file_problems("toy", path, text, system.signature())
    assert problem.startswith("toy:") and "by hand" in problem

    changed = toy_system(extra_term=sp.Integer(1))
    problems = generated_tree.file_problems("toy", path, codegen.generate_source(changed),
                                      changed.signature())
    # The edit above is still there, and the derivation moved on: both are named.
    assert [("by hand" in q, "stale" in q) for q in problems] == [(True, False), (False, True)]

    path.write_text(text, encoding="utf-8")
    (problem,) = generated_tree.file_problems("toy", path, codegen.generate_source(changed),
                                        changed.signature())
    assert problem.startswith("toy:") and "stale" in problem

    path.unlink()
    (problem,) = generated_tree.file_problems("toy", path, text, system.signature())
    assert "missing" in problem


def test_generation_refuses_unknown_symbols():
    import dataclasses
    with_t = toy_system(extra_term=S.t)  # t is not a parameter of a first-order system in s
    system = dataclasses.replace(with_t, params=tuple(q for q in with_t.params if q != S.t))
    with pytest.raises(ValueError, match="neither states, parameters nor s"):
        codegen.generate_source(system)


def test_load_variant_generates_once_into_the_cache(tmp_path, monkeypatch):
    calls = []

    def fake_build(features, name):
        calls.append(name)
        import dataclasses
        return dataclasses.replace(toy_system(), name=name, features=features)

    monkeypatch.setattr(codegen, "derive_system", fake_build)
    features = Features(planar=True, dynamic=True, internal_flow=False)
    assert codegen.variant_name(features) not in PRESETS
    module = codegen.load_variant(features, directory=tmp_path)
    files = sorted(tmp_path.glob("variant_*.py"))
    assert len(files) == 1 and module.DERIVATION_HASH == toy_system().signature()
    first_bytes = files[0].read_bytes()
    again = codegen.load_variant(features, directory=tmp_path)
    assert again is module and files[0].read_bytes() == first_bytes
    # A hand-edited cache file is regenerated, not trusted.
    files[0].write_text(first_bytes.decode() + "# edit\n", encoding="utf-8")
    codegen.load_variant(features, directory=tmp_path)
    assert files[0].read_bytes() == first_bytes


def test_an_edit_of_the_generator_regenerates_the_cached_variants(tmp_path, monkeypatch):
    """A template edit changes the text of every generated module: riser derive --check flags the
    committed ones; the cached on-demand variants (the scenes' models) were reused as they were,
    their file keyed by the derivation hash alone."""
    copy = tmp_path / "derivation"
    (copy / "templates").mkdir(parents=True)
    root = ROOT / "derivation"
    for name in ("codegen.py", "banner.py"):
        shutil.copy(root / name, copy / name)
    for template in (root / "templates").glob("*.j2"):
        shutil.copy(template, copy / "templates" / template.name)
    assert codegen.generator_fingerprint(copy) == codegen.generator_fingerprint()
    module_template = copy / "templates" / "module.py.j2"
    module_template.write_text(module_template.read_text(encoding="utf-8").replace("Generated by", "Written by"),
                               encoding="utf-8")
    assert codegen.generator_fingerprint(copy) != codegen.generator_fingerprint()

    monkeypatch.setattr(codegen, "derive_system",
                        lambda features, name: dataclasses.replace(toy_system(), name=name, features=features))
    features = Features(planar=True, dynamic=True, internal_flow=False)
    cache = tmp_path / "cache"
    first = codegen.load_variant(features, directory=cache)
    monkeypatch.setattr(codegen, "generator_fingerprint", lambda root=None: "f" * 64)
    second = codegen.load_variant(features, directory=cache)
    assert second is not first and len(list(cache.glob("variant_*.py"))) == 2
    assert Path(second.__file__).name.endswith("_ffffffff.py")


# --------------------------------------------------------------------------- #
# the committed presets                                                       #
# --------------------------------------------------------------------------- #
@functools.lru_cache(maxsize=None)
def preset_system(name: str) -> FirstOrderSystem:
    from derivation.first_order import build_system
    return build_system(PRESETS[name], name)


def preset_module(name: str):
    return importlib.import_module(f"generated.{name}")


_LAMBDIFIED: dict[str, tuple] = {}


def lambdified(system: FirstOrderSystem):
    """lambdify of f, d f / d w and A (no CSE), arguments (s, *states, *params);
    cached by signature (a FirstOrderSystem holds Matrices, so it is not hashable)."""
    key = system.signature()
    if key in _LAMBDIFIED:
        return _LAMBDIFIED[key]
    args = [S.s, *system.states, *system.params]
    # Each matrix is lambdified as a flat list of entries: a Matrix would make NumPy
    # stack constant entries with (M,) ones, which it refuses.
    f = sp.lambdify(args, list(system.rhs), modules="numpy", cse=False)
    J = sp.lambdify(args, list(system.jacobian()), modules="numpy", cse=False)
    A = (sp.lambdify(args, list(system.A), modules="numpy", cse=False)
         if system.A is not None else None)
    _LAMBDIFIED[key] = (f, J, A)
    return f, J, A


def _stack(entries, shape):
    """Flat list of per-entry results (scalars or (M,) arrays) -> array of ``shape``."""
    M = shape[-1]
    return np.array([np.broadcast_to(np.asarray(v, dtype=float), (M,)) for v in entries],
                    dtype=float).reshape(shape)


def reference_values(system: FirstOrderSystem, s, w, p):
    """(f (N, M), J (N, N, M), A (N, N, M) or None) from lambdify, entry by entry."""
    n, M = w.shape
    f, J, A = lambdified(system)
    args = [s, *w, *(np.broadcast_to(np.asarray(p[q.name], dtype=float), (M,))
                     for q in system.params)]
    ref_f = _stack(f(*args), (n, M))
    ref_J = _stack(J(*args), (n, n, M))
    ref_A = _stack(A(*args), (n, n, M)) if A is not None else None
    return ref_f, ref_J, ref_A


def _param_value(sym: sp.Symbol, u: float) -> float:
    """Map u in [0, 1] to a value: positive symbols (rigidities, EA, m, g) in [2, 3];
    other real parameters in [-0.5, 0.5], so that effective rigidities such as
    EI - c**2 J_i (II.109-II.111) stay >= 2 - 0.25*0.5 and away from zero."""
    return 2.0 + u if sym.is_positive else u - 0.5


def preset_params(name: str, u: np.ndarray, M: int | None = None) -> dict:
    system = preset_system(name)
    vals = {q.name: _param_value(q, float(u[k % len(u)])) for k, q in enumerate(system.params)}
    if M is not None:
        ramp = np.linspace(0.9, 1.1, M)  # node-varying values, same signs
        vals = {k: v * ramp for k, v in vals.items()}
    return vals


M_NODES = 4


def states_strategy():
    return hnp.arrays(np.float64, (19, M_NODES),
                      elements=st.floats(-STATE_BOUND, STATE_BOUND, allow_subnormal=False,
                                         width=64))


def params_strategy():
    return hnp.arrays(np.float64, (64,), elements=st.floats(0.0, 1.0, allow_subnormal=False))


def rel_close(actual, desired, rtol, atol=0.0):
    """|actual - desired| <= rtol * (|desired| + scale of its row) + atol: relative to
    the size of the entry, with the row's largest entry as the floor so that an entry
    that cancels to ~0 is not judged by its own (meaningless) relative error."""
    desired = np.asarray(desired)
    scale = np.max(np.abs(desired), axis=tuple(range(1, desired.ndim)), keepdims=True)
    err = np.abs(actual - desired)
    bound = rtol * (np.abs(desired) + scale + np.finfo(float).tiny) + atol
    bad = err > bound
    assert not bad.any(), (f"{bad.sum()} entries differ; worst relative error "
                           f"{np.max(err / (np.abs(desired) + scale + 1e-300)):.3e}, "
                           f"first at {np.argwhere(bad)[0].tolist()}")


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_committed_module_metadata(name):
    system, module = preset_system(name), preset_module(name)
    assert module.STATES == system.state_names
    assert module.PARAMS == system.param_names
    assert set(module.PARAM_UNITS) == set(module.PARAMS)
    assert module.FEATURES == system.features.as_dict()
    assert module.DERIVATION_HASH == system.signature()
    assert module.DYNAMIC == (system.A is not None) == hasattr(module, "A")
    assert module.SOURCES == tuple(system.sources)


@pytest.mark.parametrize("name", PRESET_NAMES)
@DETERMINISTIC
@given(w_all=states_strategy(), u=params_strategy())
def test_generated_equals_lambdify(name, w_all, u):
    # Tolerance 1e-12 relative: both sides evaluate the same expressions in double
    # precision; they differ only by round-off of a few ulps (~1e-16 each), amplified
    # by the different association order CSE introduces (e.g. T*(1/EA) vs T/EA) over
    # expressions of a few dozen operations -- well below 1e-12, while any wrong term
    # gives an O(1) relative difference.
    system, module = preset_system(name), preset_module(name)
    n = len(system.states)
    w = w_all[:n]
    s = np.linspace(0.0, 10.0, M_NODES)
    p = preset_params(name, u)
    ref_f, ref_J, ref_A = reference_values(system, s, w, p)
    rel_close(module.rhs(s, w, p), ref_f, 1e-12)
    rel_close(module.jac(s, w, p), ref_J, 1e-12)
    f, J = module.rhs_jac(s, w, p)
    rel_close(f, ref_f, 1e-12)
    rel_close(J, ref_J, 1e-12)
    if system.A is not None:
        rel_close(module.A(s, p), ref_A, 1e-12)


@pytest.mark.parametrize("name", PRESET_NAMES)
@DETERMINISTIC
@given(w_all=states_strategy(), u=params_strategy())
def test_jac_equals_central_differences(name, w_all, u):
    # Central differences: error = O(h**2 |f'''|) (truncation) + O(eps |f| / h)
    # (round-off).  With h = 1e-6 * max(1, |w_j|), near the optimum eps**(1/3) ~ 6e-6,
    # truncation ~1e-12 relative to the Jacobian's scale; rtol 1e-6 leaves a margin
    # of >1e5 for the O(1) higher derivatives of the trig and quotient terms, while a
    # wrong or missing Jacobian entry is off by O(1).  The round-off term is bounded
    # separately, as an absolute tolerance 10 * eps * |f_i| / h: it scales with the
    # row's value, not its derivative, and dominates when the derivatives are tiny
    # (e.g. d(W cos phi)/d phi at phi ~ 0 next to an O(1) row value).
    system, module = preset_system(name), preset_module(name)
    n = len(system.states)
    w = w_all[:n]
    s = np.linspace(0.0, 10.0, M_NODES)
    p = preset_params(name, u)
    J = module.jac(s, w, p)
    J_fd = np.empty_like(J)
    roundoff = np.empty_like(J)
    eps = np.finfo(float).eps
    for j in range(n):
        h = 1e-6 * np.maximum(1.0, np.abs(w[j]))
        wp, wm = w.copy(), w.copy()
        wp[j] += h
        wm[j] -= h
        f_plus, f_minus = module.rhs(s, wp, p), module.rhs(s, wm, p)
        J_fd[:, j] = (f_plus - f_minus) / (2 * h)
        roundoff[:, j] = 10 * eps * np.maximum(np.abs(f_plus), np.abs(f_minus)) / h
    rel_close(J, J_fd, 1e-6, atol=roundoff)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_shapes_and_scalar_or_array_parameters(name):
    system, module = preset_system(name), preset_module(name)
    n = len(system.states)
    rng = np.random.default_rng(1)
    for M in (1, 7):
        w = rng.uniform(-STATE_BOUND, STATE_BOUND, (n, M))
        s = np.linspace(0.0, 5.0, M)
        p_scalar = preset_params(name, rng.uniform(0, 1, 64))
        p_array = {k: np.full(M, v) for k, v in p_scalar.items()}
        f, J = module.rhs(s, w, p_scalar), module.jac(s, w, p_scalar)
        assert f.shape == (n, M) and J.shape == (n, n, M)
        np.testing.assert_array_equal(module.rhs(s, w, p_array), f)
        np.testing.assert_array_equal(module.jac(s, w, p_array), J)
        if module.DYNAMIC:
            a = module.A(s, p_scalar)
            assert a.shape == (n, n, M)
            np.testing.assert_array_equal(module.A(s, p_array), a)
        # Node-varying parameters: node k equals an evaluation with node k's scalars.
        p_vary = preset_params(name, rng.uniform(0, 1, 64), M)
        f_vary = module.rhs(s, w, p_vary)
        for k in range(M):
            p_k = {q: v[k] for q, v in p_vary.items()}
            np.testing.assert_allclose(f_vary[:, k], module.rhs(s[k:k + 1], w[:, k:k + 1], p_k)[:, 0],
                                       rtol=1e-15, atol=0)


@pytest.mark.parametrize("name", PRESET_NAMES)
def test_missing_parameter_is_named(name):
    system, module = preset_system(name), preset_module(name)
    n = len(system.states)
    p = preset_params(name, np.full(64, 0.5))
    required = [k for k in module.PARAMS if k not in module.PARAM_DEFAULTS]
    missing = required[len(required) // 2]
    del p[missing]
    w = np.zeros((n, 3))
    with pytest.raises(KeyError) as info:
        module.rhs(np.zeros(3), w, p)
    assert missing in str(info.value) and "expected" in str(info.value)
    with pytest.raises(KeyError, match=missing):
        module.jac(np.zeros(3), w, p)
    with pytest.raises(ValueError, match="shape"):
        module.rhs(np.zeros(3), np.zeros((n + 1, 3)), preset_params(name, np.full(64, 0.5)))


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_defaulted_parameters_may_be_omitted(name):
    """Leaving out a parameter of PARAM_DEFAULTS is the same as passing its default."""
    module = preset_module(name)
    n = len(module.STATES)
    full = preset_params(name, np.full(8, 0.5))
    for k in module.PARAM_DEFAULTS:
        full[k] = module.PARAM_DEFAULTS[k]
    short = {k: v for k, v in full.items() if k not in module.PARAM_DEFAULTS}
    w = np.full((n, 8), 0.3)
    np.testing.assert_array_equal(module.rhs(np.zeros(8), w, short), module.rhs(np.zeros(8), w, full))
    np.testing.assert_array_equal(module.jac(np.zeros(8), w, short), module.jac(np.zeros(8), w, full))


def test_committed_tree_is_fresh_and_hand_edits_are_reported(tmp_path):
    tree = tmp_path / "generated"
    shutil.copytree(GENERATED, tree, ignore=shutil.ignore_patterns("__pycache__"))
    assert generated_tree.check_variants(tree) == []

    # A hand edit below the banner: the content hash no longer matches.
    target = tree / "static2d.py"
    target.write_text(target.read_text(encoding="utf-8").replace("import numpy as np",
                                                                 "import numpy as np  # tweak"),
                      encoding="utf-8")
    problems = generated_tree.check_variants(tree, names=["static2d"])
    assert problems and all(p_.startswith("static2d:") for p_ in problems)
    assert any("by hand" in p_ for p_ in problems)

    # A stale derivation hash with a consistent content hash (as an old generator
    # would have written it): reported as stale, naming the module.
    fresh = (GENERATED / "static2d.py").read_text(encoding="utf-8")
    fields, body = banner.split_banner(fresh)
    old = body.replace(fields["derivation-hash"], "0" * 64)
    target.write_text(codegen.add_banner(old, "0" * 64), encoding="utf-8")
    (problem,) = generated_tree.check_variants(tree, names=["static2d"])
    assert problem.startswith("static2d:") and "stale" in problem

    (tree / "static2d.py").unlink()
    (problem,) = generated_tree.check_variants(tree, names=["static2d"])
    assert problem.startswith("static2d:") and "missing" in problem


def test_derive_main_check_exit_codes(tmp_path, capsys):
    tree = tmp_path / "generated"
    shutil.copytree(GENERATED, tree, ignore=shutil.ignore_patterns("__pycache__"))
    assert generated_tree.derive_main(check=True, out_dir=tree) == 0
    target = tree / "dynamic2d.py"
    target.write_text(target.read_text(encoding="utf-8") + "\n# edited\n", encoding="utf-8")
    assert generated_tree.derive_main(check=True, out_dir=tree) == 1
    out = capsys.readouterr().out
    assert "dynamic2d" in out.splitlines()[-1] and "FAILED" in out


@pytest.mark.slow
def test_preset_generation_does_not_depend_on_hash_seed():
    # The whole chain (build_system, CSE, printing) under another hash seed gives
    # the committed bytes of the largest preset.
    code = ("import sys; from derivation import codegen; "
            "from derivation.first_order import build_system; "
            "from derivation.features import PRESETS; "
            "sys.stdout.write(codegen.generate_source(build_system(PRESETS['dynamic3d'], 'dynamic3d')))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, check=True,
                         env={"PYTHONHASHSEED": "987", "PATH": ""}).stdout
    assert out == (GENERATED / "dynamic3d.py").read_bytes()


def test_load_variant_with_the_real_derivation(tmp_path):
    features = Features(planar=True, dynamic=False, internal_flow=False)
    module = codegen.load_variant(features, directory=tmp_path)
    (path,) = tmp_path.glob("variant_*.py")
    assert module.DERIVATION_HASH in path.read_text(encoding="utf-8")
    assert "c" not in module.PARAMS  # internal flow switched off symbolically
    n = len(module.STATES)
    p = {q: 2.0 for q in module.PARAMS}
    assert module.rhs(np.zeros(3), np.zeros((n, 3)), p).shape == (n, 3)
    # A preset comes from generated/, not from the cache.
    assert codegen.load_variant(PRESETS["static2d"], directory=tmp_path) is preset_module("static2d")


# ------------------------------------------------------------------ generated/rotation.py

def test_generated_rotation_is_the_derived_matrix_and_its_partials():
    """generated.rotation evaluates C (II.15) and dC/d(phi, theta, psi) of the derivation,
    for scalar and array angles; C is orthogonal (a rotation)."""
    from derivation.rotation_codegen import ANGLES, rotation_parts
    from generated import rotation

    parts = rotation_parts()
    matrices = [parts.C] + [m for _, m in parts.partials]
    exact = [sp.lambdify(ANGLES, m, "numpy") for m in matrices]
    rng = np.random.default_rng(20261220)
    angles = rng.uniform(-3.0, 3.0, size=(3, 16))
    stacked = rotation.rotation_partials(*angles)
    assert stacked.shape == (4, 3, 3, 16)
    for k in range(16):
        a = angles[:, k]
        scalar = rotation.rotation_partials(*a)
        assert scalar.shape == (4, 3, 3)
        for q, fn in enumerate(exact):
            # the same expressions evaluated the same way: equal to the last bit
            np.testing.assert_array_equal(scalar[q], np.asarray(fn(*a), dtype=float))
            np.testing.assert_array_equal(stacked[q, :, :, k], scalar[q])
        C = rotation.rotation(*a)
        np.testing.assert_allclose(C @ C.T, np.eye(3), atol=1e-15)


def test_state_index_is_the_order_of_states():
    for name in PRESETS:
        module = importlib.import_module(f"generated.{name}")
        assert module.STATE_INDEX == {state: i for i, state in enumerate(module.STATES)}


def test_a_module_no_preset_writes_is_reported_and_removed(tmp_path, capsys):
    # A preset removed or renamed in PRESETS leaves its generated module behind: the check names
    # it, `riser derive` removes it, and a hand-written file is named but never removed.
    tree = tmp_path / "generated"
    shutil.copytree(GENERATED, tree, ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(tree / "static3d.py", tree / "static4d.py")
    (tree / "notes.py").write_text("x = 1\n", encoding="utf-8")
    problems = generated_tree.check_variants(tree)
    assert [p_.split(":", 1)[0] for p_ in problems] == ["notes", "static4d"], problems
    assert "removes it" in problems[1] and "by hand" in problems[0]
    assert generated_tree.derive_main(check=True, out_dir=tree) == 1
    assert "static4d" in capsys.readouterr().out.splitlines()[-1]
    generated_tree.write_variants(tree)
    assert not (tree / "static4d.py").exists() and (tree / "notes.py").exists()
    assert generated_tree.check_variants(tree) == [generated_tree.extra_problems(tree)[0]]


def test_two_presets_of_one_model_are_refused(monkeypatch):
    # the second one's module was generated but never used: a scene gets the first (variant_name)
    monkeypatch.setitem(PRESETS, "planar_statics", Features(planar=True, rotary_inertia=False))
    with pytest.raises(ValueError, match="PRESETS: 'static2d' and 'planar_statics' are one model "
                                         r"\(planar static rod"):
        generated_tree.check_variants(Path("unused"))


def test_a_log_that_fails_does_not_leave_the_tree_half_written(tmp_path):
    # `riser derive | head -3`: the closed pipe failed the third "wrote" line, before the later
    # modules were written
    def closed_pipe(line):
        raise BrokenPipeError(32, "Broken pipe")

    tree = tmp_path / "generated"
    with pytest.raises(BrokenPipeError):
        generated_tree.write_variants(tree, log=closed_pipe)
    assert generated_tree.check_variants(tree) == []


def test_a_derivation_that_cannot_be_put_in_first_order_form_is_named(tmp_path, monkeypatch, capsys):
    # An edit that leaves a row without its own s-derivative (a singular system): the check says
    # which variants cannot be derived and checks the rest; `riser derive` writes nothing.
    tree = tmp_path / "generated"
    shutil.copytree(GENERATED, tree, ignore=shutil.ignore_patterns("__pycache__"))
    before = {p_.name: p_.read_bytes() for p_ in tree.glob("*.py")}
    from derivation import first_order

    real = first_order.build_system

    def singular_when_dynamic(features, name=None):
        if features.dynamic:
            raise ValueError("row T (II.103) has no dT/ds term")
        return real(features, name)

    monkeypatch.setattr(first_order, "build_system", singular_when_dynamic)
    assert generated_tree.derive_main(check=True, out_dir=tree) == 1
    lines = capsys.readouterr().out.splitlines()
    assert "static2d.py: ok" in lines[0] and "dynamic2d: cannot be derived: variant dynamic2d (planar dynamic rod" in lines[2]
    assert "fix the derivation of dynamic2d, dynamic3d" in lines[-1]
    with pytest.raises(ValueError, match=r"^variant dynamic2d \(planar dynamic rod.*\): row T \(II.103\) has no dT/ds"):
        generated_tree.write_variants(tree)
    assert {p_.name: p_.read_bytes() for p_ in tree.glob("*.py")} == before  # static2d, static3d not rewritten

