"""Vessel motions from RAOs: the ``[vessel]`` table's RAO file read, interpolated, and turned into an end motion.

Stages, each a small pure function:

1. :func:`read_rao_table`: a plain CSV file -> :class:`RaoTable` (one-line errors naming the
   file, the line and the column).  Layout (scenes/README.md, "[vessel]"): ``#`` lines and blank
   lines are skipped; a header, then one row per (frequency, heading) of a full grid::

       period_s,heading_deg,surge_m_per_m,surge_phase_deg,heave_m_per_m,heave_phase_deg,...

   The first column is ``period_s`` (s) or ``frequency_rad_s`` (rad/s); the second
   ``heading_deg``, the direction the waves travel towards relative to the vessel's bow, from the
   bow towards the vessel's third axis (0: following seas, 180: head seas), in [0, 360]; then, for
   any of the six dofs of :data:`analysis.schema.MOTION_DOFS`, its amplitude per metre of wave
   amplitude (``<dof>_m_per_m`` for surge, heave, sway; ``<dof>_deg_per_m`` for roll, yaw, pitch)
   and its phase ``<dof>_phase_deg``.  A dof without columns does not move.
2. :meth:`RaoTable.interpolate`: (amplitude, phase) of each dof at frequencies omega and relative
   headings beta: linear in omega between the tabulated frequencies, on the phases unwrapped along
   omega (so a phase that turns through 360 deg between two rows is interpolated the short way);
   linear in heading between the two tabulated headings that bracket beta (the phase difference
   taken in [-180, 180)); between a zero amplitude and another the other's phase (a zero's phase
   means nothing: the complex RAO's linear interpolation); zero amplitude outside the table's frequency range; a heading outside the
   table's heading range (beta brought into [h_min, h_min + 360)) is refused by the caller.
3. :func:`vessel_motion_spec`: the sea state's components (:func:`analysis.waves.wave_components`)
   and the vessel -> a :class:`analysis.scene.MotionSpec` of harmonics for
   :class:`analysis.motions.EndMotion` (reference point the RAO origin, the ramp), below.

Phase convention
----------------
A wave component eta_i = a_i cos(k_i (x cos b_i + z sin b_i) - omega_i t + phase_i) has, at the
RAO origin X_o = (x_o, y_o, z_o), the elevation eta_i(X_o, t) = a_i cos(omega_i t - theta_i),
theta_i = k_i (x_o cos b_i + z_o sin b_i) + phase_i.  Dof j of the vessel then moves

    xi_j(t) = |RAO_j(omega_i, beta_i)| a_i cos(omega_i t - theta_i + phi_j(omega_i, beta_i)),

phi_j the table's phase: the motion's phase **lead** over the wave elevation at the RAO origin
(phi_j = 90 deg: the motion peaks a quarter period before the crest passes the origin).  The sum
over the components is the motion (linear superposition).

Axes
----
The table's dofs are in the vessel's axes: the bow e1 = (cos psi, 0, sin psi), up e2 = y and
e3 = e1 x e2 = (-sin psi, 0, cos psi), psi = ``vessel.heading_deg`` from x towards z (the sense
of the waves' ``direction_deg``), so beta_i = b_i - psi; at psi = 0 they are the scene's x, y, z.
Surge, heave, sway translate along e1, e2, e3; roll, yaw, pitch turn about e1, e2, e3 with the
signs of :mod:`analysis.motions` (positive pitch turns the bow up).  The harmonics stay in the
vessel's axes (``MotionSpec.heading`` = psi), and :class:`analysis.motions.EndMotion` turns them
into the scene's where it evaluates them: the translation H u and the rotation
R = H R_y(yaw) R_z(pitch) R_x(roll) H^T = R_e2(yaw) R_e3(pitch) R_e1(roll), H = R_y(-psi) (columns
e1, e2, e3), the exact finite rotation of the hull at any heading.  (The rotation vector
(roll, pitch) turned by psi into scene-axes angles, as this module did before, composed another
rotation, O(angle^2) off: on an SCR's hang-off 28 m from the RAO origin, rolling and pitching
2.2 deg in a sea 45 deg off the bow, 8 mm of a scene turned 30 deg from its unturned twin.)
"""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from .messages import SceneError, Where, did_you_mean, read_scene_data, show
from .scene import Harmonic, MotionSpec
from .schema import MOTION_DOFS

