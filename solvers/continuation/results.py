"""What a run of :mod:`solvers.continuation` returns: branch points, events, the result and its status.

A :class:`ContinuationResult` holds the accepted :class:`BranchPoint` s (U (n,),
lam, tangent (n + 1,), test values), the located :class:`Event` s and the
points at requested values of lam, with a :class:`ContinuationStatus`.  An
event's kind is :data:`BIFURCATION`, :data:`FOLD` or :data:`UNCONFIRMED` (a sign
change of the bifurcation test that could not be confirmed as a bifurcation).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..status import MessageStatus


#: The kinds of :class:`Event`.  UNCONFIRMED: the bifurcation test changed sign between
#: two accepted points but no bifurcation was confirmed between them
#: (:func:`.events.confirm_bifurcation`; ``Event.reason`` says why).
BIFURCATION, FOLD, UNCONFIRMED = "bifurcation", "fold", "unconfirmed sign change"


class ContinuationStatus(MessageStatus):
    """Why a continuation run stopped (``ContinuationResult.status``)."""

    BOUND_REACHED = 0, "reached a parameter bound or the arclength limit"
    MAX_STEPS = 1, "took the maximum number of steps"
    STEP_TOO_SMALL = 2, "step size fell below ds_min (corrector failed to converge)"
    STOPPED_BY_CALLBACK = 3, "stopped by the callback"
    START_NOT_CONVERGED = 4, "the starting point did not converge"
    BIFURCATIONS_LOCATED = 5, "located the requested number of bifurcations"

    @property
    def success(self) -> bool:
        """The branch was followed as asked: every status but STEP_TOO_SMALL and START_NOT_CONVERGED."""
        return self not in (ContinuationStatus.STEP_TOO_SMALL, ContinuationStatus.START_NOT_CONVERGED)


#: The message of every status, by status (the keys compare equal to the integers 0..5).
STATUS = {status: status.message for status in ContinuationStatus}


@dataclasses.dataclass
class BranchPoint:
    """One converged point of a branch."""

    lam: float
    U: np.ndarray
    s: float = 0.0
    tangent: np.ndarray | None = None       # (n + 1,), unit in the metric
    det_sign: int = 0                        # of A (arclength) or J (natural)
    logdet: float = 0.0
    eig: complex = complex(math.nan)         # J's eigenvalue nearest 0, Im >= 0 (test="eig")
    iterations: int = 0
    observables: dict = dataclasses.field(default_factory=dict)

    @property
    def eig_real(self) -> float:
        return self.eig.real


@dataclasses.dataclass
class Event:
    """A detected and located special point.

    Attributes
    ----------
    kind : {"bifurcation", "fold", "unconfirmed sign change"}
        :data:`BIFURCATION`, :data:`FOLD` or :data:`UNCONFIRMED`.
    lam : float
        Located value of the parameter (for UNCONFIRMED: the trial point where the
        test was smallest).
    U : ndarray, shape (n,)
        The state there.
    lam_tol : float
        Tolerance achieved: for a bifurcation the width in lam of the final bracket
        (which contains the located point); for a fold the estimated distance in lam
        of the bracket ends from the fold (see :func:`.events.locate_on_segment`).
    s : float
        Arclength along the branch.
    index : int
        The event lies between branch points index and index + 1.
    tangent : ndarray, shape (n + 1,)
        Branch tangent at the bracket start (used for branch switching).
    converged : bool
        Whether the requested tolerance was reached.
    iterations : int
        Corrections spent locating it.
    reason : str
        Why a sign change is UNCONFIRMED (or why a location did not converge); "" otherwise.
    zero_ratio, null_ratio, second_ratio : float
        The checks of a bifurcation (:func:`.events.confirm_bifurcation`): the test
        function, and the smallest singular values of the test's matrix and of the
        matrix bordered by its null vector, at the located point, relative to the
        segment's ends; NaN for folds.
    """

    kind: str
    lam: float
    U: np.ndarray
    lam_tol: float
    s: float
    index: int
    tangent: np.ndarray
    converged: bool
    iterations: int
    reason: str = ""
    zero_ratio: float = math.nan
    null_ratio: float = math.nan
    second_ratio: float = math.nan


@dataclasses.dataclass
class ContinuationResult:
    """A followed branch.

    Attributes
    ----------
    points : list of BranchPoint
    events : list of Event
    targets : list of BranchPoint
        Points computed at exactly the requested lam_targets.
    status : ContinuationStatus
    message : str
    success : bool
        ``status.success``: every status but STEP_TOO_SMALL and START_NOT_CONVERGED.
    """

    points: list
    events: list
    targets: list
    status: ContinuationStatus
    message: str
    success: bool

    @property
    def lam(self) -> np.ndarray:
        """(K,)"""
        return np.array([p.lam for p in self.points])

    @property
    def U(self) -> np.ndarray:
        """(K, n)"""
        return np.array([p.U for p in self.points])

    @property
    def s(self) -> np.ndarray:
        """(K,)"""
        return np.array([p.s for p in self.points])

    def observable(self, name: str) -> np.ndarray:
        """(K,) values of one observable."""
        return np.array([p.observables[name] for p in self.points])

    def events_of(self, kind: str) -> list:
        """The events of one kind (BIFURCATION, FOLD or UNCONFIRMED), in branch order."""
        return [e for e in self.events if e.kind == kind]
