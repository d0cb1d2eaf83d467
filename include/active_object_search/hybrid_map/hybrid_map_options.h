// Typed options of the hybrid-map layer (DESIGN 13: one struct per component, filled by the
// node from config/mapping.yaml; defaults are the thesis' values, "(choice)" where the thesis
// gives none). validate() throws std::invalid_argument naming the field.
#pragma once

namespace aos {
namespace hybrid_map {

/// config/mapping.yaml `map_switch:` (thesis 6.5.2).
struct MapSwitchOptions {
  double beyond_threshold = 0.2;  ///< 6.5.2: [m] robot x in the doorway frame must exceed it
  double max_distance = 1.0;      ///< 6.5.2: [m] and its distance to the doorway stay below
  void validate() const;
};

/// Topology beyond the thesis (loops, issue 12 item 3): config/mapping.yaml `topology:`.
struct TopologyOptions {
  /// (choice) [m] a new doorway this close, through the chain of room transforms, to the
  /// flipped pose of a known doorway that leads into an unvisited room closes a loop.
  double loop_association_distance = 1.0;
  /// (choice) [rad] and its heading within this angle of that flipped pose.
  double loop_association_angle = 0.7854;
  /// (choice) [m] a switch into an unvisited room whose robot pose, carried through the
  /// chain of room transforms into a visited room, lies this close to that room's path
  /// (its best particle's), with no occupied cell of that room's SLAM map and no doorway's
  /// opening between, is no switch into a new room: into another room it enters that room
  /// (TopologicalMap::joinKnownRoom), in the current room it turns the doorway round;
  /// 0: never (the thesis). docs/hybrid_mapper.md "Where the robot once stood".
  double known_room_distance = 1.0;
  /// (choice) [m] a doorway into an unvisited room whose far side (0.25, 0.5 and 0.75 m
  /// behind it), carried through the chain of room transforms into another visited room,
  /// that room's SLAM map shows free and in sight of its path within this distance (no
  /// occupied cell and no doorway's opening between) leads into that room: the loop is
  /// closed at once (TopologicalMap::joinKnownRoom) though that room never saw the doorway;
  /// 0: never. docs/hybrid_mapper.md "A doorway seen from one side".
  double known_room_sight = 3.0;
  void validate() const;
};

/// config/mapping.yaml `mapping:` keys the Object-Probability-Map uses (thesis 5.5.5) plus
/// the geometry choices of this layer.
struct ObjectProbabilityOptions {
  double gaussian_sigma = 0.5;          ///< 5.5.5 (choice): [m] kernel G of Eq. 5.11
  double n_v = 40.0;                    ///< 5.5.5 (choice): 2D columns in an image, Eq. 5.12
  double min_probability_factor = 0.5;  ///< 5.5.5: floor = this x room-type probability
  double object_prior = 0.01;           ///< 5.5.2 (choice): P(O|occ) of unobserved voxels
  double occupancy_threshold = 0.5;     ///< 5.5.1: known voxels below it are free space
  double unknown_occupancy = 0.5;       ///< (choice) P(occ) of a voxel the 3D map never saw
  double robot_height = 1.1;            ///< [m] top of the 3D map's band: candidate voxels lie below it
                                        ///< space, so no object there (5.5.1 projection)
  double doorway_block_half_width = 0.6;  ///< 6.5.2 (choice): [m] room border at a doorway
  double room_occupied_margin = 0.5;    ///< (choice) [m] occupied cells this close (through
                                        ///< occupied cells) to the room's free space belong
                                        ///< to the room (walls, furniture tops)
  double doorway_seed_offset = 0.4;     ///< (choice) [m] room interior seed in front of a door
  void validate() const;
};

/// config/mapping.yaml `room_attributes:` (thesis 5.5.7) plus path choices.
struct RoomAttributeOptions {
  int n_room = 2000;             ///< 5.5.7 (choice): [2D columns] unexplored room, Eq. 5.18
  int n_min = 200;               ///< 5.5.7 (choice): minimum unexplored columns, Eq. 5.18
  /// (beyond the thesis) Share of a room's columns that can hold an object (not free
  /// floor): the unit in which Eq. 5.18's and 5.20's columns weigh in Eq. 5.21, as the
  /// explored part's free floor weighs 0 there. Used for unvisited rooms, undiscovered
  /// rooms and rooms with fewer than n_min explored columns; 1 is the thesis.
  double candidate_share = 0.3;
  /// (beyond the thesis) true: a room with n_min or more explored columns uses its own
  /// share (candidate columns / explored columns) for its unexplored part; false: always
  /// candidate_share.
  bool candidate_share_measured = true;
  double n_adj_corridor = 6.0;   ///< 5.5.7: adjacent rooms of a corridor, Eq. 5.20
  double n_adj_other = 1.2;      ///< 5.5.7: adjacent rooms of any other type, Eq. 5.20
  double t_c = 0.5;              ///< 5.5.7 (choice): [s] per occupied 2D cell, Eq. 5.22
  double t_room = 120.0;         ///< 5.5.7 (choice): [s] unexplored room, Eq. 5.22
  double t_min = 30.0;           ///< 5.5.7 (choice): [s] minimum for unexplored areas
  double time_step = 10.0;       ///< 5.5.7 (choice): [s] discretisation of Eq. 5.27
  double average_velocity = 0.2; ///< 5.5.7 (choice): [m/s] movement times
  double robot_radius = 0.18;    ///< (choice, docs/parameters.md) [m] path inflation
  double unvisited_to_doorway_time = 0.0;  ///< 5.5.7 (choice) [s] optimistic, unvisited room
  int corridor_room_type = 25;   ///< id of "corridor" in data/places205_indoor.txt
  void validate() const;
};

}  // namespace hybrid_map
}  // namespace aos
