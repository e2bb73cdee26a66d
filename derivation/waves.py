"""Linear (Airy) waves in finite depth: the velocity potential, its kinematics and their checks.

Frame (the scene's, seed II.2): y points up, x and z are horizontal.  Here the
vertical coordinate is ``zeta = y - h_w``, the elevation above the mean water
level (the scene's sea surface y = h_w); the seabed is at ``zeta = -h``
(h = the water depth).  A wave of amplitude a, angular frequency omega and
wavenumber k travels towards the horizontal direction (cos beta, sin beta) in
(x, z), beta measured from x towards z as the current's ``direction_deg``; its
phase is

    theta = k (x cos beta + z sin beta) - omega t + phase,

its elevation eta = a cos theta, and its velocity potential (u = grad Phi)

    Phi = (g a / omega) cosh(k (zeta + h)) / cosh(k h) sin theta

(written with exponentials that cannot overflow, :func:`depth_factor`).
Phi is written with g, k and omega independent: the free-surface condition holds
only where omega^2 = g k tanh(k h) (the dispersion relation), and
:func:`wave_checks` shows exactly that.  The kinematics derived from it:

* velocity u = (Phi_x, Phi_zeta, Phi_z) (m/s);
* acceleration du/dt (m/s^2), the local (linear) acceleration: the convective
  part (u . grad) u is of second order in a k and dropped with it;
* dynamic pressure p_d = -rho Phi_t (Pa), the linearised Bernoulli equation
  (the hydrostatic part rho g (h_w - y) is the scene's, not the wave's);
* elevation eta = -(1/g) Phi_t at zeta = 0 (the linear dynamic condition).

:func:`wave_checks` (the ledger's way: a relation and the computation that
decides it) proves, symbolically, Laplace's equation in the fluid, the seabed
condition Phi_zeta = 0 at zeta = -h, the linear kinematic (eta_t = Phi_zeta) and
dynamic (g eta + Phi_t = 0) conditions at zeta = 0 and their combination
Phi_tt + g Phi_zeta = 0, each after substituting the dispersion relation (and the
combined condition's residual is shown *not* to vanish without it).

Above the mean level the linear kinematics are not defined; how the numeric
evaluation extends them (Wheeler stretching) is :mod:`analysis.waves`'s.  The
numeric module ``generated/waves.py`` is generated from :func:`wave_fields` by
:mod:`derivation.wave_codegen`.
"""
from __future__ import annotations

import dataclasses

import sympy as sp

#: Symbols, in the argument order of the generated functions.
x, zeta, z, t = sp.symbols("x zeta z t", real=True)
a, omega, k, h, g, rho = sp.symbols("a omega k h g rho", positive=True)
beta, phase = sp.symbols("beta phase", real=True)

#: The point and time, then the wave's parameters.
POINT = (x, zeta, z, t)
WAVE = (a, omega, k, beta, phase, h, g)


def wave_phase() -> sp.Expr:
    """theta = k (x cos beta + z sin beta) - omega t + phase (rad)."""
    return k * (x * sp.cos(beta) + z * sp.sin(beta)) - omega * t + phase


def depth_factor() -> sp.Expr:
    """cosh(k (zeta + h)) / cosh(k h), written as exp(k zeta) (1 + e^{-2k(zeta+h)}) / (1 + e^{-2kh}).

    The same function (:func:`wave_checks`, ``depth_factor``), but every exponent is <= 0 in the
    water (-h <= zeta <= 0): cosh(k h) overflows a float from k h = 710 on (a 2 s wave in 3000 m),
    this form never does, and deep water (e^{-2kh} -> 0) is its exp(k zeta) without a special case.
    """
    return sp.exp(k * zeta) * (1 + sp.exp(-2 * k * (zeta + h))) / (1 + sp.exp(-2 * k * h))


def potential() -> sp.Expr:
    """Phi (m^2/s) of one linear wave in depth h, with g, k, omega independent (module docstring)."""
    return g * a / omega * depth_factor() * sp.sin(wave_phase())


