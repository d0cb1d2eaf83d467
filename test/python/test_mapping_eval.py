"""Scorer of the mapping benchmark (mapping_eval.outputs / score / figures) on output
directories written here in the contract's format, with answers worked out by hand."""
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from active_object_search.core import vocab
from active_object_search.core.geometry import Pose2D
from active_object_search.mapping_eval import outputs, score
from active_object_search.sim.world import load_world

# Room a (0..4 x 0..3): kitchen, with a dining-room area x >= 2; room b above it
# (0..4 x 3..6): bedroom. A table in a, a desk in b, a cup on the table.
WORLD = """
name: tiny
rooms:
  - name: a
    room_type: kitchen
    polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]
    areas:
      - {room_type: dining_room, polygon: [[2, 0], [4, 0], [4, 3], [2, 3]]}
  - name: b
    room_type: bedroom
    polygon: [[0, 3], [4, 3], [4, 6], [0, 6]]
doorways:
  - {name: d, rooms: [a, b], center: [2.0, 3.0], width: 0.8}
furniture:
  - {name: table, kind: table, class: dining table, center: [1.0, 1.0], size: [1.0, 0.6, 0.75]}
  - {name: desk, kind: table, center: [1.0, 5.0], size: [0.8, 0.4, 0.75]}
objects:
  - {name: cup_1, class: cup, on_top_of: table, position: [1.2, 1.0], size: [0.1, 0.1, 0.1]}
start_poses:
  "1": [2.0, 1.0, 90]
"""
START = Pose2D(2.0, 1.0, math.pi / 2)   # the world's start pose "1"
CUP = vocab.objects().object_id("cup")


@pytest.fixture(scope="module")
def world(tmp_path_factory):
    path = tmp_path_factory.mktemp("world") / "tiny.yaml"
    path.write_text(WORLD)
    return load_world(str(path))


# ------------------------------------------------------------------ contract writer
def write_map(folder: Path, stem: str, grid: np.ndarray, res: float, origin) -> None:
    """map_server files of a ternary grid (row 0 = smallest y): the PGM's first row is
    the grid's last."""
    pix = np.full(grid.shape, 205, np.uint8)
    pix[grid == 0] = 254
    pix[grid == 100] = 0
    pix = pix[::-1]
    h, w = grid.shape
    (folder / (stem + ".pgm")).write_bytes(b"P5\n# test\n%d %d\n255\n" % (w, h) + pix.tobytes())
    (folder / (stem + ".yaml")).write_text(yaml.safe_dump({
        "image": stem + ".pgm", "resolution": float(res), "origin": [float(origin[0]), float(origin[1]), 0.0],
        "negate": 0, "occupied_thresh": 0.65, "free_thresh": 0.196}))


def write_output(folder: Path, grid: np.ndarray, res: float, origin, room_types=None,
                 seen=None, object_cells=None, voxels=None, doorways=(), trajectory=()):
    folder.mkdir(parents=True, exist_ok=True)
    write_map(folder, "navigation_map", grid, res, origin)
    write_map(folder, "slam_map", grid, res, origin)
    h, w = grid.shape
    if room_types is None:
        room_types = np.full((h, w, 60), 1.0 / 60, np.float32)
    np.save(folder / "room_types.npy", room_types.astype(np.float32))
    np.save(folder / "room_types_seen.npy",
            (np.zeros((h, w)) if seen is None else seen).astype(np.uint8))
    np.save(folder / "object_cells.npy",
            np.zeros((0, 5), np.float32) if object_cells is None
            else np.asarray(object_cells, np.float32))
    np.save(folder / "occupied_voxels.npy",
            np.zeros((0, 4), np.float32) if voxels is None else np.asarray(voxels, np.float32))
    (folder / "doorways.yaml").write_text(yaml.safe_dump({"doorways": [
        {"id": i, "x": float(x), "y": float(y), "yaw": 0.0} for i, (x, y) in enumerate(doorways)]}))
    lines = ["stamp,x,y,yaw"] + ["%g,%g,%g,%g" % tuple(r) for r in trajectory]
    (folder / "trajectory.csv").write_text("\n".join(lines) + "\n")


