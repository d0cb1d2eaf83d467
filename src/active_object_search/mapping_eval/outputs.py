"""Read the directory ``mapping_offline --out DIR`` writes (ROS-free), checking it against
the contract (docs/mapping_benchmark.md, "The runner's output"): every deviation is a
:class:`ContractError` naming the file and what was expected.

Grids come back with row 0 = the smallest y (OccupancyGrid order), so that
``grid[r, c]`` is the cell whose centre is ``origin + ((c + 0.5) res, (r + 0.5) res)``;
the PGM's rows are flipped on reading (map_server writes the largest y first).
"""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Dict, List, Tuple

import numpy as np
import yaml

#: ternary cell values (nav_msgs/OccupancyGrid's)
FREE, OCCUPIED, UNKNOWN = 0, 100, -1
N_ROOM_TYPES = 60
N_CLASSES = 61


class ContractError(ValueError):
    """The runner's output does not match the contract."""


@dataclasses.dataclass
class GridMap:
    """A ternary map (row 0 = smallest y) with its geometry."""
    grid: np.ndarray          # int8 (H, W): FREE, OCCUPIED, UNKNOWN
    resolution: float
    origin: np.ndarray        # (2,) map-frame xy of the lower-left corner of cell (0, 0)

    def cell_centres(self) -> np.ndarray:
        """(H, W, 2) map-frame centres of all cells."""
        h, w = self.grid.shape
        c, r = np.meshgrid(np.arange(w), np.arange(h))
        return np.stack([self.origin[0] + (c + 0.5) * self.resolution,
                         self.origin[1] + (r + 0.5) * self.resolution], axis=-1)

    def cell_of(self, xy: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
        """(rows, cols) of map-frame points (may lie outside the grid)."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        cols = np.floor((xy[:, 0] - self.origin[0]) / self.resolution).astype(int)
        rows = np.floor((xy[:, 1] - self.origin[1]) / self.resolution).astype(int)
        return rows, cols


@dataclasses.dataclass
class Doorway:
    id: int
    x: float
    y: float
    yaw: float


@dataclasses.dataclass
class MappingOutput:
    navigation: GridMap
    slam: GridMap
    room_types: np.ndarray       # float32 (H, W, 60), navigation geometry, row 0 = min y
    room_types_seen: np.ndarray  # bool (H, W)
    object_cells: np.ndarray     # float32 (N, 5): x, y, z, class id, P
    occupied_voxels: np.ndarray  # float32 (M, 4): x, y, z, P(occ)
    doorways: List[Doorway]
    trajectory: np.ndarray       # (K, 4): stamp, x, y, yaw
    #: P(O | occ) of a voxel no sample touched (Eq. 5.3's prior, ``object_maps.yaml``);
    #: 0 for an output directory written before that file existed
    object_prior: float = 0.0


def ternary_from_pgm(pixels: np.ndarray, negate: int, occupied_thresh: float,
                     free_thresh: float) -> np.ndarray:
    """map_server's trinary reading of image values (rows as in the image)."""
    p = pixels.astype(np.float64) / 255.0 if negate else (255.0 - pixels) / 255.0
    out = np.full(pixels.shape, UNKNOWN, dtype=np.int8)
    out[p > occupied_thresh] = OCCUPIED
    out[p < free_thresh] = FREE
    return out


def read_pgm(path: Path) -> np.ndarray:
    """An 8-bit PGM as a uint8 array, rows as in the file."""
    import cv2
    img = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if img is None or img.ndim != 2 or img.dtype != np.uint8:
        raise ContractError("%s: not an 8-bit greyscale PGM" % path)
    return img


def read_map(yaml_path: Path) -> GridMap:
    """A map_server map (YAML + PGM) as a ternary grid, row 0 = smallest y."""
    try:
        meta = yaml.safe_load(yaml_path.read_text())
    except OSError as err:
        raise ContractError("cannot read %s: %s" % (yaml_path, err)) from None
    except yaml.YAMLError as err:
        raise ContractError("%s is not valid YAML: %s" % (yaml_path, err)) from None
    need = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
    missing = [k for k in need if not isinstance(meta, dict) or k not in meta]
    if missing:
        raise ContractError("%s: missing key(s) %s" % (yaml_path, ", ".join(missing)))
    origin = meta["origin"]
    if len(origin) != 3 or abs(float(origin[2])) > 1e-9:
        raise ContractError("%s: origin must be [x, y, 0], got %r" % (yaml_path, origin))
    image = Path(meta["image"])
    if not image.is_absolute():
        image = yaml_path.parent / image
    if not image.is_file():
        raise ContractError("%s: image %s does not exist" % (yaml_path, image))
    pixels = read_pgm(image)
    grid = ternary_from_pgm(pixels, int(meta["negate"]), float(meta["occupied_thresh"]),
                            float(meta["free_thresh"]))[::-1]
    res = float(meta["resolution"])
    if not res > 0.0:
        raise ContractError("%s: resolution must be > 0, got %r" % (yaml_path, res))
    return GridMap(np.ascontiguousarray(grid), res,
                   np.array([float(origin[0]), float(origin[1])]))


def _npy(path: Path, dtype: str, shape_tail: Tuple[int, ...], ndim: int) -> np.ndarray:
    if not path.is_file():
        raise ContractError("%s is missing" % path)
    try:
        arr = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as err:
        raise ContractError("%s: not a numpy file: %s" % (path, err)) from None
    if arr.dtype != np.dtype(dtype):
        raise ContractError("%s: expected %s, got %s" % (path, dtype, arr.dtype))
    if arr.ndim != ndim or tuple(arr.shape[ndim - len(shape_tail):]) != shape_tail:
        want = "(" + ", ".join(["N"] * (ndim - len(shape_tail)) +
                               [str(s) for s in shape_tail]) + ")"
        raise ContractError("%s: expected shape %s, got %s" % (path, want, arr.shape))
    return arr


def read_doorways(path: Path) -> List[Doorway]:
    if not path.is_file():
        raise ContractError("%s is missing" % path)
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as err:
        raise ContractError("%s is not valid YAML: %s" % (path, err)) from None
    if not isinstance(data, dict) or not isinstance(data.get("doorways"), (list, type(None))):
        raise ContractError("%s: expected a mapping with a 'doorways' list" % path)
    out = []
    for i, d in enumerate(data.get("doorways") or []):
        try:
            out.append(Doorway(int(d["id"]), float(d["x"]), float(d["y"]), float(d["yaw"])))
        except (KeyError, TypeError, ValueError):
            raise ContractError("%s: doorway %d needs id, x, y, yaw, got %r"
                                % (path, i, d)) from None
    return out


def read_trajectory(path: Path) -> np.ndarray:
    if not path.is_file():
        raise ContractError("%s is missing" % path)
    lines = path.read_text().strip().splitlines()
    if not lines or [h.strip() for h in lines[0].split(",")] != ["stamp", "x", "y", "yaw"]:
        raise ContractError("%s: expected the header stamp,x,y,yaw" % path)
    try:
        rows = [[float(v) for v in ln.split(",")] for ln in lines[1:] if ln.strip()]
    except ValueError as err:
        raise ContractError("%s: %s" % (path, err)) from None
    if any(len(r) != 4 for r in rows):
        raise ContractError("%s: every row needs 4 values" % path)
    return np.asarray(rows, dtype=float).reshape(-1, 4)


def read_output(out_dir: str | Path) -> MappingOutput:
    """Everything of the runner's output directory, checked."""
    d = Path(out_dir)
    if not d.is_dir():
        raise ContractError("output directory %s does not exist" % d)
    nav = read_map(d / "navigation_map.yaml")
    slam = read_map(d / "slam_map.yaml")
    h, w = nav.grid.shape
    rt = _npy(d / "room_types.npy", "float32", (N_ROOM_TYPES,), 3)
    if rt.shape[:2] != (h, w):
        raise ContractError("room_types.npy: shape %s, the navigation map is %dx%d"
                            % (rt.shape, h, w))
    seen = _npy(d / "room_types_seen.npy", "uint8", (), 2)
    if seen.shape != (h, w):
        raise ContractError("room_types_seen.npy: shape %s, the navigation map is %dx%d"
                            % (seen.shape, h, w))
    obj = _npy(d / "object_cells.npy", "float32", (5,), 2)
    if obj.size and (np.any(obj[:, 3] < 0) or np.any(obj[:, 3] >= N_CLASSES)
                     or np.any(obj[:, 3] != np.round(obj[:, 3]))):
        raise ContractError("object_cells.npy: class ids must be integers 0..60")
    occ = _npy(d / "occupied_voxels.npy", "float32", (4,), 2)
    return MappingOutput(nav, slam, rt, seen.astype(bool), obj, occ,
                         read_doorways(d / "doorways.yaml"),
                         read_trajectory(d / "trajectory.csv"), read_prior(d / "object_maps.yaml"))


def read_prior(path: Path) -> float:
    """The object maps' prior from ``object_maps.yaml`` (0 when the file is absent)."""
    if not path.is_file():
        return 0.0
    try:
        prior = float((yaml.safe_load(path.read_text()) or {})["prior"])
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as err:
        raise ContractError("%s: expected a key prior with a number: %s" % (path, err)) from None
    if not 0.0 < prior < 1.0:
        raise ContractError("%s: prior %g is not in (0, 1)" % (path, prior))
    return prior


def read_room_outputs(out_dir: str | Path) -> Dict[int, MappingOutput]:
    """Every visited room's output (``rooms/room_<id>/``, listed in ``rooms/rooms.yaml``),
    each in its own room's frame; empty when the runner wrote no ``rooms/``."""
    d = Path(out_dir) / "rooms"
    listing = d / "rooms.yaml"
    if not listing.is_file():
        return {}
    try:
        data = yaml.safe_load(listing.read_text()) or {}
        ids = [int(i) for i in (data.get("visited_rooms") or [])]
    except (yaml.YAMLError, AttributeError, TypeError, ValueError) as err:
        raise ContractError("%s: %s" % (listing, err)) from None
    return {i: read_output(d / ("room_%d" % i)) for i in ids}