#: The first column: its name -> how a value becomes omega (rad/s).
FREQUENCY_COLUMNS = {"period_s": lambda v: 2.0 * math.pi / v, "frequency_rad_s": lambda v: v}
HEADING_COLUMN = "heading_deg"
_ROTATIONS = ("roll", "yaw", "pitch")


def amplitude_column(dof: str) -> str:
    """The CSV column of a dof's RAO amplitude: m per m, or deg per m for a rotation."""
    return f"{dof}_deg_per_m" if dof in _ROTATIONS else f"{dof}_m_per_m"


def phase_column(dof: str) -> str:
    """The CSV column of a dof's RAO phase (deg, lead over the wave elevation at the RAO origin)."""
    return f"{dof}_phase_deg"


#: Column name -> (dof, "amplitude" or "phase").
DOF_COLUMNS = {**{amplitude_column(d): (d, "amplitude") for d in MOTION_DOFS},
               **{phase_column(d): (d, "phase") for d in MOTION_DOFS}}
#: Slack (deg) within which a relative heading counts as on a tabulated heading: the round-off of
#: degrees -> radians -> degrees and of the wrap into [h_min, h_min + 360), far below any table's spacing.
HEADING_SLACK_DEG = 1e-9


@dataclasses.dataclass(frozen=True)
class RaoTable:
    """A vessel's RAOs on a full grid of F frequencies by H headings (SI: m/m, rad/m, rad).

    Attributes
    ----------
    source : str
        The file as read (for messages).
    omega : tuple of float, shape (F,)
        Angular frequencies (rad/s), increasing.
    heading_deg : tuple of float, shape (H,)
        Relative wave headings (deg, module docstring), increasing, in [0, 360].
    amplitude, phase : tuple of (dof, tuple of tuple of float), each (F, H)
        |RAO| per metre of wave amplitude (m/m or rad/m) and its phase lead (rad), unwrapped along omega,
        for the dofs the table gives.
    """

    source: str
    omega: tuple
    heading_deg: tuple
    amplitude: tuple
    phase: tuple

    @property
    def dofs(self) -> tuple[str, ...]:
        return tuple(d for d, _ in self.amplitude)

    def covers_heading(self, beta_deg: float) -> float | None:
        """beta (deg) brought into [h_min, h_min + 360) if the table's headings bracket it, else None."""
        lo, hi = self.heading_deg[0], self.heading_deg[-1]
        b = lo + (beta_deg - lo) % 360.0
        if b > hi + HEADING_SLACK_DEG and b - 360.0 < lo - HEADING_SLACK_DEG:
            return None
        return min(b, hi) if b <= hi + HEADING_SLACK_DEG else lo

    def interpolate(self, omega, beta_deg) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """{dof: (|RAO|, phase (rad))} at frequencies ``omega`` (rad/s) and relative headings ``beta_deg``
        (deg; each within the table's headings, :meth:`covers_heading`), both shape (N,) -> (N,) each.
        Linear in omega on the unwrapped phases, zero amplitude outside [omega_1, omega_F]; linear in
        heading, the phase difference between the two headings taken in [-pi, pi); next to a zero
        amplitude the other end's phase (:func:`_between`)."""
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        beta = np.atleast_1d(np.asarray(beta_deg, dtype=float))
        grid = np.asarray(self.omega)
        headings = np.asarray(self.heading_deg)
        if headings.size == 1:
            lower = upper = np.zeros(beta.size, dtype=int)
            weight = np.zeros(beta.size)
        else:
            upper = np.clip(np.searchsorted(headings, beta, side="left"), 1, headings.size - 1)
            lower = upper - 1
            weight = (beta - headings[lower]) / (headings[upper] - headings[lower])
        inside = (omega >= grid[0]) & (omega <= grid[-1])
        f_upper = np.clip(np.searchsorted(grid, omega, side="left"), 1, grid.size - 1)
        f_weight = np.clip((omega - grid[f_upper - 1]) / (grid[f_upper] - grid[f_upper - 1]), 0.0, 1.0)
        out = {}
        for (dof, amp), (_, ph) in zip(self.amplitude, self.phase):
            amp, ph = np.asarray(amp), np.asarray(ph)
            columns = [_between(amp[f_upper - 1, j], amp[f_upper, j], ph[f_upper - 1, j], ph[f_upper, j], f_weight)
                       for j in range(headings.size)]
            a_cols, p_cols = np.array([c[0] for c in columns]), np.array([c[1] for c in columns])
            n = np.arange(omega.size)
            p0, p1 = p_cols[lower, n], p_cols[lower, n] + np.remainder(
                p_cols[upper, n] - p_cols[lower, n] + math.pi, 2.0 * math.pi) - math.pi
            a, p = _between(a_cols[lower, n], a_cols[upper, n], p0, p1, weight)
            out[dof] = (np.where(inside, a, 0.0), p)
        return out