# ------------------------------------------------------------------ frames, PGM
def test_map_world_transform_with_a_known_start_pose():
    # start (2, 1, 90 deg): map x runs along world +y, map y along world -x
    assert score.map_to_world(START, np.array([1.0, 0.0])) == pytest.approx([2.0, 2.0])
    assert score.map_to_world(START, np.array([0.0, 1.0])) == pytest.approx([1.0, 1.0])
    assert score.world_to_map(START, np.array([0.0, 2.0])) == pytest.approx([1.0, 2.0])
    # a 30 deg start, point (1, 1): (3 + cos30 - sin30, -1 + sin30 + cos30)
    s = Pose2D(3.0, -1.0, math.radians(30))
    c, n = math.cos(math.radians(30)), math.sin(math.radians(30))
    assert score.map_to_world(s, np.array([1.0, 1.0])) == pytest.approx([3 + c - n, -1 + n + c])
    back = score.world_to_map(s, score.map_to_world(s, np.array([[0.3, -2.0]])))
    assert back == pytest.approx(np.array([[0.3, -2.0]]))


def test_pgm_rows_are_flipped_to_smallest_y_first(tmp_path):
    # a 4 x 3 PGM whose top row (largest y) holds one obstacle pixel at column 2, its
    # bottom row one free pixel at column 0, the rest unknown
    pix = np.full((3, 4), 205, np.uint8)
    pix[0, 2] = 0
    pix[2, 0] = 254
    (tmp_path / "m.pgm").write_bytes(b"P5\n4 3\n255\n" + pix.tobytes())
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\n"
                                     "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    m = outputs.read_map(tmp_path / "m.yaml")
    assert m.grid.shape == (3, 4)
    assert m.grid[2, 2] == outputs.OCCUPIED          # top image row = last grid row
    assert m.grid[0, 0] == outputs.FREE
    assert (m.grid == outputs.UNKNOWN).sum() == 10   # 205 reads as unknown
    # the obstacle cell's centre: origin + (2.5, 2.5) cells of 0.5 m
    assert m.cell_centres()[2, 2] == pytest.approx([0.25, 3.25])
    assert m.cell_of(np.array([[0.25, 3.25]])) == (np.array([2]), np.array([2]))


def test_contract_mismatches_name_the_file(tmp_path):
    grid = np.zeros((3, 3), np.int8)
    write_output(tmp_path, grid, 0.1, (0.0, 0.0))
    np.save(tmp_path / "room_types.npy", np.zeros((3, 3, 60), np.float64))
    with pytest.raises(outputs.ContractError, match="room_types.npy: expected float32"):
        outputs.read_output(tmp_path)
    np.save(tmp_path / "room_types.npy", np.zeros((3, 4, 60), np.float32))
    with pytest.raises(outputs.ContractError, match="room_types.npy: shape"):
        outputs.read_output(tmp_path)
    np.save(tmp_path / "room_types.npy", np.zeros((3, 3, 60), np.float32))
    np.save(tmp_path / "object_cells.npy", np.array([[0, 0, 0, 61, 0.5]], np.float32))
    with pytest.raises(outputs.ContractError, match="class ids"):
        outputs.read_output(tmp_path)
    np.save(tmp_path / "object_cells.npy", np.zeros((0, 5), np.float32))
    (tmp_path / "doorways.yaml").unlink()
    with pytest.raises(outputs.ContractError, match="doorways.yaml is missing"):
        outputs.read_output(tmp_path)


