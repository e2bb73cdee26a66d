"""Where the example scenes are, for the tests that are parametrised over them (one place)."""
from __future__ import annotations

from pathlib import Path

#: The project root and its scenes.
ROOT = Path(__file__).resolve().parents[1]
SCENES = ROOT / "scenes"
#: The example scenes and the invalid ones (each of these names its expected error on its second line).
EXAMPLES = sorted(SCENES.glob("*.toml"))
INVALID = sorted((SCENES / "invalid").glob("*.toml"))
EXAMPLE_IDS = [p.stem for p in EXAMPLES]


def scene_file(name: str) -> Path:
    """The example scene ``scenes/<name>.toml``."""
    path = SCENES / f"{name}.toml"
    if not path.is_file():
        raise FileNotFoundError(f"no example scene {name!r}; expected one of {EXAMPLE_IDS}")
    return path
