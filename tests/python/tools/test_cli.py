"""The command line."""

import subprocess
import sys
from pathlib import Path

from bevplan.tools.cli import main


def test_demo_prints_table_and_writes_figure(tmp_path: Path, capsys) -> None:
    assert main(["demo", "--scenario", "b", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    for text in (
        "Path length (m)",
        "Minimum clearance (m)",
        "Max heading change per step (deg)",
        "Planning time (ms)",
        "| astar | paper | kinematic |",
    ):
        assert text in out
    figure = tmp_path / "demo_b.png"
    assert figure.stat().st_size > 10_000
    assert figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_console_script_entry_point(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "bevplan.tools.cli", "demo", "--scenario", "z"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert "invalid choice" in proc.stderr