def _between(a0, a1, p0, p1, weight):
    """(amplitude, phase) a fraction ``weight`` of the way from (a0, p0) to (a1, p1), all shape (N,):
    both linear, except that a zero amplitude's phase, which means nothing (a table gives any number
    there), is the other end's -- so that where one end is zero the result is the linear interpolation
    of the complex RAO, w a1 e^{i p1}, whatever phase the table wrote beside the zero."""
    p0, p1 = np.where(a0 == 0.0, p1, p0), np.where(a1 == 0.0, p0, p1)
    return a0 + weight * (a1 - a0), p0 + weight * (p1 - p0)


def _fail(where: Where, key: str, file: Path, text: str) -> SceneError:
    return where.error(key, f"{file}: {text}")


def _header(line: str, lineno: int, file: Path, key: str, where: Where) -> list[str]:
    names = [h.strip() for h in line.split(",")]
    if names[0] not in FREQUENCY_COLUMNS:
        raise _fail(where, key, file, f"line {lineno}, column 1: expected period_s or frequency_rad_s, got "
                                      f"{show(names[0])}")
    if len(names) < 2 or names[1] != HEADING_COLUMN:
        raise _fail(where, key, file, f"line {lineno}, column 2: expected heading_deg, got "
                                      f"{show(names[1] if len(names) > 1 else '')}")
    for c, name in enumerate(names[2:], start=3):
        if name not in DOF_COLUMNS:
            raise _fail(where, key, file, f"line {lineno}, column {c}: unknown column {show(name)}; expected "
                                          f"<dof>_m_per_m / <dof>_deg_per_m and <dof>_phase_deg for a dof of "
                                          f"{', '.join(MOTION_DOFS)}{did_you_mean(name, list(DOF_COLUMNS))}")
        if name in names[2:c - 1]:
            raise _fail(where, key, file, f"line {lineno}, column {c}: {name} appears twice")
    for name in names[2:]:
        dof, part = DOF_COLUMNS[name]
        other = phase_column(dof) if part == "amplitude" else amplitude_column(dof)
        if other not in names:
            raise _fail(where, key, file, f"line {lineno}: {name} without {other} (each dof needs its amplitude "
                                          f"and its phase)")
    if len(names) == 2:
        raise _fail(where, key, file, f"line {lineno}: no dof columns (expected e.g. heave_m_per_m, "
                                      f"heave_phase_deg)")
    return names


def _row(line: str, lineno: int, names: list[str], file: Path, key: str, where: Where) -> list[float]:
    cells = line.split(",")
    if len(cells) != len(names):
        raise _fail(where, key, file, f"line {lineno}: expected {len(names)} columns, got {len(cells)}")
    values = []
    for c, (cell, name) in enumerate(zip(cells, names), start=1):
        try:
            v = float(cell)
        except ValueError:
            v = math.nan
        if not math.isfinite(v):
            raise _fail(where, key, file, f"line {lineno}, column {c} ({name}): expected a number, got "
                                          f"{show(cell.strip())}")
        expected, ok = _cell_rule(c, name, v)
        if not ok:
            raise _fail(where, key, file, f"line {lineno}, column {c} ({name}): expected {expected}, got {v:g}")
        values.append(v)
    return values


def _cell_rule(column: int, name: str, v: float) -> tuple[str, bool]:
    """(what a cell of ``column`` (1-based) must be, whether ``v`` is): a positive frequency or period,
    a heading in [0, 360], an amplitude >= 0; a phase is any number."""
    if column == 1:
        return "a positive number", v > 0.0
    if column == 2:
        return "a heading in [0, 360] deg", 0.0 <= v <= 360.0
    if DOF_COLUMNS[name][1] == "amplitude":
        return "a number >= 0", v >= 0.0
    return "a number", True


