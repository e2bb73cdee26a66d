"""Code generation of ``generated/waves.py``: the linear-wave kinematics of :mod:`derivation.waves` as NumPy code.

Stages, each a pure function of the one before:

1. :func:`wave_parts`
   nothing -> :class:`WaveParts`: the expressions of every generated function
   (:func:`derivation.waves.wave_fields`, their slopes
   :func:`derivation.waves.slopes_in_fields`, and both in the phase's cosine and
   sine, :func:`derivation.waves.phase_form`), in a fixed order.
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
                  W.beta: "beta", W.phase: "phase", W.h: "h", W.g: "g", W.COS_THETA: "cos_theta",
                  W.SIN_THETA: "sin_theta"}


@dataclasses.dataclass(frozen=True)
class GeneratedFunction:
    """One generated function: its name, arguments, outputs (name, expression) and docstring."""

    name: str
    arguments: tuple
    outputs: tuple
    doc: str
    #: (name of an earlier function, the symbols its outputs stand for, None for one not used): the
    #: function calls it first and its outputs are written in those symbols (the values bit for bit
    #: those of the earlier function, its subexpressions shared).
    base: tuple = ()
    #: The arguments that are arrays over the points (the rest per wave or scalar): products print
    #: with the per-wave factors first, ``(a*k*cos(beta))*sin_theta`` one array operation, not three.
    #: Empty: printed as they come (the first functions, unchanged).
    nodes: tuple = ()


@dataclasses.dataclass(frozen=True)
class WaveParts:
    """The generated functions, in file order."""

    functions: tuple


def wave_parts() -> WaveParts:
    """Stage 1: the expressions of :func:`derivation.waves.wave_fields`, one group per function."""
    f = W.wave_fields()
    d = W.wave_slopes(f)
    full = W.POINT + W.WAVE
    surface = (W.x, W.z, W.t, W.a, W.omega, W.k, W.beta, W.phase)
    theta = W.wave_phase()
    at_phase = (W.COS_THETA, W.SIN_THETA, W.zeta, W.a, W.omega, W.k, W.beta, W.h, W.g)
    phase_nodes = (W.COS_THETA, W.SIN_THETA, W.zeta)
    values = (("u_x", f.velocity[0]), ("u_y", f.velocity[1]), ("u_z", f.velocity[2]),
              ("du_x", f.acceleration[0]), ("du_y", f.acceleration[1]), ("du_z", f.acceleration[2]),
              ("p_over_rho", f.pressure_over_rho))
    return WaveParts((
        GeneratedFunction("potential", full, (("Phi", f.potential),),
                          "Phi (m^2/s), the velocity potential (g, k, omega as given: the free-surface "
                          "condition holds where omega^2 = g k tanh(k h))."),
        GeneratedFunction("elevation", surface, (("eta", f.elevation),),
                          "eta (m), the free surface above the mean water level."),
        GeneratedFunction("kinematics", full, values,
                          "(u_x, u_y, u_z) = grad Phi (m/s), their time derivatives (m/s^2) and the "
                          "dynamic pressure over the density p_d/rho = -Phi_t (m^2/s^2), one tuple of "
                          "seven arrays of the arguments' broadcast shape."),
        GeneratedFunction("phase_terms", surface, (("cos_theta", sp.cos(theta)), ("sin_theta", sp.sin(theta))),
                          "(cos theta, sin theta) of the phase theta = k (x cos beta + z sin beta) - omega t "
                          "+ phase: what the functions *_at_phase take.", nodes=(W.x, W.z)),
        GeneratedFunction("elevation_at_phase", (W.COS_THETA, W.SIN_THETA, W.a, W.k, W.beta),
                          (("eta", W.phase_form(f.elevation)), ("eta_x", W.phase_form(d.elevation[0])),
                           ("eta_z", W.phase_form(d.elevation[1]))),
                          "eta (m) and its slopes eta_x, eta_z (-) from the phase's cosine and sine "
                          "(:func:`phase_terms`), one tuple of three arrays of the arguments' broadcast "
                          "shape.", nodes=phase_nodes),
        GeneratedFunction("kinematics_at_phase", at_phase, tuple((n, W.phase_form(e)) for n, e in values),
                          "The seven arrays of :func:`kinematics` from the phase's cosine and sine "
                          "(:func:`phase_terms`) and zeta.", nodes=phase_nodes),
        GeneratedFunction("kinematics_slopes_at_phase", at_phase, _values_and_slopes(W.slopes_in_fields()),
                          "(u_x, u_y, u_z) (m/s) and (du_x, du_y, du_z) (m/s^2), the values of "
                          ":func:`kinematics_at_phase`, then their derivatives with respect to x, zeta, z "
                          "(1/s, 1/s^2): u_x_x, u_x_zeta, u_x_z, u_y_x, ..., du_z_z (derivation.waves."
                          "slopes_in_fields: each a multiple of a field); one tuple of 24 arrays of the "
                          "arguments' broadcast shape.",
                          base=("kinematics_at_phase", (*W.FIELD_SYMBOLS, None)), nodes=phase_nodes),
    ))


#: The coordinates of the slopes, in the order of ``kinematics_slopes_at_phase``'s outputs.
SLOPE_NAMES = ("x", "zeta", "z")


def _values_and_slopes(slopes: W.WaveSlopes) -> tuple:
    """((name, expression), ...): the six fields (as :data:`derivation.waves.FIELD_SYMBOLS`), then
    each field's three slopes, field by field."""
    rows = (*slopes.velocity, *slopes.acceleration)
    return (tuple((str(f), f) for f in W.FIELD_SYMBOLS)
            + tuple((f"{f}_{c}", row[j]) for f, row in zip(W.FIELD_SYMBOLS, rows)
                    for j, c in enumerate(SLOPE_NAMES)))