def elevation() -> sp.Expr:
    """eta = a cos theta (m), the free surface above the mean level."""
    return a * sp.cos(wave_phase())


def dispersion_g() -> sp.Expr:
    """g from the dispersion relation omega^2 = g k tanh(k h): g = omega^2 / (k tanh(k h))."""
    return omega ** 2 / (k * sp.tanh(k * h))


def gradient(f: sp.Expr) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(f_x, f_zeta, f_z): the gradient in the scene's axes (x, y, z), y = h_w + zeta."""
    return sp.diff(f, x), sp.diff(f, zeta), sp.diff(f, z)


@dataclasses.dataclass(frozen=True)
class WaveFields:
    """The derived kinematics of one linear wave, each a SymPy expression in :data:`POINT` and :data:`WAVE`.

    Attributes
    ----------
    potential : Phi (m^2/s)
    velocity : (u_x, u_y, u_z) = grad Phi (m/s)
    acceleration : (du_x/dt, du_y/dt, du_z/dt) (m/s^2)
    pressure_over_rho : p_d / rho = -Phi_t (m^2/s^2)
    elevation : eta (m)
    """

    potential: sp.Expr
    velocity: tuple
    acceleration: tuple
    pressure_over_rho: sp.Expr
    elevation: sp.Expr


def wave_fields() -> WaveFields:
    """Phi and what is derived from it (module docstring); the expressions the generator prints."""
    phi = potential()
    velocity = gradient(phi)
    return WaveFields(potential=phi, velocity=velocity,
                      acceleration=tuple(sp.diff(u, t) for u in velocity),
                      pressure_over_rho=-sp.diff(phi, t), elevation=elevation())


#: The coordinates of the slopes, in the scene's axes (x, y, z): y = h_w + zeta, so d/dy = d/dzeta.
COORDINATES = (x, zeta, z)


@dataclasses.dataclass(frozen=True)
class WaveSlopes:
    """The position slopes of :class:`WaveFields` at the linear (unstretched) coordinates, each a
    SymPy expression in :data:`POINT` and :data:`WAVE`.

    Attributes
    ----------
    velocity, acceleration : tuple of 3 tuples of 3
        [i][j] = d(u_i) / d(coordinate j) and d(du_i/dt) / d(coordinate j), coordinates
        :data:`COORDINATES` (1/s, 1/s^2).
    elevation : tuple of 2
        (eta_x, eta_z), the surface's slopes (-).
    """

    velocity: tuple
    acceleration: tuple
    elevation: tuple


def wave_slopes(fields: WaveFields | None = None) -> WaveSlopes:
    """The x-, zeta- and z-derivatives of the velocity and acceleration of :func:`wave_fields`, and
    eta's x- and z-derivatives: what the chain rule through a stretching (analysis.waves) is made of."""
    f = wave_fields() if fields is None else fields
    return WaveSlopes(velocity=tuple(gradient(u) for u in f.velocity),
                      acceleration=tuple(gradient(du) for du in f.acceleration),
                      elevation=(sp.diff(f.elevation, x), sp.diff(f.elevation, z)))


#: The six fields of one wave as symbols, in the order of the generated ``kinematics``:
#: :func:`slopes_in_fields` writes the slopes in them.
FIELD_SYMBOLS = sp.symbols("u_x u_y u_z du_x du_y du_z", real=True)
#: eta as a symbol (the generated ``elevation``'s output).
ETA = sp.Symbol("eta", real=True)


