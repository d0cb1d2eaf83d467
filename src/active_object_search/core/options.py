"""Typed options of the mapping, map switch and planners, with the thesis' values.

Every field names the thesis section its default comes from. Where the thesis says a
value "was found in tests" without giving it, the default is this package's choice and
the field's ``section`` reads ``"<sec> (choice)"``; ``docs/parameters.md`` explains each
choice. Perception options (vision gating, doorway detection, scan filter) live beside
their cores in ``active_object_search.perception`` and ``config/perception.yaml``.

Files: ``config/mapping.yaml`` (sections ``mapping``, ``map_switch``, ``topology``, ``room_attributes``)
and ``config/planning.yaml`` (``high_level``, ``low_level``, ``search``, ``robot``).
"""
from __future__ import annotations

import dataclasses
import math
from typing import Optional

from active_object_search import config_path
from active_object_search.core.params import ParameterError, load_options, param


@dataclasses.dataclass(frozen=True)
class RobotOptions:
    """Turtlebot 2 (Kobuki) and its sensors, thesis 5.2."""
    max_vel_x: float = param(0.7, "m/s", lo=0.0, lo_open=True, section="5.2")
    max_vel_theta: float = param(math.pi, "rad/s", lo=0.0, lo_open=True, section="5.2")
    radius: float = param(0.18, "m", lo=0.05, hi=1.0, section="5.2 (choice)")
    height: float = param(1.1, "m", lo=0.1, hi=3.0, section="5.2 (choice)")
    laser_height: float = param(0.15, "m", lo=0.0, section="5.2")
    laser_min_range: float = param(0.02, "m", lo=0.0, section="5.2")
    laser_max_range: float = param(4.0, "m", lo=0.1, section="5.2")
    laser_fov_deg: float = param(240.0, "deg", lo=1.0, hi=360.0, section="5.2")
    laser_resolution_deg: float = param(0.36, "deg", lo=0.01, hi=10.0, section="5.2")
    laser_rate: float = param(10.0, "Hz", lo=0.1, section="5.2")
    camera_height: float = param(1.0, "m", lo=0.1, hi=3.0, section="5.2")
    camera_hfov_deg: float = param(58.0, "deg", lo=1.0, hi=180.0, section="5.2")
    camera_vfov_deg: float = param(45.0, "deg", lo=1.0, hi=180.0, section="5.2")
    camera_min_tilt_deg: float = param(-30.0, "deg", lo=-90.0, hi=90.0, section="5.2")
    camera_max_tilt_deg: float = param(15.0, "deg", lo=-90.0, hi=90.0, section="5.2")
    camera_min_range: float = param(0.55, "m", lo=0.0, section="5.2")
    camera_max_range: float = param(3.5, "m", lo=0.1, section="5.2")
    camera_rate: float = param(5.0, "Hz", lo=0.1, section="6.1")

    def __post_init__(self):
        if self.camera_min_tilt_deg >= self.camera_max_tilt_deg:
            raise ParameterError("RobotOptions: camera_min_tilt_deg must be below "
                             "camera_max_tilt_deg")
        if self.camera_max_tilt_deg - self.camera_min_tilt_deg > self.camera_vfov_deg + 1e-9:
            raise ParameterError("RobotOptions: the visible tilt band (%g deg) exceeds the "
                             "vertical field of view (%g deg)" % (
                                 self.camera_max_tilt_deg - self.camera_min_tilt_deg,
                                 self.camera_vfov_deg))
        if self.camera_min_range >= self.camera_max_range:
            raise ParameterError("RobotOptions: camera_min_range must be below camera_max_range")


