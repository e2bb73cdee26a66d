"""Stage 1 of :mod:`solvers.dynamics`: the time-stepping scheme's coefficients.

The generalised-alpha method for first-order systems (Jansen, Whiting & Hulbert,
CMAME 190 (2000) 305-319), applied to the cable and riser equations by Gobat &
Grosenbaugh (Ocean Eng. 28 (2001)): with W the unknowns and V = dW/dt,

    W_{n+1} = W_n + dt [(1 - gamma) V_n + gamma V_{n+1}],
    W_{n+af} = W_n + af (W_{n+1} - W_n),      V_{n+am} = V_n + am (V_{n+1} - V_n),

and the semi-discrete equations R(W, V, t) = 0 hold at (W_{n+af}, V_{n+am}, t_n + af dt).
One parameter, the spectral radius rho_inf in [0, 1] of the amplification matrix
as dt -> infinity, sets

    am = (3 - rho_inf) / (2 (1 + rho_inf)),   af = 1 / (1 + rho_inf),   gamma = 1/2 + am - af,

for which the method is second order and unconditionally stable on linear
problems; rho_inf = 1 has no numerical dissipation (am = af = gamma = 1/2: the
midpoint/trapezoid rule, which rings at low tension), rho_inf = 0 annihilates the
highest frequencies in one step.

Units: dt in s.
"""
from __future__ import annotations

import dataclasses
import math

#: The default spectral radius: damps the highest (unresolved) frequencies by half per
#: step while the resolved ones, dt omega << 1, lose a fraction O((dt omega)^3) per
#: cycle: the value Gobat & Grosenbaugh recommend for cable dynamics (0.5-0.6).
DEFAULT_RHO_INF = 0.5


@dataclasses.dataclass(frozen=True)
class GeneralizedAlpha:
    """The generalised-alpha coefficients of one spectral radius.

    Attributes
    ----------
    rho_inf : float
        Spectral radius at infinite step, 0 <= rho_inf <= 1.
    alpha_m, alpha_f, gamma : float
        The coefficients above.
    """

    rho_inf: float
    alpha_m: float
    alpha_f: float
    gamma: float

    @classmethod
    def from_rho(cls, rho_inf: float = DEFAULT_RHO_INF) -> "GeneralizedAlpha":
        """The second-order, unconditionally stable member with spectral radius ``rho_inf``."""
        rho = float(rho_inf)
        if not (math.isfinite(rho) and 0.0 <= rho <= 1.0):
            raise ValueError(f"rho_inf: expected a number in [0, 1], got {rho_inf!r}")
        am = (3.0 - rho) / (2.0 * (1.0 + rho))
        af = 1.0 / (1.0 + rho)
        return cls(rho, am, af, 0.5 + am - af)

    def rate_map(self, dt: float) -> tuple[float, float]:
        """(kappa, beta): V_{n+am} = kappa (W_{n+af} - W_n) + beta V_n.

        From the update rules, with X = W_{n+af}: W_{n+1} - W_n = (X - W_n) / af,
        V_{n+1} = (W_{n+1} - W_n) / (gamma dt) - (1 - gamma) / gamma V_n, so
        V_{n+am} = am / (af gamma dt) (X - W_n) + (1 - am / gamma) V_n.
        """
        return self.alpha_m / (self.alpha_f * self.gamma * dt), 1.0 - self.alpha_m / self.gamma

    def advance(self, w_n, v_n, x, dt: float):
        """(W_{n+1}, V_{n+1}) from W_n, V_n and the solved X = W_{n+af} (arrays of any one shape)."""
        w_next = w_n + (x - w_n) / self.alpha_f
        v_next = (w_next - w_n) / (self.gamma * dt) - (1.0 - self.gamma) / self.gamma * v_n
        return w_next, v_next

    def end_map(self, w_n):
        """(scale, offset): W_{n+1} = scale X + offset, the affine map of the solved X = W_{n+af}
        (:meth:`advance`; offset like w_n)."""
        scale = 1.0 / self.alpha_f
        return scale, (1.0 - scale) * w_n


#: The named schemes a caller may ask for: name -> spectral radius.
SCHEMES = {
    "generalized-alpha": DEFAULT_RHO_INF,
    "midpoint": 1.0,          # no numerical dissipation (energy-conserving on linear problems)
    "asymptotic-annihilation": 0.0,
}


def amplification_matrix(scheme: GeneralizedAlpha, z: complex):
    """The map (W_n, dt V_n) -> (W_{n+1}, dt V_{n+1}) on W' = lam W, z = lam dt, shape (2, 2).

    The step's equation V_{n+am} = lam W_{n+af}, with V_{n+am} = kappa (X - W_n) + beta V_n
    (:meth:`GeneralizedAlpha.rate_map`), gives X = W_{n+af} linearly in (W_n, V_n).
    """
    import numpy as np

    am, af, g = scheme.alpha_m, scheme.alpha_f, scheme.gamma
    k = am / (af * g)                  # kappa dt
    b = 1.0 - am / g                   # beta
    # k (X - W) + b V~ = z X  (V~ = dt V)  ->  X = (k W - b V~) / (k - z)
    x_w, x_v = k / (k - z), -b / (k - z)
    w_w, w_v = 1.0 + (x_w - 1.0) / af, x_v / af
    v_w, v_v = (w_w - 1.0) / g, w_v / g - (1.0 - g) / g
    return np.array([[w_w, w_v], [v_w, v_v]], dtype=complex)


def error_constant(scheme: GeneralizedAlpha) -> float:
    """|c| in W_{n+1} - W(t_{n+1}) = c dt^3 W''' + O(dt^4): the local error of the principal root.

    Measured on W' = lam W from the amplification matrix's eigenvalue closest to e^z at
    z = 1e-2, (mu(z) - e^z) / z^3; the O(z) remainder is 1e-2 relative, enough for a
    step-size controller (it scales the step by the cube root of the error).
    """
    import numpy as np

    z = 1e-2
    mu = np.linalg.eigvals(amplification_matrix(scheme, z))
    principal = mu[np.argmin(np.abs(mu - np.exp(z)))]
    return float(abs((principal - np.exp(z)) / z ** 3))
