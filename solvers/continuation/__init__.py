r"""Continuation of F(U, lambda) = 0 in one scalar parameter lambda.

What it does
------------
Given a discretised nonlinear system ``F(U, lam) = 0`` (U of shape (n,), lam a
scalar: a parameter of the variant's ``PARAMS`` or a boundary-condition value),
follow a solution branch U(lam):

* **natural-parameter continuation** (:func:`continue_natural`): steps in lam,
  secant or tangent predictor, Newton corrector at fixed lam.  Cannot pass a fold
  (J is singular there); the step shrinks and the run stops with STEP_TOO_SMALL.
* **pseudo-arclength continuation** (:func:`continue_arclength`, Keller 1977):
  the unknowns are X = (U, lam) and the extra equation is
  ``<tau_0, X - X_0>_W = ds`` with tau_0 the unit tangent at the last point.  The
  Newton matrix is the bordered matrix

  .. math::  A = \begin{bmatrix} J & F_\lambda \\ (W\tau_0)^T \end{bmatrix},

  assembled with ``scipy.sparse.bmat`` and factorised with ``splu``; it is
  regular at folds, so folds are passed.

Along the branch
----------------
* **bifurcations**: a sign change of det(A) (arclength; det(J) for the natural
  method).  det comes from the LU factors: with ``Pr A Pc = L U`` (SuperLU, L with
  unit diagonal), ``sign det A = sign(Pr) sign(Pc) prod sign(U_ii)``
  (:func:`lu_det_sign`).  Why det(A) and not det(J) on the arclength branch:
  det(A) = <W tau_0, nu> where nu spans ker[J, F_lam] (generalised cross product
  of the rows); nu keeps its orientation through a fold but passes through zero
  and flips at a simple bifurcation, while det(J) changes sign at both.
* **bifurcations, eigenvalue test** (``test="eig"``): when a symmetry makes two
  eigenvalues of J reach 0 together (a rod symmetric about its axis: the mode and
  its rotation), det keeps its sign.  The test is then the real part of J's
  eigenvalue nearest 0 (ARPACK shift-invert), accepted as a zero of J only if the
  eigenvalue itself, not just its real part, passes through 0 (an eigenvalue pair
  crossing the imaginary axis at +-i omega leaves J regular): see
  :data:`.events.EIG_PASS_FRACTION`, :data:`.events.ZERO_FRACTION`.
* **folds**: a sign change of dlam/ds, the lam-component of the tangent.
* **location**: on the segment between two accepted points, points are
  re-corrected on the hyperplanes <tau_a, X - X_a>_W = sigma (at lam_a + sigma for
  the natural method), and the smooth test function (det(A)/det(A_a) from the LU
  log-determinants, Re mu, or dlam/dsigma for a fold) is solved for its root in
  sigma by the Illinois variant of regula falsi, keeping a bracket.  The
  tolerance achieved, reported with the event (``lam_tol``), is for a bifurcation
  the width in lam of the final bracket, which contains the located point; for a
  fold, where lam is stationary, the distance in lam from the bracket ends to the
  fold estimated from the quadratic lam(sigma) (see :func:`.events.locate_on_segment`).
* **confirmation** (:func:`.events.confirm_bifurcation`): a located sign change
  is reported as a bifurcation only if it was located to ``lam_tol``, the test
  function vanishes there, the test's matrix has a null vector d there and the
  matrix bordered by d is singular too (ker [J, F_lam] two-dimensional: the
  branch has a second direction); otherwise it is an event of kind
  ``"unconfirmed sign change"`` (:data:`.results.UNCONFIRMED`) with the reason.
  The sign is compared at two accepted points assumed to be on one branch; a
  step that lands on a nearby branch instead (across the gap of a slightly
  imperfect bifurcation) changes it with no zero on either.
* **branch switching** (:func:`switch_branch`): at a simple bifurcation the
  kernel of [J, F_lam] is two-dimensional; the null vector of A (inverse
  iteration on its LU factors) is the direction of that kernel orthogonal to the
  known branch.  The predictor steps along it and the corrector works on the
  hyperplane through the predictor orthogonal to it, which the known branch
  meets only far away.

Correctors and steps
--------------------
Newton stops when the scaled step is below tol, or has stalled a little above it,
or when the residual is at round-off (:data:`.correctors.ROUNDOFF_FACTOR`): near a singular
point a further step would be round-off amplified along the near-null vector.
The step ds is multiplied by clip(n_opt / iterations, 1/2, 2) after each accepted
point, and halved when the corrector fails, lands far from the predictor or turns
the tangent by more than ``max_angle``.

Metric
------
Steps and tangents are measured in the weighted inner product
``<a, b>_W = mean(a_U * b_U / scale**2) + a_lam * b_lam / lam_scale**2``: the U
part is a root-mean-square, so ds means the same on coarse and fine meshes.

Modules
-------
Shapes: U (n,), X = (U, lam) (n + 1,), J a scipy.sparse (n, n) matrix.

:mod:`.systems` -- the system and its metric
    Input:  callables F(U, lam) -> (n,), J(U, lam) -> (n, n) (or a collocation
            ``Discretization`` and a parameter name or a :class:`ParameterCell`).
    Output: a :class:`System`; a :class:`Metric` (weights (n + 1,)) from the
            scales (n,) and lam_scale.
:mod:`.linalg` -- LU determinants and null vectors
    Input:  sparse matrices (n, n), or (n + 1, n + 1) bordered ones.
    Output: SuperLU factors, (sign, log|det|), null vectors (n,), the
            eigenvalue of J nearest 0.
:mod:`.correctors` -- Newton correctors and the tangent
    Input:  a System, a predictor (n,) or (n + 1,), the Metric.
    Output: a :class:`Correction` (U (n,), lam, iterations, converged, the LU
            at the point); the unit tangent (n + 1,).
:mod:`.results` -- what a run returns
    :class:`BranchPoint`, :class:`Event` (kinds BIFURCATION, FOLD, UNCONFIRMED),
    :class:`ContinuationResult` with its :class:`ContinuationStatus`.
:mod:`.events` -- detection, location and confirmation of bifurcations and folds
    Input:  two accepted BranchPoints and the test ("det" or "eig").
    Output: whether the test changed sign; a located :class:`Event`, confirmed
            or relabelled unconfirmed; points at requested values of lam.
:mod:`.drivers` -- natural and arclength continuation, branch switching
    Input:  a System, a start U0 (n,), lam0 and a first step.
    Output: a ContinuationResult; :func:`switch_branch`: a point (n,), lam and
            a tangent (n + 1,) on the other branch through a bifurcation.
"""
from .correctors import Correction, newton_arclength, newton_fixed, tangent
from .drivers import MAX_CORRECTION, continue_arclength, continue_natural, switch_branch
from .linalg import bordered_matrix, lu_det_sign, nearest_eigenvalue, null_vector, permutation_parity
from .events import ZERO_FRACTION, confirm_bifurcation
from .results import BIFURCATION, FOLD, STATUS, UNCONFIRMED, BranchPoint, ContinuationResult, ContinuationStatus, Event
from .systems import Metric, ParameterCell, System, cell_system, param_system

__all__ = [
    "System", "ParameterCell", "Metric", "BranchPoint", "Event", "ContinuationResult",
    "permutation_parity", "lu_det_sign", "bordered_matrix", "newton_fixed", "newton_arclength",
    "tangent", "null_vector", "nearest_eigenvalue", "continue_natural", "continue_arclength", "switch_branch",
    "param_system", "cell_system", "STATUS",
    "ContinuationStatus", "Correction", "MAX_CORRECTION",
    "BIFURCATION", "FOLD", "UNCONFIRMED", "ZERO_FRACTION", "confirm_bifurcation",
]
