"""ROS 2 bags in and out: what bevplan writes reads back equal, a bag written by rosbags' own
writer with foreign topics and QoS is read, and every malformed bag is a typed error naming
the topic."""

import math
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer

from bevplan.io import bags
from bevplan.io.bags import BagError, BagWriter
from bevplan.maps import GridMap


def sample_map(seed: int = 0) -> GridMap:
    rng = np.random.default_rng(seed)
    occupancy = rng.random((40, 60)) < 0.2
    unknown = rng.random((40, 60)) < 0.05
    return GridMap(occupancy | unknown, 0.2, (3.0, -2.0, 0.0), unknown=unknown)


@pytest.mark.parametrize("name", ["run.mcap", "run.db3"])
def test_a_bag_written_by_bevplan_reads_back_equal(tmp_path: Path, name: str) -> None:
    path = tmp_path / name
    maps = [sample_map(k) for k in range(3)]
    with BagWriter(path) as bag:
        for k, grid in enumerate(maps):
            bag.grid("/bev", 10**9 * k + 5, grid)
            bag.odometry("/odom", 10**9 * k + 7, (1.0 + k, 2.0, 0.3), -0.5)
        bag.plan("/plan", 9, np.array([[0.0, 0.0, 0.0], [1.0, 0.5, 0.2]]))
        bag.footprint("/body", 9, np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float))
    assert bags.topics(path) == {
        "/bev": bags.GRID_TYPE,
        "/odom": bags.ODOMETRY_TYPE,
        "/plan": bags.PATH_TYPE,
        "/body": bags.POLYGON_TYPE,
    }
    read = bags.read_grids(path, "/bev")
    assert [s for s, _ in read] == [5, 10**9 + 5, 2 * 10**9 + 5]
    for (_stamp, got), want in zip(read, maps):
        assert got.resolution == pytest.approx(want.resolution)
        assert got.origin == pytest.approx(want.origin)
        np.testing.assert_array_equal(got.occupancy, want.occupancy)
        np.testing.assert_array_equal(got.unknown, want.unknown)
    poses = bags.read_poses(path, "/odom")
    assert [p.stamp for p in poses] == [7, 10**9 + 7, 2 * 10**9 + 7]
    assert poses[1].pose == pytest.approx((2.0, 2.0, 0.3)) and poses[1].speed == -0.5


def grid_message(
    stamp: int,
    resolution: float,
    width: int,
    height: int,
    origin: tuple[float, float],
    data: np.ndarray,
    frame: str = bags.FRAME,
) -> Any:
    """An OccupancyGrid built field by field, as another stack's recorder writes it."""
    t = bags._STORE.types
    return t[bags.GRID_TYPE](
        header=bags._header(stamp, frame),
        info=t["nav_msgs/msg/MapMetaData"](
            map_load_time=bags._header(stamp).stamp,
            resolution=resolution,
            width=width,
            height=height,
            origin=bags._pose(*origin, 0.0),
        ),
        data=data,
    )


def foreign_bag(path: Path, grid_type: str = bags.GRID_TYPE, empty: bool = False) -> None:
    """A bag as another stack records it: its own topic names, QoS, sqlite3."""
    qos = Qos(
        QosHistory.KEEP_LAST,
        1,
        QosReliability.RELIABLE,
        QosDurability.TRANSIENT_LOCAL,
        QosTime(0, 0),
        QosTime(0, 0),
        QosLiveliness.AUTOMATIC,
        QosTime(0, 0),
        False,
    )
    store = bags._STORE
    grid = grid_message(
        42, 0.5, 4, 2, (10.0, 20.0), np.array([0, 100, -1, 30, 0, 0, 70, 0], np.int8), "odom"
    )
    with Writer(path, version=8, storage_plugin=StoragePlugin.SQLITE3) as writer:
        c = writer.add_connection(
            "/perception/bev_grid", grid_type, typestore=store, offered_qos_profiles=[qos]
        )
        if not empty and grid_type == bags.GRID_TYPE:
            writer.write(c, 42, store.serialize_cdr(grid, bags.GRID_TYPE))
        p = writer.add_connection("/truck/pose", bags.POSE_TYPE, typestore=store)
        pose = store.types[bags.POSE_TYPE](
            header=bags._header(40), pose=bags._pose(1.0, 2.0, math.pi / 2)
        )
        writer.write(p, 40, store.serialize_cdr(pose, bags.POSE_TYPE))


def test_a_foreign_bag_is_read_by_its_own_topics(tmp_path: Path) -> None:
    path = tmp_path / "foreign"
    foreign_bag(path)
    ((stamp, grid),) = bags.read_grids(path, "/perception/bev_grid")
    assert stamp == 42 and grid.origin == (10.0, 20.0, 0.0) and grid.resolution == 0.5
    # Row 0 of the message is at the origin, the bottom of the map: the GridMap's last row.
    np.testing.assert_array_equal(grid.unknown, [[False] * 4, [False, False, True, False]])
    np.testing.assert_array_equal(
        grid.occupancy, [[False, False, True, False], [False, True, True, False]]
    )
    (pose,) = bags.read_poses(path, "/truck/pose")
    assert pose.pose == pytest.approx((1.0, 2.0, math.pi / 2)) and pose.speed == 0.0


def test_malformed_bags_are_typed_errors_naming_the_topic(tmp_path: Path) -> None:
    good = tmp_path / "good"
    foreign_bag(good)
    with pytest.raises(BagError, match="topic /nowhere: no such topic"):
        bags.read_grids(good, "/nowhere")
    with pytest.raises(BagError, match="topic /truck/pose: holds geometry_msgs/msg/PoseStamped"):
        bags.read_grids(good, "/truck/pose")
    wrong = tmp_path / "wrong"
    foreign_bag(wrong, grid_type=bags.POSE_TYPE)
    with pytest.raises(BagError, match="topic /perception/bev_grid: holds"):
        bags.read_grids(wrong, "/perception/bev_grid")
    empty = tmp_path / "empty"
    foreign_bag(empty, empty=True)
    with pytest.raises(BagError, match="topic /perception/bev_grid: the topic has no messages"):
        bags.read_grids(empty, "/perception/bev_grid")
    # A grid whose data does not match its size.
    short = tmp_path / "short.mcap"
    with BagWriter(short) as bag:
        bag.grid("/bev", 1, sample_map())
    bad = tmp_path / "bad"
    store = bags._STORE
    msg = grid_message(1, 0.1, 10, 10, (0.0, 0.0), np.zeros(99, dtype=np.int8))
    with Writer(bad, version=8) as writer:
        c = writer.add_connection("/bev", bags.GRID_TYPE, typestore=store)
        writer.write(c, 1, store.serialize_cdr(msg, bags.GRID_TYPE))
    with pytest.raises(BagError, match="topic /bev: a grid of 10 x 10 cells holds 99 values"):
        bags.read_grids(bad, "/bev")
    # Truncated: the storage file cut in half.
    cut = tmp_path / "cut.mcap"
    shutil.copytree(short, cut)
    (storage,) = [f for f in cut.iterdir() if f.suffix == ".mcap"]
    storage.write_bytes(storage.read_bytes()[: storage.stat().st_size // 2])
    with pytest.raises(BagError):
        bags.read_grids(cut, "/bev")
    with pytest.raises(BagError, match="not a readable rosbag2"):
        bags.read_grids(tmp_path / "missing", "/bev")