def slopes_in_fields() -> WaveSlopes:
    """:func:`wave_slopes` written in the wave's own fields (:data:`FIELD_SYMBOLS`): each slope is a
    multiple of one field or two, so that the generated slopes cost one product each.

    A plane wave depends on x, z, t through theta alone, so d/dx = k cos beta d/dtheta =
    -(k cos beta / omega) d/dt and d/dz = -(k sin beta / omega) d/dt; d2/dt2 = -omega^2 on every
    field (a sine or cosine of theta).  Hence, with c_x = k cos beta / omega, c_z = k sin beta / omega,

    * d u_i/dx = -c_x du_i,  d u_i/dz = -c_z du_i;  d du_i/dx = omega^2 c_x u_i,  d du_i/dz = omega^2 c_z u_i;
    * the zeta-slopes from the irrotational flow (d u_x/d zeta = d u_y/dx, d u_z/d zeta = d u_y/dz)
      and Laplace's equation (d u_y/d zeta = -(d u_x/dx + d u_z/dz)), the same for du.

    That they are the derivatives is :func:`slope_checks`'s (symbolically) and the verification's
    ``waves.kinematics.generated`` (numerically, against complex steps of the generated fields).
    """
    ux, uy, uz, ax, ay, az = FIELD_SYMBOLS
    cx, cz = k * sp.cos(beta) / omega, k * sp.sin(beta) / omega
    w2 = omega ** 2
    velocity = ((-cx * ax, -cx * ay, -cz * ax),
                (-cx * ay, cx * ax + cz * az, -cz * ay),
                (-cx * az, -cz * ay, -cz * az))
    acceleration = ((w2 * cx * ux, w2 * cx * uy, w2 * cz * ux),
                    (w2 * cx * uy, -w2 * (cx * ux + cz * uz), w2 * cz * uy),
                    (w2 * cx * uz, w2 * cz * uy, w2 * cz * uz))
    return WaveSlopes(velocity=velocity, acceleration=acceleration, elevation=wave_slopes().elevation)


#: cos theta and sin theta of :func:`wave_phase` as symbols: :func:`phase_form` writes the fields in them.
COS_THETA, SIN_THETA = sp.symbols("cos_theta sin_theta", real=True)


def phase_form(expr: sp.Expr) -> sp.Expr:
    """``expr`` with cos(theta) and sin(theta) replaced by :data:`COS_THETA` and :data:`SIN_THETA`.

    Every field of one wave depends on x, z and t through its phase theta alone: in this form it is a
    function of zeta, the phase's cosine and sine and the wave's parameters, so that a sea's
    elevation (needed first, for the stretching) and its kinematics share one evaluation of the
    phases (analysis.waves).  Raises ValueError if x, z or t remain (an expression not of that kind).
    """
    theta = wave_phase()
    out = expr.xreplace({sp.cos(theta): COS_THETA, sp.sin(theta): SIN_THETA})
    left = out.free_symbols & {x, z, t, phase}
    if left:
        raise ValueError(f"phase_form: {sorted(map(str, left))} remain outside cos(theta), sin(theta)")
    return out


# --------------------------------------------------------------------------- checks
@dataclasses.dataclass(frozen=True)
class WaveCheck:
    """One condition the potential must meet, and whether the computation says it does.

    Attributes
    ----------
    name : str
        Short identifier (``laplace``, ``seabed``, ...).
    title : str
        What the condition says.
    residual : sympy.Expr
        lhs - rhs of the condition, before the dispersion relation is used.
    with_dispersion : bool
        Whether g was replaced by omega^2 / (k tanh(k h)) before simplifying.
    expect_zero : bool
        True for a condition the wave must meet; False for the control (the
        combined free-surface condition without the dispersion relation).
    vanishes : bool
        Whether the residual simplified to 0.
    """

    name: str
    title: str
    residual: sp.Expr
    with_dispersion: bool
    expect_zero: bool
    vanishes: bool

    @property
    def agrees(self) -> bool:
        return self.vanishes == self.expect_zero

    def as_record(self) -> dict:
        return {"name": self.name, "title": self.title, "residual": sp.latex(self.residual),
                "with_dispersion": self.with_dispersion, "expect_zero": self.expect_zero,
                "vanishes": self.vanishes, "agrees": self.agrees, "method": "symbolic"}


