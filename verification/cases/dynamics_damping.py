r"""Area ``dynamics``: the structural damping Delta, Theta (II.1, II.2) and the seabed's contact damping.

Both are in the derived model (:mod:`derivation.damping`, switched on by the scene's
``[segments.damping]`` and ``environment.seabed.damping``), so ``riser modes`` linearises
them with the rest and ``riser simulate`` integrates them.  Each case has a closed-form
reference for the eigenvalue and a free oscillation started on the mode
(:func:`verification.builders.oscillations.free_oscillation`, the code path of
``riser simulate``), whose decay is held to the eigenvalue's as in
:mod:`verification.cases.dynamics_time` (with the scheme's own, predicted error subtracted
in a second record).

Cases
-----
``dynamics.time.structural_damping``
    the pinned-pinned tensioned beam of :mod:`verification.cases.dynamics_time` in air with
    mass-proportional damping, c_Delta = a m and c_Theta = a J.  Then the damping matrix
    is a times the mass matrix (translation and rotation alike), and every mode's
    eigenvalue is lambda = -a/2 +- i sqrt(w0^2 - a^2/4) exactly (w0 the undamped
    frequency): Re lambda = -a/2 for all modes, the reference of the ``riser modes``
    records; the free oscillation of mode 1 decays with the damping ratio ``riser modes``
    prints.
``dynamics.time.seabed_damping``
    a straight light pipe resting on the seabed between two pins, in contact all along,
    oscillating vertically: a beam on a damped elastic foundation,
    (m + J k^2) y_tt + c y_t + (EI k^4 + T k^2 + k_s) y = 0 for y = sin(k s) e^{lambda t},
    k = n pi / L (rotary inertia J = m D^2/16 of the tube about a diameter, no added mass
    and no drag: C_a = C_Dn = C_Dt = 0), so Re lambda = -c / (2 (m + J k^2)),
    the reference of the ``riser modes`` records; the free oscillation of mode 1 decays at
    that rate.  The pipe is nearly neutrally buoyant so that its static sag into the soil,
    whose slope couples a horizontal motion the seabed does not damp, is small (module
    constants).

Both cases also close the energy balance d/dt E = end power - P_e - D with the damping's
power D (:func:`energy_remainder`, :mod:`analysis.energy`) at the midpoint rule's second order.
"""
from __future__ import annotations

import functools
import math

import numpy as np

import analysis
from analysis.energy import EnergyBalance
from solvers.dynamics import integrate

from ..builders import oscillations as osc
from ..builders import user_path as up
from ..registry import Case, Measurement, register, verify_command
from .dynamics_time import BEAM, BEAM_AMPLITUDE, _details, measured

#: Mass-proportional damping of the beam, a (1/s): zeta = a / (2 |lambda|) = 0.028 in mode 1
#: (|lambda| = 5.42 1/s), a damping a structure has, resolved in 5 periods (decay e^-0.87).
BEAM_ALPHA = 0.3
#: Rotary inertia per length of the beam's solid 0.02 m tube about a diameter, m D^2/16 (kg m):
#: the seed's J_R (II.59) of a solid circular section.
BEAM_DIAMETER = 0.02
#: The runs' [dynamics]: tol 1e-6 gives omega h ~ 0.03 (the scheme's decay error 1.5e-4 of
#: Re lambda, predicted and subtracted in the residual record); order 6 as the statics.
DAMPED_DYNAMICS = dict(tol=1e-6, rho_inf=0.95, order=6)
DAMPED_PERIODS = 5.0
#: Modes whose eigenvalues are compared with the closed form.
MODES_COMPARED = 4

