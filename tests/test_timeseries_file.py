"""timeseries.nc as TimeSeriesFile writes it: the output times held and written in slabs
(analysis.timeseries_file.BUFFER_TIMES) hold every value as given, in order, the last partial slab
written on close."""
from __future__ import annotations

import types

import netCDF4
import numpy as np

from analysis import timeseries_file
from analysis.timeseries_file import TimeSeriesFile


def test_every_output_time_is_written_as_given_across_slabs(tmp_path, monkeypatch):
    monkeypatch.setattr(timeseries_file, "BUFFER_TIMES", 7)      # 30 times: four full slabs and a part
    module = types.SimpleNamespace(STATES=("x", "T"), STATE_UNITS={"x": "m", "T": "N"}, STATE_DOCS={})
    s = np.linspace(0.0, 10.0, 5)
    extra = {"s_td": {"dims": ("time",), "units": "m", "long_name": "touchdown"}}
    sink = TimeSeriesFile(tmp_path / "timeseries.nc", module, s, {"scene": "test"}, extra)
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.random(30))
    states = rng.standard_normal((30, 2, 5))
    strain = rng.standard_normal((30, 5))
    for k, t in enumerate(times):
        q = {"strain": strain[k]}
        if k % 4:                   # the touchdown is missing at some times: those stay unwritten
            q["s_td"] = float(k)
        sink(t, states[k], q)
    sink.close()
    with netCDF4.Dataset(tmp_path / "timeseries.nc") as nc:
        assert np.array_equal(nc["time"][:], times)
        assert np.array_equal(nc["x"][:], states[:, 0]) and np.array_equal(nc["T"][:], states[:, 1])
        assert np.array_equal(nc["strain"][:], strain)
        td = nc["s_td"][:]
        assert np.array_equal(np.ma.getmaskarray(td), np.arange(30) % 4 == 0)
        assert np.array_equal(td.compressed(), [float(k) for k in range(30) if k % 4])
        assert np.all(np.ma.getmaskarray(nc["P"][:]))            # never given: all fill values