@dataclasses.dataclass(frozen=True)
class MappingOptions:
    """Semantic room maps, thesis 5.5.1-5.5.5."""
    particles: int = param(30, "", lo=1, hi=1000, section="4.3 (choice: slam_gmapping default)")
    resolution_2d: float = param(0.05, "m", lo=0.005, hi=1.0, section="5.5 (choice)")
    resolution_3d: float = param(0.1, "m", lo=0.01, hi=1.0, section="5.5.2 (choice)")
    occupancy_threshold: float = param(0.5, "", lo=0.0, hi=1.0, section="5.5.1 (choice)")
    ground_margin: float = param(0.05, "m", lo=0.0, hi=0.5, section="6.5.2 (choice)")
    object_prior: float = param(0.01, "", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
                                section="5.5.2 (choice)", doc="P(O_c^o | occ_c), Eq. 5.3")
    v_hit: float = param(0.7, "", lo=0.0, hi=1.0, section="5.5.2 (choice)", doc="Eq. 5.5")
    v_miss: float = param(0.005, "", lo=0.0, hi=1.0, section="5.5.2 (choice)",
                          doc="Eq. 5.5")
    v_eq: float = param(0.4, "", lo=0.0, hi=1.0, lo_open=True,
                        section="5.5.3 (choice)", doc="diagonal of P(R_c|R_I), Eq. 5.9")
    room_type_view_range: float = param(3.5, "m", lo=0.1, section="5.5.3 (choice)")
    gaussian_sigma: float = param(0.5, "m", lo=0.01, section="5.5.5 (choice)",
                                  doc="kernel G of Eq. 5.11")
    n_v: float = param(40.0, "cells", lo=1.0, section="5.5.5 (choice)",
                       doc="cells visible in a typical dataset image, Eq. 5.12")
    min_probability_factor: float = param(0.5, "", lo=0.0, hi=1.0, section="5.5.5",
                                          doc="floor = factor * room-type probability")
    doorway_association_distance: float = param(0.5, "m", lo=0.0, section="5.5.4 (choice)")
    doorway_average_window: int = param(10, "", lo=1, section="6.5.2 (choice)")
    doorway_block_half_width: float = param(0.6, "m", lo=0.0, section="6.5.2 (choice)")
    room_occupied_margin: float = param(
        0.7, "m", lo=0.0, section="5.5.5 (choice)",
        doc="occupied cells this close to the room's free space, through occupied cells, "
            "belong to the room: a 0.6 m counter's back and the 0.1 m column over it")
    samples_per_image: int = param(1000, "", lo=1, section="5.4.1 (choice)")


@dataclasses.dataclass(frozen=True)
class TopologyOptions:
    """The topological map beyond the thesis' loop-free homes (docs/hybrid_map.md "Loops",
    docs/hybrid_mapper.md "Where the robot once stood"). Read by mapping_node only."""
    loop_association_distance: float = param(
        1.0, "m", lo=0.0, section="beyond the thesis (choice)",
        doc="a new doorway this close, through the chain of room transforms, to the flipped "
            "pose of a known doorway into an unvisited room closes a loop")
    loop_association_angle: float = param(
        0.7854, "rad", lo=0.0, hi=math.pi, section="beyond the thesis (choice)",
        doc="and its heading within this angle of that flipped pose")
    known_room_distance: float = param(
        1.0, "m", lo=0.0, section="beyond the thesis (choice)",
        doc="a pass into an unvisited room this close to where the robot stood in a visited "
            "room (its path, in sight, no doorway between) is no new room: the current room "
            "turns the doorway round, another room is entered (0: the thesis)")
    known_room_sight: float = param(
        3.0, "m", lo=0.0, section="beyond the thesis (choice)",
        doc="a doorway into an unvisited room whose far side (0.25-0.75 m behind it) another "
            "visited room's SLAM map shows free, in sight of that room's path this close (no "
            "occupied cell, no doorway's opening between), leads into that room: the loop is "
            "closed though that room never saw the doorway (0: never)")


@dataclasses.dataclass(frozen=True)
class MapSwitchOptions:
    """Doorway passing and room transfer, thesis 5.5.6 and 6.5.2."""
    beyond_threshold: float = param(0.2, "m", lo=0.0, section="6.5.2",
                                    doc="x of the robot in the doorway frame must exceed it")
    max_distance: float = param(1.0, "m", lo=0.0, lo_open=True, section="6.5.2",
                                doc="and its distance to the doorway stay below it")

    def __post_init__(self):
        if self.beyond_threshold >= self.max_distance:
            raise ParameterError("MapSwitchOptions: beyond_threshold (%g) must be below "
                             "max_distance (%g) or no doorway can ever be passed"
                             % (self.beyond_threshold, self.max_distance))


