"""Scenes: loading and validation, the variant choice, the scene -> problem mapping, ``riser solve``.

All randomness is hypothesis with ``derandomize=True`` (or a seeded NumPy
generator).
"""
from __future__ import annotations

import io
import json
import math
import os
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analysis import (SceneError, build_problem, choose_features, current_speed, explain, load_scene, model_shape,
                      parse_scene, pressure_offset, segment_params, solve_scene, variant_module)
from analysis import ends, scene as scene_model, schema, sections
from analysis.boundary import boundary_conditions
from analysis.schema import REQUIRED
from analysis.initial_states import omega_from_angles
from derivation.features import variant_name
from examples import EXAMPLE_IDS, EXAMPLES, INVALID, SCENES
from riser import cli, cmd_solve

#: The example scenes and what the variant choice must make of them.
EXPECTED_SHAPES = {
    "steel_catenary_riser": dict(planar=True, bending=True, loads=("seabed", "strip"), internal_flow=False),
    "steel_catenary_riser_vessel_motion": dict(planar=True, bending=True, loads=("seabed", "strip"),
                                               internal_flow=False),
    "steel_catenary_riser_3000m": dict(planar=True, bending=True, loads=("seabed", "strip"), internal_flow=False),
    "steel_catenary_riser_regular_wave": dict(planar=True, bending=True, loads=("seabed", "strip"),
                                              internal_flow=False),
    "lazy_wave_jonswap": dict(planar=True, bending=True, loads=("seabed", "strip"), internal_flow=False),
    "lazy_wave": dict(planar=True, bending=True, loads=("seabed", "strip"), internal_flow=False),
    "chinese_lantern": dict(planar=False, torsion=True, loads=("strip",)),
    "top_tensioned_sheared_current": dict(planar=False, torsion=False, loads=("strip",)),
    "top_tensioned_small_wave": dict(planar=True, bending=True, loads=("strip",), internal_flow=False),
    "top_tensioned_regular_wave": dict(planar=True, bending=True, loads=("strip",), internal_flow=False),
    "euler_column": dict(planar=True, loads=("general",)),
    "euler_column_buckling": dict(planar=True, loads=("general",)),
    "greenhill_twisted_rod": dict(planar=False, torsion=True, loads=("general",)),
    "cantilever_pipe_conveying_fluid": dict(planar=True, internal_flow=True, loads=("general",)),
}


# ----------------------------------------------------------------------------
# helpers
# ----------------------------------------------------------------------------
def _one_line(message: str) -> None:
    assert message and "\n" not in message and "Traceback" not in message, message


def _toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)  # a TOML basic string for the characters scenes use
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(x)}" for k, x in v.items()) + " }"
    return "[" + ", ".join(_toml_value(x) for x in v) + "]"


def _is_tables(v) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def dump_toml(data: dict) -> str:
    """A small TOML writer for scene dictionaries (tables, arrays of tables, inline values)."""
    lines: list[str] = []

    def emit(table: dict, prefix: str) -> None:
        for k, v in table.items():
            if not isinstance(v, dict) and not _is_tables(v):
                lines.append(f"{k} = {_toml_value(v)}")
        for k, v in table.items():
            if isinstance(v, dict):
                lines.append(f"[{prefix}{k}]")
                emit(v, f"{prefix}{k}.")
            elif _is_tables(v):
                for item in v:
                    lines.append(f"[[{prefix}{k}]]")
                    emit(item, f"{prefix}{k}.")

    emit(data, "")
    return "\n".join(lines) + "\n"


def _raw(path: Path) -> dict:
    import tomllib

    return tomllib.loads(path.read_text(encoding="utf-8"))


def _key_at(path: tuple) -> schema.Key | None:
    """The schema Key of a path like ("segments", 0, "EA") (indices skipped); None for an array item."""
    if isinstance(path[-1], int):
        return None
    keys, key = schema.ROOT_KEYS, None
    for part in path:
        if isinstance(part, int):
            continue
        key = next((k for k in keys if k.name == part), None)
        if key is None:
            return None
        keys = key.keys
    return key


def _walk(data, prefix=()):
    """Every (path, value) in a parsed scene, tables included (array-of-table items by index)."""
    if isinstance(data, dict):
        for k, v in data.items():
            yield prefix + (k,), v
            yield from _walk(v, prefix + (k,))
    elif _is_tables(data):
        for i, item in enumerate(data):
            yield prefix + (i,), item
            yield from _walk(item, prefix + (i,))


def _get_parent(data, path):
    for part in path[:-1]:
        data = data[part]
    return data


def _solve_cli(argv):
    out, err = io.StringIO(), io.StringIO()
    code = cli.run(argv, out, err)
    return code, out.getvalue(), err.getvalue()


# ----------------------------------------------------------------------------
# the example scenes
# ----------------------------------------------------------------------------
def test_there_are_the_example_scenes():
    assert set(EXPECTED_SHAPES) == set(EXAMPLE_IDS)


@pytest.mark.parametrize("path", EXAMPLES, ids=EXAMPLE_IDS)
def test_example_scene_loads_and_chooses_the_expected_model(path):
    scene = load_scene(path)
    features, reasons = choose_features(scene)
    assert reasons and all(isinstance(r, str) and "\n" not in r for r in reasons)
    for name, value in EXPECTED_SHAPES[scene.name].items():
        assert getattr(features, name) == value, (name, features)


@pytest.mark.parametrize("path", EXAMPLES, ids=EXAMPLE_IDS)
def test_example_scene_maps_to_a_problem_with_n_conditions_and_every_parameter(path):
    scene = load_scene(path)
    features, _ = choose_features(scene)
    module = variant_module(features)
    setup = build_problem(scene, features, module)
    problem = setup.problem
    assert len(problem.bcs) == len(module.STATES) == model_shape(scene).n_states
    s_guess, w_guess = setup.guess
    assert w_guess.shape == (len(module.STATES), len(s_guess)) and np.all(np.isfinite(w_guess))
    for seg in problem.segments:
        assert set(module.PARAMS) <= set(seg.params)
        s = np.linspace(seg.s0, seg.s1, 5)
        values = seg.evaluate(s)
        for name in module.PARAMS:
            assert np.all(np.isfinite(np.broadcast_to(values[name], s.shape))), name
    # The guess satisfies the boundary conditions that fix a state exactly.
    for bc in problem.bcs:
        if bc.label.startswith(("x(", "y(", "z(", "s_star(")):
            assert abs(bc.residual(w_guess[:, 0], w_guess[:, -1])) <= 1e-9 * scene.length, bc.label  # round-off


@pytest.mark.parametrize("path", EXAMPLES, ids=EXAMPLE_IDS)
def test_explain_names_the_variant_and_the_states(path, capsys):
    scene = load_scene(path)
    features, _ = choose_features(scene)
    assert cli.main(["solve", str(path), "--explain"]) == 0
    text = capsys.readouterr().out
    assert f"variant: {variant_name(features)}" in text
    assert "states kept" in text and "switched off" in text and "end conditions" in text


def test_chinese_lantern_has_the_seeds_thirteen_conditions():
    """II.15: phi, theta, psi, x, y, z at both ends and s*(0) = 0."""
    scene = load_scene(SCENES / "chinese_lantern.toml")
    shape = model_shape(scene)
    conds = ends.end_conditions(scene, shape.planar, shape.cable, shape.torsion)
    kinds = sorted((c.end.which if c.end else "-", c.kind, c.component) for c in conds)
    expected = sorted([(w, "position", c) for w in ("bottom", "top") for c in "xyz"]
                      + [(w, "tangent", a) for w in ("bottom", "top") for a in ("phi", "theta")]
                      + [(w, "twist", "psi") for w in ("bottom", "top")] + [("-", "arc", "s_star")])
    assert kinds == expected


# ----------------------------------------------------------------------------
# invalid scenes
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("path", INVALID, ids=[p.stem for p in INVALID])
def test_invalid_scene_gives_its_one_line_message(path):
    expected = path.read_text(encoding="utf-8").splitlines()[1].split("expect: ", 1)[1]
    with pytest.raises(SceneError) as info:
        load_scene(path)
    _one_line(str(info.value))
    assert expected in str(info.value)
    assert str(info.value).startswith(str(path))


@pytest.mark.parametrize("path", INVALID, ids=[p.stem for p in INVALID])
def test_invalid_scene_through_the_cli_is_one_line_and_exit_2(path):
    code, out, err = _solve_cli(["solve", str(path)])
    assert code == 2 and out == ""
    _one_line(err.rstrip("\n"))
    assert err.startswith("riser: error: ")


def test_missing_file_is_a_scene_error():
    with pytest.raises(SceneError, match="no such scene file"):
        load_scene(SCENES / "does_not_exist.toml")


def test_unknown_key_suggests_the_closest():
    text = (SCENES / "euler_column.toml").read_text().replace("[ends.top]", "[ends.top]\norientaton = \"pinned\"")
    with pytest.raises(SceneError, match='ends.top.orientaton: unknown key; did you mean "orientation"'):
        parse_scene(text, "scene.toml")


