"""The outcome codes of the static solve, shared by stage 5 (Newton) and stage 8 (the driver).

``StaticResult.status`` and ``NewtonOutcome.status`` are :class:`StaticStatus`
members: integers 0..4 as before (JSON and ``int(status)`` unchanged), each
with its ``message``.  Newton never returns MESH_LIMIT.
"""
from __future__ import annotations

from ..status import MessageStatus


class StaticStatus(MessageStatus):
    """Why :func:`~solvers.collocation.solve_static` (or :func:`~solvers.collocation.newton`) stopped."""

    CONVERGED = 0, "converged"
    NEWTON_FAILED = 1, "Newton did not converge"
    MESH_LIMIT = 2, "mesh limit reached before the error estimate met the tolerance"
    SINGULAR_JACOBIAN = 3, "singular Jacobian"
    EULER_SINGULARITY = 4, "Euler-angle singularity (theta = +-pi/2)"
