"""The wave elevation a run writes beside its response, and the time from which the response is read.

* :func:`surface_elevation`: the scene's sea surface as ``riser simulate`` applies it, eta(t, x, z)
  (m above the mean water level y = h_w) at horizontal positions and a time: the sum of the
  sea's linear components (:meth:`analysis.waves.WaveComponents.elevation`) times the wave
  ramp r(t) (:func:`analysis.motions.ramp` over ``environment.waves.ramp``): the surface
  whose kinematics load the riser (:func:`analysis.simulation.wave_loads` ramps every
  amplitude so) and over which the wet test is made;
* :func:`elevation_variables`: the netCDF variables of it in ``timeseries.nc``
  (:class:`analysis.timeseries_file.TimeSeriesFile`): ``eta`` (time, point), the elevation
  over every output point's instantaneous plan position (x, z), and ``eta_hangoff`` (time),
  over the top end's instantaneous (x, z) (the hang-off), with units and attributes;
* :func:`response_start`: the end of the start-up transient (the longest ramp of the waves
  and of the ends' motions), from which the spectra and statistics are taken.

Units SI.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from .motions import motion_spec, ramp
from .scene import Scene

#: The recording's channel of the hang-off elevation (channels.csv) and its netCDF variables.
HANGOFF_CHANNEL = "hangoff_eta_m"
ELEVATION, HANGOFF_ELEVATION = "eta", "eta_hangoff"


def surface_elevation(scene: Scene) -> Callable[[float, np.ndarray, np.ndarray], np.ndarray] | None:
    """(t (s), x (P,), z (P,)) -> r(t) eta(t, x, z) (m, shape (P,)): the ramped sea surface over
    the horizontal positions (module docstring); None without ``[environment.waves]``."""
    from .waves import wave_components

    sea = wave_components(scene)
    if sea is None:
        return None
    duration = float(scene.environment.waves.ramp or 0.0)

    def eta(t: float, x: np.ndarray, z: np.ndarray) -> np.ndarray:
        r = ramp(float(t), duration)
        x = np.asarray(x, dtype=float)
        return np.zeros(x.shape) if r == 0.0 else r * sea.elevation(float(t), x, z)

    return eta


def elevation_variables(scene: Scene) -> dict[str, dict] | None:
    """The netCDF variables of the elevation: name -> {"dims", "units", "long_name", attributes};
    None without waves."""
    from .waves import wave_components

    sea = wave_components(scene)
    if sea is None:
        return None
    waves = scene.environment.waves
    about = {"ramp_s": float(waves.ramp or 0.0), "mean_water_level_y_m": float(scene.environment.h_w),
             "sea": ", ".join(f"{k} {v}" for k, v in sea.describe().items()),
             "ramped": "the sea's amplitudes times the wave ramp 10 u^3 - 15 u^4 + 6 u^5, u = t / ramp_s (the "
                       "surface the wave loads see)"}
    return {
        ELEVATION: {"dims": ("time", "point"), "units": "m", **about,
                    "long_name": "wave surface elevation above the mean water level over the point's "
                                 "instantaneous plan position (x, z)"},
        HANGOFF_ELEVATION: {"dims": ("time",), "units": "m", **about,
                            "long_name": "wave surface elevation above the mean water level over the hang-off: the "
                                         "top end's instantaneous plan position (x, z)"},
    }


def response_start(scene: Scene) -> float:
    """The time (s) from which a run's response is read for its spectra and statistics: the
    longest ramp of the scene's waves (``environment.waves.ramp``) and of its ends' motions
    (``[dynamics.<end>_motion]`` or the ``[vessel]``'s ``ramp``); 0 when nothing ramps.  Before
    it the loads grow from the static state: a transient, not the sea state's response."""
    ramps = [0.0]
    waves = scene.environment.waves
    if waves is not None:
        ramps.append(float(waves.ramp or 0.0))
    for end in ("top", "bottom"):
        spec = motion_spec(scene, end)
        if spec is not None and spec.ramp is not None and math.isfinite(spec.ramp):
            ramps.append(float(spec.ramp))
    return max(ramps)
