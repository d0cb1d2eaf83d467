"""PNG figures of the SLAM benchmark: the final map with the corrected trajectory."""
from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np


def read_pgm_map(path: str | Path) -> tuple[np.ndarray, float, float, float]:
    """Read a map PGM written by slam_offline: (image rows north-up, resolution, origin x, y)
    from its ``# resolution R origin X Y`` comment."""
    path = Path(path)
    with open(path, "rb") as f:
        magic = f.readline().strip()
        comment = f.readline().decode("ascii", "replace").split()
    if magic != b"P5" or len(comment) < 6 or comment[1] != "resolution":
        raise ValueError(f"{path}: not a slam_offline map (P5 with a resolution comment)")
    img = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if img is None:
        raise ValueError(f"{path}: unreadable PGM")
    return img, float(comment[2]), float(comment[4]), float(comment[5])


def map_png_with_trajectory(pgm: str | Path, poses: np.ndarray, out_png: str | Path) -> None:
    """Draw the trajectory (N, 3) in blue over the map and write a PNG."""
    img, res, ox, oy = read_pgm_map(pgm)
    rgb = cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)
    h = img.shape[0]
    px = ((poses[:, 0] - ox) / res).astype(np.int32)
    py = (h - 1 - (poses[:, 1] - oy) / res).astype(np.int32)
    pts = np.stack([px, py], axis=1).reshape(-1, 1, 2)
    cv2.polylines(rgb, [pts], isClosed=False, color=(200, 80, 0), thickness=1, lineType=cv2.LINE_AA)
    if not cv2.imwrite(str(out_png), rgb):
        raise OSError(f"cannot write {out_png}")