#: The pipe on the seabed (SI): L = 10 m pinned at both ends on the seabed (y = 0), stretched
#: 0.05 m (T = EA e = 1 kN), EI = 5e3 N m^2, D = 0.02 m, m = 0.4 kg/m against a displaced
#: 0.322 kg/m: submerged weight 0.77 N/m, static penetration W/k = 3.8 mm.  Its sag's largest
#: slope ~ W / sqrt(k T) = 1.7e-3 (in the ends' boundary layers of length sqrt(T/k) = 2.2 m)
#: couples a horizontal motion of relative energy ~ slope^2 ~ 3e-6 there, which the vertical
#: seabed damping does not damp; measured against the closed form: 4e-8 (mode 1) to 1e-6.
PIPE = dict(L=10.0, EA=2.0e5, EI=5.0e3, mass=0.4, stretch=0.05, diameter=0.02)
#: Seabed stiffness (N/m^2) and damping (N s/m^2): sqrt(k/m) = 22 1/s beside the beam's own
#: 21 1/s in mode 1 (|lambda| = 29.4 1/s); c/(2m) = 1.25 1/s, zeta = 0.042.
SEABED_K, SEABED_C = 200.0, 1.0
#: Largest displacement of the seeded mode (m): 1/38 of the penetration, so the pipe stays in
#: contact (near the pins, where the penetration vanishes, so does the mode, at a slope 30x less).
PIPE_AMPLITUDE = 1e-4

#: Tolerances (relative), with their reasons.
PROPORTIONAL_RTOL = 1e-8
PROPORTIONAL_REASON = ("mass-proportional damping keeps Re lambda = -a/2 exactly in the linearised problem and in "
                       "its collocation (the discrete damping matrix is a times the discrete mass matrix); what is "
                       "left is the eigen-solver's round-off, 1e-13 (mode 1) to 7e-11 (mode 4) measured; a damping "
                       "missing the rotational part (Theta) is off by J k^2/m = 2.5e-6 (mode 1) and fails, a wrong "
                       "factor or sign fails by O(1)")
SEABED_RTOL = 1e-5
SEABED_REASON = ("the closed form is that of the straight pipe; the static sag into the soil (slope <= 1.7e-3) "
                 "couples a horizontal motion the vertical seabed damping does not damp, of relative energy "
                 "<= slope^2 ~ 3e-6 (measured 4e-8 in mode 1 to 1e-6 in mode 2); the stretch's (1 + e) in the "
                 "rotary term is 1e-2 of J k^2/m = 2.5e-8; a damping of the whole velocity (not its vertical "
                 "part), no rotary term in the reference, or the damping outside the contact are off by "
                 ">= 2.5e-6 x n^2 or O(1)")
DECAY_RTOL = 1e-3
DECAY_REASON = ("the scheme's own error of the decay rate at the steps taken (1.5e-4 to 8e-4 of Re lambda, "
                "predicted from the amplification matrix and reported) and the rest (<= 1e-4: the residual record) "
                "hold inside; no damping, or a damping of a wrong factor, is off by O(1)")
#: The energy balance d/dt E = end power - P_e - D (analysis.energy, D the damping's power) on the midpoint
#: rule (rho_inf = 1, fixed steps): two periods of mode 1 at these steps per period.
ENERGY_PERIODS = 2.0
ENERGY_STEPS = (100, 200)
ENERGY_REMAINDER_TOL = 2e-3
ENERGY_REMAINDER_REASON = ("the midpoint rule's O((omega dt)^2) error of the balance at omega dt = 0.063: measured "
                           "1.2e-3 (beam) and 3.7e-4 (pipe) of the dissipated energy; a power D off by any factor "
                           "leaves O(1) of the dissipated energy at every step")
ENERGY_ORDER_TOL = 0.1
ENERGY_ORDER_REASON = ("the scheme's second order, its next term (omega dt)^2 ~ 4e-3 smaller; a balance missing a "
                       "term would not fall with dt (order ~0); measured 2.00 (beam) and 1.98 (pipe)")
