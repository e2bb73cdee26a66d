"""The damped variants checked against the seed's general loads (ledger-style, decided by derivation.ledger.compare).

:mod:`derivation.damping` adds the structural damping Delta = -c_Delta v,
Theta = -c_Theta omega and the seabed's contact damping -c_seabed y_t j to a dynamic
variant.  :func:`general_form_entry` checks that the damped rows are the undamped rows
of the same variant with the general loads of II.1, II.2 (F_H, Delta, Theta, kept
symbolic there) replaced by those forms: the damping enters exactly as the seed's
structural damping and an external force, through every reduction of the variant
(planar, cable).  Like :mod:`derivation.cable`'s checks these are not seed equations,
so they are not part of the ledger itself.
"""
from __future__ import annotations

import sympy as sp

from . import symbols as S
from .damping import c_Delta, c_seabed, c_Theta
from .features import Features
from .first_order import build_system
from .ledger import LedgerEntry


def damped_features(planar: bool, bending: bool = True, damping=("seabed", "structural")):
    """A dynamic variant with the general loads, the seabed and ``damping`` (the checks' subject)."""
    return Features(planar=planar, dynamic=True, bending=bending, loads=("general", "seabed"),
                    damping=tuple(damping))


def _full_rows(system) -> sp.Matrix:
    """f + A u with u the rate symbols (w_s of each row), shape (N, 1)."""
    return system.rhs + system.A * sp.Matrix(system.rates)


def general_load_substitution(system) -> dict:
    """The damping written into the seed's general loads: Delta -> Delta - c_Delta v,
    Theta -> Theta - c_Theta omega (II.1, II.2), F_H -> F_H - c_seabed y_t j where y < y_seabed,
    y_t = v^zeta c_12 + v^xi c_22 + v^eta c_32 (II.29 with the c_i2 of II.15); only for the
    parameters and states the system has (a planar or cable variant has fewer)."""
    from .loads import y_seabed
    from .rotation import rotation_matrix
    sym = S.STATE_SYMBOLS
    names = {x.name for x in system.states}
    zero = sp.S.Zero

    def state(n):
        return sym[n] if n in names else zero

    C = rotation_matrix(state("phi"), state("theta"), state("psi"))
    v = [state(n) for n in ("v_zeta", "v_xi", "v_eta")]
    omega = [state(n) for n in ("omega_zeta", "omega_xi", "omega_eta")]
    y_t = v[0] * C[0, 1] + v[1] * C[1, 1] + v[2] * C[2, 1]
    contact = sp.Piecewise((y_t, sym["y"] < y_seabed), (0, True))
    rep = {}
    for k, comp in enumerate(("zeta", "xi", "eta")):
        rep[getattr(S, f"Delta_{comp}")] = getattr(S, f"Delta_{comp}") - c_Delta * v[k]
        rep[getattr(S, f"Theta_{comp}")] = getattr(S, f"Theta_{comp}") - c_Theta * omega[k]
        rep[getattr(S, f"F_H_{comp}")] = getattr(S, f"F_H_{comp}") - c_seabed * contact * C[k, 1]
    return rep


def general_form_entry(planar: bool, bending: bool = True):
    """The damped variant's rows against the undamped variant's with the damping put into the
    general loads (:func:`general_load_substitution`): the damping enters exactly as the seed's
    Delta, Theta and an external force (II.1, II.2 into II.103-II.108, II.112), through every
    reduction of the variant (planar, cable)."""
    damped = build_system(damped_features(planar, bending))
    plain = build_system(damped_features(planar, bending, damping=()))
    if damped.state_names != plain.state_names:
        raise ValueError("damping changed the unknowns")
    printed = _full_rows(plain).xreplace(general_load_substitution(plain))
    w_s = sp.Matrix([sp.Symbol(f"{n}__s", real=True) for n in damped.state_names])
    kind = f"{'planar' if planar else '3-D'} dynamic {'rod' if bending else 'cable'}"
    return LedgerEntry(
        "II.112", "II.14", f"{kind}: structural and seabed damping as the general loads Delta, Theta, F_H",
        "verified", sp.Eq(w_s, printed), sp.Eq(w_s, _full_rows(damped)),
        "Printed: the undamped rows (general loads, seabed) with Delta = -c_Delta v, Theta = -c_Theta omega and "
        "F_H - c_seabed y_t j in contact; derived: the variant with the damping feature.")


def entries() -> list:
    """The checks above: planar and 3-D, rod and cable."""
    return [general_form_entry(planar, bending) for bending in (True, False) for planar in (True, False)]