# ------------------------------------------------------------------ table tops
def test_table_footprint_half_covered_gives_recall_one_half(tmp_path, world):
    # In the map frame (start (2, 1, 90 deg)) the table (world x 0.5..1.5, y 0.7..1.3)
    # covers map x -0.3..0.3, y 0.5..1.5: on 0.1 m cells from origin (-1, -1) the
    # centres x -0.25..0.25 (6 columns 7..12) and y 0.55..1.45 (10 rows 15..24), 60
    # cells. The desk (world (1, 5), room b) lies at map x 3.8..4.2, y 0.6..1.4: off
    # this 3 m x 3 m map (columns 48..51)
    grid = np.zeros((30, 30), np.int8)
    grid[15:20, 7:13] = 100          # 5 of the 10 rows: half the table top
    grid[15:20, 13:16] = 100         # beside the table: does not count
    write_output(tmp_path, grid, 0.1, (-1.0, -1.0), trajectory=[(1.0, 0.0, 0.0, 0.0),
                                                                (2.0, 0.5, 0.2, 0.0)])
    out = outputs.read_output(tmp_path)
    assert score.rooms_driven(out.trajectory[:, 1:3], world, START) == ["a"]
    rows, cols = score.table_footprint(out.navigation, world, START, ["a"])
    assert sorted(zip(rows.tolist(), cols.tolist())) == \
        [(r, c) for r in range(15, 25) for c in range(7, 13)]
    assert score.table_top_recall(out.navigation, (rows, cols)) == pytest.approx(0.5)
    # with room b driven too the desk's 4 x 8 cells join; off the map they count as not
    # occupied: 30 / 92
    both = score.table_footprint(out.navigation, world, START, ["a", "b"])
    assert len(both[0]) == 92 and sorted(set(both[1].tolist()))[-4:] == [48, 49, 50, 51]
    assert score.table_top_recall(out.navigation, both) == pytest.approx(30 / 92)
    s = score.score(out, world, START)
    assert s.table_top_recall == pytest.approx(0.5) and s.table_cells == 60


# ------------------------------------------------------------------ objects
def test_roc_auc_by_hand():
    # positives 0.8, 0.3; negatives 0.3, 0.1, 0: 0.8 beats all three (3), 0.3 ties one
    # (0.5) and beats two (2): 5.5 of 6 pairs
    assert score.roc_auc([0.8, 0.3], [0.3, 0.1, 0.0]) == pytest.approx(5.5 / 6)
    assert score.roc_auc([1.0], [0.0, 0.5]) == 1.0
    assert score.roc_auc([0.2, 0.2], [0.2]) == 0.5
    assert score.roc_auc([0.0], [0.4, 0.9]) == 0.0
    assert math.isnan(score.roc_auc([], [0.1]))


def test_object_auc_over_occupied_voxels(tmp_path, world):
    # cup box: world x 1.15..1.25, y 0.95..1.05, z 0.75..0.85; voxels of 0.1 m given in
    # the map frame (world = (2 - map y, 1 + map x)), positive when the centre lies in
    # the box grown by half a voxel
    voxels = np.array([
        [0.05, 0.75, 0.85, 0.9],   # P1 -> world (1.25, 1.05, 0.85): cup
        [0.05, 0.85, 0.85, 0.9],   # P2 -> world (1.15, 1.05, 0.85): cup
        [0.05, 0.55, 0.75, 0.9],   # N1 -> world (1.45, 1.05): 0.25 m off the cup
        [0.55, 0.55, 0.75, 0.9],   # N2
        [1.05, 1.05, 0.25, 0.9],   # N3: never touched by the cup's map -> 0
    ])
    other = vocab.objects().object_id("bowl")
    cells = np.array([
        [0.05, 0.75, 0.85, CUP, 0.8],
        [0.05, 0.85, 0.85, CUP, 0.3],
        [0.05, 0.55, 0.75, CUP, 0.3],
        [0.55, 0.55, 0.75, CUP, 0.1],
        [1.55, 1.55, 0.25, CUP, 0.99],     # not an occupied voxel: not ranked
        [1.05, 1.05, 0.25, other, 0.95],   # another class's map
    ])
    write_output(tmp_path, np.zeros((5, 5), np.int8), 0.1, (0.0, 0.0), object_cells=cells,
                 voxels=voxels)
    out = outputs.read_output(tmp_path)
    assert score.voxel_resolution(out.occupied_voxels) == pytest.approx(0.1, abs=1e-6)
    (cup,) = score.object_aucs(out, world, START, classes=[CUP])
    assert (cup.positives, cup.negatives) == (2, 3)
    assert cup.auc == pytest.approx(5.5 / 6)
    # classes not placed in the world are not scored; unseen ones are left out
    assert score.object_aucs(out, world, START, classes=[other]) == []
    both = score.object_aucs(out, world, START)
    assert [a.name for a in both] == sorted(["cup", "dining table"],
                                            key=vocab.objects().object_id)