RESIDUAL_TOL = 1e-4
RESIDUAL_REASON = ("what is left after the scheme's predicted error: the order-6 collocation's spatial error of "
                   "Re lambda, the amplitude's nonlinearity ((eps/L)^2 ~ 1e-8 for the beam; for the pipe on the "
                   "seabed eps/penetration = 1/38 acting at second order through the contact) and the peaks' "
                   "interpolation (~1e-5 of the rate); measured 4e-6 (beam) and 3e-5 (pipe)")


# --------------------------------------------------------------------------- #
# scenes                                                                      #
# --------------------------------------------------------------------------- #
def rotary_inertia(mass: float, diameter: float) -> float:
    """J of a solid circular tube about a diameter per length, m D^2/16 (kg m)."""
    return mass * diameter ** 2 / 16.0


def damped_beam_text(alpha: float = BEAM_ALPHA) -> str:
    """The tensioned beam of :data:`verification.cases.dynamics_time.BEAM` with c_Delta = a m, c_Theta = a J."""
    text = up.string_text(**BEAM)
    J = rotary_inertia(BEAM["mass"], BEAM_DIAMETER)
    table = f"[segments.damping]\ntranslational = {alpha * BEAM['mass']!r}\nrotational = {alpha * J!r}\n"
    return text.replace("[environment]", table + "[environment]", 1)


def pipe_on_seabed_text(damping: float = SEABED_C) -> str:
    """The pipe of :data:`PIPE` pinned at both ends on the seabed (y = 0), in still water."""
    p = PIPE
    return f"""
[riser]
name = "pipe_on_seabed"
[[segments]]
length = {p['L']!r}
EA = {p['EA']!r}
EI = {p['EI']!r}
outer_diameter = {p['diameter']!r}
mass_per_length = {p['mass']!r}
C_a = 0.0
C_Dn = 0.0
C_Dt = 0.0
[environment]
water_depth = 100.0
[environment.seabed]
stiffness = {SEABED_K!r}
damping = {damping!r}
[ends.bottom]
orientation = "pinned"
torsion = "fixed"
[ends.top]
x = {p['L'] + p['stretch']!r}
y = 0.0
z = 0.0
orientation = "pinned"
"""


def seabed_decay_rate(n: int) -> float:
    """-Re lambda of the pipe's n-th vertical mode on the damped seabed, c / (2 (m + J k^2)), k = n pi / L (1/s)."""
    k = n * math.pi / PIPE["L"]
    return SEABED_C / (2.0 * (PIPE["mass"] + rotary_inertia(PIPE["mass"], PIPE["diameter"]) * k ** 2))


# --------------------------------------------------------------------------- #
# the runs                                                                    #
# --------------------------------------------------------------------------- #
@functools.lru_cache(maxsize=1)
def beam_run() -> osc.FreeOscillation:
    """The damped beam started in mode 1."""
    scene = analysis.parse_scene(osc.with_dynamics(damped_beam_text(), **DAMPED_DYNAMICS), "damped_beam.toml")
    return osc.free_oscillation(scene, BEAM_AMPLITUDE, DAMPED_PERIODS, mode=0, n_modes=MODES_COMPARED)


@functools.lru_cache(maxsize=1)
def pipe_run() -> osc.FreeOscillation:
    """The pipe on the damped seabed started in mode 1."""
    scene = analysis.parse_scene(osc.with_dynamics(pipe_on_seabed_text(), **DAMPED_DYNAMICS), "pipe_on_seabed.toml")
    return osc.free_oscillation(scene, PIPE_AMPLITUDE, DAMPED_PERIODS, mode=0, n_modes=MODES_COMPARED)


