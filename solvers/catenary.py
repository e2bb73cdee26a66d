"""The elastic catenary: a cable without bending stiffness, in closed form.

Used for the solvers' initial guesses and as a verification reference.  The
closed form is Irvine, *Cable Structures* (1981), ch. 1-2 (also the OrcaFlex
manual's "analytic catenary"); see ``/work/shared/REFERENCES.md``.

Conventions
-----------
* ``s`` (m) is the *unstretched* arc length, measured from the lower end A of the
  suspended span (for :func:`solve_touchdown`: from the anchor).
* ``x`` (m) is horizontal, ``y`` (m) vertical and positive upwards; the lower end
  A of a suspended span is the origin.
* ``H`` (N) is the horizontal component of the tension (constant along the
  cable: no horizontal load), ``V_A`` (N) the vertical component of the tension
  at A, so that V(s) = V_A + w*s; ``V_A < 0`` means the cable leaves A downwards
  (the lowest point lies inside the span).
* ``w`` (N/m) is the submerged weight per *unstretched* length, ``EA`` (N) the
  extensional rigidity with the linear law T = EA*e (strain e = ds*/ds - 1);
  ``EA = numpy.inf`` gives the inextensible catenary.  For a riser, w and T are
  the effective weight and tension (II.8, II.91).
* ``phi`` (rad) is the angle of the tangent above the horizontal, the Euler angle
  of the planar model (x_s = (1+e) cos(phi), y_s = (1+e) sin(phi)).

Closed forms (Irvine), with T(s) = sqrt(H**2 + (V_A + w*s)**2)::

    x(s) = H*s/EA + (H/w) * [asinh((V_A + w*s)/H) - asinh(V_A/H)]
    y(s) = (V_A*s + w*s**2/2)/EA + (T(s) - T(0))/w
    phi(s) = atan2(V_A + w*s, H)

The second line is Irvine's (H/w)[sqrt(1 + ((V_A+ws)/H)**2) - sqrt(1 + (V_A/H)**2)]
written with T, which stays well defined as H -> 0.  The differences of asinh and
of T are evaluated in forms free of cancellation (see :func:`asinh_increment`).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from .roots import brentq

#: Largest strain (T/EA) that :func:`solve_suspended` accepts by default: the linear
#: law T = EA*e is meaningless far beyond it (steel yields at ~0.2 %).
DEFAULT_MAX_STRAIN = 0.1


# --------------------------------------------------------------------------- #
# closed forms                                                                #
# --------------------------------------------------------------------------- #
def asinh_increment(a, delta):
    """asinh(a + delta) - asinh(a) for delta >= 0, without cancellation.

    When a and a + delta have the same sign the plain difference loses digits
    (both asinh are large and close); there it is written as
    log1p(delta * (1 + (2a + delta)/(sqrt(1+a^2) + sqrt(1+b^2))) / (a + sqrt(1+a^2)))
    for a >= 0 and mirrored (asinh is odd) for b = a + delta <= 0.

    Parameters
    ----------
    a, delta : array_like, broadcastable
        delta >= 0 (dimensionless).

    Returns
    -------
    numpy.ndarray, the broadcast shape
    """
    a, delta = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(delta, dtype=float))
    b = a + delta
    # Mirror the all-negative case onto the all-positive one: asinh(b) - asinh(a)
    # = asinh(-a) - asinh(-b), with -b >= 0 as the new lower argument.
    lower = np.where(b <= 0.0, -b, a)
    upper = lower + delta
    root_l, root_u = np.sqrt(1.0 + lower ** 2), np.sqrt(1.0 + upper ** 2)
    stable = np.log1p(delta * (1.0 + (lower + upper) / (root_l + root_u)) / (lower + root_l))
    same_sign = (a >= 0.0) | (b <= 0.0)
    return np.where(same_sign, stable, np.arcsinh(b) - np.arcsinh(a))


def _validate_cable(w: float, EA: float) -> None:
    if not w > 0.0:
        raise ValueError(f"w (submerged weight per length) must be > 0 N/m, got {w!r}")
    if not EA > 0.0:
        raise ValueError(f"EA (extensional rigidity) must be > 0 N (numpy.inf: inextensible), got {EA!r}")


def catenary_tension(s, H: float, V_A: float, w: float) -> np.ndarray:
    """Tension T(s) = sqrt(H^2 + (V_A + w s)^2) (N), shape of ``s``.

    Parameters
    ----------
    s : array_like
        Unstretched arc length from the lower end (m).
    H, V_A : float
        Horizontal tension and vertical force at the lower end (N).
    w : float
        Submerged weight per unstretched length (N/m).
    """
    s = np.asarray(s, dtype=float)
    return np.hypot(H, V_A + w * s)


def catenary_angle(s, H: float, V_A: float, w: float) -> np.ndarray:
    """Tangent angle above the horizontal, phi(s) = atan2(V_A + w s, H) (rad), shape of ``s``."""
    s = np.asarray(s, dtype=float)
    return np.arctan2(V_A + w * s, H)


def catenary_x(s, H: float, V_A: float, w: float, EA: float) -> np.ndarray:
    """Horizontal position x(s) - x(0) (m), shape of ``s``.

    x(s) = H s/EA + (H/w) [asinh((V_A + w s)/H) - asinh(V_A/H)]  (Irvine 1981).

    Parameters
    ----------
    s : array_like
        Unstretched arc length from the lower end (m), s >= 0.
    H : float
        Horizontal tension (N), > 0 (H = 0 is the vertical cable, x = 0).
    V_A : float
        Vertical force at the lower end (N).
    w : float
        Submerged weight per unstretched length (N/m), > 0.
    EA : float
        Extensional rigidity (N); ``numpy.inf`` for an inextensible cable.
    """
    s = np.asarray(s, dtype=float)
    if H == 0.0:
        return np.zeros_like(s)
    return H * s / EA + (H / w) * asinh_increment(V_A / H, w * s / H)


def catenary_y(s, H: float, V_A: float, w: float, EA: float) -> np.ndarray:
    """Vertical position y(s) - y(0) (m, up), shape of ``s``.

    y(s) = (V_A s + w s^2/2)/EA + (T(s) - T(0))/w  (Irvine 1981), with
    T(s) - T(0) = w s (2 V_A + w s) / (T(s) + T(0)) free of cancellation.

    Parameters are those of :func:`catenary_x`.
    """
    s = np.asarray(s, dtype=float)
    T_s, T_0 = catenary_tension(s, H, V_A, w), math.hypot(H, V_A)
    rise = s * (2.0 * V_A + w * s) / (T_s + T_0)  # (T(s) - T(0))/w
    return (V_A * s + 0.5 * w * s ** 2) / EA + rise


@dataclasses.dataclass(frozen=True)
class CatenaryProfile:
    """A catenary sampled at unstretched arc lengths ``s``; every array has the shape of ``s``.

    Attributes
    ----------
    s : numpy.ndarray
        Unstretched arc length (m).
    x, y : numpy.ndarray
        Position (m); y vertical, up.
    T : numpy.ndarray
        Tension (N).
    phi : numpy.ndarray
        Tangent angle above the horizontal (rad).
    """

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    T: np.ndarray
    phi: np.ndarray


def catenary_profile(s, H: float, V_A: float, w: float, EA: float) -> CatenaryProfile:
    """x, y, T, phi of a suspended catenary at ``s`` (lower end at the origin).

    Parameters are those of :func:`catenary_x`; ``s`` is array_like (m).
    """
    s = np.asarray(s, dtype=float)
    return CatenaryProfile(s=s, x=catenary_x(s, H, V_A, w, EA), y=catenary_y(s, H, V_A, w, EA),
                           T=catenary_tension(s, H, V_A, w), phi=catenary_angle(s, H, V_A, w))


# --------------------------------------------------------------------------- #
# solutions                                                                   #
# --------------------------------------------------------------------------- #
@dataclasses.dataclass(frozen=True)
class CatenarySolution:
    """A solved cable: grounded part (possibly empty) on a flat seabed, then a catenary.

    The unstretched arc length s runs from the lower end (the anchor) at s = 0 to
    the upper end at s = L.  On 0 <= s <= ``grounded_length`` the cable lies on the
    seabed y = 0 with tension H (frictionless: no axial load); from there to L it
    hangs as a catenary that starts with vertical force ``V_A`` (0 at a touchdown
    point, where the cable is tangent to the seabed).

    Attributes
    ----------
    L : float
        Unstretched length (m).
    w : float
        Submerged weight per unstretched length (N/m).
    EA : float
        Extensional rigidity (N), ``numpy.inf`` for inextensible.
    H : float
        Horizontal tension (N).
    V_A : float
        Vertical force at the start of the suspended part (N): the lower end of a
        fully suspended cable, 0 at a touchdown point.
    grounded_length : float
        Unstretched length on the seabed (m); 0 when the cable is fully suspended.
    """

    L: float
    w: float
    EA: float
    H: float
    V_A: float
    grounded_length: float = 0.0

    @property
    def suspended_length(self) -> float:
        """Unstretched length of the hanging part (m)."""
        return self.L - self.grounded_length

    @property
    def touches_down(self) -> bool:
        """True when part of the cable lies on the seabed."""
        return self.grounded_length > 0.0

    @property
    def touchdown_x(self) -> float:
        """Horizontal distance anchor -> touchdown point (m): the grounded part stretched by H/EA."""
        return self.grounded_length * (1.0 + self.H / self.EA)

    def profile(self, s) -> CatenaryProfile:
        """x, y, T, phi at the unstretched arc lengths ``s`` (array_like, m, 0 <= s <= L).

        Returns
        -------
        CatenaryProfile
            Arrays of the shape of ``s``; the anchor is the origin.
        """
        s = np.asarray(s, dtype=float)
        if np.any(s < 0.0) or np.any(s > self.L * (1.0 + 1e-12)):
            raise ValueError(f"s must lie in [0, L = {self.L} m]; got [{s.min()}, {s.max()}]")
        # Strict: at s = grounded_length both branches agree (V_A = 0 there), and a
        # fully suspended cable (grounded_length = 0) has no grounded point.
        grounded = s < self.grounded_length
        s_hang = np.maximum(s - self.grounded_length, 0.0)
        hang = catenary_profile(s_hang, self.H, self.V_A, self.w, self.EA)
        x_ground = s * (1.0 + self.H / self.EA)
        return CatenaryProfile(
            s=s,
            x=np.where(grounded, x_ground, self.touchdown_x + hang.x),
            y=np.where(grounded, 0.0, hang.y),
            T=np.where(grounded, self.H, hang.T),
            phi=np.where(grounded, 0.0, hang.phi),
        )

    def end_tensions(self) -> tuple[float, float]:
        """(T at the lower end s = 0, T at the upper end s = L) (N)."""
        T_lower = math.hypot(self.H, self.V_A) if not self.touches_down else self.H
        return T_lower, math.hypot(self.H, self.V_A + self.w * self.suspended_length)

    def end_angles(self) -> tuple[float, float]:
        """(phi at s = 0, phi at s = L) (rad above the horizontal)."""
        phi_lower = math.atan2(self.V_A, self.H) if not self.touches_down else 0.0
        return phi_lower, math.atan2(self.V_A + self.w * self.suspended_length, self.H)


# --------------------------------------------------------------------------- #
# the suspended span                                                          #
# --------------------------------------------------------------------------- #
def inextensible_solution(L: float, w: float, dx: float, dy: float) -> tuple[float, float]:
    """(H, V_A) of the inextensible catenary of length L through (0, 0) and (dx, dy).

    With a = H/w and xi = dx/(2a), the length satisfies
    sqrt(L^2 - dy^2) = 2 a sinh(xi), i.e. sinh(xi)/xi = sqrt(L^2 - dy^2)/dx,
    solved by brentq; then asinh(V_A/H) = asinh(dy/(2 a sinh xi)) - xi.

    Parameters
    ----------
    L : float
        Length (m), > sqrt(dx^2 + dy^2).
    w : float
        Weight per length (N/m), > 0.
    dx, dy : float
        Span (m, > 0) and rise (m) of the upper end over the lower one.

    Returns
    -------
    (H, V_A) : tuple of float
        Horizontal tension and vertical force at the lower end (N).
    """
    _validate_span(L, dx)
    chord = math.hypot(dx, dy)
    if not chord < L:
        raise ValueError(f"taut inextensible cable: chord sqrt(dx^2 + dy^2) = {chord:.6g} m "
                         f"is not shorter than the length L = {L:.6g} m")
    ratio = math.sqrt((L - dy) * (L + dy)) / dx  # sinh(xi)/xi > 1

    def log_sinhc_minus(xi):
        # log(sinh(xi)/xi) without overflow: sinh(xi) = e^xi (1 - e^-2xi)/2.
        return xi + math.log1p(-math.exp(-2.0 * xi)) - math.log(2.0 * xi) - math.log(ratio)

    # sinh(xi)/xi >= 1 + xi^2/6 bounds the root above by sqrt(6 (ratio - 1));
    # the function tends to -log(ratio) < 0 as xi -> 0.
    xi_hi = math.sqrt(6.0 * (ratio - 1.0))
    xi_lo = min(1e-3, xi_hi) * 1e-3
    while log_sinhc_minus(xi_lo) > 0.0:
        xi_lo *= 1e-3
    xi = brentq(log_sinhc_minus, xi_lo, xi_hi, xtol=1e-300, rtol=4 * np.finfo(float).eps)
    a = dx / (2.0 * xi)
    u_A = math.asinh(dy / (2.0 * a * math.sinh(xi))) - xi
    H = w * a
    return H, H * math.sinh(u_A)


def _validate_span(L: float, dx: float) -> None:
    if not L > 0.0:
        raise ValueError(f"L (unstretched length) must be > 0 m, got {L!r}")
    if not dx > 0.0:
        raise ValueError(f"dx (horizontal span) must be > 0 m (a vertical cable has H = 0), got {dx!r}")


def _initial_guess(L, w, EA, dx, dy):
    """(H, V_A) close to the elastic solution: the inextensible catenary of the
    length stretched by the mean strain, iterated; a straight taut cable when the
    chord is (nearly) as long as L."""
    chord = math.hypot(dx, dy)
    if chord < L * (1.0 - 1e-3):
        stretched = L  # >= L > chord throughout, so each inextensible problem is solvable
        for _ in range(4):
            H, V_A = inextensible_solution(stretched, w, dx, dy)
            mean_T = 0.5 * (math.hypot(H, V_A) + math.hypot(H, V_A + w * L))
            stretched = L * (1.0 + mean_T / EA)
        return H, V_A
    # Straight and taut: the tension that stretches L to the chord, along the chord,
    # with the weight shared by the two ends.
    T = EA * max(chord / L - 1.0, 1e-3) if np.isfinite(EA) else w * L
    return T * dx / chord, T * dy / chord - 0.5 * w * L


def _expand_bracket(f, lo, hi, *, positive=False, grow=2.0, max_steps=2000):
    """Widen [lo, hi] until the increasing function f changes sign.

    ``positive``: the variable must stay > 0, so the lower end is divided by
    ``grow`` instead of moved down by a multiple of the width.
    """
    f_lo, f_hi = f(lo), f(hi)
    for _ in range(max_steps):
        if f_lo <= 0.0 <= f_hi:
            return lo, hi
        width = hi - lo
        if f_lo > 0.0:
            lo = lo / grow if positive else lo - grow * width
            f_lo = f(lo)
        if f_hi < 0.0:
            hi = hi + grow * width
            f_hi = f(hi)
    raise RuntimeError(f"no sign change found in [{lo:.6g}, {hi:.6g}]")


def solve_suspended(L: float, w: float, EA: float, dx: float, dy: float,
                    max_strain: float = DEFAULT_MAX_STRAIN) -> CatenarySolution:
    """(H, V_A) of an elastic catenary of unstretched length L between two points.

    The upper end is at (dx, dy) relative to the lower end.  Solved as nested
    one-dimensional roots, each bracketed from a good starting guess
    (:func:`_initial_guess`) and found by Brent's method (:func:`solvers.roots.brentq`):

    * for a given H, the rise y(L) is strictly increasing in V_A
      (dy(L)/dV_A = L/EA + (sin phi_B - sin phi_A)/w > 0), so V_A(H) is unique;
    * the span x(L; H, V_A(H)) grows from 0 (H -> 0, hanging vertically) without
      bound (elastic) or to sqrt(L^2 - dy^2) (inextensible), so H is bracketed.

    Parameters
    ----------
    L : float
        Unstretched length (m), > 0.
    w : float
        Submerged weight per unstretched length (N/m), > 0.
    EA : float
        Extensional rigidity (N), > 0; ``numpy.inf`` for an inextensible cable.
    dx : float
        Horizontal span (m), > 0.
    dy : float
        Vertical rise of the upper end over the lower end (m, may be negative).
    max_strain : float
        Largest mean strain accepted (dimensionless); see Raises.

    Returns
    -------
    CatenarySolution
        With ``grounded_length = 0``.

    Raises
    ------
    ValueError
        For non-positive L, w, EA or dx; and at the taut-cable limit: when the
        chord sqrt(dx^2 + dy^2) is not shorter than L (inextensible) or than
        L*(1 + max_strain) (elastic: the cable would have to stretch by more than
        max_strain on average, beyond the range of the linear law T = EA*e).
    """
    _validate_cable(w, EA)
    _validate_span(L, dx)
    chord = math.hypot(dx, dy)
    reach = L * (1.0 + max_strain) if np.isfinite(EA) else L
    if not chord < reach:
        what = (f"the unstretched length L = {L:.6g} m stretched by max_strain = {max_strain:g} "
                f"(L*(1 + max_strain) = {reach:.6g} m)" if np.isfinite(EA)
                else f"the length L = {L:.6g} m of the inextensible (EA = inf) cable")
        raise ValueError(f"taut cable: the chord sqrt(dx^2 + dy^2) = {chord:.6g} m "
                         f"(dx = {dx:.6g} m, dy = {dy:.6g} m) is not shorter than {what}; "
                         f"shorten the span or lengthen the cable")

    H0, V0 = _initial_guess(L, w, EA, dx, dy)
    tiny = 4.0 * np.finfo(float).eps

    def vertical_force(H):
        def rise_error(V_A):
            return float(catenary_y(L, H, V_A, w, EA)) - dy
        lo, hi = _expand_bracket(rise_error, V0 - w * L, V0 + w * L)
        return brentq(rise_error, lo, hi, xtol=1e-15 * w * L, rtol=tiny)

    def span_error(H):
        return float(catenary_x(L, H, vertical_force(H), w, EA)) - dx

    H_lo, H_hi = _expand_bracket(span_error, 0.5 * H0, 2.0 * H0, positive=True)
    H = brentq(span_error, H_lo, H_hi, xtol=1e-15 * w * L, rtol=tiny)
    return CatenarySolution(L=float(L), w=float(w), EA=float(EA), H=float(H),
                            V_A=float(vertical_force(H)))


# --------------------------------------------------------------------------- #
# touchdown on a flat seabed                                                  #
# --------------------------------------------------------------------------- #
def _touchdown_horizontal_tension(L_s, w, EA, dy):
    """H of a catenary of length L_s tangent to the seabed (V_A = 0) that rises dy.

    From dy = w L_s^2/(2 EA) + (sqrt(H^2 + w^2 L_s^2) - H)/w: with
    d = dy - w L_s^2/(2 EA) > 0, H = w (L_s^2 - d^2)/(2 d) (>= 0 for L_s >= d).
    """
    d = dy - 0.5 * w * L_s ** 2 / EA
    return w * (L_s - d) * (L_s + d) / (2.0 * d)


def solve_touchdown(L: float, w: float, EA: float, dx: float, dy: float,
                    max_strain: float = DEFAULT_MAX_STRAIN) -> CatenarySolution:
    """A cable from an anchor on a flat frictionless seabed rising to a hang-off point.

    The anchor is the origin on the seabed y = 0, the hang-off point at (dx, dy),
    dy > 0.  A grounded length L_g lies on the seabed with tension H (no friction,
    so H is constant and stretches it to L_g (1 + H/EA)); the suspended length
    L_s = L - L_g leaves the touchdown point tangentially (V = 0).  For each L_s the
    rise fixes H in closed form (:func:`_touchdown_horizontal_tension`); L_s then
    follows from the span by Brent's method (:func:`solvers.roots.brentq`) on
    [L_hang, L], where L_hang is the length that hangs vertically (H = 0) over dy.

    When even L_s = L (touchdown at the anchor) reaches less than dx, the anchor
    lifts off: the fully suspended solution of :func:`solve_suspended` is returned
    (``grounded_length = 0``, ``V_A > 0`` the uplift at the anchor).

    Parameters
    ----------
    L : float
        Unstretched length (m), > 0.
    w : float
        Submerged weight per unstretched length (N/m), > 0.
    EA : float
        Extensional rigidity (N), > 0; ``numpy.inf`` for inextensible.
    dx : float
        Horizontal distance anchor -> hang-off (m), > 0.
    dy : float
        Height of the hang-off point above the seabed (m), > 0.
    max_strain : float
        Passed to :func:`solve_suspended` for the fully suspended fallback.

    Returns
    -------
    CatenarySolution
        ``grounded_length`` > 0 when the cable touches down; then ``V_A = 0``.

    Raises
    ------
    ValueError
        For non-positive inputs; when the cable is so long that, hanging
        vertically over dy, more than dx of it is left on the seabed (L - L_hang >
        dx: the grounded part is slack, H = 0, and its shape is not determined);
        at the taut limit (see :func:`solve_suspended`).
    """
    _validate_cable(w, EA)
    _validate_span(L, dx)
    if not dy > 0.0:
        raise ValueError(f"dy (hang-off height above the seabed) must be > 0 m, got {dy!r}")
    # Vertical hanging length: L_s + w L_s^2/(2 EA) = dy, in the form without cancellation.
    L_hang = 2.0 * dy / (1.0 + math.sqrt(1.0 + 2.0 * w * dy / EA))
    if L <= L_hang:
        return solve_suspended(L, w, EA, dx, dy, max_strain)
    if L - L_hang > dx:
        raise ValueError(f"slack cable: hanging vertically over dy = {dy:.6g} m takes L_hang = "
                         f"{L_hang:.6g} m, leaving L - L_hang = {L - L_hang:.6g} m on the seabed, more "
                         f"than the span dx = {dx:.6g} m; the grounded part has H = 0 and no unique shape")

    def span_error(L_s):
        H = _touchdown_horizontal_tension(L_s, w, EA, dy)
        if H <= 0.0:
            return L - L_s - dx
        grounded_x = (L - L_s) * (1.0 + H / EA)
        return grounded_x + float(catenary_x(L_s, H, 0.0, w, EA)) - dx

    # H -> infinity as the stretch term alone reaches dy (L_s -> sqrt(2 EA dy / w)).
    L_s_hi = min(L, math.sqrt(2.0 * EA * dy / w) * (1.0 - 1e-12))
    if span_error(L_s_hi) < 0.0:
        solution = solve_suspended(L, w, EA, dx, dy, max_strain)
        if solution.V_A < 0.0:
            raise RuntimeError(f"fully suspended fallback dips below the seabed (V_A = {solution.V_A:.6g} N)")
        return solution
    tiny = 4.0 * np.finfo(float).eps
    L_s = brentq(span_error, L_hang, L_s_hi, xtol=1e-15 * L, rtol=tiny)
    H = _touchdown_horizontal_tension(L_s, w, EA, dy)
    return CatenarySolution(L=float(L), w=float(w), EA=float(EA), H=float(H), V_A=0.0,
                            grounded_length=float(L - L_s))
