"""Code generation of ``generated/rotation.py``: C(phi, theta, psi) and its partials as NumPy code.

Stages, each a pure function of the one before:

1. :func:`rotation_parts`
   nothing -> :class:`RotationParts`: C of :func:`derivation.rotation.rotation_matrix`
   (II.14, II.15) and its three partial derivatives, as SymPy matrices.
2. :func:`printed_entries`
   a SymPy matrix -> its nine entries printed by the NumPy printer of
   :mod:`derivation.codegen` (``np.sin(phi)``, ...), without common
   subexpressions: each entry is a product of at most three sines and cosines,
   printed in SymPy's canonical order, so the arithmetic is that of the derived
   expression itself.
3. :func:`generate_rotation_source`
   -> the file text: ``derivation/templates/rotation.py.j2`` rendered, with the
   banner of :func:`derivation.codegen.add_banner`; its derivation hash is
   :func:`rotation_signature` (sha256 of the matrices' ``srepr``), which changes
   exactly when the derived C or a partial changes.

The scene analysis evaluates end forces and moments (II.3, II.11) and the
initial guess's curvatures (II.18-II.20) with these functions, so that no
solve needs SymPy.
"""
from __future__ import annotations

import dataclasses
import hashlib

import sympy as sp

from .codegen import (GENERATOR_NAME, GENERATOR_VERSION, RiserNumPyPrinter, template_environment, normalise_text,
                      text_table, add_banner)
from .rotation import rotation_matrix

#: The module name inside ``generated/``.
MODULE_NAME = "rotation"
#: Their names in the generated code, in the argument order of the generated functions.
ANGLE_NAMES = ("phi", "theta", "psi")
#: The angles as plain real symbols (the derivation's phi, theta, psi are functions of s and t).
ANGLES = sp.symbols(ANGLE_NAMES, real=True)


@dataclasses.dataclass(frozen=True)
class RotationParts:
    """C and its partials, each a 3x3 SymPy matrix in the symbols of :data:`ANGLES`.

    Attributes
    ----------
    C : sympy.Matrix, shape (3, 3)
        Rows zeta, xi, eta in i, j, k (II.15).
    partials : tuple of (str, sympy.Matrix)
        ("phi", dC/dphi), ("theta", dC/dtheta), ("psi", dC/dpsi).
    """

    C: sp.Matrix
    partials: tuple


def rotation_parts() -> RotationParts:
    """Stage 1: C (II.15) and its partial derivatives."""
    C = rotation_matrix(*ANGLES)
    return RotationParts(C, tuple((name, C.diff(angle)) for name, angle in zip(ANGLE_NAMES, ANGLES)))


def rotation_signature(parts: RotationParts) -> str:
    """sha256 of the matrices' ``srepr``: the derivation hash of ``generated/rotation.py``."""
    h = hashlib.sha256()
    for name, matrix in (("C", parts.C), *parts.partials):
        h.update(name.encode())
        h.update(sp.srepr(matrix).encode())
    return h.hexdigest()


def printed_entries(matrix: sp.Matrix) -> list[list[str]]:
    """Stage 2: the entries of a 3x3 matrix as NumPy code in ``phi, theta, psi``, row by row."""
    printer = RiserNumPyPrinter(dict(zip(ANGLES, ANGLE_NAMES)))
    return [[printer.doprint(matrix[i, j]) for j in range(3)] for i in range(3)]


def generate_rotation_source(parts: RotationParts | None = None) -> str:
    """Stage 3: the full text of ``generated/rotation.py`` (banner included), deterministic."""
    parts = rotation_parts() if parts is None else parts
    C = printed_entries(parts.C)
    rows = [(f"C[{i}, {j}]", C[i][j]) for i in range(3) for j in range(3)]
    body = template_environment().get_template("rotation.py.j2").render(
        generator=f"{GENERATOR_NAME} {GENERATOR_VERSION}", C=C,
        partials=[(name, printed_entries(matrix)) for name, matrix in parts.partials],
        entry_table=text_table(rows))
    return add_banner(normalise_text(body), rotation_signature(parts))
