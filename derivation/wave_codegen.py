"""Code generation of ``generated/waves.py``: the linear-wave kinematics of :mod:`derivation.waves` as NumPy code.

Stages, each a pure function of the one before:

1. :func:`wave_parts`
   nothing -> :class:`WaveParts`: the expressions of every generated function
   (:func:`derivation.waves.wave_fields`), in a fixed order.
2. :func:`function_code`
   one function's expressions -> its printed statements: one ``sympy.cse`` over
   the function's outputs (temporaries ``_x0, _x1, ...``, ``optimizations=None``,
   canonical order: deterministic), printed by
   :class:`derivation.codegen.RiserNumPyPrinter` (``np.sin``, products for small
   powers), so that the kinematics of one call share their hyperbolic and
   trigonometric factors.
3. :func:`generate_waves_source`
   -> the file text: ``derivation/templates/waves.py.j2`` rendered, with the
   banner of :func:`derivation.codegen.add_banner`; its derivation hash is
   :func:`waves_signature` (sha256 of the expressions' ``srepr``).

The generated functions take NumPy arrays (or scalars) that broadcast together,
and complex values too (nothing but +, *, /, sin, cos, sinh, cosh): the
verification differentiates them by the complex step.
"""
from __future__ import annotations

import dataclasses
import hashlib

import sympy as sp

from . import waves as W
from .codegen import (GENERATOR_NAME, GENERATOR_VERSION, RiserNumPyPrinter, add_banner, normalise_text,
                      template_environment)

#: The module name inside ``generated/``.
MODULE_NAME = "waves"

#: Argument names of the generated functions, by symbol.
ARGUMENT_NAMES = {W.x: "x", W.zeta: "zeta", W.z: "z", W.t: "t", W.a: "a", W.omega: "omega", W.k: "k",
                  W.beta: "beta", W.phase: "phase", W.h: "h", W.g: "g"}


@dataclasses.dataclass(frozen=True)
class GeneratedFunction:
    """One generated function: its name, arguments, outputs (name, expression) and docstring."""

    name: str
    arguments: tuple
    outputs: tuple
    doc: str


@dataclasses.dataclass(frozen=True)
class WaveParts:
    """The generated functions, in file order."""

    functions: tuple


def wave_parts() -> WaveParts:
    """Stage 1: the expressions of :func:`derivation.waves.wave_fields`, one group per function."""
    f = W.wave_fields()
    full = tuple(ARGUMENT_NAMES)
    surface = (W.x, W.z, W.t, W.a, W.omega, W.k, W.beta, W.phase)
    return WaveParts((
        GeneratedFunction("potential", full, (("Phi", f.potential),),
                          "Phi (m^2/s), the velocity potential (g, k, omega as given: the free-surface "
                          "condition holds where omega^2 = g k tanh(k h))."),
        GeneratedFunction("elevation", surface, (("eta", f.elevation),),
                          "eta (m), the free surface above the mean water level."),
        GeneratedFunction("kinematics", full,
                          (("u_x", f.velocity[0]), ("u_y", f.velocity[1]), ("u_z", f.velocity[2]),
                           ("du_x", f.acceleration[0]), ("du_y", f.acceleration[1]), ("du_z", f.acceleration[2]),
                           ("p_over_rho", f.pressure_over_rho)),
                          "(u_x, u_y, u_z) = grad Phi (m/s), their time derivatives (m/s^2) and the "
                          "dynamic pressure over the density p_d/rho = -Phi_t (m^2/s^2), one tuple of "
                          "seven arrays of the arguments' broadcast shape."),
    ))


def waves_signature(parts: WaveParts) -> str:
    """sha256 of every function's name, arguments and expressions (``srepr``): the derivation hash."""
    digest = hashlib.sha256()
    for fn in parts.functions:
        digest.update(fn.name.encode())
        digest.update(repr(tuple(ARGUMENT_NAMES[a] for a in fn.arguments)).encode())
        for name, expr in fn.outputs:
            digest.update(name.encode())
            digest.update(sp.srepr(expr).encode())
    return digest.hexdigest()


def function_code(fn: GeneratedFunction) -> dict:
    """Stage 2: {name, arguments, doc, statements [(temporary, code)], outputs [(name, code)]}."""
    replacements, reduced = sp.cse([e for _, e in fn.outputs], symbols=sp.numbered_symbols("_x"),
                                   optimizations=None, order="canonical", list=True)
    names = {sym: ARGUMENT_NAMES[sym] for sym in fn.arguments}
    names.update({sym: sym.name for sym, _ in replacements})
    printer = RiserNumPyPrinter(names)
    return {"name": fn.name, "arguments": [ARGUMENT_NAMES[a] for a in fn.arguments], "doc": fn.doc,
            "statements": [(sym.name, printer.doprint(expr)) for sym, expr in replacements],
            "outputs": [(name, printer.doprint(expr)) for (name, _), expr in zip(fn.outputs, reduced)],
            "derived": [(name, sp.sstr(expr)) for name, expr in fn.outputs]}


def generate_waves_source(parts: WaveParts | None = None) -> str:
    """Stage 3: the full text of ``generated/waves.py`` (banner included), deterministic."""
    parts = wave_parts() if parts is None else parts
    body = template_environment().get_template("waves.py.j2").render(
        generator=f"{GENERATOR_NAME} {GENERATOR_VERSION}",
        functions=[function_code(fn) for fn in parts.functions])
    return add_banner(normalise_text(body), waves_signature(parts))