def waves_signature(parts: WaveParts) -> str:
    """sha256 of every function's name, arguments and expressions (``srepr``): the derivation hash."""
    digest = hashlib.sha256()
    for fn in parts.functions:
        digest.update(fn.name.encode())
        digest.update(repr(tuple(ARGUMENT_NAMES[a] for a in fn.arguments)).encode())
        if fn.base:
            digest.update(repr((fn.base[0], tuple(str(b) for b in fn.base[1]))).encode())
        if fn.nodes:
            digest.update(repr(tuple(ARGUMENT_NAMES[n] for n in fn.nodes)).encode())
        for name, expr in fn.outputs:
            digest.update(name.encode())
            digest.update(sp.srepr(expr).encode())
    return digest.hexdigest()


def _node_dependent(replacements, nodes: frozenset) -> frozenset:
    """``nodes`` and the CSE temporaries that depend on them (replacements in dependency order)."""
    out = set(nodes)
    for sym, expr in replacements:
        if expr.free_symbols & out:
            out.add(sym)
    return frozenset(out)


def function_code(fn: GeneratedFunction) -> dict:
    """Stage 2: {name, arguments, doc, base [(call, unpacked names)], statements [(temporary, code)],
    outputs [(name, code)]}.  A function with ``nodes`` prints them, the base's outputs and the
    temporaries that depend on them as node symbols (:class:`derivation.codegen.RiserNumPyPrinter`):
    products put the per-wave factors first, ``(k*cos(beta)/omega)*du_x`` one array operation, not
    three."""
    replacements, reduced = sp.cse([e for _, e in fn.outputs], symbols=sp.numbered_symbols("_x"),
                                   optimizations=None, order="canonical", list=True)
    names = {sym: ARGUMENT_NAMES[sym] for sym in fn.arguments}
    names.update({sym: sym.name for sym, _ in replacements})
    base = []
    nodes = set(fn.nodes)
    if fn.base:
        called, symbols = fn.base
        names.update({sym: str(sym) for sym in symbols if sym is not None})
        base = [(f"{called}({', '.join(ARGUMENT_NAMES[a] for a in fn.arguments)})",
                 ", ".join("_" if sym is None else str(sym) for sym in symbols))]
        nodes |= {sym for sym in symbols if sym is not None}
    printer = RiserNumPyPrinter(names, _node_dependent(replacements, frozenset(nodes)) if nodes else frozenset())
    return {"name": fn.name, "arguments": [ARGUMENT_NAMES[a] for a in fn.arguments], "doc": fn.doc,
            "base": base, "statements": [(sym.name, printer.doprint(expr)) for sym, expr in replacements],
            "outputs": [(name, printer.doprint(expr)) for (name, _), expr in zip(fn.outputs, reduced)],
            "derived": [(name, sp.sstr(expr)) for name, expr in fn.outputs if not expr.is_Symbol]}


def generate_waves_source(parts: WaveParts | None = None) -> str:
    """Stage 3: the full text of ``generated/waves.py`` (banner included), deterministic."""
    parts = wave_parts() if parts is None else parts
    body = template_environment().get_template("waves.py.j2").render(
        generator=f"{GENERATOR_NAME} {GENERATOR_VERSION}",
        functions=[function_code(fn) for fn in parts.functions])
    return add_banner(normalise_text(body), waves_signature(parts))