@functools.lru_cache(maxsize=None)
def energy_remainder(text: str, amplitude: float, steps_per_period: int) -> tuple[float, float]:
    """Mode 1 of the scene ``text``, two periods at rho_inf = 1 with the fixed step T_1 / ``steps_per_period``:
    (max_t |balance| / the energy the damping took, that energy [J]), the balance E(t) - E(0) - end work +
    work of P_e + damping work (:meth:`analysis.energy.EnergyBalance.change`)."""
    scene = analysis.parse_scene(osc.with_dynamics(text, rho_inf=1.0, order=DAMPED_DYNAMICS["order"]), "energy.toml")
    statics = analysis.solve_scene(scene)
    modes = analysis.scene_modes(scene, n_modes=2, static=statics)
    lam, period = complex(modes.modes[0].eigenvalue), modes.modes[0].period
    settings = analysis.simulation_settings(scene, ENERGY_PERIODS * period)
    setup = analysis.dynamic_setup(scene, statics, settings)
    rest, s = osc.rest_state(setup, setup.mesh, settings.order)
    w1 = modes.state(0, s)
    balance = EnergyBalance(setup.discretisation)
    steps = int(round(ENERGY_PERIODS * steps_per_period))
    run = integrate(setup.problem, setup.mesh, rest + amplitude * w1.real, settings.duration,
                    v0=amplitude * (lam * w1).real, order=settings.order, rho_inf=1.0, dt=settings.duration / steps,
                    adaptive=False, settle=setup.at_rest, output_times=[0.0], observer=balance,
                    step_observer=balance, max_steps=steps + 1)
    if not run.success:
        raise RuntimeError(f"{scene.name}: the energy run failed: {run.message}")
    lost = float(balance.arrays()["damping_work"][-1])
    return float(np.abs(balance.change(balanced=True)).max() / lost), lost


def _energy_records(name: str, text: str, amplitude: float, variant: str) -> list[Measurement]:
    """The energy balance with the damping's power: its remainder at ENERGY_STEPS[0] steps per period and the
    observed order between ENERGY_STEPS."""
    (coarse, lost), (fine, _) = (energy_remainder(text, amplitude, n) for n in ENERGY_STEPS)
    order = math.log2(coarse / fine)
    details = {"remainder_coarse": coarse, "remainder_fine": fine, "dissipated_J": lost,
               "steps_per_period": list(ENERGY_STEPS), "command": verify_command(name)}
    return [Measurement(value=coarse, reference=0.0, variant=variant, units="",
                        metric=f"energy balance remainder / dissipated energy, {ENERGY_STEPS[0]} steps per period",
                        tolerance=ENERGY_REMAINDER_TOL, sense="at_most", relative=False,
                        details={**details, "tolerance_reason": ENERGY_REMAINDER_REASON}),
            Measurement(value=order, reference=2.0, variant=variant, units="",
                        metric="observed order of the energy balance with the damping's power",
                        tolerance=ENERGY_ORDER_TOL, relative=False,
                        details={**details, "tolerance_reason": ENERGY_ORDER_REASON})]


def _decay_records(name: str, run: osc.FreeOscillation, m: dict, extra: dict) -> list[Measurement]:
    """The damping ratio of the free oscillation against ``riser modes``'s, and its residual after the scheme's."""
    variant = run.setup.module.NAME
    deviation = (m["sigma"] - m["sigma_reference"]) / abs(m["sigma_reference"])
    scheme = m["scheme_sigma"] / abs(m["sigma_reference"])
    return [Measurement(value=m["damping_ratio"], reference=m["damping_ratio_reference"], variant=variant,
                        metric="damping ratio from the decay per cycle, mode 1", units="", tolerance=DECAY_RTOL,
                        relative=True,
                        details=_details(name, m, cycle_ratio=m["cycle_ratio"],
                                         cycle_ratio_reference=m["cycle_ratio_reference"],
                                         tolerance_reason=DECAY_REASON, **extra)),
            Measurement(value=deviation - scheme, reference=0.0, variant=variant,
                        metric="decay-rate deviation minus the scheme's predicted, mode 1", units="",
                        tolerance=RESIDUAL_TOL, relative=False,
                        details=_details(name, m, deviation=deviation, scheme_relative=scheme,
                                         tolerance_reason=RESIDUAL_REASON))]