# ------------------------------------------------------------------ room types
def test_room_type_accuracy_on_a_3x3_grid(tmp_path, world):
    # identity start: cells of 1 m from (1, 0): centres x 1.5 (kitchen), 2.5 and 3.5
    # (the dining-room area), y 0.5..2.5, all in room a
    rt = vocab.room_types()
    kitchen, dining, bedroom = (rt.room_id(n) for n in ("kitchen", "dining_room", "bedroom"))
    grid = np.zeros((3, 3), np.int8)
    grid[1, 1] = 100                                 # occupied: not scored
    seen = np.ones((3, 3), bool)
    seen[2, 2] = False                               # never seen: not scored
    probs = np.full((3, 3, 60), 0.01, np.float32)
    best = np.array([[kitchen, dining, kitchen],     # row 0 (y 0.5): right, right, wrong
                     [kitchen, bedroom, dining],     # row 1: right, (occupied), right
                     [kitchen, bedroom, kitchen]])   # row 2: right, wrong, (unseen)
    for r in range(3):
        for c in range(3):
            probs[r, c, best[r, c]] = 0.5
    write_output(tmp_path, grid, 1.0, (1.0, 0.0), room_types=probs, seen=seen)
    out = outputs.read_output(tmp_path)
    labels = score.room_type_labels(out.navigation, world, Pose2D())
    assert labels.tolist() == [[kitchen, dining, dining]] * 3
    acc, n = score.room_type_accuracy(out, labels)
    assert n == 7 and acc == pytest.approx(5 / 7)


# ------------------------------------------------------------------ doorways
def test_doorways_within_tolerance_of_the_true_centre(world):
    # map (x, y) -> world (2 - y, 1 + x); the true doorway is at world (2, 3)
    found, false = score.doorway_match(np.array([[2.0, 0.1]]), world, START)
    assert found.tolist() == [True] and false == 0           # 0.1 m off
    found, false = score.doorway_match(np.array([[2.0, -0.25], [0.5, -1.0]]), world, START)
    assert found.tolist() == [True] and false == 1           # 0.25 m; world (3, 1.5)
    found, false = score.doorway_match(np.array([[2.0, -0.35]]), world, START)
    assert found.tolist() == [False] and false == 1          # 0.35 m > 0.3 m
    found, false = score.doorway_match(np.zeros((0, 2)), world, START)
    assert found.tolist() == [False] and false == 0