def _vanishes(expr: sp.Expr, with_dispersion: bool) -> bool:
    """Whether ``expr`` is identically 0 (after g -> omega^2/(k tanh kh) when asked): hyperbolic
    functions rewritten as exponentials, then brought to one canonical fraction (``cancel``) of
    polynomials in those exponentials and the sines and cosines of the phase.  A 0 there is a
    proof; ``simplify`` decides the same in seconds more (15 s for the free surface, measured)."""
    if with_dispersion:
        expr = expr.subs(g, dispersion_g())
    return sp.cancel(sp.expand(expr.rewrite(sp.exp))) == 0


def _check(name, title, residual, with_dispersion, expect_zero=True) -> WaveCheck:
    return WaveCheck(name, title, residual, with_dispersion, expect_zero, _vanishes(residual, with_dispersion))


def wave_checks() -> tuple[WaveCheck, ...]:
    """The conditions of linear wave theory on :func:`potential`, each decided symbolically.

    * ``depth_factor``: the overflow-safe form of :func:`depth_factor` is the textbook one;
    * ``laplace``: Phi_xx + Phi_zeta,zeta + Phi_zz = 0 in the fluid (any g);
    * ``seabed``: Phi_zeta = 0 at zeta = -h (no flow through the flat seabed);
    * ``kinematic_surface``: eta_t - Phi_zeta = 0 at zeta = 0 (with the dispersion relation);
    * ``dynamic_surface``: g eta + Phi_t = 0 at zeta = 0 (linearised Bernoulli; any g);
    * ``free_surface``: Phi_tt + g Phi_zeta = 0 at zeta = 0 (the two combined; with it);
    * ``free_surface_needs_dispersion``: the same residual without the dispersion relation
      must *not* vanish: the check can fail.
    """
    phi, eta = potential(), elevation()
    u = gradient(phi)
    hyperbolic = g * a / omega * sp.cosh(k * (zeta + h)) / sp.cosh(k * h) * sp.sin(wave_phase())
    laplace = sum(sp.diff(c, v) for c, v in zip(u, (x, zeta, z)))
    surface = {zeta: 0}
    combined = (sp.diff(phi, t, 2) + g * sp.diff(phi, zeta)).subs(surface)
    return (
        _check("depth_factor", "the potential is (g a / omega) cosh(k (zeta + h)) / cosh(k h) sin theta",
               phi - hyperbolic, False),
        _check("laplace", "Laplace's equation in the fluid", laplace, False),
        _check("seabed", "no flow through the seabed: Phi_zeta = 0 at zeta = -h",
               sp.diff(phi, zeta).subs(zeta, -h), False),
        _check("kinematic_surface", "kinematic free-surface condition eta_t = Phi_zeta at zeta = 0",
               (sp.diff(eta, t) - sp.diff(phi, zeta)).subs(surface), True),
        _check("dynamic_surface", "dynamic free-surface condition g eta + Phi_t = 0 at zeta = 0",
               (g * eta + sp.diff(phi, t)).subs(surface), False),
        _check("free_surface", "combined free-surface condition Phi_tt + g Phi_zeta = 0 at zeta = 0",
               combined, True),
        _check("free_surface_needs_dispersion", "the combined condition without omega^2 = g k tanh(k h) "
               "(must not vanish)", combined, False, expect_zero=False),
    )


def slope_checks() -> tuple[WaveCheck, ...]:
    """Each slope of :func:`slopes_in_fields`, its fields replaced by :func:`wave_fields`, against the
    derivative of :func:`wave_slopes` (any g): one check per field and coordinate, ``slope_<field>_<coordinate>``."""
    fields = wave_fields()
    values = dict(zip(FIELD_SYMBOLS, (*fields.velocity, *fields.acceleration)))
    exact, written = wave_slopes(fields), slopes_in_fields()
    names = [str(s) for s in FIELD_SYMBOLS]
    rows = zip(names, (*exact.velocity, *exact.acceleration), (*written.velocity, *written.acceleration))
    return tuple(_check(f"slope_{name}_{c}", f"d {name} / d {c} as written in the fields is the derivative",
                        w.xreplace(values) - e, False)
                 for name, exact_row, written_row in rows
                 for c, e, w in zip(("x", "zeta", "z"), exact_row, written_row))