@pytest.mark.parametrize("path", sorted((SCENES / "sweeps").glob("*.toml")), ids=lambda p: p.stem)
def test_a_sweep_file_given_as_a_scene_says_what_it_is(path):
    with pytest.raises(SceneError, match=r"base: this is a sweep file \(base, vary\), not a scene: run `riser sweep`"):
        load_scene(path)


@pytest.mark.parametrize("path", sorted((SCENES / "sweeps").glob("*.toml")), ids=lambda p: p.stem)
def test_riser_solve_on_a_sweep_file_solves_its_base_scene_and_says_so(path, tmp_path, capsys):
    """The commands that take a scene run a sweep file's base scene (with its patch), saying so on
    stderr in one line, and exit as for that scene."""
    import analysis
    from riser.cli import run

    out = io.StringIO()
    code = run(["solve", str(path), "--json", "--out", str(tmp_path)], out, io.StringIO())
    assert code == 0
    note = capsys.readouterr().err.strip().splitlines()
    sweep = analysis.load_sweep(path)
    assert note == [analysis.sweep_base_note(sweep, "riser solve")]
    assert json.loads(out.getvalue())["scene"] == sweep.base.name


def test_the_brief_example_message():
    text = (SCENES / "lazy_wave.toml").read_text().replace("EA = 6.0e8", "EA = -3.0", 2)
    with pytest.raises(SceneError) as info:
        parse_scene(text, "scene.toml")
    assert str(info.value) == "scene.toml: segments[0].EA: expected a positive number (N), got -3.0"


# ----------------------------------------------------------------------------
# property tests: corrupted scenes always give a one-line SceneError
# ----------------------------------------------------------------------------
BROKEN_SNIPPETS = ("= 1", "[broken", "key = ", 'name = "unterminated', "[[segments]", "x = [1, 2")


def _corrupt(data: st.DataObject, path: Path) -> str:
    """A corrupted version of a valid scene's text (each kind is certain to be invalid)."""
    kind = data.draw(st.sampled_from(["delete", "unknown", "type", "negate", "syntax"]), label="kind")
    if kind == "syntax":
        lines = path.read_text(encoding="utf-8").splitlines()
        at = data.draw(st.integers(0, len(lines)), label="line")
        return "\n".join(lines[:at] + [data.draw(st.sampled_from(BROKEN_SNIPPETS))] + lines[at:]) + "\n"
    raw = _raw(path)
    entries = list(_walk(raw))
    if kind == "delete":
        required = [p for p, _ in entries if (k := _key_at(p)) is not None and k.default is REQUIRED]
        target = data.draw(st.sampled_from(required), label="delete")
        del _get_parent(raw, target)[target[-1]]
    elif kind == "unknown":
        tables = [()] + [p for p, v in entries if isinstance(v, dict)]
        target = data.draw(st.sampled_from(tables), label="table")
        table = raw
        for part in target:
            table = table[part]
        name = data.draw(st.from_regex(r"zz_[a-z_]{1,12}", fullmatch=True), label="name")
        table[name] = data.draw(st.sampled_from([1.0, "text", True, [1, 2]]), label="value")
    elif kind == "type":
        target = data.draw(st.sampled_from([p for p, _ in entries]), label="retype")
        parent = _get_parent(raw, target)
        value = parent[target[-1]]
        if isinstance(value, str):
            parent[target[-1]] = [1, 2]      # no string key accepts a list
        elif isinstance(value, dict) or _is_tables(value):
            parent[target[-1]] = 3           # a table (or array of tables) turned into a number
        else:
            parent[target[-1]] = "oops"      # no number, flag or list accepts this string
    else:  # negate a quantity that must be positive (or >= 0, or a fraction)
        signed = [p for p, v in entries if isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0
                  and (k := _key_at(p)) is not None and k.rule in ("positive", "nonnegative", "fraction")]
        target = data.draw(st.sampled_from(signed), label="negate")
        parent = _get_parent(raw, target)
        parent[target[-1]] = -parent[target[-1]]
    return dump_toml(raw)