def test_figures_are_written_per_room(tmp_path, world):
    from active_object_search.mapping_eval import figures
    grid = np.zeros((30, 60), np.int8)
    grid[15:25, 7:13] = 100
    seen = np.zeros((30, 60), bool)
    seen[:, :20] = True
    cells = np.array([[0.05, 0.75, 0.85, CUP, 0.8]])
    write_output(tmp_path / "out", grid, 0.1, (-1.0, -1.0), seen=seen, object_cells=cells,
                 voxels=np.array([[0.05, 0.75, 0.85, 0.9], [0.05, 0.85, 0.85, 0.9]]))
    out = outputs.read_output(tmp_path / "out")
    prob = figures.object_probability_grid(out, CUP)
    # map (0.05, 0.75) lies in cell row 17, column 10
    assert prob[17, 10] == pytest.approx(0.8) and np.isfinite(prob).sum() == 1
    # room a holds the cup (its placed class with the highest value) and the table
    assert figures.figure_class(world, "a", out) == CUP
    written = figures.room_figures(out, world, START, ["a", "b"], tmp_path / "fig")
    assert sorted(written) == ["a", "b"]
    for p in written.values():
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# ------------------------------------------------------------------ the hybrid map, room by room
def test_untouched_voxels_score_the_prior_times_occupancy(tmp_path, world):
    # P1 touched 0.8, P2 untouched; N1 touched by negative evidence 0.004, N2 untouched,
    # N3 touched 0.3. With the prior 0.01 an untouched voxel of P(occ) 0.9 scores 0.009
    # (Eq. 5.6): P1 beats all three (3), P2 beats N1, ties N2, loses to N3 (1.5): 4.5 / 6.
    # Without object_maps.yaml (an older output) it scores 0: P2 loses to N1, ties N2: 3.5 / 6
    voxels = np.array([
        [0.05, 0.75, 0.85, 0.9],   # P1 -> world (1.25, 1.05, 0.85): cup
        [0.05, 0.85, 0.85, 0.9],   # P2 -> world (1.15, 1.05, 0.85): cup, untouched
        [0.05, 0.55, 0.75, 0.9],   # N1
        [0.55, 0.55, 0.75, 0.9],   # N2, untouched
        [1.05, 1.05, 0.25, 0.9],   # N3
    ])
    cells = np.array([[0.05, 0.75, 0.85, CUP, 0.8], [0.05, 0.55, 0.75, CUP, 0.004],
                      [1.05, 1.05, 0.25, CUP, 0.3]])
    write_output(tmp_path, np.zeros((5, 5), np.int8), 0.1, (0.0, 0.0), object_cells=cells,
                 voxels=voxels)
    (cup,) = score.object_aucs(outputs.read_output(tmp_path), world, START, classes=[CUP])
    assert cup.auc == pytest.approx(3.5 / 6)
    (tmp_path / "object_maps.yaml").write_text("prior: 0.01\nresolution: 0.1\n")
    out = outputs.read_output(tmp_path)
    assert out.object_prior == pytest.approx(0.01)
    (cup,) = score.object_aucs(out, world, START, classes=[CUP])
    assert cup.auc == pytest.approx(4.5 / 6)
    (tmp_path / "object_maps.yaml").write_text("prior: 1.5\n")
    with pytest.raises(outputs.ContractError, match="object_maps.yaml: prior 1.5"):
        outputs.read_output(tmp_path)


def test_fit_room_frame_recovers_a_known_frame():
    # the room frame F = (0.5, -0.3, 20 deg); the robot drives world (t, 0.1 t) heading
    # atan(0.1) and turns on the spot at the end; the room's trajectory is F^-1 (+) truth at
    # stamps t + 1 (the simulator's offset), taken between the truth's samples
    f = Pose2D(0.5, -0.3, math.radians(20))
    t = np.arange(0.0, 10.01, 0.5)
    yaw = np.where(t < 8, math.atan(0.1), math.atan(0.1) + (t - 8) * 0.5)
    truth = np.column_stack([t, t, 0.1 * t, yaw])
    stamps = np.array([1.25, 3.75, 6.0, 9.25, 10.5])
    wx, wy = stamps - 1.0, 0.1 * (stamps - 1.0)
    wyaw = np.interp(stamps - 1.0, t, yaw)
    mxy = score.world_to_map(f, np.column_stack([wx, wy]))
    traj = np.column_stack([stamps, mxy, wyaw - f.theta])
    got = score.fit_room_frame(traj, truth, time_offset=1.0)
    assert (got.x, got.y, got.theta) == pytest.approx((f.x, f.y, f.theta), abs=1e-9)
    # no trajectory pose within the truth's span
    assert score.fit_room_frame(traj[:1], truth[5:], time_offset=1.0) is None
    assert score.fit_room_frame(np.zeros((0, 4)), truth) is None


