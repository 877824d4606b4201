"""MovingAI grid benchmark files: octile ``.map`` and ``.map.scen`` scenario lists."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from .grid_map import GridMap, MapFormatError

PASSABLE = frozenset(".GS")
BLOCKED = frozenset("@OTW")


@dataclasses.dataclass(frozen=True)
class ScenarioEntry:
    """One scenario line. Cells are (row, col); the file gives x = column, y = row."""

    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal_length: float


def _text(path: Path) -> str:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise MapFormatError(path, f"cannot read file: {exc.strerror}") from exc
    try:
        return data.decode("ascii")
    except UnicodeDecodeError as exc:
        raise MapFormatError(path, f"not an ASCII text file (byte {exc.start})") from exc


def read_map(path: str | Path, resolution: float = 1.0) -> GridMap:
    """Read an octile ``.map``: header ``type octile``, ``height H``, ``width W``, ``map``, then
    H rows of W characters. ``.``, ``G``, ``S`` are passable, ``@ O T W`` blocked."""
    path = Path(path)
    lines = _text(path).splitlines()  # LF and CRLF alike
    header: dict[str, str] = {}
    body_at = None
    for i, line in enumerate(lines[:5]):
        words = line.split()
        if words == ["map"]:
            body_at = i + 1
            break
        if len(words) != 2:
            raise MapFormatError(
                path, f"line {i + 1}: expected a 'key value' header line, got {line!r}"
            )
        header[words[0]] = words[1]
    if body_at is None:
        raise MapFormatError(path, "no 'map' line ending the header")
    if header.get("type") != "octile":
        raise MapFormatError(path, f"type must be 'octile', got {header.get('type')!r}")
    try:
        height, width = int(header["height"]), int(header["width"])
    except KeyError as exc:
        raise MapFormatError(path, f"header lacks {exc.args[0]!r}") from None
    except ValueError:
        raise MapFormatError(path, "height and width must be integers") from None
    if height <= 0 or width <= 0:
        raise MapFormatError(path, f"height and width must be positive, got {height} x {width}")
    rows = [line for line in lines[body_at:]]
    while rows and rows[-1] == "":
        rows.pop()
    if len(rows) != height:
        raise MapFormatError(path, f"header says {height} rows, the file has {len(rows)}")
    grid = np.zeros((height, width), dtype=bool)
    for r, line in enumerate(rows):
        if len(line) != width:
            raise MapFormatError(path, f"row {r + 1} has {len(line)} characters, expected {width}")
        chars = set(line)
        bad = chars - PASSABLE - BLOCKED
        if bad:
            raise MapFormatError(
                path, f"row {r + 1}: unknown map character(s) {''.join(sorted(bad))!r}"
            )
        grid[r] = [ch not in PASSABLE for ch in line]
    return GridMap(occupancy=grid, resolution=resolution, source=path)


def read_scenarios(path: str | Path) -> list[ScenarioEntry]:
    """Read a ``.map.scen`` file (``version 1`` then tab-separated lines)."""
    path = Path(path)
    lines = _text(path).splitlines()
    if not lines or lines[0].split() not in (["version", "1"], ["version", "1.0"]):
        raise MapFormatError(path, "first line must be 'version 1'")
    entries = []
    for n, line in enumerate(lines[1:], start=2):
        if not line.strip():
            continue
        fields = line.split("\t") if "\t" in line else line.split()
        if len(fields) != 9:
            raise MapFormatError(path, f"line {n}: expected 9 fields, got {len(fields)}")
        try:
            bucket, width, height, sx, sy, gx, gy = (int(fields[i]) for i in (0, 2, 3, 4, 5, 6, 7))
            optimal = float(fields[8])
        except ValueError:
            raise MapFormatError(path, f"line {n}: bad number in {line!r}") from None
        entries.append(ScenarioEntry(bucket, fields[1], width, height, (sy, sx), (gy, gx), optimal))
    return entries
