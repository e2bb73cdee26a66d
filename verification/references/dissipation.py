r"""The numerical dissipation of the generalised-alpha method on an undamped mode, from its defining equations.

The method for first-order systems (Jansen, Whiting & Hulbert, CMAME 190 (2000) 305-319, eqs. 2-4,
the parameters of their eq. 20 for second order and a spectral radius rho_inf at infinite step):

    W_{n+1} = W_n + dt [(1 - gamma) V_n + gamma V_{n+1}],
    (1 - am) V_n + am V_{n+1} = lam [(1 - af) W_n + af W_{n+1}]          (on W' = lam W),

    am = (3 - rho_inf) / (2 (1 + rho_inf)),   af = 1 / (1 + rho_inf),   gamma = 1/2 + am - af.

With z = lam dt and U = dt V, one step maps (W_n, U_n) to (W_{n+1}, U_{n+1}) by G = L^-1 R,

    L = [[1, -gamma], [-z af, am]],      R = [[1, 1 - gamma], [z (1 - af), -(1 - am)]],

whose eigenvalues mu solve det(R - mu L) = 0, a quadratic in mu (:func:`characteristic`),
with the principal root mu_p -> e^z (mu_p = 1 at z = 0) and the spurious root -> (am - 1)/am.
An undamped mode of circular frequency omega has lam = +-i omega; its amplitude is multiplied by
|mu_p(i omega dt)| per step (the conjugate root for -i omega has the same modulus), its energy
(quadratic in the amplitude) by |mu_p|^2: the energy decays at the rate

    r = 2 ln |mu_p(i omega dt)| / dt    (1/s),

and a part of the start that is not the mode's (the spurious root's) dies as |mu_s|^n.

Nothing here calls the solver: the case compares this with the time-domain runs, and the tests
with :func:`solvers.dynamics.amplification_matrix` (the same method coded the other way round).
"""
from __future__ import annotations

import math

import numpy as np

#: Steps of the continuation of the principal root from z = 0 (its root is simple for |z| < oo, so
#: steps of |z|/CONTINUATION_STEPS never jump to the other root where the two are apart).
CONTINUATION_STEPS = 400


def coefficients(rho_inf: float) -> tuple[float, float, float]:
    """(am, af, gamma) of JWH 2000 eq. 20 for ``rho_inf`` in [0, 1]."""
    rho = float(rho_inf)
    if not 0.0 <= rho <= 1.0:
        raise ValueError(f"rho_inf: expected a number in [0, 1], got {rho_inf!r}")
    am = (3.0 - rho) / (2.0 * (1.0 + rho))
    af = 1.0 / (1.0 + rho)
    return am, af, 0.5 + am - af


def characteristic(rho_inf: float, z: complex) -> np.ndarray:
    """Coefficients (3,) of det(R - mu L) = c2 mu^2 + c1 mu + c0 (highest first), from L and R above."""
    am, af, g = coefficients(rho_inf)
    # det [[1 - mu, (1 - g) + mu g], [z (1 - af) + mu z af, -(1 - am) - mu am]]
    # = (1 - mu)(-(1 - am) - mu am) - ((1 - g) + mu g)(z (1 - af) + mu z af)
    c2 = am - g * z * af
    c1 = -am + (1.0 - am) - (1.0 - g) * z * af - g * z * (1.0 - af)
    c0 = -(1.0 - am) - (1.0 - g) * z * (1.0 - af)
    return np.array([c2, c1, c0], dtype=complex)


def roots(rho_inf: float, z: complex) -> tuple[complex, complex]:
    """(principal, spurious) roots at z, the principal followed by continuation from mu = 1 at z = 0."""
    principal = 1.0 + 0.0j
    for k in range(1, CONTINUATION_STEPS + 1):
        r = np.roots(characteristic(rho_inf, z * k / CONTINUATION_STEPS))
        principal = complex(r[np.argmin(np.abs(r - principal))])
    r = np.roots(characteristic(rho_inf, z))
    spurious = complex(r[np.argmax(np.abs(r - principal))])
    return principal, spurious


def energy_decay_rate(rho_inf: float, omega: float, dt: float) -> float:
    """r = 2 ln |mu_p(i omega dt)| / dt (1/s): the energy of an undamped mode of circular frequency omega
    (rad/s) is multiplied by e^{r dt} per step of dt (s)."""
    mu, _ = roots(rho_inf, 1j * omega * dt)
    return 2.0 * math.log(abs(mu)) / dt


def transient_steps(rho_inf: float, omega: float, dt: float, fraction: float = 1e-6) -> int:
    """Steps after which the spurious root's part of the start is below ``fraction`` of itself:
    ceil(ln fraction / ln |mu_s(i omega dt)|); 0 when |mu_s| = 1 (rho_inf = 1: it never dies, and
    there is no transient to wait for: no root loses energy)."""
    _, spurious = roots(rho_inf, 1j * omega * dt)
    size = abs(spurious)
    if size >= 1.0 - 1e-12:
        return 0
    return int(math.ceil(math.log(fraction) / math.log(size)))
