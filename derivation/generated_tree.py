"""The ``generated/`` tree: write every generated module, or check that it is what a fresh derivation writes.

Input: the preset feature sets (:data:`derivation.features.PRESETS`) and the
derived rotation matrix.  Output: ``generated/<preset>.py`` for every preset
(:func:`derivation.codegen.generate_source`), ``generated/rotation.py``
(:func:`derivation.rotation_codegen.generate_rotation_source`), ``generated/waves.py``
(the linear-wave kinematics, :func:`derivation.wave_codegen.generate_waves_source`) and
``generated/__init__.py``, the registry of the presets; or, with
:func:`check_variants`, the list of problems of an existing tree (missing,
stale, edited by hand, not byte-identical to a fresh regeneration, not derivable, or a
module a fresh derivation does not write: a generated one of a removed preset, which
``riser derive`` removes, or a hand-written file).
``riser derive [--check]`` is :func:`derive_main`.
"""
from __future__ import annotations

import hashlib
import time
from pathlib import Path
from typing import Iterable, Sequence

import sympy as sp

from .banner import content_hash, split_banner
from .codegen import (GENERATOR_NAME, GENERATOR_VERSION, template_environment, normalise_text, add_banner,
                      derive_system, generate_source, write_text)
from .features import PRESETS, feature_words
from .rotation_codegen import MODULE_NAME, generate_rotation_source, rotation_parts, rotation_signature
from .wave_codegen import MODULE_NAME as WAVES_MODULE, generate_waves_source, wave_parts, waves_signature


def registry_hash(names: Sequence[str]) -> str:
    """The 'derivation hash' of ``generated/__init__.py``: the sorted variant names."""
    return hashlib.sha256(repr(sorted(names)).encode("utf-8")).hexdigest()


def generate_registry(names: Sequence[str] | None = None) -> str:
    """The text of ``generated/__init__.py`` listing the preset variants."""
    names = sorted(PRESETS) if names is None else sorted(names)
    body = template_environment().get_template("registry.py.j2").render(
        variants=[(nm, PRESETS[nm].normalised().as_dict()["dynamic"]) for nm in names],
        generator=f"{GENERATOR_NAME} {GENERATOR_VERSION}")
    return add_banner(normalise_text(body), registry_hash(names))


#: The generated modules that are not model variants: (name, parts, source from parts, derivation hash).
_SINGLE_MODULES = (
    (MODULE_NAME, rotation_parts, generate_rotation_source, rotation_signature),
    (WAVES_MODULE, wave_parts, generate_waves_source, waves_signature),
)


def _preset_names(names: Iterable[str] | None) -> list[str]:
    chosen = list(PRESETS) if names is None else list(names)
    unknown = sorted(set(chosen) - set(PRESETS))
    if unknown:
        raise ValueError(f"unknown variant(s) {unknown}; expected some of {sorted(PRESETS)}")
    # Two presets of one model: a scene needing it would get the first (variant_name), the other
    # module would be generated and never used.
    seen: dict = {}
    for name in PRESETS:
        first = seen.setdefault(PRESETS[name].normalised(), name)
        if first != name:
            raise ValueError(f"derivation.features.PRESETS: {first!r} and {name!r} are one model "
                             f"({feature_words(PRESETS[name].as_dict())}); expected one preset per model")
    return chosen


