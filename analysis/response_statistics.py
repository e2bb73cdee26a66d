"""The response a riser engineer reads from a run: statistics and spectra over the post-ramp window.

* :func:`response_window`: the output times the statistics and spectra use: from the end of
  the start-up transient t_0 (:func:`analysis.sea_surface.response_start`: the longest ramp of
  the waves and of the ends' motions) to the last output time reached at the output interval
  (a last, shorter interval up to the duration is dropped, so the samples are equally spaced);
* :func:`response_statistics`: max, min, mean and standard deviation (numpy's, ddof = 0) over
  the window of the top tension, of the touchdown's curvature (on the state's polynomial at the
  instantaneous touchdown, :mod:`analysis.touchdown_series`; output times without a touchdown
  are left out and counted) and, with waves, of the elevation over the hang-off;
* :func:`response_spectra`: one-sided power spectral densities (per Hz) of the top tension and
  of the elevation over the hang-off by Welch's method (:func:`scipy.signal.welch`) with the
  settings of :func:`welch_settings`: Hann windows of 2 n / (K + 1) samples for K =
  :data:`WELCH_SEGMENTS` half-overlapping segments over the window's n samples, lengthened to
  hold :data:`PERIODS_PER_SEGMENT` of the scene's slowest period (the wave's T or T_p, the end
  motions' slowest harmonic, a time series' strongest component) where the window allows (at least :data:`MIN_SEGMENT_SAMPLES`, at
  most n: a short run gets one segment, a Hann periodogram), each segment's mean removed; with the target
  spectrum of the sea: JONSWAP in Hz, S_f(f) = 2 pi S(2 pi f) over the components' band (zero
  outside it, where no component is), or a regular wave's line, variance H^2/8 at 1/T;
* :func:`write_spectra` (``spectra.csv``) and :func:`plot_spectra` (``spectra.png``).

Units SI; frequencies in Hz.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .output import write_columns
from .sea_surface import HANGOFF_CHANNEL, response_start
from .touchdown_series import TOUCHDOWN_CURVATURE

#: Statistics need at least this many post-ramp outputs: the standard deviation of n samples
#: scatters by ~1/sqrt(2 (n - 1)) of itself, 24 % at 10 (one output gave a std of 0).
MIN_STATISTICS_SAMPLES = 10
#: Half-overlapping Welch segments over the window: 7 (the record split in 4, overlapping by half)
#: trades resolution (1 / (segment length)) for the estimate's scatter (about 1/sqrt(7 * 0.9) of it
#: per bin for Hann at 50 %, against 1 for a single periodogram).
WELCH_SEGMENTS = 7
#: A Welch segment holds at least this many of the scene's slowest periods when the window allows:
#: a regular wave's line then falls within 1/8 of its frequency of a bin and the Hann window's
#: weighting of whole periods leaves its variance within a few per cent (1.25 periods per
#: segment, the 7-segment rule's on a 50 s window of a 10 s wave, measured m0 23 % high).
PERIODS_PER_SEGMENT = 8
#: The shortest Welch segment (samples): below it the window leaves a handful of bins.
MIN_SEGMENT_SAMPLES = 16
#: The most equally spaced samples a time-series column is resampled on to find its strongest period
#: (a 3 h record at 0.01 s is 1.08e6 rows; 2^20 keeps its FFT well under a second).
SERIES_PERIOD_SAMPLES = 2 ** 20
#: Fewer window samples than this: no spectra (nothing to resolve).
MIN_SPECTRUM_SAMPLES = 8
#: An output time within this fraction of the output interval of t_0 counts as at t_0 (the output
#: times are 0, dt, 2 dt, ... in floating point: 60 * 0.1 = 6.000000000000001).
TIME_SLACK = 1e-9


def response_window(times: np.ndarray, interval: float, start: float) -> np.ndarray:
    """Indices (n,) of the output times ``times`` (K,) in the window: t >= ``start`` (s) and on the
    grid of the output ``interval`` (s) from the first of them (module docstring)."""
    times = np.asarray(times, dtype=float)
    chosen = np.flatnonzero(times >= start - TIME_SLACK * interval)
    if not chosen.size:
        return chosen
    steps = (times[chosen] - times[chosen[0]]) / interval
    return chosen[np.abs(steps - np.round(steps)) < 1e-6]


def series_period(times, values) -> float | None:
    """The period (s) of the strongest component of one time-series column, ``values`` at ``times``
    (increasing, s): the peak of the periodogram of the column interpolated linearly onto equal steps
    of the rows' median spacing, its mean removed (at most :data:`SERIES_PERIOD_SAMPLES` of them); None
    for a column that does not move.  A series carries no period of its own: this is the one a
    spectrum must resolve, as T_p is a sea's (a single excursion's is the record's length)."""
    times = np.asarray(times, dtype=float)
    values = np.asarray(values, dtype=float)
    span = float(times[-1] - times[0]) if times.size > 1 else 0.0
    if span <= 0.0:
        return None
    n = min(SERIES_PERIOD_SAMPLES, int(round(span / float(np.median(np.diff(times))))) + 1)
    step = span / (n - 1)
    sampled = np.interp(times[0] + step * np.arange(n), times, values)
    amplitude = np.abs(np.fft.rfft(sampled - sampled.mean()))
    if amplitude.size < 2 or not np.max(amplitude[1:]) > 0.0:
        return None
    return n * step / (1 + int(np.argmax(amplitude[1:])))