def _eigenvalue_records(name: str, run: osc.FreeOscillation, m: dict, reference, tolerance: float,
                        reason: str, label: str) -> list[Measurement]:
    """Re lambda of each computed mode against ``reference(n)`` (1-based n)."""
    out = []
    for n, mode in enumerate(run.modes.modes, start=1):
        lam = complex(mode.eigenvalue)
        out.append(Measurement(value=lam.real, reference=reference(n), variant=run.modes.problem.module.NAME,
                               metric=f"Re lambda of mode {n} (riser modes) against {label}", units="1/s",
                               tolerance=tolerance, relative=True,
                               details=_details(name, m, eigenvalue=[lam.real, lam.imag],
                                                damping_ratio=mode.damping_ratio, tolerance_reason=reason)))
    return out


# --------------------------------------------------------------------------- #
# the cases                                                                   #
# --------------------------------------------------------------------------- #
def structural_damping_case() -> list[Measurement]:
    """The beam with mass-proportional structural damping: Re lambda = -a/2 in every mode, and mode 1's decay."""
    name = "dynamics.time.structural_damping"
    run = beam_run()
    m = measured(run)
    extra = {"alpha_per_s": BEAM_ALPHA, "c_Delta_N_s_m2": BEAM_ALPHA * BEAM["mass"],
             "c_Theta_N_s": BEAM_ALPHA * rotary_inertia(BEAM["mass"], BEAM_DIAMETER)}
    out = _eigenvalue_records(name, run, m, lambda n: -0.5 * BEAM_ALPHA, PROPORTIONAL_RTOL, PROPORTIONAL_REASON,
                              "-a/2 (mass-proportional damping)")
    energy = _energy_records(name, damped_beam_text(), BEAM_AMPLITUDE, run.setup.module.NAME)
    return out + _decay_records(name, run, m, extra) + energy


def seabed_damping_case() -> list[Measurement]:
    """The pipe on the damped seabed: Re lambda = -c/(2 (m + J k^2)) in every vertical mode, and mode 1's decay."""
    name = "dynamics.time.seabed_damping"
    run = pipe_run()
    m = measured(run)
    extra = {"seabed_stiffness_N_m2": SEABED_K, "seabed_damping_N_s_m2": SEABED_C,
             "closed_form_sigma": -seabed_decay_rate(1),
             "sigma_vs_closed_form": m["sigma"] / -seabed_decay_rate(1) - 1.0}
    out = _eigenvalue_records(name, run, m, lambda n: -seabed_decay_rate(n), SEABED_RTOL, SEABED_REASON,
                              "-c/(2 (m + J k^2)) (damped elastic foundation)")
    energy = _energy_records(name, pipe_on_seabed_text(), PIPE_AMPLITUDE, run.setup.module.NAME)
    return out + _decay_records(name, run, m, extra) + energy


def register_cases() -> None:
    """The damping cases (:func:`verification.cases.dynamics.register_cases` calls it)."""
    register(Case(name="dynamics.time.structural_damping", area="dynamics", variant="scene",
                  reference="closed form Re lambda = -a/2 of mass-proportional damping (c_Delta = a m, "
                            "c_Theta = a J) for riser modes; riser modes's damping ratio for the free oscillation",
                  metric="Re lambda", units="1/s", tolerance=PROPORTIONAL_RTOL, relative=True, quick=True,
                  tolerance_reason=PROPORTIONAL_REASON, compute=structural_damping_case))
    register(Case(name="dynamics.time.seabed_damping", area="dynamics", variant="scene",
                  reference="closed form Re lambda = -c/(2 (m + J k^2)) of a straight pipe on a damped elastic "
                            "seabed for riser modes; riser modes's damping ratio for the free oscillation",
                  metric="Re lambda", units="1/s", tolerance=SEABED_RTOL, relative=True, quick=True,
                  tolerance_reason=SEABED_REASON, compute=seabed_damping_case))
