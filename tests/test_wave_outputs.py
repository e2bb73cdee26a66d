"""What riser simulate writes beside the response: the wave elevation (timeseries.nc, channels.csv),
the Welch spectra (spectra.csv, spectra.png) and the post-ramp statistics of the summary."""
from __future__ import annotations

import csv
import math

import numpy as np
import pytest

import analysis
from analysis.motions import ramp
from analysis.response_statistics import slowest_period, welch_settings
from verification.builders import sea as B

from examples import SMALL

#: The wave run: the submerged riser of the wave-load cases in its 2 m / 6 s wave, ramped in over
#: 1.5 s and run for 4 s (a regular sea; the elevation's values, not its spectrum, are compared).
RAMP = 1.5


def _read_csv(path) -> dict[str, np.ndarray]:
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return {name: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}


@pytest.fixture(scope="module")
def regular(tmp_path_factory):
    text = (B.submerged_riser_text().replace('stretching = "vertical"', f'stretching = "vertical"\nramp = {RAMP!r}')
            .replace("duration = 18.0", "duration = 4.0"))
    sim = analysis.simulate_scene(analysis.parse_scene(text, "submerged.toml"))
    out = tmp_path_factory.mktemp("regular")
    analysis.write_simulation(sim, out, plot=True)
    return sim, out


def test_the_written_elevation_is_the_sea_at_the_hang_off_and_along_the_riser(regular):
    import xarray as xr

    sim, out = regular
    assert sim.success, sim.message
    sea = analysis.wave_components(sim.scene)
    with xr.open_dataset(out / "timeseries.nc") as ds:
        t, x, z = ds["time"].values, ds["x"].values, ds["z"].values if "z" in ds else np.zeros(ds["x"].shape)
        eta, top = ds["eta"].values, ds["eta_hangoff"].values
        assert ds["eta"].attrs["units"] == "m" and ds["eta_hangoff"].attrs["units"] == "m"
        assert ds["eta_hangoff"].attrs["ramp_s"] == RAMP and "plan position" in ds["eta_hangoff"].attrs["long_name"]
    wanted = np.array([ramp(tk, RAMP) * sea.elevation(tk, x[k], z[k]) for k, tk in enumerate(t)])
    # the same sum of the same generated elevation at the same (x, z, t): round-off only (1e-15 of H)
    assert np.max(np.abs(eta - wanted)) < 1e-12
    assert np.max(np.abs(top - wanted[:, -1])) < 1e-12
    assert np.max(np.abs(wanted[t >= RAMP])) > 0.5, "the wave must have reached the riser's top"
    channels = _read_csv(out / "channels.csv")
    # channels.csv prints 10 significant digits
    assert np.max(np.abs(channels["hangoff_eta_m"] - top)) < 1e-9


def test_the_statistics_are_numpys_over_the_post_ramp_written_series(regular):
    sim, out = regular
    summary = analysis.simulation_summary(sim)
    stats = summary["statistics"]
    assert stats["start_s"] == pytest.approx(RAMP, abs=1e-9) and stats["end_s"] == pytest.approx(4.0, abs=1e-9)
    channels = _read_csv(out / "channels.csv")
    t = channels["t_s"]
    window = (t >= stats["start_s"] - 1e-9) & (t <= stats["end_s"] + 1e-9)
    assert stats["samples"] == int(window.sum()) == 26
    for key in ("top_T_N", "hangoff_eta_m"):
        values = channels[key][window]
        e = stats[key]
        # channels.csv holds 10 significant digits of the recorded doubles
        for name, reference in (("max", np.max(values)), ("min", np.min(values)), ("mean", np.mean(values)),
                                ("std", np.std(values))):
            scale = max(abs(reference), np.max(np.abs(values)) * 1e-6)
            assert e[name] == pytest.approx(reference, rel=1e-9, abs=1e-9 * scale), (key, name)
    text = analysis.format_simulation_summary(summary)
    assert "hang-off elevation [m]" in text and "the ramp left out" in text


