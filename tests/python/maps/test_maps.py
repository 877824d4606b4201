"""Map loaders on every shared map, the map_server rule, and malformed files."""

from pathlib import Path

import numpy as np
import pytest
import yaml
from PIL import Image
from scipy import ndimage

from bevplan import PlannerConfig
from bevplan.maps import GridMap, MapFormatError, load

ROS_MAPS = [
    "f1tenth_columbia",
    "f1tenth_levinelobby",
    "mit_basement_fixed",
    "nav2_depot",
    "nav2_tb3_sandbox",
    "nav2_warehouse",
    "willow-2010-02-18-0.10",
]


def read_pgm_independently(path: Path) -> np.ndarray:
    """A separate PGM reader (P5 and P2) so the counts do not share Pillow's decoding."""
    data = path.read_bytes()
    tokens, pos = [], 0
    while len(tokens) < 4:
        while data[pos : pos + 1].isspace():
            pos += 1
        if data[pos : pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end : end + 1].isspace():
            end += 1
        tokens.append(data[pos:end].decode())
        pos = end
    magic, width, height, _ = tokens[0], int(tokens[1]), int(tokens[2]), int(tokens[3])
    if magic == "P5":
        pixels = np.frombuffer(data[pos + 1 : pos + 1 + width * height], dtype=np.uint8)
    else:
        pixels = np.array(data[pos:].split(), dtype=np.int64)[: width * height]
    return pixels.reshape(height, width)


def independent_counts(yaml_path: Path) -> tuple[int, int, int]:
    meta = yaml.safe_load(yaml_path.read_text())
    image = yaml_path.parent / meta["image"]
    if image.suffix == ".pgm":
        v = read_pgm_independently(image).astype(np.int64)
    else:
        v = np.asarray(Image.open(image).convert("RGB"), dtype=np.int64).sum(axis=2) // 3
    if meta["negate"]:
        v = 255 - v
    p = (255 - v) / 255.0
    occupied = int((p > meta["occupied_thresh"]).sum())
    free = int((p < meta["free_thresh"]).sum())
    return occupied, free, v.size - occupied - free


def far_apart_free_points(grid_map: GridMap) -> tuple[tuple[int, int], tuple[int, int], float]:
    """Two cells of the largest free region, at least 0.4 m from obstacles, far apart, and the
    diagonal (cells) of that region's bounding box."""
    free = ~grid_map.occupancy
    labels, _ = ndimage.label(free)
    sizes = np.bincount(labels.ravel())
    sizes[0] = 0
    inner = (ndimage.distance_transform_edt(free) * grid_map.resolution >= 0.4) & (
        labels == sizes.argmax()
    )
    rows, cols = np.nonzero(inner)
    i = np.argmin(rows + cols)
    j = np.argmax(np.hypot(rows - rows[i], cols - cols[i]))  # the farthest from the first
    diagonal = float(np.hypot(np.ptp(rows), np.ptp(cols)))
    return (int(rows[i]), int(cols[i])), (int(rows[j]), int(cols[j])), diagonal


@pytest.mark.parametrize("name", ROS_MAPS)
def test_ros_maps_load_with_map_server_counts(shared_data: Path, name: str) -> None:
    path = shared_data / "ros_maps" / f"{name}.yaml"
    grid_map = load(path)
    occupied, free, unknown = independent_counts(path)
    assert grid_map.unknown is not None
    assert int(grid_map.unknown.sum()) == unknown
    assert int((grid_map.occupancy & ~grid_map.unknown).sum()) == occupied
    assert int((~grid_map.occupancy).sum()) == free  # unknown counts as obstacle by default
    as_free = load(path, unknown_is_free=True)
    assert int(as_free.occupancy.sum()) == occupied
    meta = yaml.safe_load(path.read_text())
    assert grid_map.resolution == meta["resolution"]
    assert grid_map.origin == tuple(float(v) for v in meta["origin"])


@pytest.mark.parametrize("name", ROS_MAPS)
def test_plan_across_each_ros_map(shared_data: Path, name: str) -> None:
    grid_map = load(shared_data / "ros_maps" / f"{name}.yaml")
    a, b, diagonal = far_apart_free_points(grid_map)
    assert np.hypot(a[0] - b[0], a[1] - b[1]) > 0.5 * diagonal
    for profile in ("astar", "paper"):
        result = grid_map.plan(
            grid_map.to_world(*a),
            grid_map.to_world(*b),
            PlannerConfig(profile=profile, max_planning_time=20.0),
        )
        assert result.ok, (name, profile, result.message)
        assert not grid_map.occupancy[result.cells[:, 0], result.cells[:, 1]].any()


@pytest.mark.parametrize("name", ["Berlin_0_256", "den520d", "maze512-8-0", "32room_000"])
def test_movingai_maps_load(shared_data: Path, name: str) -> None:
    grid_map = load(shared_data / "movingai" / f"{name}.map")
    assert grid_map.resolution == 1.0 and grid_map.unknown is None
    assert 0 < grid_map.occupancy.mean() < 1


def test_every_shared_map_loads(shared_data: Path) -> None:
    files = sorted((shared_data / "ros_maps").glob("*.yaml")) + sorted(
        (shared_data / "movingai").glob("*.map")
    )
    assert len(files) == 16
    for path in files:
        assert load(path).occupancy.ndim == 2