def slowest_period(scene) -> float | None:
    """The scene's slowest period (s): the regular wave's T or the sea's T_p, the end motions'
    slowest harmonic and the period of each time-series column's strongest component
    (:func:`series_period`); None when none is given."""
    from .motions import motion_spec

    periods = []
    waves = scene.environment.waves
    if waves is not None:
        periods.append(waves.period if waves.kind == "regular" else waves.Tp)
    for end in ("top", "bottom"):
        spec = motion_spec(scene, end)
        if spec is not None and spec.slowest_period is not None:
            periods.append(spec.slowest_period)
        if spec is not None:
            periods += [series_period(spec.series_times, column) for _, column in spec.series]
    periods = [p for p in periods if p is not None and math.isfinite(p) and p > 0.0]
    return max(periods) if periods else None


def welch_settings(samples: int, interval: float, period: float | None = None) -> dict:
    """The Welch settings for ``samples`` equally spaced values ``interval`` (s) apart, a slowest
    ``period`` (s) to resolve: segment and overlap in samples and seconds, the window, the number
    of segments averaged, the frequency resolution (Hz) and the samples used (Welch leaves out a
    tail shorter than a step)."""
    wanted = 2 * samples // (WELCH_SEGMENTS + 1)
    if period is not None:
        wanted = max(wanted, math.ceil(PERIODS_PER_SEGMENT * period / interval))
    segment = min(samples, max(MIN_SEGMENT_SAMPLES, wanted))
    overlap = segment // 2 if segment < samples else 0     # one segment over the record overlaps nothing
    count = (samples - segment) // (segment - overlap) + 1
    return {"window": "hann", "segment_samples": segment, "segment_s": segment * interval,
            "overlap_samples": overlap, "overlap_fraction": overlap / segment, "segments": count,
            "detrend": "each segment's mean removed", "scaling": "one-sided power spectral density per Hz",
            "sample_interval_s": interval, "resolution_Hz": 1.0 / (segment * interval),
            "samples_used": (count - 1) * (segment - overlap) + segment}