def test_the_spectra_file_is_welchs_of_the_written_series(regular):
    from scipy import signal

    sim, out = regular
    spectra = _read_csv(out / "spectra.csv")
    channels = _read_csv(out / "channels.csv")
    stated = analysis.simulation_summary(sim)["spectra"]
    window = channels["t_s"] >= stated["start_s"] - 1e-9
    eta = channels["hangoff_eta_m"][window]
    settings = welch_settings(eta.size, sim.settings.output_interval, slowest_period(sim.scene))
    assert {k: stated[k] for k in settings} == settings and slowest_period(sim.scene) == 6.0
    f, psd = signal.welch(eta, fs=10.0, window="hann", nperseg=settings["segment_samples"],
                          noverlap=settings["segment_samples"] // 2)
    assert np.allclose(spectra["f_Hz"], f) and stated["resolution_Hz"] == pytest.approx(f[1] - f[0])
    # the CSV's 10 digits of the series and of the densities
    assert np.allclose(spectra["hangoff_eta_m2_per_Hz"], psd, rtol=1e-7, atol=1e-9 * psd.max())
    assert "target_eta_m2_per_Hz" not in spectra and stated["target"]["kind"] == "regular"
    assert (out / "spectra.png").is_file()
    # the 2.5 s window after the ramp is shorter than the wave's 6 s: said, in the JSON and printed
    assert stated["segment_s"] < 6.0 and "shorter than the scene's slowest period (6 s)" in stated["note"]
    assert stated["note"] in analysis.format_simulation_summary(analysis.simulation_summary(sim))


def test_the_printed_summary_gives_each_spectrums_m0_and_peak(regular):
    sim, _ = regular
    summary = analysis.simulation_summary(sim)
    top, eta = summary["spectra"]["top_T"], summary["spectra"]["hangoff_eta"]
    text = analysis.format_simulation_summary(summary)
    assert f"top tension: m0 = {top['m0_N2']:.4g} N^2, peak at {top['peak_Hz']:.4g} Hz" in text
    assert f"hang-off elevation: m0 = {eta['m0_m2']:.4g} m^2" in text


def test_a_window_that_holds_the_slowest_period_has_no_note():
    from analysis.response_statistics import short_window_note

    assert short_window_note(welch_settings(601, 0.1, 10.0), 10.0) is None     # 60 s of a 10 s sea
    assert short_window_note(welch_settings(601, 0.1), None) is None            # nothing periodic
    assert "resolve nothing below 0.476 Hz" in short_window_note(welch_settings(21, 0.1, 10.0), 10.0)


def test_a_scene_without_waves_writes_no_elevation_and_reads_the_touchdown_from_the_polynomial(tmp_path):
    import xarray as xr

    motion = """
[environment.seabed]
stiffness = 1.0e5

[dynamics]
duration = 3.0
output_interval = 0.1
[dynamics.top_motion]
ramp = 2.0
[[dynamics.top_motion.harmonics]]
dof = "surge"
amplitude = 0.5
period = 8.0
"""
    sim = analysis.simulate_scene(analysis.parse_scene(SMALL.format(top_y=60.0, top_extra="") + motion, "small.toml"))
    assert sim.success, sim.message
    analysis.write_simulation(sim, tmp_path, plot=False)
    with xr.open_dataset(tmp_path / "timeseries.nc") as ds:
        assert "eta" not in ds and "eta_hangoff" not in ds
        s_td, kappa_td = ds["touchdown_s"].values, ds["touchdown_curvature"].values
    channels = _read_csv(tmp_path / "channels.csv")
    assert "hangoff_eta_m" not in channels
    assert np.all(np.isfinite(s_td)) and np.allclose(channels["touchdown_s_m"], s_td, rtol=1e-9)
    # at t = 0 the run holds its settled static state: the statics' touchdown, found on the statics'
    # polynomials, to the settle's Newton tolerance (measured 6e-5 m on the 120 m line)
    static = sim.statics.summary["touchdown"]
    assert s_td[0] == pytest.approx(static["s"], abs=1e-3)
    # the curvature there from the statics' own solution (its Omega rows) at the same s
    from analysis.quantities import quantities
    sp, sol = sim.statics.setup, sim.statics.result.sol
    w = np.asarray(sol(np.array([s_td[0]])))
    assert kappa_td[0] == pytest.approx(quantities(sp, w, np.array([s_td[0]]))["curvature"][0], rel=1e-3)
    # the touchdown moves with the surging top, and its curvature is not an output point's
    assert np.ptp(s_td) > 0.05 and not np.any(np.isin(s_td, sim.s))
    stats = analysis.simulation_summary(sim)["statistics"]
    window = channels["t_s"] >= 2.0 - 1e-9
    assert stats["touchdown_curvature_per_m"]["max"] == pytest.approx(np.max(kappa_td[window]), rel=1e-12)
    assert stats["touchdown_curvature_per_m"]["std"] == pytest.approx(np.std(kappa_td[window]), rel=1e-9)
    assert "hangoff_eta_m" not in stats


# --------------------------------------------------------------------------- the irregular sea
#: A JONSWAP sea over a still riser (the vessel's RAOs zero, no loads on the riser: the run is the
#: elevation's writer, its structure at rest takes few steps): H_s 0.5 m, T_p 4 s, 60 components,
#: 1200 s after a 4 s ramp, outputs every 0.25 s (Nyquist 2 Hz above the band's top 0.75 Hz).
SEA_RUN = dict(Hs=0.5, Tp=4.0, components=60, seed=7, duration=1200.0, interval=0.25)


def _still_riser_in_jonswap(tmp_path) -> str:
    rao = tmp_path / "still.csv"
    rao.write_text("period_s,heading_deg,heave_m_per_m,heave_phase_deg\n"
                   + "".join(f"{p},{h},0,0\n" for p in (1.0, 40.0) for h in (0.0, 360.0)), encoding="utf-8")
    s = SEA_RUN
    text = B.submerged_riser_text(H=None, tensioned=False).replace(
        "duration = 18.0", f"duration = {s['duration']!r}").replace("output_interval = 0.1",
                                                                   f"output_interval = {s['interval']!r}")
    return text + f"""
[environment.waves]
spectrum = "jonswap"
Hs = {s['Hs']!r}
Tp = {s['Tp']!r}
components = {s['components']!r}
seed = {s['seed']!r}
loads_on_riser = false

[vessel]
rao_file = "{rao.name}"
rao_origin = [0.0, 30.0, 0.0]
"""


def welch_integral_moments(amplitude, omega, start, interval, settings) -> tuple[float, float]:
    """(expectation, standard deviation) over independent uniform phases of the Welch integral
    Q = sum(PSD) df = (1/K) sum_k sum_n w_n^2 (x_kn - mean_k)^2 / sum w^2 of
    x(t) = sum_i a_i cos(omega_i t + phi_i) sampled at start + n interval.

    Q is a quadratic form; with A_ij = (1/K) sum_k e^{i(w_i + w_j) t_k} u_i^T G u_j,
    B_ij = (1/K) sum_k e^{i(w_i - w_j) t_k} u_i^T G conj(u_j) (u_i = e^{i w_i tau} over one
    segment, G = C diag(w^2) C / sum w^2, C the mean removal, t_k the segments' starts):
    E Q = sum_i a_i^2/2 Re B_ii, var Q = sum_i a_i^4 |A_ii|^2 / 8 + sum_{i<j} a_i^2 a_j^2 (|A_ij|^2 + |B_ij|^2) / 2
    (each phase monomial z_i^2, z_i z_j, z_i conj(z_j) is uncorrelated with the others; Var 2 Re(c z) = 2 |c|^2).
    """
    from scipy import signal

    L, step, K = settings["segment_samples"], settings["segment_samples"] - settings["overlap_samples"], \
        settings["segments"]
    w2 = signal.get_window("hann", L) ** 2
    C = np.eye(L) - 1.0 / L
    G = C @ np.diag(w2 / w2.sum()) @ C
    tau = np.arange(L) * interval
    U = np.exp(1j * np.outer(tau, omega))                                     # (L, N)
    starts = start + np.arange(K) * step * interval
    plus = np.mean(np.exp(1j * (omega[:, None] + omega[None, :])[None] * starts[:, None, None]), axis=0)
    minus = np.mean(np.exp(1j * (omega[:, None] - omega[None, :])[None] * starts[:, None, None]), axis=0)
    A = plus * (U.T @ G @ U)
    Bm = minus * (U.T @ G @ U.conj())
    a2 = np.asarray(amplitude) ** 2
    mean = float(np.sum(a2 / 2.0 * np.real(np.diag(Bm))))
    var = np.sum(a2 * a2 / 8.0 * np.abs(np.diag(A)) ** 2)
    i, j = np.triu_indices(len(omega), k=1)
    var += np.sum(a2[i] * a2[j] / 2.0 * (np.abs(A[i, j]) ** 2 + np.abs(Bm[i, j]) ** 2))
    return mean, float(math.sqrt(var))


@pytest.mark.slow
def test_the_welch_spectrum_of_the_written_jonswap_elevation_integrates_to_m0(tmp_path):
    scene = analysis.parse_scene(_still_riser_in_jonswap(tmp_path), tmp_path / "jonswap.toml")
    sim = analysis.simulate_scene(scene, keep=False, stream_to=tmp_path / "timeseries.nc")
    assert sim.success, sim.message
    analysis.write_simulation(sim, tmp_path, plot=True)
    stated = analysis.simulation_summary(sim)["spectra"]
    spectra = _read_csv(tmp_path / "spectra.csv")
    m0_written = float(np.sum(spectra["hangoff_eta_m2_per_Hz"]) * (spectra["f_Hz"][1] - spectra["f_Hz"][0]))
    assert stated["hangoff_eta"]["m0_m2"] == pytest.approx(m0_written, rel=1e-8)   # the CSV's 10 digits
    sea = analysis.wave_components(scene)
    m0 = float(np.sum(sea.amplitude ** 2) / 2.0)
    assert stated["target"]["m0_m2"] == pytest.approx(m0, rel=1e-12)
    settings = {k: stated[k] for k in ("segment_samples", "overlap_samples", "segments")}
    expected, std = welch_integral_moments(sea.amplitude, sea.omega, stated["start_s"], SEA_RUN["interval"],
                                           settings)
    # the estimator's own bias (the Hann window and each segment's mean removal): measured 6e-6 of m0
    assert abs(expected / m0 - 1.0) < 1e-3, f"E[Q] = {expected:.6g} against m0 = {m0:.6g}"
    # the sampling error over the random phases: 4 standard deviations (Gaussian tail 6e-5)
    assert abs(m0_written - m0) <= abs(expected - m0) + 4.0 * std, (
        f"Welch m0 {m0_written:.5g} m^2 against {m0:.5g} m^2 (std {std:.3g} m^2)")
    # 1200 s of a 60-component sea: measured std 0.9 % of m0 (the bound then a few per cent)
    assert std / m0 < 0.02, f"the sampling error {std / m0:.3g} of m0 is not a test at this length"
    print(f"Welch m0 {m0_written:.6g} m^2, components' m0 {m0:.6g} m^2, E[Q] {expected:.6g} m^2, std {std:.3g} m^2")
    assert (tmp_path / "spectra.png").is_file() and np.all(spectra["target_eta_m2_per_Hz"] >= 0.0)


def test_the_polynomial_slope_is_the_derivative_of_the_collocation_polynomial():
    from analysis.touchdown_series import polynomial_slope

    solved = analysis.solve_scene(analysis.parse_scene(SMALL.format(top_y=80.0, top_extra=""), "small.toml"))
    sol = solved.result.sol
    lo, hi = sol.segment_bounds(0)
    s = np.linspace(lo, hi, 41)[1:-1] + 0.37          # off the mesh and the collocation points
    h = 1e-4
    fd = (sol.on_segment(0, s + h) - sol.on_segment(0, s - h)) / (2 * h)
    slope = polynomial_slope(sol, 0, s)
    scale = np.max(np.abs(slope), axis=1, keepdims=True) + 1e-300
    # central differences over 1e-4 m of a polynomial on ~5 m intervals: truncation ~1e-9, round-off
    # ~eps |u| / h ~ 1e-10 of the slopes' scale (a point within h of an interval end takes two pieces)
    inside = np.all(np.abs(s[:, None] - np.asarray(sol.left)[None, :]) > 2 * h, axis=1)
    assert np.max(np.abs(fd - slope)[:, inside] / scale) < 1e-6
    # at the stages the slope is the collocation's F itself (the Lagrange basis is a delta there)
    stages = sol.left[0] + sol.h[0] * sol.tableau.c
    assert np.allclose(polynomial_slope(sol, 0, stages), sol.F[:, 0, :], rtol=1e-12, atol=1e-12 * scale)


def test_one_welch_segment_over_the_record_overlaps_nothing():
    from analysis.response_statistics import welch_settings

    one = welch_settings(100, 0.1, period=20.0)         # the slowest period asks for more than the record
    assert one["segments"] == 1 and one["segment_samples"] == 100
    assert one["overlap_samples"] == 0 and one["overlap_fraction"] == 0.0
    many = welch_settings(1000, 0.1)
    assert many["segments"] > 1 and many["overlap_samples"] == many["segment_samples"] // 2


def test_the_touchdown_and_curvature_readers_share_one_polynomial_per_output():
    """The state's polynomial (a right-hand side for its slopes) is made once per output state."""
    from analysis.touchdown_series import polynomial_at

    calls = []

    class Disc:
        def solution_at(self, t, w, v):
            calls.append(t)
            return object()

    at = polynomial_at(Disc())
    w, v = np.zeros((2, 3)), np.zeros((2, 3))
    assert at(0.5, w, v) is at(0.5, w, v)                 # both readers of one output: one polynomial
    w2 = w.copy()
    at(0.5, w2, v)                                       # another state, even at the same time: afresh
    at(0.6, w2, v)
    assert calls == [0.5, 0.5, 0.6]


def test_a_motion_time_series_gives_the_spectra_its_period(tmp_path):
    """A 10 s surge given as a time series: the spectra's segments hold its period as they do a
    harmonic's, and a window shorter than it is said; the segments were 2n/8 samples long whatever
    the motion (3.7 s for a 15 s run of a 10 s series: nothing at its 0.1 Hz, and no note)."""
    from analysis.response_statistics import series_period, short_window_note

    t = np.arange(0.0, 20.0 + 1e-9, 0.125)
    surge = 3.0 * np.sin(2.0 * np.pi * t / 10.0)
    rows = "\n".join(f"{a:.17g},{b:.17g},0.0" for a, b in zip(t, surge))
    (tmp_path / "series.csv").write_text("t,surge,heave\n" + rows + "\n", encoding="utf-8")
    text = SMALL.format(top_y="80.0", top_extra="") + '\n[dynamics.top_motion]\ntime_series = "series.csv"\n'
    scene = analysis.parse_scene(text, str(tmp_path / "small.toml"))
    # two whole periods on the record: the periodogram's peak is its second bin, whose period is the
    # DFT's record length over 2: its 161 samples 0.125 s apart span 161 x 0.125 = 20.125 s (one
    # step more than the rows' 20 s); round-off only
    assert slowest_period(scene) == pytest.approx(161 * 0.125 / 2.0, rel=1e-12)
    assert series_period(t, np.zeros_like(t)) is None          # a column that does not move
    settings = welch_settings(151, 0.1, slowest_period(scene))  # 15 s of outputs at 0.1 s
    assert settings["segment_samples"] == 151 and short_window_note(settings, 10.0) is None
    assert "shorter than the scene's slowest period (10 s)" in short_window_note(welch_settings(51, 0.1, 10.0),
                                                                                  10.0)


def test_statistics_of_a_run_with_nothing_ramped_say_so(tmp_path):
    """A motion without a ramp (a time series from rest): the window starts at t = 0 and the summary
    says that nothing was left out, not that "the ramp" was."""
    (tmp_path / "series.csv").write_text("t,surge\n0,0\n1,0.05\n2,0\n", encoding="utf-8")
    text = (SMALL.format(top_y="80.0", top_extra="") + '\n[dynamics]\nduration = 1.5\noutput_interval = 0.1\n'
            '[dynamics.top_motion]\ntime_series = "series.csv"\n')
    sim = analysis.simulate_scene(analysis.parse_scene(text, str(tmp_path / "small.toml")))
    assert sim.success, sim.message
    summary = analysis.simulation_summary(sim)
    assert summary["statistics"]["start_s"] == 0.0 and summary["statistics"]["excluded"].startswith("nothing")
    text = analysis.format_simulation_summary(summary)
    assert "(16 outputs; nothing ramps in)" in text and "the ramp left out" not in text


def test_a_run_that_ends_inside_its_ramp_says_how_long_a_run_gives_statistics():
    """1 s of a 2 s ramp at 0.1 s outputs: no output follows the ramp, which a shorter output
    interval (the advice for a few outputs past it) does not change: the note gives the run that
    has MIN_STATISTICS_SAMPLES outputs from the ramp's end on, 2 + 9 x 0.1 = 2.9 s."""
    from analysis.response_statistics import MIN_STATISTICS_SAMPLES, statistics_note
    from examples import top_motion

    text = SMALL.format(top_y="80.0", top_extra="") + top_motion(1.0, 0.1, 2.0, ("surge", 0.5, 4.0))
    sim = analysis.simulate_scene(analysis.parse_scene(text, "small.toml"))
    assert sim.success, sim.message
    assert MIN_STATISTICS_SAMPLES == 10
    note = statistics_note(sim)
    assert note == ("no statistics: the run ends at t = 1 s, before the ramp does (t = 2 s); a run of at least "
                    "2.9 s gives them (10 outputs after the ramp)")
    assert note in analysis.format_simulation_summary(analysis.simulation_summary(sim))