@dataclasses.dataclass(frozen=True)
class RoomAttributeOptions:
    """High-level room information, thesis 5.5.7 (Eq. 5.17-5.28)."""
    n_room: int = param(2000, "cells", lo=0, section="5.5.7 (choice)", doc="Eq. 5.18")
    n_min: int = param(200, "cells", lo=0, section="5.5.7 (choice)", doc="Eq. 5.18")
    candidate_share: float = param(
        0.3, "", lo=0.0, hi=1.0, lo_open=True, section="beyond the thesis (choice)",
        doc="share of a room's columns that can hold an object: the weight of each column of "
            "Eq. 5.18 / 5.20 in Eq. 5.21 (unvisited and undiscovered rooms; 1: the thesis)")
    candidate_share_measured: bool = param(
        True, section="beyond the thesis (choice)",
        doc="a room with n_min explored columns or more weighs its unexplored columns with "
            "its own candidate share")
    n_adj_corridor: float = param(6.0, "rooms", lo=0.0, section="5.5.7", doc="Eq. 5.20")
    n_adj_other: float = param(1.2, "rooms", lo=0.0, section="5.5.7", doc="Eq. 5.20")
    t_c: float = param(0.5, "s/cell", lo=0.0, section="5.5.7 (choice)", doc="Eq. 5.22")
    t_room: float = param(120.0, "s", lo=0.0, section="5.5.7 (choice)", doc="Eq. 5.22")
    t_min: float = param(30.0, "s", lo=0.0, section="5.5.7 (choice)", doc="Eq. 5.22")
    time_step: float = param(10.0, "s", lo=0.0, lo_open=True, section="5.5.7 (choice)",
                             doc="discretisation of Eq. 5.27")
    average_velocity: float = param(0.2, "m/s", lo=0.0, lo_open=True,
                                    section="5.5.7 (choice)", doc="movement times")


@dataclasses.dataclass(frozen=True)
class HighLevelPlannerOptions:
    """Room ordering and task generation, thesis 5.6 and 6.6."""
    method: str = param("exact", section="DESIGN 10 (beyond the thesis)",
                        doc="exact (subset DP), branch_and_bound (6.6.2) or greedy (6.6.2)")
    exact_max_rooms: int = param(20, "rooms", lo=1, hi=26, section="DESIGN 10 (choice)",
                                 doc="more rooms to search: exact falls back to greedy")
    branch_and_bound_max_rooms: int = param(10, "rooms", lo=1, section="(choice)",
                                            doc="more rooms: branch_and_bound falls back "
                                                "to greedy")
    max_task_aborts: int = param(2, "", lo=1, section="6.6.2 (choice)",
                                 doc="ABORTED results before a task is given up")
    search_passes: int = param(2, "passes", lo=1, section="beyond the thesis (choice)",
                               doc="times every room is searched before a search ends "
                                   "not found (1: the thesis)")
    wait_timeout: float = param(30.0, "s", lo=0.0, lo_open=True, section="(choice)",
                                doc="sim and wall time (both) to wait for the mapping "
                                    "service (and for one answer of it) and the low-level "
                                    "server; a low-level server silent this long during a "
                                    "task is lost")

    def __post_init__(self):
        if self.method not in ("greedy", "branch_and_bound", "exact"):
            raise ParameterError("HighLevelPlannerOptions.method: expected greedy, "
                             "branch_and_bound or exact, got %r" % self.method)


@dataclasses.dataclass(frozen=True)
class LowLevelPlannerOptions:
    """Tasks of the low-level planner, thesis 5.7 and 6.7."""
    doorway_goal_distance: float = param(0.5, "m", lo=0.0, section="6.7.1")
    peek_angle_deg: float = param(90.0, "deg", lo=0.0, hi=180.0, section="6.7.2")
    peek_angular_velocity: float = param(0.3, "rad/s", lo=0.0, lo_open=True,
                                         section="6.7.2 (choice: 'low')")
    high_confidence: float = param(0.9, "", lo=0.0, hi=1.0, section="6.4.3")
    stuck_timeout: float = param(20.0, "s", lo=0.0, section="6.7.3 (choice)")
    border_penalty: float = param(0.5, "m", lo=0.0, section="6.7.3 (choice)")
    frontier_goal_distance: float = param(0.3, "m", lo=0.0, section="6.7.3 (choice)")
    clearance: float = param(0.05, "m", lo=0.0, section="6.7.3 (choice)",
                             doc="added to the robot radius for the accessibility kernel")
    min_frontier_cells: int = param(5, "cells", lo=1, section="6.7.3 (choice)",
                                    doc="smaller frontier clusters are noise")
    failed_goal_radius: float = param(0.5, "m", lo=0.0, section="6.7.3 (choice)",
                                      doc="goals near a failed one are skipped")
    goal_change_distance: float = param(0.5, "m", lo=0.0, section="6.7.1, 6.7.3 (choice)",
                                        doc="a new goal this far off the sent one is sent")
    doorway_shift_step: float = param(0.1, "m", lo=0.0, section="6.7.1 (choice)",
                                      doc="side shift of a blocked doorway goal")
    doorway_max_shift: float = param(0.4, "m", lo=0.0, section="6.7.1 (choice)")
    doorway_match_distance: float = param(0.5, "m", lo=0.0, section="6.7.1 (choice)",
                                          doc="task pose -> tracked doorway id")
    door_block_half_width: float = param(0.6, "m", lo=0.0, section="5.7.3 (choice)",
                                         doc="virtual obstacle across each doorway")
    move_retries: int = param(1, "", lo=0, section="6.7 (choice)",
                              doc="shifted retries after a move_base abort")
    wait_timeout: float = param(10.0, "s", lo=0.0, section="6.7 (choice)",
                                doc="sim and wall time (both) to wait for a map, pose or "
                                    "service")
    control_rate: float = param(10.0, "Hz", lo=0.1, section="6.7 (choice)")