@settings(derandomize=True, deadline=None, max_examples=150, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_corrupted_scenes_give_a_one_line_scene_error(data):
    path = data.draw(st.sampled_from(EXAMPLES), label="scene")
    text = _corrupt(data, path)
    with pytest.raises(SceneError) as info:
        parse_scene(text, "corrupt.toml")
    _one_line(str(info.value))
    assert str(info.value).startswith("corrupt.toml: ")


@settings(derandomize=True, deadline=None, max_examples=40, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_corrupted_scenes_through_the_cli_exit_2_with_one_line(data):
    path = data.draw(st.sampled_from(EXAMPLES), label="scene")
    text = _corrupt(data, path)
    with tempfile.TemporaryDirectory() as tmp:
        file = Path(tmp) / "corrupt.toml"
        file.write_text(text, encoding="utf-8")
        code, out, err = _solve_cli(["solve", str(file), "--explain"])
    assert code == 2 and out == ""
    _one_line(err.rstrip("\n"))
    assert err.startswith(f"riser: error: {file}: ")


#: Bytes that no scene may contain: invalid UTF-8 (0xff, 0xfe, a lone continuation
#: byte 0x80, an overlong lead 0xc0) or control characters TOML forbids even in
#: comments and strings (NUL, SOH, ESC, DEL).
GARBAGE_BYTES = (b"\xff", b"\xfe", b"\x80", b"\xc0", b"\x00", b"\x01", b"\x1b", b"\x7f")


def _misspell(data: st.DataObject, path: Path) -> tuple[str, str]:
    """(text, the misspelt key): one key of a valid scene renamed by a typo that is no key of its table."""
    raw = _raw(path)
    entries = [(p, v) for p, v in _walk(raw) if isinstance(p[-1], str)]
    target, _ = data.draw(st.sampled_from(entries), label="key")
    name = target[-1]
    i = data.draw(st.integers(0, len(name) - 1), label="at")
    typo = data.draw(st.sampled_from(["swap", "drop", "double", "q"]), label="typo")
    if typo == "swap" and i + 1 < len(name):
        wrong = name[:i] + name[i + 1] + name[i] + name[i + 2:]
    elif typo == "drop" and len(name) > 1:
        wrong = name[:i] + name[i + 1:]
    elif typo == "double":
        wrong = name[:i] + name[i] + name[i:]
    else:
        wrong = name[:i] + "q" + name[i:]
    parent = _get_parent(raw, target)
    table = tuple(target[:-1])
    while table and isinstance(table[-1], int):
        table = table[:-1]                                 # an item of an array of tables
    holder = _key_at(table) if table else None
    siblings = {k.name for k in (holder.keys if holder is not None else schema.ROOT_KEYS)}
    from hypothesis import assume

    assume(wrong != name and wrong not in siblings and wrong not in parent and wrong.strip() == wrong and wrong)
    parent[wrong] = parent.pop(name)
    return dump_toml(raw), wrong


def _corrupt_bytes(data: st.DataObject, path: Path) -> tuple[bytes, str | None]:
    """(file bytes, the key the message must name or None): every corruption kind, garbage bytes included."""
    kind = data.draw(st.sampled_from(["text", "misspell", "garbage"]), label="family")
    if kind == "text":
        return _corrupt(data, path).encode("utf-8"), None
    if kind == "misspell":
        text, wrong = _misspell(data, path)
        return text.encode("utf-8"), wrong
    raw = path.read_bytes()
    at = data.draw(st.integers(0, len(raw)), label="byte")
    return raw[:at] + data.draw(st.sampled_from(GARBAGE_BYTES), label="garbage") + raw[at:], None


@settings(derandomize=True, deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_corrupted_scene_files_through_riser_solve_exit_2_with_one_line(data):
    """Deleted, unknown, misspelt, wrongly typed or negated keys, syntax errors and garbage
    bytes: ``riser solve`` (not only --explain) stops before solving, exit 2, one line."""
    path = data.draw(st.sampled_from(EXAMPLES), label="scene")
    content, key = _corrupt_bytes(data, path)
    with tempfile.TemporaryDirectory() as tmp:
        file = Path(tmp) / "corrupt.toml"
        file.write_bytes(content)
        code, out, err = _solve_cli(["solve", str(file), "--out", str(Path(tmp) / "out")])
        assert not (Path(tmp) / "out").exists()            # nothing solved, nothing written
    assert code == 2 and out == ""
    _one_line(err.rstrip("\n"))
    assert err.startswith(f"riser: error: {file}: ")
    if key is not None:
        assert f".{key}: unknown key" in err or f": {key}: unknown key" in err, err


def test_the_round_trip_writer_keeps_valid_scenes_valid():
    """The corruption tests rely on dump_toml: uncorrupted, it must give the same scene."""
    for path in EXAMPLES:
        again = parse_scene(dump_toml(_raw(path)), str(path))
        assert again == load_scene(path)


# ----------------------------------------------------------------------------
# the format's documentation
# ----------------------------------------------------------------------------
def test_readme_documents_every_key():
    readme = (SCENES / "README.md").read_text(encoding="utf-8")
    for path in schema.schema_paths():
        *tables, name = path.split(".")
        assert f"`{name}`" in readme or re.search(rf"`[^`]*\b{re.escape(name)}\b[^`]*`", readme), path
        if tables:
            header = ".".join(tables)
            assert header in readme, (path, header)


def _readme_key_tables(text: str) -> dict[str, dict[str, str]]:
    """The key tables of scenes/README.md: table path (``segments.damping``, ``ends.bottom`` ...) ->
    {key: its default column}, each table under the heading (or the paragraph) that names it."""
    tables: dict[str, dict[str, str]] = {}
    current: list[str] = []
    for line in text.splitlines():
        named = re.findall(r"`\[\[?([\w.]+)\]?\]`", line)
        if line.startswith("#") or (named and line.startswith("`[")):
            current = named
            continue
        row = re.match(r"\| ((?:`\w+`(?:, )?)+) \| [^|]* \| (.*?) \| (.*)", line)
        if row and current:
            # "Top only: ..." (the vessel offset) is a row of the top end's table alone
            for table in [c for c in current if not (row.group(3).startswith("Top only") and c != "ends.top")]:
                for key in re.findall(r"`(\w+)`", row.group(1)):
                    tables.setdefault(table, {})[key] = row.group(2).strip()
    return tables


def _literal(text: str):
    """A default column as a value when it is one literal (a number, true/false, a quoted word,
    an empty list), else None (a formula or words: not compared)."""
    text = text.strip("`")
    if text in ("true", "false"):
        return text == "true"
    if text == "[]":
        return ()
    if re.fullmatch(r'"\w+"', text):
        return text.strip('"')
    try:
        return float(text)
    except ValueError:
        return None


def _schema_table(path: str):
    keys = schema.ROOT_KEYS
    for name in path.split("."):
        keys = next(k for k in keys if k.name == name).keys
    return keys


def test_the_documented_keys_and_defaults_are_the_schemas():
    """Each key table of scenes/README.md lists exactly the keys analysis/schema.py accepts there, and
    a default written as one literal is the schema's."""
    documented = _readme_key_tables((SCENES / "README.md").read_text(encoding="utf-8"))
    for table, rows in documented.items():
        keys = {k.name: k for k in _schema_table(table)}
        assert set(rows) <= set(keys), (table, sorted(set(rows) - set(keys)))
        # the harmonics' own keys are documented in their row of the motion table
        assert set(keys) - set(rows) <= ({"dof", "amplitude", "period", "phase_deg"} if "harmonics" in table
                                         else set()), (table, sorted(set(keys) - set(rows)))
        for name, column in rows.items():
            value, default = _literal(column), keys[name].default
            if value is None or default is None or default is REQUIRED:
                continue
            assert value == (tuple(default) if isinstance(default, (tuple, list)) else default), (table, name, column)
    # every table of the format with keys of its own is documented (the harmonics' within the
    # motion tables; [ends] holds only the two end tables)
    for path in schema.schema_paths():
        head, _, name = path.rpartition(".")
        key = next(k for k in (_schema_table(head) if head else schema.ROOT_KEYS) if k.name == name)
        own = [k for k in key.keys if k.kind not in ("table", "tables")]
        if key.kind in ("table", "tables") and own and not path.endswith("harmonics"):
            assert path in documented, path


# ----------------------------------------------------------------------------
# section rigidities (App. A), end conditions, variant choice
# ----------------------------------------------------------------------------
def _part(**kw):
    base = dict(shape="annulus", E=207e9, G=80e9, density=7850.0, center=(0.0, 0.0))
    base.update(kw)
    return scene_model.SectionPart(**base)


def test_section_of_one_annulus_is_the_closed_form():
    D, d = 0.273, 0.2318
    props = sections.section_properties([_part(outer_diameter=D, inner_diameter=d)])
    I = math.pi * (D ** 4 - d ** 4) / 64
    assert props.EI_xi == pytest.approx(207e9 * I, rel=1e-12)  # round-off only
    assert props.EI_eta == pytest.approx(207e9 * I, rel=1e-12)  # the same sums: round-off only
    assert props.GI_p == pytest.approx(80e9 * 2 * I, rel=1e-12)  # likewise
    assert props.EA == pytest.approx(207e9 * math.pi * (D ** 2 - d ** 2) / 4, rel=1e-12)  # likewise
    assert props.mass_per_length == pytest.approx(7850 * math.pi * (D ** 2 - d ** 2) / 4, rel=1e-12)  # likewise


def test_section_principal_axes_of_an_offset_assembly():
    """Parallel-axis terms about the E-centroid; the principal product vanishes (A.16)."""
    from derivation.appendix_a import rotate_rigidities

    parts = [_part(outer_diameter=0.2, inner_diameter=0.1),
             _part(shape="rectangle", width=0.05, height=0.3, center=(0.25, 0.1), E=70e9)]
    props = sections.section_properties(parts)
    A1, A2 = math.pi * (0.2 ** 2 - 0.1 ** 2) / 4, 0.05 * 0.3
    XC = (207e9 * A1 * 0 + 70e9 * A2 * 0.25) / (207e9 * A1 + 70e9 * A2)
    YC = (70e9 * A2 * 0.1) / (207e9 * A1 + 70e9 * A2)
    I1 = math.pi * (0.2 ** 4 - 0.1 ** 4) / 64
    EIxx = 207e9 * (I1 + A1 * YC ** 2) + 70e9 * (0.05 * 0.3 ** 3 / 12 + A2 * (0.1 - YC) ** 2)
    EIyy = 207e9 * (I1 + A1 * XC ** 2) + 70e9 * (0.3 * 0.05 ** 3 / 12 + A2 * (0.25 - XC) ** 2)
    EIxy = 207e9 * A1 * XC * YC + 70e9 * A2 * (0.25 - XC) * (0.1 - YC)
    xi, eta, prod = rotate_rigidities(EIxx, EIyy, EIxy, props.angle)
    # two routes to the same numbers (principal values vs rotation at the angle): round-off
    assert float(xi) == pytest.approx(props.EI_xi, rel=1e-12)
    assert float(eta) == pytest.approx(props.EI_eta, rel=1e-12)
    assert abs(float(prod)) <= 1e-12 * props.EI_xi  # round-off of the principal angle
    assert props.EI_xi >= props.EI_eta


def _scene_text(**subs) -> str:
    """The Euler column with substitutions (old -> new text)."""
    text = (SCENES / "euler_column.toml").read_text(encoding="utf-8")
    for old, new in subs.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


def test_out_of_plane_end_makes_the_model_3d_with_13_conditions():
    scene = parse_scene(_scene_text(**{"[ends.top]\nx = 0.0\ny = \"free\"\nz = 0.0":
                                       "[ends.top]\nx = 0.5\ny = \"free\"\nz = 0.3"}))
    shape = model_shape(scene)
    assert not shape.planar
    assert any("ends.top.z = 0.3 m" in r for r in shape.reasons)


def test_over_specified_end_names_the_count_and_the_conflict():
    text = _scene_text(**{"force = [0.0, -36223.0, 0.0]": "force = [10.0, -36223.0, 0.0]"})
    with pytest.raises(SceneError) as info:
        parse_scene(text, "column.toml")
    msg = str(info.value)
    _one_line(msg)
    assert "ends: 8 conditions for the 7 unknowns" in msg and "over-specified: top F_x = 10 on the fixed x" in msg


def test_free_at_both_ends_is_rejected_as_undetermined():
    text = _scene_text(**{"[ends.bottom]\nx = 0.0": "[ends.bottom]\nx = \"free\"",
                          "[ends.top]\nx = 0.0": "[ends.top]\nx = \"free\""})
    with pytest.raises(SceneError, match="x is free at both ends"):
        parse_scene(text)


def test_cable_scene_gets_the_cable_model():
    text = (SCENES / "steel_catenary_riser.toml").read_text().replace("EI = 2.710e7", "EI = 0.0")
    scene = parse_scene(text)
    features, reasons = choose_features(scene)
    assert features.bending is False and features.planar
    assert model_shape(scene).states == ("T", "phi", "x", "y", "s_star")
    assert any("cable" in r for r in reasons)


def test_clamped_cable_is_rejected():
    text = (SCENES / "euler_column.toml").read_text().replace("EI = 3.4953e5", "EI = 0.0")
    text = text.replace('[ends.bottom]\nx = 0.0\ny = 0.0\nz = 0.0\norientation = "pinned"',
                        '[ends.bottom]\nx = 0.0\ny = 0.0\nz = 0.0\norientation = "clamped"\nphi_deg = 90.0\ntheta_deg = 0.0')
    with pytest.raises(SceneError, match="cannot be clamped"):
        parse_scene(text)


def test_internal_flow_only_when_c_is_not_zero():
    moving = load_scene(SCENES / "cantilever_pipe_conveying_fluid.toml")
    still = parse_scene((SCENES / "cantilever_pipe_conveying_fluid.toml").read_text()
                        .replace("flow_speed = 8.0", "flow_speed = 0.0"))
    assert choose_features(moving)[0].internal_flow and not choose_features(still)[0].internal_flow


def test_taper_switches_varying_rigidity_on_and_gives_the_slope():
    scene = parse_scene(_scene_text(**{"EI = 3.4953e5": "EI = [3.4953e5, 2.0e5]"}))
    features, _ = choose_features(scene)
    assert features.varying_rigidity
    module = variant_module(features)
    params = segment_params(scene, scene.segments[0], module, model_shape(scene))
    s = np.array([0.0, 5.0, 10.0])
    at = lambda v: np.broadcast_to(v(s) if callable(v) else v, s.shape)  # noqa: E731
    assert at(params["EI_eta_s"]) == pytest.approx((2.0e5 - 3.4953e5) / 10.0, rel=1e-12)  # round-off
    assert at(params["EI_eta"]) == pytest.approx([3.4953e5, 2.74765e5, 2.0e5], rel=1e-12)  # linear: round-off


# ----------------------------------------------------------------------------
# scene -> problem pieces
# ----------------------------------------------------------------------------
def test_current_profile_is_linear_in_depth_constant_beyond_and_zero_above_the_surface():
    scene = load_scene(SCENES / "top_tensioned_sheared_current.toml")
    h_w = scene.environment.h_w
    y = h_w - np.array([0.0, 25.0, 125.0, 1199.0, 1200.0, -5.0 + 0.0])
    y[-1] = h_w + 5.0  # above the surface
    speed, slope = current_speed(scene, y)
    # linear interpolation of the profile's points: exact up to round-off
    assert speed == pytest.approx([1.0, 0.95, 0.75, 0.1 + 0.2 / 700, 0.1, 0.0], rel=1e-12)
    # dU/dy = -dU/d(depth): between 0 and 50 m the speed drops 0.1 m/s
    assert slope[1] == pytest.approx(0.1 / 50.0, rel=1e-12)
    assert slope[-1] == 0.0


def test_omega_from_angles_matches_the_derivation():
    """The numeric Omega of the guess is II.18-II.20 of derivation.rotation (seeded random points)."""
    import sympy as sp

    from derivation import symbols as S
    from derivation.rotation import rate_from_rotation

    rng = np.random.default_rng(20240611)
    values = rng.uniform(-1.2, 1.2, size=(6, 7))
    ang, rates = sp.symbols("a b c", real=True), sp.symbols("d e f", real=True)
    rep = {S.phi.diff(S.s): rates[0], S.theta.diff(S.s): rates[1], S.psi.diff(S.s): rates[2]}
    expr = rate_from_rotation(S.s).xreplace(rep).xreplace({S.phi: ang[0], S.theta: ang[1], S.psi: ang[2]})
    ref_fn = sp.lambdify((*ang, *rates), expr, "numpy")
    ref = np.array([np.asarray(ref_fn(*values[:, k]), dtype=float).ravel() for k in range(values.shape[1])]).T
    assert np.max(np.abs(omega_from_angles(*values) - ref)) <= 1e-14  # round-off of O(1) trig products


@pytest.mark.parametrize("name", ["greenhill_twisted_rod", "cantilever_pipe_conveying_fluid",
                                  "top_tensioned_sheared_current"])
def test_force_and_moment_conditions_have_the_jacobian_of_their_residual(name):
    _check_condition_jacobians(load_scene(SCENES / f"{name}.toml"))


def _check_condition_jacobians(scene) -> None:
    """Every end condition's analytic Jacobian against central differences about a perturbed guess."""
    setup = build_problem(scene)
    s, w = setup.guess
    rng = np.random.default_rng(7)
    wa = w[:, 0] * (1 + 0.1 * rng.standard_normal(w.shape[0])) + 0.01 * rng.standard_normal(w.shape[0])
    wb = w[:, -1] * (1 + 0.1 * rng.standard_normal(w.shape[0])) + 0.01 * rng.standard_normal(w.shape[0])
    for bc in setup.problem.bcs:
        ga, gb = bc.jacobian(wa, wb)
        for i in range(len(wa)):
            for side, base, grad in (("a", wa, ga), ("b", wb, gb)):
                h = 1e-6 * (abs(base[i]) + 1e-3)
                e = np.zeros_like(base)
                e[i] = h
                args_p = (wa + e, wb) if side == "a" else (wa, wb + e)
                args_m = (wa - e, wb) if side == "a" else (wa, wb - e)
                fd = (bc.residual(*args_p) - bc.residual(*args_m)) / (2 * h)
                # central differences: truncation ~h^2, round-off ~eps*|g|/h; 1e-5 relative covers both
                assert fd == pytest.approx(grad[i], rel=1e-5, abs=1e-5 * (np.max(np.abs(grad)) + 1)), (bc.label, i)


def test_wall_tension_offset_is_II_91_2():
    scene = load_scene(SCENES / "steel_catenary_riser.toml")
    seg = scene.segments[0]
    y = 100.0
    env, con = scene.environment, scene.contents
    p_o = env.water_density * env.gravity * (env.h_w - y)
    p_i = con.density * env.gravity * (con.free_surface_elevation - y)
    A_o, A_i = math.pi * 0.273 ** 2 / 4, math.pi * 0.2318 ** 2 / 4
    # the same formula evaluated by hand: round-off
    assert float(pressure_offset(scene, seg, 0.5, y)) == pytest.approx(p_o * A_o - p_i * A_i, rel=1e-12)


def test_boundary_condition_count_matches_every_example_module():
    for path in EXAMPLES:
        scene = load_scene(path)
        features, _ = choose_features(scene)
        module = variant_module(features)
        assert len(boundary_conditions(scene, module, model_shape(scene))) == len(module.STATES)


def test_explain_text_lists_the_reasons():
    scene = load_scene(SCENES / "top_tensioned_sheared_current.toml")
    text = explain(scene)
    assert "current flows at 30 deg" in text and "torsion dropped" in text


# ----------------------------------------------------------------------------
# solving
# ----------------------------------------------------------------------------
@pytest.mark.parametrize("name", EXAMPLE_IDS)
def test_example_scene_solves(solved_scene, name):
    solution = solved_scene(name)
    assert solution.result.success, solution.summary["message"]
    summary = solution.summary
    scene = solution.setup.scene
    for end, spec in (("bottom", scene.bottom), ("top", scene.top)):
        for i, fixed in enumerate(spec.position):
            if fixed is not None:
                # the boundary condition holds to Newton's tolerance, far below 1e-8 of L
                assert summary["ends"][end]["position_m"][i] == pytest.approx(fixed, abs=1e-8 * scene.length)


def test_scr_touches_down_and_the_tension_is_least_on_the_seabed(solved_scene):
    summary = solved_scene("steel_catenary_riser").summary
    td = summary["touchdown"]
    assert td is not None and 0 < td["s"] < 1800.0
    # frictionless seabed: the grounded part carries the constant H; the least tension is
    # there or where the pipe bends up from it, within a bending length sqrt(EI/H) (9.4 m)
    # of the touchdown, and it is H to the solver's tolerance (1e-6 of the largest state)
    bending_length = math.sqrt(2.710e7 / td["T"])
    assert summary["min_effective_tension"]["s"] <= td["s"] + bending_length
    assert summary["min_effective_tension"]["value"] == pytest.approx(td["T"], abs=1e-6 * 1.29e6)
    # the hang-off carries the whole suspended weight: the maximum is at the top end
    assert summary["max_effective_tension"]["s"] == pytest.approx(1800.0, rel=1e-12)


def test_euler_column_deflection_is_the_elastica(solved_scene):
    """2 k / sqrt(P/EI) with P/P_cr = (2K(k)/pi)^2 at the mean compression P + wL/2 (scene comment)."""
    from scipy.optimize import brentq
    from scipy.special import ellipk

    prof = solved_scene("euler_column").profiles
    EI, L, w = 3.4953e5, 10.0, 11.71 * 9.80665
    P = 36223.0 + w * L / 2
    ratio = P / (math.pi ** 2 * EI / L ** 2)
    m = brentq(lambda m_: 2 * ellipk(m_) / math.pi - math.sqrt(ratio), 1e-9, 0.99)
    deflection = 2 * math.sqrt(m) / math.sqrt(P / EI)
    # The weight varies the compression along the column (the mean load is an
    # approximation, ~1e-4 here) and the tube stretches (T/EA ~ 1e-4): 2e-3.
    assert float(np.max(np.abs(prof["x"]))) == pytest.approx(deflection, rel=2e-3)


def test_a_nearly_tensionless_span_converges_to_the_beam_and_its_membrane_tension():
    """The Euler column's tube laid horizontal and pinned exactly its length apart under g = 1e-3 m/s^2
    (the scene's solver tol 1e-8): its sag 4.4e-6 m stretches it by ~5e-13, T ~ 1.5e-4 N.  Measured
    against that magnitude its round-off (1.8e-8 N) read as a relative error that no mesh removed (at
    tol 1e-6: 21 -> 8731 nodes, the mesh limit); against EA x STRAIN_RESOLUTION it converges on the
    first mesh."""
    from analysis import solve_scene
    from analysis.setup import STRAIN_RESOLUTION

    text = _scene_text(**{"[ends.top]\nx = 0.0\ny = \"free\"": "[ends.top]\nx = 10.0\ny = 0.0",
                          "force = [0.0, -36223.0, 0.0]   # N, 1.05 P_cr downwards\n": "",
                          "guess_bow = 2.0": "guess_bow = 0.0", 'medium = "air"': 'medium = "air"\ngravity = 1e-3'})
    sol = solve_scene(parse_scene(text, "light_span.toml"))
    assert sol.result.success, sol.result.message
    assert len(sol.result.mesh) < 100, len(sol.result.mesh)
    g, L, EI, EA = 1e-3, 10.0, 3.4953e5, 3.089e8
    w = 11.71 * g
    at = sol.at([0.5 * L])
    # the Euler-Bernoulli sag 5 w L^4 / (384 EI); the tension's stiffening (k L = sqrt(T/EI) L ~ 2e-4)
    # changes it by ~(kL)^2 / 10 ~ 4e-9, the extension by T/EA ~ 5e-13: 1e-6 is far above both and
    # the scene's solver tolerance (1e-8)
    assert -at["y"][0] == pytest.approx(5 * w * L ** 4 / (384 * EI), rel=1e-6)
    # the membrane tension of that sag: T = EA / (2 L) int y'^2 = EA 17 w^2 L^6 / (2 x 35 x 576 EI^2),
    # resolved to the scene's tol x EA x STRAIN_RESOLUTION = 1e-8 x 31 N absolute (2e-3 of its 1.46e-4 N)
    membrane = EA * 17 * w ** 2 * L ** 6 / (2 * 35 * 576 * EI ** 2)
    assert at["T"][0] == pytest.approx(membrane, abs=sol.setup.scene.solver.tol * EA * STRAIN_RESOLUTION)


@pytest.mark.parametrize("a", [10.001, 10.0])
def test_horizontal_pinned_span_under_its_weight_is_the_tensioned_beam(a):
    """The Euler column's tube laid horizontal, pinned at both ends a = 10.001 m apart (a free span),
    and exactly its length apart (10 m: no tension at all in the straight guess).

    Its straight guess has phi = 0 at every point, so phi's state scale fell to the
    absolute floor 1e-12 rad and Newton stopped at its first iteration with a
    'singular Jacobian' (the same span tilted by 1 deg solved).  At a = L the sag is set
    by the stretch it causes (cubic in the sag): from the chord's stretch alone, T = 0,
    Newton did not converge and the loads had to be followed up from a thousandth
    (analysis.statics.continue_in_loads); the straight guess's tension is now the shallow
    parabola's (analysis.guess.sagged_chord_tension), from which Newton converges.  Reference: the
    pinned-pinned beam under a uniform load q with the axial force N set by the
    stretch, v = q/(N k^2) (cosh k(x - a/2)/cosh(k a/2) - 1) + q x (a - x)/(2 N),
    k^2 = N/EI, N = EA (arc length / L - 1), solved for N independently here.
    """
    from scipy.optimize import brentq
    from analysis import solve_scene

    text = _scene_text(**{"[ends.top]\nx = 0.0\ny = \"free\"": f"[ends.top]\nx = {a!r}\ny = 0.0",
                          "force = [0.0, -36223.0, 0.0]   # N, 1.05 P_cr downwards\n": "",
                          "guess_bow = 2.0": "guess_bow = 0.0"})
    solution = solve_scene(parse_scene(text, "span.toml"))
    assert solution.result.success, solution.result.message
    EA, EI, L, q = 3.089e8, 3.4953e5, 10.0, 11.71 * 9.80665
    x = np.linspace(0.0, a, 20001)

    def sag(N: float) -> np.ndarray:
        k = math.sqrt(N / EI)
        return q / (N * k * k) * (np.cosh(k * (x - a / 2)) / math.cosh(k * a / 2) - 1) + q * x * (a - x) / (2 * N)

    def stretch_miss(N: float) -> float:
        slope = np.gradient(sag(N), x)
        return EA * (np.trapezoid(np.sqrt(1 + slope ** 2), x) / L - 1) - N

    N = brentq(stretch_miss, 1e3, 1e6)
    midspan = float(sag(N)[x.size // 2])
    # The closed form is the moderate-rotation beam (slopes 0.3 deg: terms of order
    # slope^2 ~ 3e-5 dropped) on a 20001-point quadrature: 1e-3 is far above both
    # and far below the 1e-12-rad failure it guards.
    assert -float(np.min(solution.profiles["y"])) == pytest.approx(midspan, rel=1e-3)
    assert solution.summary["ends"]["bottom"]["T_N"] == pytest.approx(N, rel=1e-3)
    assert not solution.summary["load_continuation"]


def test_discharging_flow_reduces_the_cantilever_sag_by_k2l2_over_18(solved_scene):
    from analysis import solve_scene

    with_flow = solved_scene("cantilever_pipe_conveying_fluid")
    still = solve_scene(parse_scene((SCENES / "cantilever_pipe_conveying_fluid.toml").read_text()
                                    .replace("flow_speed = 8.0", "flow_speed = 0.0")))
    A_i = math.pi * 0.044 ** 2 / 4
    head = 1000.0 * 9.80665 * (0.0 - with_flow.profiles["y"][-1])  # p_i' at the sagged outlet (h_i = 0)
    # P(L) = 0 at the open outlet: T = -(p_i' + rho_i c^2) A_i, to Newton's tolerance: 1e-7
    assert with_flow.profiles["T"][-1] == pytest.approx(-(head + 1000.0 * 64.0) * A_i, rel=1e-7)
    change = 1 - with_flow.profiles["y"][-1] / still.profiles["y"][-1]
    k2 = 1000.0 * 64.0 * math.pi * 0.044 ** 2 / 4 / 2.52e4
    # linear theory; the slope reaches 0.5 deg and T varies with the weight along
    # the (sagging) pipe, both ~1e-2 of the change: 5 %
    assert change == pytest.approx(k2 * 3.0 ** 2 / 18, rel=0.05)


def test_greenhill_torque_turns_the_deflection_out_of_the_plane(solved_scene):
    prof = solved_scene("greenhill_twisted_rod").profiles
    assert abs(prof["z"][-1]) > 0.1 * abs(prof["x"][-1])  # not a planar bend
    # the torque is carried as twist: GI_p Omega^zeta = M . zeta at the free end
    tilt = math.radians(solved_scene("greenhill_twisted_rod").summary["ends"]["top"]["from_vertical_deg"])
    # M . zeta with zeta_y = cos(tilt); the end condition holds to Newton's tolerance: 1e-7
    assert prof["torque"][-1] == pytest.approx(10.0 * math.cos(tilt), rel=1e-7)


@pytest.mark.parametrize("name", ["top_tensioned_sheared_current", "steel_catenary_riser"])
def test_the_shape_plot_shows_the_out_of_plane_deflection_on_its_own_scale(solved_scene, name):
    """In 3-D, z-y has an axis of its own: the TTR's 6 m of z fill it (on the x axis of a 3-D catenary
    a few metres of z beside a kilometre of x were a flat line); a planar scene (the SCR) has none."""
    from analysis.output import _figure, shape_panel

    solution = solved_scene(name)
    ax = _figure().subplots()
    side = shape_panel(ax, solution.setup, solution.profiles)
    if solution.setup.shape.planar:
        assert side is None and ax.get_xlabel() == "horizontal position x [m]"
        return
    z = solution.profiles["z"]
    lo, hi = side.get_xlim()
    # matplotlib's autoscale margin is 5 % a side: the data span at least 80 % of the axis
    assert lo <= z.min() and z.max() <= hi and (z.max() - z.min()) >= 0.8 * (hi - lo)


def test_cli_solve_writes_the_files_and_prints_the_summary(tmp_path, capsys):
    code = cli.main(["solve", str(SCENES / "euler_column.toml"), "--out", str(tmp_path)])
    out, err = capsys.readouterr()  # progress goes to sys.stderr
    assert code == 0, err
    assert "max bending moment" in out and "min effective tension" in out
    assert (tmp_path / "profiles.csv").read_text().startswith("s (m),s_star (m),x (m)")
    assert (tmp_path / "profiles.png").stat().st_size > 1000
    assert "mesh" in err  # progress lines


def test_cli_solve_json_prints_only_json(tmp_path):
    code, out, err = _solve_cli(["solve", str(SCENES / "euler_column.toml"), "--json", "--out", str(tmp_path)])
    assert code == 0, err
    summary = json.loads(out)
    assert summary["success"] and summary["variant"].startswith("variant_")
    assert {"ends", "max_curvature", "max_bending_moment", "min_effective_tension", "n_nodes", "residual",
            "wall_time_s"} <= set(summary)


def test_cli_solver_failure_exits_1_with_status_message_and_residual(tmp_path):
    text = (SCENES / "steel_catenary_riser.toml").read_text().replace("order = 6", "order = 6\nmax_nodes = 25")
    scene_file = tmp_path / "limited.toml"
    scene_file.write_text(text)
    code, out, err = _solve_cli(["solve", str(scene_file), "--out", str(tmp_path / "out")])
    assert code == 1
    assert "FAILED (status" in out and "residual" in out


@pytest.mark.parametrize("k, top_x, surface_current", [(1e7, 1250.0, 0.2), (1e7, 1250.0, 1.0), (1e7, 1350.0, 0.6)])
def test_a_light_line_in_current_on_a_stiff_seabed_solves_by_the_seabed_continuation(k, top_x, surface_current):
    """A polyester line in a sheared current on a stiff seabed: Newton from the catenary guess fails
    at the touchdown, and with the continuation's steps at 1e-4 the last step to the full stiffness
    failed too (these three among 5 of 12 such scenes), its mesh not resolving the contact's
    boundary layer sqrt(T / k) (7 cm); with the steps at the scene's tolerance each solves."""
    from analysis import parse_scene, solve_scene
    from examples import POLYESTER_LINE

    current = f"[environment.current]\nprofile = [[0.0, {surface_current!r}], [1000.0, {0.4 * surface_current!r}]]\n"
    solution = solve_scene(parse_scene(POLYESTER_LINE.format(k=k, top_x=top_x, extra=current), "line.toml"))
    assert solution.result.success, solution.result.message
    assert solution.summary["seabed_continuation"][-1] == 1.0


def test_a_mooring_legs_seabed_continuation_stays_in_tension():
    """A chain-wire-chain leg whose fairlead is 1575 m out: Newton from the guess fails there (only in
    a window about 0.05 m wide), and the seabed continuation's step from 1e-3 k to 4e-3 k jumped to the
    straight line squeezed to its chord (T = -40 MN, "converged" with the compression warning); the
    step refused, the path stays in tension and ends at the solution Newton reaches from the neighbour
    1 m closer (its fairlead tension 272.2 kN)."""
    from analysis import parse_scene, solve_scene
    from examples import CHAIN_WIRE_CHAIN

    near = solve_scene(parse_scene(CHAIN_WIRE_CHAIN.format(top_x=1574.0), "leg.toml"))
    leg = parse_scene(CHAIN_WIRE_CHAIN.format(top_x=1575.0), "leg.toml")
    alone, continued = solve_scene(leg), solve_scene(leg, start=near)
    assert alone.result.success and alone.summary["seabed_continuation"][-1] == 1.0, alone.result.message
    assert not any("compression" in w for w in alone.summary["warnings"]), alone.summary["warnings"]
    top = alone.summary["ends"]["top"]["T_N"]
    # both solve one problem to the scene's tolerance, 1e-6 of the state scales (T ~ 0.3 MN): 1e-5
    # leaves room for the two meshes; the compressed branch is 150 times the tension off
    assert top == pytest.approx(continued.summary["ends"]["top"]["T_N"], rel=1e-5)
    assert top > 0.0


def test_a_stiff_seabed_is_reached_by_continuation_in_its_stiffness(tmp_path):
    """The SCR on a seabed 300 times stiffer (k = 3e7 N/m^2, penetration 0.2 mm): Newton from the
    catenary guess failed ('the line search failed at iteration 6'); following k up from 1e-3 k solves
    it, and the touchdown agrees with the k = 1e7 solution (which Newton reaches directly) to within
    the rigid-seabed shift of the contact zone (measured 0.14 m of 540 m)."""
    from analysis import solve_scene
    base = (SCENES / "steel_catenary_riser.toml").read_text()
    assert "stiffness = 1.0e5" in base

    def touchdown(k: str, name: str):
        path = tmp_path / f"{name}.toml"
        path.write_text(base.replace("stiffness = 1.0e5", f"stiffness = {k}"))
        return solve_scene(load_scene(path))

    stiff, softer = touchdown("3.0e7", "stiff"), touchdown("1.0e7", "softer")
    assert stiff.result.success, stiff.result.message
    assert stiff.summary["seabed_continuation"] and stiff.summary["seabed_continuation"][-1] == 1.0
    assert softer.result.success and not softer.summary["seabed_continuation"]
    s_stiff, s_soft = stiff.summary["touchdown"]["s"], softer.summary["touchdown"]["s"]
    assert abs(s_stiff - s_soft) < 0.5, (s_stiff, s_soft)


def test_a_current_read_at_a_known_shape_is_a_smooth_load(tmp_path):
    """The lazy wave in a sheared current, tol 1e-6: with y(s) of the known shape interpolated
    linearly the current had a kink at every node and the mesh grew to 1706 nodes (measured);
    with the C2 spline it needs 396.  The touchdown agrees with a tol-1e-8 solve."""
    from analysis import solve_scene
    base = (SCENES / "lazy_wave.toml").read_text()
    current = "[environment.current]\ndirection_deg = 0.0\nprofile = [[0.0, 1.0], [500.0, 0.5], [1000.0, 0.2]]\n\n"
    path = tmp_path / "lazy_wave_current.toml"
    path.write_text(base.replace("[environment.seabed]", current + "[environment.seabed]"))
    scene = load_scene(path)
    loose, tight = solve_scene(scene), solve_scene(scene, tol=1e-8)
    assert loose.result.success and tight.result.success, (loose.result.message, tight.result.message)
    assert loose.result.n_nodes < 800, loose.result.n_nodes
    assert abs(loose.summary["touchdown"]["s"] - tight.summary["touchdown"]["s"]) < 1e-3


# ----------------------------------------------------------------------------
# property test: random valid scenes solve or fail with a stated reason
# ----------------------------------------------------------------------------
def _random_scene(L, chord_fraction, angle_deg, EA, EI, mass, D, bore_fraction) -> str:
    dx = chord_fraction * L * math.cos(math.radians(angle_deg))
    dy = chord_fraction * L * math.sin(math.radians(angle_deg))
    return f"""
[riser]
name = "random"
[[segments]]
length = {L!r}
EA = {EA!r}
EI = {EI!r}
outer_diameter = {D!r}
inner_diameter = {bore_fraction * D!r}
mass_per_length = {mass!r}
[environment]
water_depth = 10000.0
[ends.bottom]
orientation = "pinned"
[ends.top]
x = {dx!r}
y = {dy!r}
z = 0.0
orientation = "pinned"
[solver]
max_nodes = 4000
"""


@settings(derandomize=True, deadline=None, max_examples=20, suppress_health_check=[HealthCheck.too_slow])
@given(L=st.floats(100.0, 2000.0), chord_fraction=st.floats(0.5, 0.95), angle_deg=st.floats(10.0, 80.0),
       EA=st.floats(1e8, 1e10), EI=st.floats(1e3, 1e8), mass=st.floats(20.0, 300.0), D=st.floats(0.1, 0.5),
       bore_fraction=st.floats(0.5, 0.9))
def test_random_valid_scenes_solve_or_fail_with_a_stated_reason(L, chord_fraction, angle_deg, EA, EI, mass, D,
                                                                bore_fraction):
    from analysis import solve_scene

    scene = parse_scene(_random_scene(L, chord_fraction, angle_deg, EA, EI, mass, D, bore_fraction), "random.toml")
    solution = solve_scene(scene)
    summary = solution.summary
    assert summary["status"] in (0, 1, 2, 3, 4) and summary["message"]
    if summary["success"]:
        top = summary["ends"]["top"]["position_m"]
        # boundary conditions hold to Newton's tolerance (far below 1e-8 of L)
        assert top[0] == pytest.approx(scene.top.position[0], abs=1e-8 * L)
        assert top[1] == pytest.approx(scene.top.position[1], abs=1e-8 * L)


# ----------------------------------------------------------------------------
# property test: random valid scenes with offsets, current and weights, through riser solve
# ----------------------------------------------------------------------------
def _random_riser_scene(L, chord_fraction, angle_deg, EA, EI, mass, D, offset_fraction, current, shear,
                        buoyant) -> str:
    dx = chord_fraction * L * math.cos(math.radians(angle_deg))
    dy = chord_fraction * L * math.sin(math.radians(angle_deg))
    depth = dy + 50.0
    lower = L * 0.5
    buoyancy = f"""
[segments.buoyancy]
outer_diameter = {2.5 * D!r}
mass_per_length = {0.3 * mass!r}
coverage = 0.5
""" if buoyant else ""
    current_table = f"""
[environment.current]
profile = [[0.0, {current!r}], [{depth!r}, {current * (1.0 - shear)!r}]]
""" if current > 0 else ""
    return f"""
[riser]
name = "random"
[[segments]]
length = {lower!r}
EA = {EA!r}
EI = {EI!r}
outer_diameter = {D!r}
mass_per_length = {mass!r}
[[segments]]
length = {L - lower!r}
EA = {EA!r}
EI = {EI!r}
outer_diameter = {D!r}
mass_per_length = {mass!r}
{buoyancy}
[environment]
water_depth = {depth!r}
{current_table}
[ends.bottom]
orientation = "pinned"
[ends.top]
x = {dx!r}
y = {dy!r}
z = 0.0
vessel_offset = [{offset_fraction * dx!r}, 0.0]
orientation = "pinned"
[solver]
max_nodes = 3000
[solver.output]
csv = false
plot = false
"""


@settings(derandomize=True, deadline=None, max_examples=12, suppress_health_check=[HealthCheck.too_slow])
@given(L=st.floats(200.0, 2000.0), chord_fraction=st.floats(0.5, 0.9), angle_deg=st.floats(20.0, 70.0),
       EA=st.floats(1e8, 1e10), EI=st.floats(1e3, 1e7), mass=st.floats(30.0, 300.0), D=st.floats(0.1, 0.4),
       offset_fraction=st.floats(-0.1, 0.1), current=st.sampled_from([0.0, 0.3, 1.0]),
       shear=st.floats(0.0, 0.9), buoyant=st.booleans())
def test_random_scenes_with_offsets_current_and_buoyancy_solve_or_say_why(L, chord_fraction, angle_deg, EA, EI,
                                                                         mass, D, offset_fraction, current, shear,
                                                                         buoyant):
    """Through ``riser solve --json``: exit 0 (solved) or 1 (failed, with the solver's
    status and message), never 2 (the scene is valid) and never a traceback."""
    text = _random_riser_scene(L, chord_fraction, angle_deg, EA, EI, mass, D, offset_fraction, current, shear,
                               buoyant)
    with tempfile.TemporaryDirectory() as tmp:
        file = Path(tmp) / "random.toml"
        file.write_text(text, encoding="utf-8")
        code, out, err = _solve_cli(["solve", str(file), "--json", "--out", tmp])
    assert code in (0, 1), err
    summary = json.loads(out)
    assert summary["success"] == (code == 0)
    assert summary["status"] in (0, 1, 2, 3, 4) and summary["message"].strip()
    if code == 0:
        scene = parse_scene(text, "random.toml")
        top = summary["ends"]["top"]["position_m"]
        # the fixed top (vessel offset included) holds to Newton's tolerance, far below 1e-8 L
        assert top[0] == pytest.approx(scene.top.position[0], abs=1e-8 * L)
        assert top[1] == pytest.approx(scene.top.position[1], abs=1e-8 * L)
    else:
        assert summary["residual"] is None or math.isfinite(summary["residual"])


def test_no_plot_writes_no_png_and_a_second_run_says_what_it_replaced(tmp_path):
    argv = ["solve", str(SCENES / "euler_column.toml"), "--no-plot", "--out", str(tmp_path)]
    code, out, err = _solve_cli(argv)
    assert code == 0, err
    assert not (tmp_path / "profiles.png").exists()
    assert "replacing" not in out
    (tmp_path / "modes.json").write_text("{}")           # a file of an earlier riser modes run
    code, out, err = _solve_cli(argv)
    assert code == 0, err
    wrote = next(line for line in out.splitlines() if line.startswith("wrote "))
    assert "(replacing those of an earlier run: profiles.csv, summary.json)" in wrote
    assert wrote.endswith("left from an earlier run: modes.json")


def test_profile_prints_every_stage_and_a_total_that_adds_up(tmp_path, capsys):
    code = cli.main(["solve", str(SCENES / "euler_column.toml"), "--json", "--profile", "--out", str(tmp_path)])
    out, err = capsys.readouterr()        # the profile goes to sys.stderr, beside the progress
    assert code == 0, err
    json.loads(out)                                        # stdout stays pure JSON
    rows = [line.split(None, 3) for line in err.splitlines() if line.startswith("profile:")]
    names = [r[3] for r in rows]
    for stage in ("read the scene", "solve", "write csv", "write plot", "write json", "total"):
        assert any(n.startswith(stage) for n in names), names
    seconds = [float(r[1]) for r in rows]
    # each row is printed to 1 ms; the total is their sum before rounding
    assert seconds[-1] == pytest.approx(sum(seconds[:-1]), abs=1e-3 * len(seconds))


#: What a statics solve without plots does without: SciPy's optimisers, interpolators and special
#: functions (the guesses' roots and the loads' spline are the project's own, solvers.roots and
#: solvers.spline), its sparse matrices (a banded LU solves every example; SuperLU is for conditions
#: that couple both ends), the continuation machinery, the printed summary (--json), and matplotlib
#: (a third of a second the --no-plot user never asked for).
NOT_FOR_A_SOLVE = ("scipy.optimize", "scipy.interpolate", "scipy.special", "scipy.sparse", "solvers.continuation",
                   "analysis.continuation", "analysis.summaries", "matplotlib")


def test_a_solve_without_plots_imports_only_what_it_needs(tmp_path):
    """Every single-solve example, solved one after the other in one fresh interpreter."""
    import subprocess
    import sys

    from analysis import variant_module

    singles = [path for path in EXAMPLES if load_scene(path).continuation is None]
    for path in singles:
        variant_module(choose_features(load_scene(path))[0])   # an on-demand variant derived here, if new
    runs = [["solve", str(path), "--json", "--no-plot", "--out", str(tmp_path / path.stem)] for path in singles]
    script = ("import json, os, sys; from riser import cli; "
              f"codes = [cli.main(argv) for argv in {runs!r}]; "
              f"print(json.dumps([codes, [m for m in {NOT_FOR_A_SOLVE!r} if m in sys.modules], "
              "os.environ.get('OPENBLAS_NUM_THREADS')]), file=sys.stderr)")
    env = {k: v for k, v in os.environ.items() if k not in cmd_solve.BLAS_THREAD_VARIABLES}
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=False, env=env)
    assert done.returncode == 0, done.stderr
    codes, imported, threads = json.loads(done.stderr.strip().splitlines()[-1])
    assert codes == [0] * len(singles)
    assert imported == []
    assert threads == "1"          # asked for before NumPy was loaded


def test_a_solve_asks_for_one_blas_thread_unless_the_user_chose_or_numpy_is_loaded():
    environ: dict = {}
    assert cmd_solve.one_blas_thread(environ, {}) and environ == {"OPENBLAS_NUM_THREADS": "1"}
    for chosen in ({"OPENBLAS_NUM_THREADS": "4"}, {"GOTO_NUM_THREADS": "2"}, {"OMP_NUM_THREADS": "3"}):
        environ = dict(chosen)
        assert not cmd_solve.one_blas_thread(environ, {}) and environ == chosen
    environ = {}
    assert not cmd_solve.one_blas_thread(environ, {"numpy": np}) and environ == {}


def test_the_solution_at_any_s_is_its_polynomial_not_the_output_grid(solved_scene):
    solution = solved_scene("steel_catenary_riser")
    prof = solution.profiles
    # at the output points it is what profiles.csv holds (the same evaluation: 1e-12 of the value)
    at = solution.at(prof["s"])
    for name in ("x", "y", "T", "curvature"):
        np.testing.assert_allclose(at[name], prof[name], rtol=1e-12, atol=1e-12 * np.max(np.abs(prof[name])))
    # between two output points it is not their linear interpolation: the riser is curved there
    s = 0.5 * (prof["s"][200] + prof["s"][201])
    y = float(solution.at(s)["y"][0])
    chord = 0.5 * (prof["y"][200] + prof["y"][201])
    assert y != pytest.approx(chord, abs=1e-9)
    assert float(solution.at([s])["y"][0]) == y


@pytest.mark.parametrize("s", [-1.0, 1800.5, 5000.0, math.nan])
def test_the_solution_is_not_read_beyond_the_riser(solved_scene, s):
    """An s outside 0 <= s <= L is an error naming it, not the polynomials' extrapolation (which put
    the steel catenary's s = 5000 m at x = 3.3e7 m)."""
    solution = solved_scene("steel_catenary_riser")
    with pytest.raises(ValueError, match=r"outside the riser; expected 0 <= s <= 1800 m"):
        solution.at([100.0, s])
    assert solution.at([0.0, 1800.0])["s"].tolist() == [0.0, 1800.0]


@pytest.mark.parametrize("analyse", ["solve_scene", "scene_modes", "simulate_scene"])
@pytest.mark.parametrize("value", [str(SCENES / "steel_catenary_riser.toml"), None])
def test_an_analysis_of_something_not_a_scene_says_so(analyse, value):
    """A path (or None) where the Scene belongs: one line naming the function and the type, with the
    way to read a path, not an AttributeError from inside the set-up."""
    import analysis

    with pytest.raises(TypeError, match=rf"^{analyse}: expected a Scene") as caught:
        getattr(analysis, analyse)(value)
    assert "\n" not in str(caught.value)
    assert ("analysis.load_scene(path)" in str(caught.value)) == isinstance(value, str)


#: A cable hanging from a pinned top in air, its bottom end free: ``{force}`` on the bottom end.
HANGING_CABLE = """
[riser]
name = "hanging_cable"
[[segments]]
length = 50.0
EA = 1.0e10
EI = 0.0
outer_diameter = 0.02
mass_per_length = 5.0
[environment]
medium = "air"
[ends]
bottom = {{ x = "free", y = "free", z = "free", force = {force} }}
top = {{ x = 0.0, y = 50.0, z = 0.0 }}
"""


def test_a_cable_slack_at_a_free_end_is_refused_in_one_line():
    """With nothing on its free end a hanging cable has T = 0 there, where its equations divide by T
    (the solve failed with a residual "not finite at the initial guess" and NumPy's invalid-value
    warnings); with a weight on that end it hangs straight: T = F + m g L at the top."""
    with pytest.raises(SceneError, match=r"ends.bottom.force: a cable \(EI = 0 on every segment\) with an end free "
                                         r"in every direction and no force on it is slack there \(T = 0\)"):
        parse_scene(HANGING_CABLE.format(force="[0.0, 0.0, 0.0]"), "hanging_cable.toml")
    solution = solve_scene(parse_scene(HANGING_CABLE.format(force="[0.0, -10.0, 0.0]"), "hanging_cable.toml"))
    assert solution.result.success, solution.result.message
    # the solver's tolerance (1e-6 of the state scales) on the straight line's end tension
    assert solution.summary["ends"]["top"]["T_N"] == pytest.approx(10.0 + 5.0 * 9.80665 * 50.0, rel=1e-6)


def test_the_printed_summary_gives_the_largest_tension_where_it_is(solved_scene):
    """The lazy wave's largest effective tension is not at either end but at the foot of its buoyancy
    section (s = 1300 m), which the touchdown segment hangs from: the summary prints it, as its JSON
    has it, and it exceeds the top's (the line a reader would otherwise take for the largest)."""
    from analysis import format_summary

    summary = solved_scene("lazy_wave").summary
    top, largest = summary["ends"]["top"]["T_N"], summary["max_effective_tension"]
    assert largest["value"] > 1.5 * top
    # the buoyancy section's foot, to the placement of the bounded maximisation on the polynomials
    assert largest["s"] == pytest.approx(1300.0, abs=1e-6)
    lines = [ln for ln in format_summary(summary).splitlines() if "max effective tension" in ln]
    assert lines == [f"  max effective tension {largest['value'] / 1e3:.4g} kN at s = {largest['s']:.2f} m "
                     f"(y = {largest['y']:.2f} m)"]


@pytest.mark.parametrize("table, value", [("solver", 10.0), ("solver", 1.0), ("dynamics", 1.0)])
def test_a_tolerance_of_one_or_more_is_refused_naming_the_key(table, value):
    """A relative tolerance of 1 accepts an error the size of the states themselves (the SCR at
    solver.tol = 10 'converged' with an estimate of 2.07 on 18 nodes): one line naming the key."""
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    text = text.replace("tol = 1e-6", f"tol = {value}") if table == "solver" else text + f"\n[dynamics]\ntol = {value}\n"
    with pytest.raises(SceneError, match=rf"{table}\.tol: expected a number in \(0, 1\)") as err:
        parse_scene(text, "tol.toml")
    assert "\n" not in str(err.value)


def test_cli_solve_refuses_a_tolerance_of_one_or_more(tmp_path, capsys):
    code = cli.main(["solve", str(SCENES / "euler_column.toml"), "--tol", "10", "--out", str(tmp_path)])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert "argument --tol: expected a number in (0, 1)" in err and err.count("\n") == 1


@pytest.mark.parametrize("coordinate, value, advice", [
    ("z", 5.0, "move ends.top.z (and any reference_point) by -5 m"),
    ("x", -20.0, "move ends.top.x (and any reference_point) by +20 m"),
    ("y", 3.0, "give environment.bottom_height_above_seabed = 3 and subtract 3 from ends.top.y"),
])
def test_an_anchor_off_the_origin_is_refused_with_the_shift_that_puts_it_there(coordinate, value, advice):
    """An anchor given at its own coordinates (out of the x-y plane, say): the origin is the bottom end
    (seed II.2), and the one-line error says how to move the scene onto it."""
    text = (SCENES / "steel_catenary_riser.toml").read_text(encoding="utf-8")
    old = "x = 0.0\ny = 0.0\nz = 0.0"
    assert old in text
    text = text.replace(old, old.replace(f"{coordinate} = 0.0", f"{coordinate} = {value!r}"), 1)
    with pytest.raises(SceneError, match=rf"ends\.bottom\.{coordinate}: the origin is the bottom end") as err:
        parse_scene(text, "anchor.toml")
    assert advice in str(err.value) and "\n" not in str(err.value)


def test_a_scene_file_with_a_byte_order_mark_reads_as_without(tmp_path):
    """Windows editors start a UTF-8 file with a byte-order mark, which TOML does not allow: the scene
    read 'TOML syntax: Invalid statement (at line 1, column 1)'.  It is skipped, as in a motion's CSV."""
    text = (SCENES / "euler_column.toml").read_text(encoding="utf-8")
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + text.encode("utf-8"))
    assert load_scene(path) == parse_scene(text, str(path))


def test_a_toml_date_where_a_number_belongs_is_shown_as_written():
    text = (SCENES / "euler_column.toml").read_text(encoding="utf-8")
    assert "length = 10.0" in text
    with pytest.raises(SceneError, match=r"segments\[0\]\.length: expected a positive number \(m\), got 1979-05-27$"):
        parse_scene(text.replace("length = 10.0", "length = 1979-05-27", 1), "date.toml")


def _column_with_contents(contents: str, top_y: str = "\"free\"") -> str:
    """The Euler column with a [contents] table and its top's y (free: only the bottom's y is known)."""
    held = {} if top_y == "\"free\"" else {"force = [0.0, -36223.0, 0.0]": ""}
    return _scene_text(**{"[environment]": f"[contents]\n{contents}\n\n[environment]",
                          "[ends.top]\nx = 0.0\ny = \"free\"": f"[ends.top]\nx = 0.0\ny = {top_y}"}, **held)


def test_an_overpressure_below_vacuum_at_a_fixed_end_is_refused_naming_the_key():
    # one pascal below vacuum (the absolute pressure at the bottom, no head) is refused; at vacuum it is not
    with pytest.raises(SceneError, match=r"contents\.overpressure: expected at least -101325 Pa: .* at the bottom "
                                         r"end \(y = 0 m\) would be -1 Pa, below vacuum; got -101326"):
        parse_scene(_column_with_contents("overpressure = -101326.0"), "scene.toml")
    assert parse_scene(_column_with_contents("overpressure = -101325.0"), "scene.toml").contents.overpressure \
        == -101325.0


def test_a_suction_held_up_by_the_contents_head_is_not_refused():
    # water to 20 m above a top fixed at 10 m: the head there, 1000 g 10 = 98067 Pa, keeps -1.9 bar gauge
    # above vacuum (the absolute pressure 101325 - 190000 + 98067 = 9392 Pa); 10 m lower the same is refused
    held = "density = 1000.0\noverpressure = -1.9e5\nfree_surface_elevation = 20.0"
    assert parse_scene(_column_with_contents(held, "10.0"), "scene.toml").contents.overpressure == -1.9e5
    with pytest.raises(SceneError, match=r"at the top end \(y = 10 m\) would be -88675 Pa"):
        parse_scene(_column_with_contents(held.replace("20.0", "10.0"), "10.0"), "scene.toml")


#: A flooded steel pipe standing 10 m tall in 1000 m of water, pinned at the seabed, its top open and
#: free (a wall-force end with no force), the sea water inside it to the surface: physically its
#: effective tension is 0 at the open top (the water presses the wall's open end, the annulus
#: A_o - A_i, with p_o: P = -p_o (A_o - A_i) there) and -w L at the seabed, w its submerged weight.
FLOODED_PIPE = """
[riser]
name = "flooded_pipe"
[[segments]]
length = 10.0
EA = 3.089e8
EI = 3.4953e5
outer_diameter = 0.1
inner_diameter = 0.09
mass_per_length = 11.71
[contents]
density = 1025.0
free_surface_elevation = 1000.0
[environment]
water_depth = 1000.0
[ends]
bottom = { x = 0.0, y = 0.0, z = 0.0, orientation = "pinned" }
top = { x = 0.0, y = "free", z = 0.0, force_on = "wall", orientation = "pinned" }
"""


def test_an_open_wall_force_end_under_water_takes_the_waters_pressure_on_its_annulus():
    """The flooded pipe's T: 0 at its open top and -w L = -998.4 N at the seabed (w = (11.71 - 1025 A_wall) g);
    P at the top -p_o A_wall = -14.85 kN.  Without the annulus's pressure T was +14.85 kN at the top."""
    scene = parse_scene(FLOODED_PIPE, "flooded.toml")
    solved = solve_scene(scene)
    assert solved.result.success, solved.summary["message"]
    g, A_wall = 9.80665, math.pi * (0.1 ** 2 - 0.09 ** 2) / 4.0
    w = (11.71 - 1025.0 * A_wall) * g
    p_top = 1025.0 * g * 990.0
    top, bottom = solved.summary["ends"]["top"], solved.summary["ends"]["bottom"]
    # a straight vertical pipe: T and P exact but for the stretch's 1e-6 shift of the top's depth
    # (1e-2 m of water on A_wall: 0.15 N) and the solver's tolerance; 1 N bounds both
    assert abs(top["T_N"]) <= 1.0 and bottom["T_N"] == pytest.approx(-w * 10.0, abs=1.0)
    assert top["P_N"] == pytest.approx(-p_top * A_wall, abs=1.0)
    _check_condition_jacobians(scene)


def test_the_printed_end_tensions_say_which_tension_they_are():
    """The ends' table heads its tensions as the effective T and the wall's P: the example TTR, its oil
    (800 kg/m^3) at 2 MPa above its head, where the two differ by (p_i' + p) A_i - p_o A_o (II.91.2:
    at its bottom, 1200 m down, P is 0.21 MN below T)."""
    from analysis import format_summary
    from analysis.summaries import si

    text = (SCENES / "top_tensioned_sheared_current.toml").read_text(encoding="utf-8")
    summary = solve_scene(parse_scene(text, "ttr.toml")).summary
    lines = format_summary(summary).splitlines()
    head = next(ln for ln in lines if ln.strip().startswith("end "))
    assert head.split()[1:4] == ["T", "(eff.)", "P"] and "P (wall)" in head
    bottom = summary["ends"]["bottom"]
    assert bottom["T_N"] - bottom["P_N"] > 1e5          # the two are told apart by more than round-off
    row = next(ln for ln in lines if ln.strip().startswith("bottom "))
    assert row.split()[1:5] == [*si(bottom["T_N"], "N").split(), *si(bottom["P_N"], "N").split()]
