"""The netCDF file of a run's time series, written as the run goes (bounded memory for long runs).

``timeseries.nc`` holds every state of the dynamic variant and the engineering quantities at every
output point (dimension ``point``, coordinate ``s``) and output time (unlimited dimension ``time``),
with their SI units and descriptions, and the scene (its TOML text, name and variant) as global
attributes.  Written with netCDF4 (an unlimited dimension appended to one time at a time, which
xarray cannot do in place); read it with ``xarray.open_dataset``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

#: Quantities written besides the states, with their units.
QUANTITY_UNITS = {"T": "N", "P": "N", "curvature": "rad/m", "bending_moment": "N*m", "strain": "1"}
#: Output times held in memory before they are written as one slab (bounded memory: at most
#: :data:`BUFFER_BYTES` of them): netCDF4 costs ~0.2 ms a variable per write, whatever its size
#: (measured on the SCR with vessel motion, 16 variables on 429 points: 0.67 s for 201 output times
#: written one at a time, 15 % of its time loop under cProfile; 0.03 s in slabs).
BUFFER_TIMES = 64
BUFFER_BYTES = 8_000_000
#: Their descriptions (the variables' long_name; a state among them keeps its generated one).
QUANTITY_DOCS = {"T": "effective tension (II.91)",
                 "P": "wall tension P = T - p_o A_o + (p_i' + p + rho_i c^2) A_i (II.91.2)",
                 "curvature": "curvature |zeta_s| of the centreline",
                 "bending_moment": "bending moment |M^xi xi + M^eta eta|",
                 "strain": "axial strain e = T / EA (II.13, C.21)"}


class TimeSeriesFile:
    """An open ``timeseries.nc`` (see the module docstring); a callable sink (t, w (N, P), quantities).

    Parameters
    ----------
    path : Path
    module : generated dynamic variant
        Its STATES, STATE_UNITS, STATE_DOCS name the variables.
    s : ndarray, shape (P,)
    attrs : dict
        Global attributes (strings).
    extra : dict, optional
        Further variables the quantities carry, name -> {"dims": ("time", "point") or ("time",),
        "units", "long_name", other attributes}: the wave elevation
        (:func:`analysis.sea_surface.elevation_variables`), the touchdown
        (:func:`analysis.touchdown_series.touchdown_variables`).
    """

    def __init__(self, path: Path, module, s: np.ndarray, attrs: dict, extra: dict | None = None):
        import netCDF4  # only runs that write the file pay its import

        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._nc = netCDF4.Dataset(self.path, "w", format="NETCDF4")
        nc = self._nc
        nc.createDimension("time", None)
        nc.createDimension("point", len(s))
        time = nc.createVariable("time", "f8", ("time",))
        time.units, time.long_name = "s", "time since the start from the static state"
        svar = nc.createVariable("s", "f8", ("point",))
        svar.units, svar.long_name = "m", "unstretched arc length (collocation points; a join twice)"
        svar[:] = np.asarray(s, dtype=float)
        units = getattr(module, "STATE_UNITS", {})
        docs = getattr(module, "STATE_DOCS", {})
        self._states = list(module.STATES)
        for name in self._states:
            var = nc.createVariable(name, "f8", ("time", "point"), zlib=True, complevel=1)
            var.units, var.long_name = units.get(name, ""), docs.get(name, name)
            var.coordinates = "s"
        self._quantities = [q for q in QUANTITY_UNITS if q not in self._states]
        for name in self._quantities:
            var = nc.createVariable(name, "f8", ("time", "point"), zlib=True, complevel=1)
            var.units, var.long_name = QUANTITY_UNITS[name], QUANTITY_DOCS[name]
            var.coordinates = "s"
        self._extra = list(extra or {})
        for name, spec in (extra or {}).items():
            dims = tuple(spec["dims"])
            var = nc.createVariable(name, "f8", dims, zlib=True, complevel=1)
            for key, value in spec.items():
                if key != "dims":
                    var.setncattr(key, value if isinstance(value, (int, float)) else str(value))
            if "point" in dims:
                var.coordinates = "s"
        for key, value in attrs.items():
            nc.setncattr(key, str(value))
        self._k = 0           # output times written
        self._pending: dict[str, list] = {}    # name -> the rows of the times not yet written
        self._times: list[float] = []
        row_bytes = 8 * len(s) * (len(self._states) + len(self._quantities) + len(self._extra))
        self._flush_every = max(1, min(BUFFER_TIMES, BUFFER_BYTES // max(row_bytes, 1)))

    def __call__(self, t: float, w: np.ndarray, quantities: dict) -> None:
        """One output time: held, and written with the next :data:`BUFFER_TIMES` (or on :meth:`close`)."""
        pending = self._pending
        for i, name in enumerate(self._states):
            pending.setdefault(name, []).append((len(self._times), np.array(w[i], dtype=float)))
        for name in (*self._quantities, *self._extra):
            if name in quantities:
                pending.setdefault(name, []).append((len(self._times), np.array(quantities[name], dtype=float)))
        self._times.append(float(t))
        if len(self._times) >= self._flush_every:
            self._flush()

    def _flush(self) -> None:
        """Write the held times: each variable's rows as one slab (a variable missing at some of those
        times as the rows it has, one at a time, as they came)."""
        nc, k, n = self._nc, self._k, len(self._times)
        if not n:
            return
        nc["time"][k:k + n] = np.array(self._times)
        for name, rows in self._pending.items():
            if len(rows) == n:
                nc[name][k:k + n, ...] = np.stack([row for _, row in rows])
            else:
                for j, row in rows:
                    nc[name][k + j, ...] = row
        self._k += n
        self._pending, self._times = {}, []

    def close(self) -> Path:
        try:
            self._flush()
        finally:
            self._nc.close()
        return self.path