def write_variants(out_dir: Path = Path("generated"), names: Iterable[str] | None = None,
                   log=None) -> list[Path]:
    """Derive and write the preset modules, ``rotation.py`` and the registry ``__init__.py``.

    Parameters
    ----------
    out_dir : Path
        Target package directory.
    names : iterable of str, optional
        Preset names to (re)generate; all of :data:`PRESETS` by default.  The
        rotation module and the registry (which lists every preset) are always written.
    log : callable, optional
        Called with one line per file written.

    Returns
    -------
    list of Path
        The files written, in the order written.
    """
    out_dir = Path(out_dir)
    # Every module is derived before any is written: a derivation that fails (ValueError naming
    # the variant) leaves the tree as it was, not half regenerated.
    texts = []
    for name in _preset_names(names):
        system = derive_system(PRESETS[name], name)
        texts.append((out_dir / f"{name}.py", generate_source(system), f"derivation {system.signature()[:12]}"))
    for module, parts_of, source_of, signature_of in _SINGLE_MODULES:
        parts = parts_of()
        texts.append((out_dir / f"{module}.py", source_of(parts), f"derivation {signature_of(parts)[:12]}"))
    texts.append((out_dir / "__init__.py", generate_registry(), f"registry of {len(PRESETS)} variants"))
    # Written, then said: a log that fails (stdout closed, `riser derive | head`) cannot leave the
    # tree half written.
    for path, text, _ in texts:
        write_text(path, text)
    removed = stale_modules(out_dir)
    for path in removed:
        path.unlink()
    if log:
        for path, _, what in texts:
            log(f"wrote {path} ({what})")
        for path in removed:
            log(f"removed {path} (a generated module that no preset of derivation.features.PRESETS writes)")
    return [path for path, _, _ in texts]


def expected_files() -> set[str]:
    """The file names a fresh derivation writes into ``generated/``."""
    return ({f"{name}.py" for name in PRESETS} | {f"{module}.py" for module, *_ in _SINGLE_MODULES}
            | {"__init__.py"})


