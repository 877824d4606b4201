"""The map loaders on malformed bytes: only MapFormatError comes out, never a crash or hang.
Seeds live in tests/python/maps/fuzz_corpus/; hypothesis mutates them."""

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from bevplan.maps import MapFormatError, load, read_scenarios

CORPUS = Path(__file__).parent / "fuzz_corpus"
SEEDS = sorted(p for p in CORPUS.iterdir() if p.is_file())
SETTINGS = settings(
    max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


def mutate(data: bytes, edits: list[tuple[int, int]], cut: int) -> bytes:
    out = bytearray(data)
    for position, value in edits:
        if out:
            out[position % len(out)] = value
    return bytes(out[: max(0, len(out) - cut)])


def load_quietly(path: Path, **options) -> None:
    try:
        load(path, **options)
    except MapFormatError:
        pass  # the documented error; anything else fails the test


@pytest.mark.parametrize("seed", SEEDS, ids=lambda p: p.name)
@SETTINGS
@given(
    edits=st.lists(st.tuples(st.integers(0, 10_000), st.integers(0, 255)), max_size=12),
    cut=st.integers(0, 64),
)
def test_mutated_files_raise_only_map_format_errors(tmp_path, seed: Path, edits, cut) -> None:
    data = mutate(seed.read_bytes(), edits, cut)
    if seed.suffix == ".yaml":
        image = CORPUS / "tiny.pgm"
        (tmp_path / "tiny.pgm").write_bytes(mutate(image.read_bytes(), edits[::2], cut // 2))
    target = tmp_path / seed.name
    target.write_bytes(data)
    if seed.name.endswith(".scen"):
        try:
            read_scenarios(target)
        except MapFormatError:
            pass
        return
    resolution = None if seed.suffix in (".yaml", ".map") else 0.1
    load_quietly(target, resolution=resolution)


@SETTINGS
@given(
    data=st.binary(max_size=400), suffix=st.sampled_from([".map", ".yaml", ".pgm", ".png", ".npy"])
)
def test_random_bytes_raise_only_map_format_errors(tmp_path, data: bytes, suffix: str) -> None:
    target = tmp_path / f"random{suffix}"
    target.write_bytes(data)
    load_quietly(target, resolution=None if suffix in (".yaml", ".map") else 0.1)
