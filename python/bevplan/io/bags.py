"""ROS 2 bags through ``rosbags``: ``nav_msgs/msg/OccupancyGrid`` in (the grid, its resolution
and origin, by the ROS map loader's occupied/free/unknown rule) and the truck's pose from
``nav_msgs/msg/Odometry`` or ``geometry_msgs/msg/PoseStamped``; plans (``nav_msgs/msg/Path``),
footprints (``geometry_msgs/msg/PolygonStamped``) and grids out, stamped on the recording's
clock. Poses here are in the map frame (ROS: x right, y up, row 0 of a GridMap at the top)."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray
from rosbags.rosbag2 import CompressionFormat, CompressionMode, Reader, StoragePlugin, Writer
from rosbags.typesys import Stores, get_typestore

from .._core import InvalidInputError
from ..maps.grid_map import GridMap
from ..maps.ros import classify

#: The topics ``bevplan sim --bag`` records and ``bevplan replay`` reads by default.
GRID_TOPIC = "/bevplan/grid"
TRUTH_TOPIC = "/bevplan/truth"
POSE_TOPIC = "/bevplan/odom"
GOAL_TOPIC = "/bevplan/goal"
PLAN_TOPIC = "/bevplan/plan"
FOOTPRINT_TOPIC = "/bevplan/footprint"
FRAME = "map"
#: The ROS map loader's default: a cell above 65 % is occupied.
OCCUPIED_THRESH = 0.65

GRID_TYPE = "nav_msgs/msg/OccupancyGrid"
ODOMETRY_TYPE = "nav_msgs/msg/Odometry"
POSE_TYPE = "geometry_msgs/msg/PoseStamped"
PATH_TYPE = "nav_msgs/msg/Path"
POLYGON_TYPE = "geometry_msgs/msg/PolygonStamped"

_STORE = get_typestore(Stores.ROS2_HUMBLE)
_T = _STORE.types


class BagError(InvalidInputError):
    """A bag that cannot be read as asked; the message names the bag and the topic."""

    def __init__(self, path: str | Path, topic: str | None, problem: str) -> None:
        where = f"{path}" if topic is None else f"{path}, topic {topic}"
        super().__init__(f"{where}: {problem}")
        self.path, self.topic, self.problem = Path(path), topic, problem


@dataclasses.dataclass(frozen=True)
class StampedPose:
    """The truck at ``stamp`` (ns on the recording's clock): map-frame (x, y, yaw), its signed
    speed along its heading (m/s; Odometry's twist, 0 for a PoseStamped)."""

    stamp: int
    pose: tuple[float, float, float]
    speed: float = 0.0


def _yaw(q: Any) -> float:
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def _quaternion(yaw: float) -> Any:
    return _T["geometry_msgs/msg/Quaternion"](
        x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2)
    )


def _header(stamp: int, frame: str = FRAME) -> Any:
    time = _T["builtin_interfaces/msg/Time"](sec=int(stamp // 10**9), nanosec=int(stamp % 10**9))
    return _T["std_msgs/msg/Header"](stamp=time, frame_id=frame)


def _pose(x: float, y: float, yaw: float) -> Any:
    point = _T["geometry_msgs/msg/Point"](x=float(x), y=float(y), z=0.0)
    return _T["geometry_msgs/msg/Pose"](position=point, orientation=_quaternion(yaw))


def _messages(path: Path, topic: str, types: Sequence[str]) -> Iterator[tuple[int, Any]]:
    """The topic's messages, deserialized, in time order; BagError for a bag that cannot be
    opened, a topic missing or of another type, or a message that does not deserialize."""
    try:
        reader = Reader(path)
        reader.open()
    except Exception as exc:  # rosbags raises its own kinds for every broken bag
        raise BagError(path, None, f"not a readable rosbag2: {exc}") from None
    try:
        connections = [c for c in reader.connections if c.topic == topic]
        if not connections:
            raise BagError(path, topic, "no such topic in the bag")
        wrong = [c.msgtype for c in connections if c.msgtype not in types]
        if wrong:
            raise BagError(path, topic, f"holds {wrong[0]}, expected {' or '.join(types)}")
        for connection, stamp, raw in reader.messages(connections=connections):
            try:
                yield stamp, _STORE.deserialize_cdr(raw, connection.msgtype)
            except Exception as exc:
                raise BagError(path, topic, f"a message does not deserialize: {exc}") from None
    except BagError:
        raise
    except Exception as exc:
        raise BagError(path, topic, f"unreadable: {exc}") from None
    finally:
        reader.close()


def _grid_map(path: Path, topic: str, msg: Any, unknown_is_free: bool) -> GridMap:
    info = msg.info
    width, height = int(info.width), int(info.height)
    data = np.asarray(msg.data, dtype=np.int8)
    if width <= 0 or height <= 0 or data.size != width * height:
        raise BagError(path, topic, f"a grid of {width} x {height} cells holds {data.size} values")
    if not (math.isfinite(info.resolution) and info.resolution > 0):
        raise BagError(path, topic, f"resolution must be positive, got {info.resolution}")
    # Row 0 of the message is the row at the origin (lowest y); a GridMap's is the top row.
    values = data.reshape(height, width)[::-1].view(np.uint8)
    occupied, unknown = classify(values, False, OCCUPIED_THRESH, 0.0, "raw")
    origin = info.origin
    return GridMap(
        occupancy=occupied if unknown_is_free else occupied | unknown,
        resolution=float(info.resolution),
        origin=(float(origin.position.x), float(origin.position.y), _yaw(origin.orientation)),
        unknown=unknown,
        source=path,
    )


def read_grids(
    path: str | Path, topic: str = GRID_TOPIC, unknown_is_free: bool = False
) -> list[tuple[int, GridMap]]:
    """Every OccupancyGrid on ``topic`` as (stamp ns, GridMap)."""
    bag = Path(path)
    grids = [
        (s, _grid_map(bag, topic, m, unknown_is_free))
        for s, m in _messages(bag, topic, [GRID_TYPE])
    ]
    if not grids:
        raise BagError(bag, topic, "the topic has no messages")
    return grids


def read_poses(path: str | Path, topic: str = POSE_TOPIC) -> list[StampedPose]:
    """Every Odometry or PoseStamped on ``topic``, in time order."""
    bag = Path(path)
    out = []
    for stamp, msg in _messages(bag, topic, [ODOMETRY_TYPE, POSE_TYPE]):
        if msg.__msgtype__ == ODOMETRY_TYPE:
            pose, speed = msg.pose.pose, float(msg.twist.twist.linear.x)
        else:
            pose, speed = msg.pose, 0.0
        out.append(
            StampedPose(
                stamp,
                (float(pose.position.x), float(pose.position.y), _yaw(pose.orientation)),
                speed,
            )
        )
    if not out:
        raise BagError(bag, topic, "the topic has no messages")
    return out


class BagWriter:
    """A new bag (MCAP, or sqlite3 for a path ending in .db3; zstd-compressed)
    that bevplan writes grids, poses, plans and footprints to; use as a context manager."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        plugin = StoragePlugin.SQLITE3 if self.path.suffix == ".db3" else StoragePlugin.MCAP
        if self.path.exists():
            raise InvalidInputError(f"{self.path}: a bag there exists already")
        self._writer = Writer(self.path, version=8, storage_plugin=plugin)
        # Compressed by the storage itself (MCAP's zstd chunks, which every MCAP reader opens;
        # sqlite3 rows each): a grid of mostly rock shrinks a hundredfold.
        mode = CompressionMode.STORAGE if plugin == StoragePlugin.MCAP else CompressionMode.MESSAGE
        self._writer.set_compression(mode, CompressionFormat.ZSTD)
        self._writer.open()
        self._connections: dict[str, Any] = {}

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self._writer.close()

    def _write(self, topic: str, msgtype: str, stamp: int, msg: Any) -> None:
        if topic not in self._connections:
            self._connections[topic] = self._writer.add_connection(topic, msgtype, typestore=_STORE)
        self._writer.write(self._connections[topic], int(stamp), _STORE.serialize_cdr(msg, msgtype))

    def grid(self, topic: str, stamp: int, grid: GridMap) -> None:
        rows, cols = grid.shape
        values = np.where(grid.occupancy, 100, 0).astype(np.int8)
        if grid.unknown is not None:
            values[grid.unknown] = -1
        x, y, yaw = grid.origin
        info = _T["nav_msgs/msg/MapMetaData"](
            map_load_time=_header(stamp).stamp,
            resolution=float(grid.resolution),
            width=cols,
            height=rows,
            origin=_pose(x, y, yaw),
        )
        msg = _T[GRID_TYPE](header=_header(stamp), info=info, data=values[::-1].ravel().copy())
        self._write(topic, GRID_TYPE, stamp, msg)

    def odometry(self, topic: str, stamp: int, pose: Sequence[float], speed: float) -> None:
        twist = _T["geometry_msgs/msg/Twist"](
            linear=_T["geometry_msgs/msg/Vector3"](x=float(speed), y=0.0, z=0.0),
            angular=_T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
        )
        msg = _T[ODOMETRY_TYPE](
            header=_header(stamp),
            child_frame_id="base_link",
            pose=_T["geometry_msgs/msg/PoseWithCovariance"](
                pose=_pose(*pose), covariance=np.zeros(36)
            ),
            twist=_T["geometry_msgs/msg/TwistWithCovariance"](twist=twist, covariance=np.zeros(36)),
        )
        self._write(topic, ODOMETRY_TYPE, stamp, msg)

    def pose(self, topic: str, stamp: int, pose: Sequence[float]) -> None:
        self._write(
            topic, POSE_TYPE, stamp, _T[POSE_TYPE](header=_header(stamp), pose=_pose(*pose))
        )

    def plan(self, topic: str, stamp: int, poses: NDArray[np.float64]) -> None:
        stamped = [_T[POSE_TYPE](header=_header(stamp), pose=_pose(*p)) for p in poses]
        self._write(topic, PATH_TYPE, stamp, _T[PATH_TYPE](header=_header(stamp), poses=stamped))

    def footprint(self, topic: str, stamp: int, corners: NDArray[np.float64]) -> None:
        points = [
            _T["geometry_msgs/msg/Point32"](x=float(x), y=float(y), z=0.0) for x, y in corners
        ]
        msg = _T[POLYGON_TYPE](
            header=_header(stamp), polygon=_T["geometry_msgs/msg/Polygon"](points=points)
        )
        self._write(topic, POLYGON_TYPE, stamp, msg)


def topics(path: str | Path) -> dict[str, str]:
    """Topic name -> message type of every connection in the bag."""
    bag = Path(path)
    try:
        with Reader(bag) as reader:
            return {c.topic: c.msgtype for c in reader.connections}
    except Exception as exc:
        raise BagError(bag, None, f"not a readable rosbag2: {exc}") from None