def stale_modules(out_dir: Path) -> list[Path]:
    """Generated modules in ``out_dir`` that a fresh derivation does not write (a preset removed
    or renamed): files with a generated-file banner only, so that nothing hand-written is touched."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        return []
    expected = expected_files()
    return [path for path in sorted(out_dir.glob("*.py"))
            if path.name not in expected and split_banner(path.read_text(encoding="utf-8"))[0] is not None]


def extra_problems(out_dir: Path) -> list[str]:
    """The modules of ``out_dir`` that a fresh derivation does not write, one problem each."""
    out_dir = Path(out_dir)
    if not out_dir.is_dir():
        return []
    expected = expected_files()
    problems = []
    for path in sorted(out_dir.glob("*.py")):
        if path.name in expected:
            continue
        generated = split_banner(path.read_text(encoding="utf-8"))[0] is not None
        problems.append(f"{path.stem}: {path.name} is not written by a fresh derivation ("
                        + ("a generated module of a preset removed or renamed? `riser derive` removes it)"
                           if generated else "no generated-file banner: remove it by hand; generated/ holds "
                                             "only what `riser derive` writes)"))
    return problems


def file_problems(label: str, path: Path, fresh_text: str, fresh_hash: str) -> list[str]:
    """The problems of one generated file compared to its fresh text."""
    if not path.exists():
        return [f"{label}: missing module {path.name}"]
    text = path.read_text(encoding="utf-8")
    fields, body = split_banner(text)
    if fields is None:
        return [f"{label}: {path.name} has no valid generated-file banner (hand-written or edited)"]
    problems = []
    if fields["content-hash"] != content_hash(body):
        problems.append(f"{label}: {path.name} was edited by hand (content hash does not match its text)")
    if fields["derivation-hash"] != fresh_hash:
        problems.append(f"{label}: {path.name} is stale (derivation hash {fields['derivation-hash'][:12]}, "
                        f"fresh derivation {fresh_hash[:12]}); regenerate with `riser derive`")
    if not problems and fields["sympy"] == sp.__version__ and text != fresh_text:
        problems.append(f"{label}: {path.name} differs from a fresh regeneration with the same "
                        f"SymPy {sp.__version__}; regenerate with `riser derive`")
    return problems


def check_module(out_dir: Path, name: str) -> list[str]:
    """The problems of ``out_dir/<name>.py`` (``name`` a preset) against a fresh derivation."""
    try:
        system = derive_system(PRESETS[name], name)
    except ValueError as exc:  # the derivation cannot be put in first-order form: say so, check the rest
        return [f"{name}: cannot be derived: {exc}"]
    return file_problems(name, Path(out_dir) / f"{name}.py", generate_source(system),
                          system.signature())


def check_rotation(out_dir: Path) -> list[str]:
    """The problems of ``out_dir/rotation.py`` against a fresh generation."""
    parts = rotation_parts()
    return file_problems(MODULE_NAME, Path(out_dir) / f"{MODULE_NAME}.py", generate_rotation_source(parts),
                          rotation_signature(parts))


def check_waves(out_dir: Path) -> list[str]:
    """The problems of ``out_dir/waves.py`` against a fresh generation."""
    parts = wave_parts()
    return file_problems(WAVES_MODULE, Path(out_dir) / f"{WAVES_MODULE}.py", generate_waves_source(parts),
                          waves_signature(parts))


def check_registry(out_dir: Path) -> list[str]:
    """The problems of ``out_dir/__init__.py`` against a fresh registry."""
    return file_problems("__init__", Path(out_dir) / "__init__.py", generate_registry(),
                          registry_hash(sorted(PRESETS)))


def check_variants(out_dir: Path = Path("generated"), names: Iterable[str] | None = None) -> list[str]:
    """Problems of a ``generated/`` tree; empty if it is what ``riser derive`` would write.

    Reported per module: missing; stale (banner derivation hash differs from a fresh
    derivation); edited by hand (content hash does not match the text); and, when
    the installed SymPy is the one named in the banner, any byte difference from a
    fresh regeneration.

    Parameters
    ----------
    out_dir : Path
    names : iterable of str, optional
        Presets to check (default all); the rotation and wave modules and the registry are always checked.

    Returns
    -------
    list of str
        One message per problem, each starting with the module name.
    """
    problems = []
    for name in _preset_names(names):
        problems += check_module(out_dir, name)
    return (problems + check_rotation(out_dir) + check_waves(out_dir) + check_registry(out_dir)
            + extra_problems(out_dir))


def derive_main(check: bool = False, out_dir: Path = Path("generated")) -> int:
    """``riser derive [--check]``: regenerate (or check) ``generated/``.

    Parameters
    ----------
    check : bool
        Only compare ``out_dir`` with a fresh derivation; write nothing.
    out_dir : Path

    Returns
    -------
    int
        Exit code: 0 on success, 1 if ``--check`` found a problem.
    """
    out_dir = Path(out_dir)
    start = time.perf_counter()
    if not check:
        written = write_variants(out_dir, log=print)
        print(f"derived {len(written) - 1 - len(_SINGLE_MODULES)} variants, the rotation and wave modules into {out_dir} in "
              f"{time.perf_counter() - start:.1f} s")
        return 0
    problems: list[str] = []
    for name in _preset_names(None):
        found = check_module(out_dir, name)
        print(f"checked {out_dir / (name + '.py')}: " + ("ok" if not found else "; ".join(found)))
        problems += found
    for label, check_one in ((f"{MODULE_NAME}.py", check_rotation), (f"{WAVES_MODULE}.py", check_waves),
                             ("__init__.py", check_registry)):
        found = check_one(out_dir)
        print(f"checked {out_dir / label}: " + ("ok" if not found else "; ".join(found)))
        problems += found
    for found in extra_problems(out_dir):
        print(f"checked {out_dir}: {found}")
        problems.append(found)
    elapsed = time.perf_counter() - start
    if problems:
        bad = sorted({msg.split(":", 1)[0] for msg in problems})
        underivable = sorted({msg.split(":", 1)[0] for msg in problems if ": cannot be derived: " in msg})
        todo = (f"fix the derivation of {', '.join(underivable)}, then regenerate with `riser derive`"
                if underivable else "regenerate with `riser derive`")
        print(f"check FAILED in {elapsed:.1f} s: {len(problems)} problem(s) in {', '.join(bad)}; {todo}")
        return 1
    print(f"check ok: {len(PRESETS)} variants, the rotation and wave modules and the registry are up to date "
          f"({elapsed:.1f} s)")
    return 0
