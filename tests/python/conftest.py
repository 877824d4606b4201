"""Shared fixtures: where the third-party data lives."""

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
DATA = Path(os.environ.get("BEVPLAN_SHARED_DATA", REPO.parent / "shared" / "data"))


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """The shared MovingAI and ROS maps; required in CI, skipped only on a machine without them."""
    if not DATA.is_dir():
        if os.environ.get("CI"):
            pytest.fail(f"shared data not found at {DATA}")
        pytest.skip(f"shared data not found at {DATA}")
    return DATA