@dataclasses.dataclass(frozen=True)
class SearchOptions:
    """Search-room next best view, thesis 5.7.4 and 6.7.4 (Eq. 5.31-5.35)."""
    sectors: int = param(8, "", lo=1, hi=360, section="6.7.4 (choice)")
    seen_range: float = param(2.2, "m", lo=0.0, lo_open=True, section="6.7.4")
    update_count_threshold: int = param(20, "", lo=1, section="6.7.4",
                                        doc="listing 6.23: cells seen this often are done")
    exhaustion: str = param("miss_probability", section="beyond the thesis (choice)",
                            doc="when a voxel is searched: updates (listing 6.23, "
                                "update_count_threshold) or miss_probability (the class' "
                                "detection rate, exhausted_miss_probability)")
    exhausted_miss_probability: float = param(
        0.02, "", lo=0.0, hi=1.0, lo_open=True, hi_open=True,
        section="beyond the thesis (choice)",
        doc="a voxel is searched once every image so far would have missed an object "
            "in it with at most this probability")
    direction_miss: float = param(
        0.1, "", lo=0.0, hi=1.0, hi_open=True, section="beyond the thesis (choice)",
        doc="with miss_probability: the chance that clutter the search's map cannot "
            "resolve hides an object from one of the `sectors` directions, so misses "
            "from one side never take a voxel below it (0: off)")
    service_every: int = param(5, "poses", lo=1, section="6.7.4",
                               doc="ObjectProbabilityMap requested every 5th pose")
    border_seen_threshold: int = param(2, "", lo=1, section="5.7.4 (choice)",
                                       doc="border counter limit of Eq. 5.35")
    v_b: float = param(1e-4, "", lo=0.0, lo_open=True, section="5.7.4 (choice)",
                       doc="coverage weight V_B, Eq. 5.35")
    omega: float = param(0.4, "rad/s", lo=0.0, lo_open=True, section="5.7.4 (choice)",
                         doc="average rotational velocity of Eq. 5.32")
    v: float = param(0.2, "m/s", lo=0.0, lo_open=True, section="5.7.4 (choice)",
                     doc="average translational velocity of Eq. 5.32")
    t_const: float = param(3.0, "s", lo=0.0, section="5.7.4 (choice)", doc="Eq. 5.32")
    visibility_sigma_deg: float = param(45.0, "deg", lo=1.0, section="5.7.4 (choice)",
                                        doc="Eq. 5.34, lost from the thesis")
    found_threshold: float = param(0.5, "", lo=0.0, hi=1.0, lo_open=True,
                                   section="5.7.4 (choice)",
                                   doc="multi-image object-found probability")
    found_min_detection: float = param(
        0.2, "", lo=0.0, hi=1.0, section="beyond the thesis (choice)",
        doc="the multi-image find (and a second look) needs a voxel where one image's "
            "sample gave the class at least this: more than a similar class' share "
            "(the simulated detector gives at most 0.15 of a box to one)")
    sample_spacing: float = param(0.25, "m", lo=0.01, section="5.7.4 (choice)")
    kernel_full_range: float = param(1.5, "m", lo=0.0, section="5.7.4 (choice)",
                                     doc="figure 5.19: P(det) 1 up to here, 0 at max range")
    kernel_edge_deg: float = param(10.0, "deg", lo=0.0, lo_open=True,
                                   section="5.7.4 (choice)",
                                   doc="figure 5.19: P(det) falls to 0 over this FOV edge")
    border_dilation: float = param(0.15, "m", lo=0.0, section="6.7.4 (choice)",
                                   doc="dilation of the accessible map, figure 6.13")
    uniform_probability: float = param(0.01, "", lo=0.0, hi=1.0, lo_open=True,
                                       section="7.3.1 (choice)",
                                       doc="uninformed baseline: P on occupied cells")
    occlusion: bool = param(True, section="beyond the thesis (choice)",
                            doc="P(vis) of Eq. 5.33 also needs a line of sight over the "
                                "surfaces the search has seen")
    occlusion_transmission: float = param(
        0.5, "", lo=0.0, hi=1.0, hi_open=True, section="beyond the thesis (choice)",
        doc="share of a view a seen surface on the line of sight lets through, per line "
            "sample (0.05 m)")
    residual_p_min: float = param(0.0, "", lo=0.0, hi=1.0,
                                  section="beyond the thesis (choice)",
                                  doc="after the border is fully viewed, view poses "
                                      "whose finding probability is at least this still "
                                      "count (0: the thesis' termination only)")
    confirm_probability: float = param(
        0.15, "", lo=0.0, hi=1.0, section="beyond the thesis (choice)",
        doc="an image that leaves a voxel of the searched class at this or more stops the "
            "search for a second look from the spot (0: off)")
    confirm_cover: float = param(0.3, "m", lo=0.0, section="beyond the thesis (choice)",
                                 doc="a second look covers the voxels of the searched class "
                                     "within this horizontal distance of its target, at "
                                     "every height (the look aims at a point on the floor "
                                     "plan)")
    confirm_images: int = param(5, "", lo=1, section="beyond the thesis (choice)",
                                doc="images of a second look (headings toward the voxel, "
                                    "then confirm_step_deg to either side)")
    confirm_step_deg: float = param(9.0, "deg", lo=0.0, lo_open=True,
                                    section="beyond the thesis (choice)",
                                    doc="turn between the second look's images (over the "
                                        "vision gate's 0.1 rad, 6.4)")
    confirm_approach: bool = param(True, section="beyond the thesis (choice)",
                                   doc="a second look from farther than the class' full "
                                       "detection range first drives within it")
    confirm_approach_timeout: float = param(30.0, "s", lo=0.0,
                                            section="beyond the thesis (choice)",
                                            doc="the drive to a second look gives up "
                                                "after this")
    confirm_turn_rate: float = param(0.4, "rad/s", lo=0.0, lo_open=True,
                                     section="beyond the thesis (choice)",
                                     doc="turn rate of the second look (under the vision "
                                         "gate's 0.5 rad/s, 6.4)")
    view_turn_rate: float = param(0.15, "rad/s", lo=0.0,
                                  section="beyond the thesis (choice)",
                                  doc="at a reached view pose the robot turns on at this "
                                      "rate until an image from there came, so the vision "
                                      "gate passes a sharp one (0: stand still)")

    def __post_init__(self):
        if self.exhaustion not in ("updates", "miss_probability"):
            raise ParameterError("SearchOptions.exhaustion: expected updates or "
                                 "miss_probability, got %r" % (self.exhaustion,))