def read_rao_table(file: str | Path, key: str, where: Where) -> RaoTable:
    """The RAO table of a CSV file (module docstring, stage 1); ``key`` the scene key naming it.

    Raises
    ------
    SceneError
        One line naming ``key``, the file, and the line and column: an unreadable file or one that
        is not UTF-8 (a leading byte-order mark is skipped: :func:`read_scene_data`), a header
        that is not the layout, a cell that is not a number or out of range, a (frequency, heading)
        given twice or missing from the grid, fewer than two frequencies.
    """
    file = Path(file)
    text = read_scene_data(file, "RAO table", key, where)
    lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise _fail(where, key, file, "no header line (expected period_s,heading_deg,<dof columns>)")
    names = _header(lines[0][1], lines[0][0], file, key, where)
    to_omega = FREQUENCY_COLUMNS[names[0]]
    cells: dict[tuple[float, float], tuple[int, list[float]]] = {}
    for lineno, line in lines[1:]:
        values = _row(line, lineno, names, file, key, where)
        point = (to_omega(values[0]), values[1])
        if point in cells:
            raise _fail(where, key, file, f"line {lineno}: {names[0]} = {values[0]:g}, heading_deg = {values[1]:g} "
                                          f"already given on line {cells[point][0]}")
        cells[point] = (lineno, values)
    omegas = sorted({w for w, _ in cells})
    headings = sorted({h for _, h in cells})
    if len(omegas) < 2:
        raise _fail(where, key, file, f"expected at least two frequencies (the RAOs are interpolated in "
                                      f"frequency), got {len(omegas)}")
    for w in omegas:
        for h in headings:
            if (w, h) not in cells:
                shown = 2.0 * math.pi / w if names[0] == "period_s" else w
                raise _fail(where, key, file, f"no row for {names[0]} = {shown:g}, heading_deg = {h:g} (the "
                                              f"rows must fill the grid of frequencies by headings)")
    amplitude, phase = [], []
    for dof in MOTION_DOFS:
        if amplitude_column(dof) not in names:
            continue
        ia, ip = names.index(amplitude_column(dof)), names.index(phase_column(dof))
        scale = math.pi / 180.0 if dof in _ROTATIONS else 1.0
        amp = np.array([[scale * cells[(w, h)][1][ia] for h in headings] for w in omegas])
        ph = np.unwrap(np.radians([[cells[(w, h)][1][ip] for h in headings] for w in omegas]), axis=0)
        amplitude.append((dof, tuple(map(tuple, amp))))
        phase.append((dof, tuple(map(tuple, ph))))
    return RaoTable(str(file), tuple(omegas), tuple(headings), tuple(amplitude), tuple(phase))


# --------------------------------------------------------------------------- the vessel's motion
def vessel_harmonics(table: RaoTable, components, origin, heading: float) -> tuple[Harmonic, ...]:
    """The harmonics of the vessel's six dofs (its own axes, module docstring) in the sea of ``components``
    (:class:`analysis.waves.WaveComponents`, N of them), the RAOs read at each component's frequency
    and relative heading beta_i = b_i - ``heading`` (module docstring): per component and dof one
    :class:`analysis.scene.Harmonic` amplitude |c| sin(omega t + arg c + pi/2), i.e.
    |c| cos(omega t + arg c), c = |RAO| a e^{i(phi - theta)}.  Headings outside the table are for
    the caller to refuse (:meth:`RaoTable.covers_heading`)."""
    x_o, _, z_o = (float(v) for v in origin)
    omega, a, k, b = components.omega, components.amplitude, components.k, components.direction
    theta = k * (x_o * np.cos(b) + z_o * np.sin(b)) + components.phase
    beta = np.array([table.covers_heading(math.degrees(bi - heading)) for bi in b], dtype=float)
    raos = table.interpolate(omega, beta)
    vessel = {dof: amp * a * np.exp(1j * (ph - theta)) for dof, (amp, ph) in raos.items()}
    harmonics = []
    for i in range(omega.size):
        for dof in MOTION_DOFS:
            if dof not in vessel:
                continue
            c = vessel[dof][i]
            if abs(c) > 0.0:
                harmonics.append(Harmonic(dof, float(abs(c)), 2.0 * math.pi / float(omega[i]),
                                          float(np.angle(c)) + 0.5 * math.pi))
    return tuple(harmonics)


def vessel_motion_spec(table: RaoTable, components, origin, heading: float, ramp: float) -> MotionSpec:
    """The :class:`analysis.scene.MotionSpec` of the vessel's rigid-body motion: :func:`vessel_harmonics`
    in the vessel's axes (``heading``, rad), the rotations about the RAO origin ``origin`` (m, (3,)),
    times the ramp (s)."""
    return MotionSpec(harmonics=vessel_harmonics(table, components, origin, heading), ramp=ramp,
                      source=table.source, reference_point=tuple(float(v) for v in origin), heading=float(heading))
