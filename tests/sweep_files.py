"""What the sweep tests share: writing a sweep file, and the table's columns that say what was computed."""
from __future__ import annotations

import pandas as pd

#: Columns that say where and how fast a case ran, not what it computed.
RUN_COLUMNS = ["wall_time_s", "worker"]


def write(tmp_path, text: str, name: str = "sweep.toml"):
    """``text`` written to ``tmp_path / name``; its path."""
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def computed(table: pd.DataFrame) -> pd.DataFrame:
    """The table without :data:`RUN_COLUMNS`."""
    return table.drop(columns=RUN_COLUMNS)


def scr_sweep(outputs: str, x_values: str, speed_values: str, extra: str = "", vary_extra: str = "") -> str:
    """A sweep file of the steel catenary with a current added (1 m/s at the surface to 0.2 m/s at
    the seabed), over the hang-off ``ends.top.x`` x the surface current speed (TOML lists as text)."""
    from examples import SCENES

    return f'''base = "{SCENES / 'steel_catenary_riser.toml'}"
outputs = {outputs}
{extra}
[patch.environment.current]
profile = [[0.0, 1.0], [1000.0, 0.2]]

[[vary]]
key = "ends.top.x"
values = {x_values}

[[vary]]
key = "environment.current.speed"
values = {speed_values}
{vary_extra}'''