def load_mapping(path: Optional[str] = None):
    """(MappingOptions, MapSwitchOptions, RoomAttributeOptions) from config/mapping.yaml."""
    path = path or config_path("mapping.yaml")
    return (load_options(MappingOptions, path, "mapping"),
            load_options(MapSwitchOptions, path, "map_switch"),
            load_options(RoomAttributeOptions, path, "room_attributes"))


def load_planning(path: Optional[str] = None):
    """(RobotOptions, HighLevelPlannerOptions, LowLevelPlannerOptions, SearchOptions)
    from config/planning.yaml."""
    path = path or config_path("planning.yaml")
    return (load_options(RobotOptions, path, "robot"),
            load_options(HighLevelPlannerOptions, path, "high_level"),
            load_options(LowLevelPlannerOptions, path, "low_level"),
            load_options(SearchOptions, path, "search"))


ALL_OPTIONS = (
    (RobotOptions, "planning.yaml", "robot"),
    (MappingOptions, "mapping.yaml", "mapping"),
    (MapSwitchOptions, "mapping.yaml", "map_switch"),
    (TopologyOptions, "mapping.yaml", "topology"),
    (RoomAttributeOptions, "mapping.yaml", "room_attributes"),
    (HighLevelPlannerOptions, "planning.yaml", "high_level"),
    (LowLevelPlannerOptions, "planning.yaml", "low_level"),
    (SearchOptions, "planning.yaml", "search"),
)


def parameter_tables() -> str:
    """The generated part of docs/parameters.md (``python -m
    active_object_search.core.options`` prints it)."""
    from active_object_search.core.params import markdown_table
    parts = []
    for cls, filename, section in ALL_OPTIONS:
        parts.append("### `%s` (`config/%s`, section `%s`)\n\n%s\n"
                     % (cls.__name__, filename, section, markdown_table(cls)))
    return "\n".join(parts)


if __name__ == "__main__":
    print(parameter_tables(), end="")