def test_plain_image_and_npy(tmp_path: Path) -> None:
    pixels = np.full((20, 30), 255, dtype=np.uint8)
    pixels[5:15, 10] = 0
    pixels[0, 0] = 127
    Image.fromarray(pixels).save(tmp_path / "m.png")
    Image.fromarray(pixels).save(tmp_path / "m.pgm")
    for name in ("m.png", "m.pgm"):
        grid_map = load(tmp_path / name, resolution=0.2)
        assert grid_map.occupancy.sum() == 11 and grid_map.occupancy[0, 0]
        assert grid_map.resolution == 0.2
    assert load(tmp_path / "m.png", resolution=0.2, threshold=100).occupancy.sum() == 10
    np.save(tmp_path / "m.npy", pixels == 0)
    assert load(tmp_path / "m.npy", resolution=0.1).occupancy.sum() == 10
    colour = np.stack([pixels] * 3, axis=2)
    Image.fromarray(colour).save(tmp_path / "rgb.png")
    assert load(tmp_path / "rgb.png", resolution=0.1).occupancy.sum() == 11


GOOD_YAML = {
    "image": "m.pgm",
    "resolution": 0.05,
    "origin": [0.0, 0.0, 0.0],
    "negate": 0,
    "occupied_thresh": 0.65,
    "free_thresh": 0.196,
}


def write_ros(tmp_path: Path, **changes: object) -> Path:
    Image.fromarray(np.full((4, 5), 254, dtype=np.uint8)).save(tmp_path / "m.pgm")
    meta = {k: v for k, v in {**GOOD_YAML, **changes}.items() if v is not None}
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump(meta))
    return path


@pytest.mark.parametrize(
    "changes, problem",
    [
        ({"image": None}, "missing key.*image"),
        ({"resolution": None, "origin": None}, "missing key.*resolution, origin"),
        ({"resolution": "fine"}, "resolution must be a finite number"),
        ({"resolution": -0.05}, "resolution must be positive"),
        ({"origin": [0.0, 0.0]}, r"origin must be \[x, y, yaw\]"),
        ({"origin": [0.0, "a", 0.0]}, "origin must be"),
        ({"negate": 2}, "negate must be 0 or 1"),
        ({"occupied_thresh": 1.5}, "thresholds must satisfy"),
        ({"free_thresh": 0.9}, "thresholds must satisfy"),
        ({"mode": "fuzzy"}, "mode must be one of"),
        ({"image": "absent.pgm"}, "image file not found"),
    ],
)
def test_malformed_ros_yaml(tmp_path: Path, changes: dict, problem: str) -> None:
    path = write_ros(tmp_path, **changes)
    with pytest.raises(MapFormatError, match=problem):
        load(path)


def test_ros_yaml_syntax_and_shape(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("image: [unclosed\n")
    with pytest.raises(MapFormatError, match="not valid YAML") as info:
        load(path)
    assert str(path) in str(info.value)
    path.write_text("- just\n- a list\n")
    with pytest.raises(MapFormatError, match="must be a mapping"):
        load(path)


def test_unreadable_and_truncated_images(tmp_path: Path) -> None:
    path = write_ros(tmp_path)
    (tmp_path / "m.pgm").write_bytes(b"P5\n5 4\n255\n\x00\x01")  # 2 of 20 bytes
    with pytest.raises(MapFormatError, match="unreadable image.*referenced from"):
        load(path)
    (tmp_path / "junk.png").write_bytes(b"not a png at all")
    with pytest.raises(MapFormatError, match="unreadable image"):
        load(tmp_path / "junk.png", resolution=0.1)


@pytest.mark.parametrize(
    "make, problem",
    [
        (lambda p: np.save(p, np.zeros((2, 3, 4))), "2-D array"),
        (lambda p: np.save(p, np.array([["a", "b"]])), "boolean or numeric"),
        (lambda p: np.save(p, np.array([[np.nan, 0.0]])), "NaN"),
        (lambda p: np.save(p, np.array([{"a": 1}], dtype=object)), "not a readable"),
        (lambda p: p.write_bytes(b"garbage"), "not a readable"),
    ],
)
def test_malformed_npy(tmp_path: Path, make, problem: str) -> None:
    path = tmp_path / "m.npy"
    make(path)
    with pytest.raises(MapFormatError, match=problem):
        load(path, resolution=0.1)


def test_nothing_is_guessed(tmp_path: Path) -> None:
    Image.fromarray(np.zeros((3, 3), dtype=np.uint8)).save(tmp_path / "m.png")
    with pytest.raises(MapFormatError, match="needs a resolution"):
        load(tmp_path / "m.png")
    np.save(tmp_path / "m.npy", np.zeros((3, 3)))
    with pytest.raises(MapFormatError, match="needs a resolution"):
        load(tmp_path / "m.npy")
    with pytest.raises(MapFormatError, match="unknown map format"):
        load(tmp_path / "m.txt")
    with pytest.raises(MapFormatError, match="scenario list"):
        load(tmp_path / "x.map.scen")


def test_negate_and_raw_modes(tmp_path: Path) -> None:
    pixels = np.array([[0, 100, 255]], dtype=np.uint8)
    Image.fromarray(pixels).save(tmp_path / "m.pgm")
    path = tmp_path / "m.yaml"
    path.write_text(yaml.safe_dump({**GOOD_YAML, "negate": 1}))
    negated = load(path, unknown_is_free=True)
    np.testing.assert_array_equal(negated.occupancy, [[False, False, True]])
    path.write_text(yaml.safe_dump({**GOOD_YAML, "mode": "raw"}))
    raw = load(path)
    np.testing.assert_array_equal(raw.unknown, [[False, False, True]])
    np.testing.assert_array_equal(raw.occupancy, [[False, True, True]])