def test_world_room_index_takes_walls_to_the_nearest_room(world):
    pts = np.array([[1.0, 1.0], [-0.2, 1.0], [-0.5, 1.0], [2.0, 6.1], [2.0, 3.5]])
    assert score.world_room_index(world, pts).tolist() == [0, 0, -1, 1, 1]


def test_score_rooms_scores_each_room_on_its_own_maps(tmp_path, world):
    # Mapped room 0 in the start frame (world = (2 - y, 1 + x)): half the table top
    # occupied (30 of 60 cells, as in the footprint test), the cup voxel at 0.8, a
    # negative at 0.3, a doorway 0.1 m off the true one; its trajectory 2 poses in a.
    # Mapped room 1 in the frame (0, 3, 0) (world = map + (0, 3)): its grid covers world
    # x 0..3, y 0..6, every cell seen as bedroom, the desk (map x 0.6..1.4, y 1.8..2.2:
    # 8 x 4 cells) and the table (map y -2.3..-1.7) occupied; the cup voxel seen at 0.001
    # and a voxel in b at 0.5; a doorway 0.05 m off and a false one at world (3.5, 5.5);
    # its trajectory 1 pose in a, 2 in b. Room a goes to mapped room 0 and b to 1, so:
    # table tops (30 + 32) / (60 + 32); room types 868 of 868 (room 1's cells in b: 900
    # less the desk's 32; its cells in a are room 0's, not scored on room 1); the cup 1.0
    # (room 1's cup voxel lies in a, whose maps are room 0's); doorways found 1/1, 1 false
    bedroom = vocab.room_types().room_id("bedroom")
    g0 = np.zeros((30, 30), np.int8)
    g0[15:20, 7:13] = 100
    write_output(tmp_path / "rooms" / "room_0", g0, 0.1, (-1.0, -1.0),
                 object_cells=[[0.05, 0.75, 0.85, CUP, 0.8], [0.05, 0.55, 0.75, CUP, 0.3]],
                 voxels=[[0.05, 0.75, 0.85, 0.9], [0.05, 0.55, 0.75, 0.9]],
                 doorways=[(2.0, 0.1)], trajectory=[(1.0, 0.0, 0.0, 0.0), (2.0, 0.5, 0.2, 0.0)])
    g1 = np.zeros((60, 30), np.int8)           # origin (0, -3): rows 0..29 world y 0..3
    g1[48:52, 6:14] = 100                      # desk: map y 1.85..2.15 -> rows 48..51
    g1[7:13, 5:15] = 100                       # the table seen from b
    rt = np.full((60, 30, 60), 0.001, np.float32)
    rt[..., bedroom] = 0.9
    write_output(tmp_path / "rooms" / "room_1", g1, 0.1, (0.0, -3.0), room_types=rt,
                 seen=np.ones((60, 30), bool),
                 object_cells=[[1.25, -1.95, 0.85, CUP, 0.001], [1.05, 1.05, 0.25, CUP, 0.5]],
                 voxels=[[1.25, -1.95, 0.85, 0.9], [1.05, 1.05, 0.25, 0.9]],
                 doorways=[(2.0, 0.05), (3.5, 2.5)],
                 trajectory=[(3.0, 1.0, -0.2, 0.0), (4.0, 1.0, 1.0, 0.0), (5.0, 1.0, 1.5, 0.0)])
    (tmp_path / "rooms" / "rooms.yaml").write_text("current_room: 1\nvisited_rooms:\n  - 0\n  - 1\n")
    rooms = outputs.read_room_outputs(tmp_path)
    assert sorted(rooms) == [0, 1]
    frames = {1: Pose2D(0.0, 3.0, 0.0)}
    assert score.assign_rooms(rooms, world, START, frames) == {"a": 0, "b": 1}
    r = score.score_rooms(rooms, world, START, seen_classes=[CUP], resolution=0.1,
                          frames=frames)
    s = r.scores
    assert s.table_cells == 92 and s.table_top_recall == pytest.approx(62 / 92)
    assert (s.room_type_cells, s.room_type_accuracy) == (868, pytest.approx(1.0))
    (cup,) = s.class_aucs
    assert (cup.positives, cup.negatives, cup.auc) == (1, 2, pytest.approx(1.0))
    assert (s.doorways_found, s.doorways_total, s.doorways_false) == (1, 1, 1)
    assert r.per_room[0].table_top_recall == pytest.approx(0.5)
    assert r.per_room[1].rooms_driven == ["b"]
    # without room 1's frame (the start pose for both) its three poses land in a, at world
    # (2.2, 2), (1, 2) and (0.5, 2), more than room 0's two: a goes to room 1, b to none
    assert score.assign_rooms(rooms, world, START) == {"a": 1}
    # a listing naming a room without its directory is a contract error
    (tmp_path / "rooms" / "rooms.yaml").write_text("visited_rooms: [0, 2]\n")
    with pytest.raises(outputs.ContractError, match="room_2"):
        outputs.read_room_outputs(tmp_path)
    assert outputs.read_room_outputs(tmp_path / "rooms" / "room_0") == {}