def welch(values: np.ndarray, settings: dict) -> tuple[np.ndarray, np.ndarray]:
    """(f (Hz, (M,)), one-sided PSD (M,), unit^2/Hz) of ``values`` by :func:`scipy.signal.welch`
    with ``settings`` (:func:`welch_settings`)."""
    from scipy import signal

    return signal.welch(np.asarray(values, dtype=float), fs=1.0 / settings["sample_interval_s"],
                        window=settings["window"], nperseg=settings["segment_samples"],
                        noverlap=settings["overlap_samples"], detrend="constant", scaling="density")


def series_statistics(values: np.ndarray) -> dict | None:
    """max, min, mean, std (ddof = 0) of ``values`` leaving NaNs out, with the count of each; None
    when all are NaN."""
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    if not finite.size:
        return None
    return {"max": float(np.max(finite)), "min": float(np.min(finite)), "mean": float(np.mean(finite)),
            "std": float(np.std(finite)), "samples": int(finite.size), "missing": int(values.size - finite.size)}


#: The statistics' series: channel -> (summary key, what it is).
STATISTICS = {"top_T_N": ("top_T_N", "effective tension at the top end"),
              TOUCHDOWN_CURVATURE: ("touchdown_curvature_per_m",
                                    "curvature at the instantaneous touchdown, on the state's polynomial"),
              HANGOFF_CHANNEL: ("hangoff_eta_m", "wave elevation over the hang-off's plan position")}


def _window(sim) -> tuple[np.ndarray, float] | None:
    if sim.record is None or not len(sim.times):
        return None
    start = response_start(sim.scene)
    return response_window(sim.times, sim.settings.output_interval, start), start


def response_statistics(sim) -> dict | None:
    """The statistics of a :class:`analysis.simulation.SceneSimulation` over its post-ramp window
    (module docstring): {"start_s", "end_s", "samples", "excluded", <series>: {max, min, mean, std,
    samples, missing} or None}; None with fewer than MIN_STATISTICS_SAMPLES outputs in the window
    (:func:`statistics_note` says why)."""
    found = _window(sim)
    if found is None or found[0].size < MIN_STATISTICS_SAMPLES:
        return None
    chosen, start = found
    times = sim.times[chosen]
    out = {"start_s": float(times[0]), "end_s": float(times[-1]), "samples": int(chosen.size),
           "excluded": (f"the start-up transient before t = {start:g} s (the longest ramp of the waves and the "
                        f"end motions)" if start > 0.0 else "nothing: no wave or end motion ramps in"), "std": "population standard deviation (ddof = 0) of the output samples"}
    for channel, (key, _) in STATISTICS.items():
        series = sim.record.channels.get(channel)
        if series is not None:
            out[key] = series_statistics(series[chosen])
    return out


def statistics_note(sim) -> str | None:
    """Why a run has no statistics (too few outputs after the ramp), or None when it has them."""
    found = _window(sim)
    if found is None:
        return None
    chosen, start = found
    if chosen.size >= MIN_STATISTICS_SAMPLES:
        return None
    if not chosen.size:
        # nothing after the ramp: no output interval helps, only a run past it
        return (f"no statistics: the run ends at t = {sim.times[-1]:g} s, before the ramp does (t = {start:g} s); "
                f"a run of at least {start + (MIN_STATISTICS_SAMPLES - 1) * sim.settings.output_interval:g} s "
                f"gives them ({MIN_STATISTICS_SAMPLES} outputs after the ramp)")
    return (f"no statistics: {chosen.size} output(s) after the ramp ends at t = {start:g} s, fewer than "
            f"{MIN_STATISTICS_SAMPLES}; a longer run or a shorter output interval gives them")


def target_spectrum(scene, f: np.ndarray) -> np.ndarray | None:
    """The sea's elevation spectrum S_f(f) (m^2/Hz, (M,)) at ``f`` (Hz): JONSWAP as 2 pi S(2 pi f)
    inside the components' band and 0 outside; None for a regular wave (a line: :func:`target_line`)
    or without waves."""
    from .waves import jonswap

    waves = scene.environment.waves
    if waves is None or waves.kind != "irregular":
        return None
    omega = 2.0 * math.pi * np.asarray(f, dtype=float)
    lo, hi = waves.band
    inside = (omega >= lo) & (omega <= hi)
    out = np.zeros(omega.shape)
    out[inside] = 2.0 * math.pi * jonswap(omega[inside], waves.Hs, waves.Tp, waves.gamma)
    return out


