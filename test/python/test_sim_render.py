"""render_world: the PNG is written, trajectories are checked and drawn."""
import numpy as np
import pytest

from active_object_search.sim.render import label_point, main, render_world
from active_object_search.sim.world import load_world


def test_render_world_with_trajectory(tmp_path):
    world = load_world("home")
    out = tmp_path / "home.png"
    traj = np.array([[3.6, 3.05], [4.0, 3.5], [3.4, 4.6], [3.4, 5.5]])
    fig = render_world(world, None, traj, ["exploration", "doorway", "search"])
    # the trajectory is one LineCollection with one colour per step
    from matplotlib.collections import LineCollection
    lines = [c for c in fig.axes[0].collections if isinstance(c, LineCollection)]
    assert len(lines) == 1 and len(lines[0].get_segments()) == 3
    colors = lines[0].get_colors()
    assert not np.allclose(colors[0], colors[1])
    fig.savefig(str(out))
    assert out.stat().st_size > 10000
    with pytest.raises(ValueError, match="expected 3 labels"):
        render_world(world, None, traj, ["search"])


def test_cli_writes_png(tmp_path, capsys):
    out = tmp_path / "lab.png"
    assert main(["--world", "lab", "--out", str(out), "--dpi", "50"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_label_point_lies_inside_an_l_shaped_room():
    from matplotlib.path import Path
    poly = np.array([[0, 0], [10, 0], [10, 2], [2, 2], [2, 6], [0, 6]], dtype=float)
    p = label_point(poly)
    assert Path(poly).contains_point(p)
    assert not Path(poly).contains_point(poly.mean(axis=0))   # why the mean is not used


def test_render_views_one_row_per_start_pose_plus_a_doorway():
    from active_object_search.sim.render import render_views
    world = load_world("home")
    fig = render_views(world)
    assert len(fig.axes) == 3 * (len(world.start_poses) + 1)
    # the door camera under the doorway shows the lintel: its image has two depths, the
    # 2.0 m lintel and the 2.5 m ceiling above the camera's 0.45 m mount
    img = fig.axes[-1].images[0].get_array()
    values = np.unique(np.round(np.asarray(img[np.isfinite(img)]), 2))
    assert 1.55 in values and 2.05 in values