def test_false_obstacles_are_occupied_cells_far_from_every_true_obstacle(tmp_path, world):
    # identity frame; 0.1 m cells from (-0.5, -0.5). Occupied: the table's centre (1, 1)
    # (a true obstacle), world (3.05, 2.05) on room a's free floor (0.95 m from the wall
    # at y = 3, 1.55 m from the table: false), (-0.05, 1.55) on room a's wall line x = 0
    # (a true obstacle), and (3.05, 4.05) in room b, which is not scored for room a
    grid = np.zeros((50, 50), np.int8)
    for x, y in [(1.0, 1.0), (3.05, 2.05), (-0.05, 1.55), (3.05, 4.05)]:
        grid[int((y + 0.5) // 0.1), int((x + 0.5) // 0.1)] = 100
    write_output(tmp_path, grid, 0.1, (-0.5, -0.5))
    out = outputs.read_output(tmp_path)
    truth = score.true_obstacle_distance(world)
    assert score.false_obstacle_counts(out, world, Pose2D(), [0], truth) == (1, 3)
    assert score.false_obstacle_counts(out, world, Pose2D(), [0, 1], truth) == (2, 4)
    # 0.95 m from the wall: within a 1 m tolerance it is no longer false
    assert score.false_obstacle_counts(out, world, Pose2D(), [0], truth, tolerance=1.0) == (0, 3)


def test_never_detected_classes_hold_nothing_above_twice_the_prior(tmp_path):
    bowl = vocab.objects().object_id("bowl")
    fork = vocab.objects().object_id("fork")
    # cup at most 0.0097 (the prior 0.01 times P(occ) 0.97), bowl 0.5 once, fork no cell
    write_output(tmp_path, np.zeros((3, 3), np.int8), 0.1, (0.0, 0.0),
                 object_cells=[[0.05, 0.05, 0.05, CUP, 0.0097], [0.15, 0.05, 0.05, CUP, 0.004],
                               [0.05, 0.15, 0.05, bowl, 0.5]])
    (tmp_path / "object_maps.yaml").write_text("prior: 0.01\n")
    out = outputs.read_output(tmp_path)
    assert score.never_detected([out], [CUP, bowl, fork]) == [CUP, fork]