def target_line(scene) -> dict | None:
    """A regular wave's line: {"frequency_Hz": 1/T, "variance_m2": H^2/8}; None otherwise."""
    waves = scene.environment.waves
    if waves is None or waves.kind != "regular":
        return None
    return {"frequency_Hz": 1.0 / waves.period, "variance_m2": waves.height ** 2 / 8.0}


def _band_summary(f: np.ndarray, psd: np.ndarray, unit: str) -> dict:
    """m0 = sum(PSD) df (the spectrum's integral on Welch's grid: the segments' mean windowed
    variance), the peak frequency and density."""
    df = float(f[1] - f[0]) if f.size > 1 else 0.0
    k = int(np.argmax(psd))
    return {f"m0_{unit}2": float(np.sum(psd) * df), "peak_Hz": float(f[k]), f"peak_{unit}2_per_Hz": float(psd[k])}


def response_spectra(sim) -> dict | None:
    """Welch spectra of the top tension and (with waves) of the hang-off elevation over the post-ramp
    window, with the target spectrum (module docstring): {"settings", "start_s", "f_Hz", "top_T_N2_per_Hz",
    ["hangoff_eta_m2_per_Hz", "target_eta_m2_per_Hz" (irregular)], "summary"}; None with fewer than
    :data:`MIN_SPECTRUM_SAMPLES` samples in the window."""
    found = _window(sim)
    if found is None or found[0].size < MIN_SPECTRUM_SAMPLES:
        return None
    chosen, _ = found
    settings = welch_settings(int(chosen.size), sim.settings.output_interval, slowest_period(sim.scene))
    f, top = welch(sim.record.channels["top_T_N"][chosen], settings)
    out = {"settings": settings, "start_s": float(sim.times[chosen[0]]), "f_Hz": f, "top_T_N2_per_Hz": top}
    summary = {"top_T": _band_summary(f, top, "N")}
    eta = sim.record.channels.get(HANGOFF_CHANNEL)
    if eta is not None:
        _, psd = welch(eta[chosen], settings)
        out["hangoff_eta_m2_per_Hz"] = psd
        summary["hangoff_eta"] = _band_summary(f, psd, "m")
        summary["hangoff_eta"]["Hs_m"] = 4.0 * math.sqrt(summary["hangoff_eta"]["m0_m2"])
        target = target_spectrum(sim.scene, f)
        if target is not None:
            out["target_eta_m2_per_Hz"] = target
            summary["target"] = _target_summary(sim.scene)
        line = target_line(sim.scene)
        if line is not None:
            summary["target"] = {"kind": "regular", "frequency_Hz": line["frequency_Hz"], "m0_m2": line["variance_m2"],
                                 "height_m": sim.scene.environment.waves.height}
    note = short_window_note(settings, slowest_period(sim.scene))
    if note is not None:
        summary["note"] = note
    out["summary"] = summary
    return out


def short_window_note(settings: dict, period: float | None) -> str | None:
    """What a Welch segment shorter than the scene's slowest ``period`` (s) means, else None: its
    spectra start at 1/segment, above the sea's (or the motion's) frequency, so their m0 and peak
    are not those of the response to it (a run of a few seconds)."""
    if period is None or settings["segment_s"] >= period:
        return None
    return (f"the window's {settings['segment_s']:.4g} s are shorter than the scene's slowest period "
            f"({period:.4g} s): the spectra resolve nothing below {settings['resolution_Hz']:.3g} Hz, and their "
            f"m0 and peak are not the response's to it; a longer run gives them")


def _target_summary(scene) -> dict:
    """The irregular sea's target: its components' m0 (sum a_i^2 / 2) and H_s = 4 sqrt(m0)."""
    from .waves import wave_components

    sea = wave_components(scene)
    m0 = float(np.sum(sea.amplitude ** 2) / 2.0)
    waves = scene.environment.waves
    return {"kind": "jonswap", "m0_m2": m0, "Hs_m": 4.0 * math.sqrt(m0), "peak_Hz": 1.0 / waves.Tp,
            "band_Hz": [waves.band[0] / (2.0 * math.pi), waves.band[1] / (2.0 * math.pi)]}


def spectra_summary(spectra: dict | None) -> dict | None:
    """What the run's summary (--json) says of the spectra: the settings, the window's start, m0
    and the peaks, the target; the arrays are in spectra.csv."""
    if spectra is None:
        return None
    return {"file": "spectra.csv", "start_s": spectra["start_s"], "method": "scipy.signal.welch",
            **spectra["settings"], **spectra["summary"]}


#: spectra.csv's columns, in order: key of :func:`response_spectra` (each written when present).
SPECTRA_COLUMNS = ("f_Hz", "top_T_N2_per_Hz", "hangoff_eta_m2_per_Hz", "target_eta_m2_per_Hz")


def write_spectra(spectra: dict, path: Path) -> Path:
    """spectra.csv: one row per Welch frequency, the columns of :data:`SPECTRA_COLUMNS` present."""
    names = [c for c in SPECTRA_COLUMNS if c in spectra]
    return write_columns(names, [spectra[c] for c in names], path)


def plot_spectra(sim, spectra: dict, path: Path) -> Path:
    """spectra.png: the top tension's Welch spectrum and, with waves, the hang-off elevation's beside
    the target (object-oriented matplotlib, as simulation.png)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    f = spectra["f_Hz"]
    waves = "hangoff_eta_m2_per_Hz" in spectra
    fig = Figure(figsize=(11, 4.5), layout="constrained")
    FigureCanvasAgg(fig)
    axes = np.atleast_1d(fig.subplots(1, 2 if waves else 1))
    s = spectra["settings"]
    about = (f"Welch: Hann, {s['segment_s']:.4g} s segments, {s['overlap_fraction']:.0%} overlap, "
             f"{s['segments']} segment{'s' if s['segments'] != 1 else ''}, df = {s['resolution_Hz']:.3g} Hz, "
             f"from t = {spectra['start_s']:.4g} s")
    ax = axes[0]
    ax.semilogy(f[1:], spectra["top_T_N2_per_Hz"][1:] / 1e6, label="top tension")
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("PSD [kN^2/Hz]")
    ax.set_title("top tension")
    ax.legend()
    if waves:
        ax = axes[1]
        ax.semilogy(f[1:], spectra["hangoff_eta_m2_per_Hz"][1:], label="elevation at the hang-off (Welch)")
        if "target_eta_m2_per_Hz" in spectra:
            inside = spectra["target_eta_m2_per_Hz"] > 0.0
            ax.semilogy(f[inside], spectra["target_eta_m2_per_Hz"][inside], "k--", lw=0.9, label="JONSWAP target")
        line = target_line(sim.scene)
        if line is not None:
            # a line spectrum drawn as its variance spread over one Welch bin
            ax.semilogy([line["frequency_Hz"]] * 2, [1e-6 * line["variance_m2"] / s["resolution_Hz"],
                                                     line["variance_m2"] / s["resolution_Hz"]], "k--", lw=0.9,
                        label="regular wave: H^2/8 over one bin")
        ax.set_xlabel("f [Hz]")
        ax.set_ylabel("PSD [m^2/Hz]")
        ax.set_title("wave elevation at the hang-off")
        ax.legend(fontsize=8)
    fig.suptitle(f"{sim.scene.name}: {about}", fontsize=9)
    fig.savefig(path, dpi=110)
    return path
