// The hybrid mapper (thesis 5.5.6, 6.5 figure 6.5, 6.5.2 "Execution"; DESIGN.md section 9):
// the one object that joins the per-room semantic maps (aos_mapping's RoomMapper) and the
// topological map (aos_hybrid_map). It owns a RoomMapper per visited room, the
// TopologicalMap and through it the current room; it routes every scan, cloud, vision
// result and doorway detection to the current room's mapper (the thesis' MappingManager),
// turns new doorways of the best particle's doorway map into topology doorways (an
// unvisited room behind each, or a closed loop), switches rooms by the 0.2 m / 1 m
// hysteresis and Eq. 5.16, and copies a room's best particle maps into the plain
// RoomSnapshot the hybrid-map code answers the services from. ROS-free; not thread-safe
// (docs/hybrid_mapper.md says which calls the node serialises).
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <vector>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_snapshot.h"
#include "active_object_search/hybrid_map/topological_map.h"
#include "active_object_search/hybrid_map/topological_map_answer.h"
#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/mapping/room_mapper.h"
#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/rbpf_slam.h"

namespace aos {
namespace hybrid_mapper {

/// Everything the hybrid mapper is built from (the node fills it: MappingOptions via
/// setMappingOption, SlamOptions via setSlamOption and the first scan's geometry, the
/// hybrid-map structs from config/mapping.yaml's map_switch / room_attributes keys).
struct HybridMapperOptions {
  mapping::MappingOptions mapping;
  slam::SlamOptions slam;
  hybrid_map::TopologyOptions topology;
  hybrid_map::MapSwitchOptions map_switch;
  hybrid_map::ObjectProbabilityOptions probability;
  hybrid_map::RoomAttributeOptions attributes;
  /// Throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// A new doorway after the current room's data association (for /mapping/doorway_found,
/// 6.7.3 NEW_DOORWAY_FOUND). Ids are the TopologicalMap's at the time of the event.
struct DoorwayFound {
  int doorway = -1;       ///< topological doorway id
  int room = -1;          ///< room it was found in (the current room)
  int other_room = -1;    ///< the unvisited room made behind it, or the known room of a loop
  slam::Pose2 pose;       ///< in `room`'s map frame, facing out of it
  double stamp = 0.0;     ///< stamp of the detections
  bool loop_closed = false;  ///< beyond the thesis: joined a known room (no new room)
  /// On a loop the unvisited placeholder room removed from the topology, else -1; room ids
  /// above it have shifted down by one (every id in this and later events is the new one).
  int removed_room = -1;
};

/// A room switch (for /mapping/room_transition).
struct RoomTransition {
  int old_room = -1;
  int new_room = -1;
  int doorway = -1;          ///< passed doorway
  slam::Pose2 old_to_new;    ///< Eq. 5.16: p_new = old_to_new (+) p_old
  double stamp = 0.0;        ///< stamp of the scan that switched
  bool fresh_room = false;   ///< never visited before: a new particle filter was started
  /// Beyond the thesis: the doorway led into an unvisited room that was in fact the known
  /// room `new_room` (TopologicalMap::joinKnownRoom): that placeholder's id, removed (room
  /// ids above it have shifted down by one, in this event too); else -1.
  int joined_placeholder = -1;
};

/// The distance from `point` to the nearest of `path` that `grid` shows in sight of it (no
/// cell with hits / visits above `occ_thresh` on the segment between, unknown cells let
/// through) and that no doorway of `doorways` stands between (the segment crosses none of
/// their openings, `half_width` to each side of the pose along its y axis), among those
/// within `max_distance`; +inf when none is. Used to tell that the robot stands where it
/// once stood in a room (HybridMapper's switch into a known room): a point seen through one
/// of the room's doorways lies in the room behind it.
double pathDistanceInSight(const slam::TiledGrid& grid, const std::vector<slam::Pose2>& path,
                           const slam::Pose2& point, double max_distance, double occ_thresh,
                           const std::vector<slam::Pose2>& doorways = {},
                           double half_width = 0.0);

/// One doorway of the current room to close with a virtual wall while exploring (6.5.2).
struct DoorwayBlock {
  int doorway = -1;
  slam::Pose2 pose;          ///< current room frame; the wall runs along the pose's y axis
  double half_width = 0.0;   ///< [m] the wall spans y in [-half_width, half_width]
};

/// Marks the cells under each block's wall (a segment across the doorway through its pose)
/// occupied (100) in `map`; cells outside the map are skipped. Returns the cells changed.
std::size_t drawDoorwayBlocks(slam::TernaryMap* map, const std::vector<DoorwayBlock>& blocks);

/// Builds the plain RoomSnapshot of particle `particle` of `mapper` (the hybrid-map input):
/// navigation grid; lidar_seen (known SLAM cells) and camera_seen / room_types (cells the
/// Room-Type-Map updated) on the navigation grid's geometry; the OctoMap's known leaves as
/// voxels of the 3D resolution (pruned leaves expanded; `ground` = a free voxel whose lower
/// face lies below the ground margin; `updates` = 0: the OctoMapper does not count them,
/// see docs/hybrid_mapper.md) over the bounds of the navigation grid, the tree and the
/// touched Object-Map voxels; the Object-Map of `object_id`; doorways and revision are
/// left to the caller. Throws std::out_of_range for a bad particle or object id.
hybrid_map::RoomSnapshot makeRoomSnapshot(const mapping::RoomMapper& mapper,
                                          std::size_t particle, int object_id);

/// The voxel bounds [k0, k1) per axis of a snapshot's 3D grid: `maps` from the navigation
/// grid and the tree alone, `grid` after the Object-Map's voxels extended them.
struct SnapshotBounds {
  int maps[6] = {0, 0, 0, 0, 0, 0};  ///< kx0, ky0, kz0, kx1, ky1, kz1
  int grid[6] = {0, 0, 0, 0, 0, 0};
};
/// makeRoomSnapshot, also giving the bounds.
hybrid_map::RoomSnapshot makeRoomSnapshot(const mapping::RoomMapper& mapper, std::size_t particle,
                                          int object_id, SnapshotBounds* bounds);
/// The snapshot of `object_id` made from `other`, a snapshot of the same particle's
/// unchanged maps for another object (with its `bounds`): a copy with the Object-Map
/// replaced, equal to makeRoomSnapshot's, when the object's voxels leave the 3D grid as it
/// is; false (and *out untouched) when they would change it.
bool snapshotForObject(const hybrid_map::RoomSnapshot& other, const SnapshotBounds& bounds,
                       const mapping::RoomMapper& mapper, std::size_t particle, int object_id,
                       hybrid_map::RoomSnapshot* out);

/// A consistent copy of what the services read, taken under the node's lock; answered
/// from another thread by MapQueries.
struct MapCapture {
  hybrid_map::TopologicalMap topology;
  /// index = room id; nullptr for an unvisited room.
  std::vector<std::shared_ptr<const hybrid_map::RoomSnapshot>> snapshots;
  int object_id = -1;
};

/// The service computations on captures: the TopologicalMap answer with the per-room
/// attribute cache (hybrid_map::AttributeCache), and the Object-Probability-Map of a room.
/// One instance per thread that answers.
class MapQueries {
 public:
  MapQueries(hybrid_map::RoomObjectMatrix kb_star,
             const hybrid_map::ObjectProbabilityOptions& probability,
             const hybrid_map::RoomAttributeOptions& attributes);
  hybrid_map::TopologicalMapAnswer topologicalMap(const MapCapture& capture);
  /// Throws std::out_of_range for an unknown room, std::invalid_argument for an unvisited
  /// one (it has no maps). The room's object-independent part (hybrid_map::RoomGeometry)
  /// comes from the same cache as the TopologicalMap answer's.
  hybrid_map::ObjectProbabilityMap objectProbabilityMap(const MapCapture& capture, int room);
  /// Room ids changed (a loop removed a room): cached attributes and geometries are dropped.
  void clearCache() { cache_.clear(); }
  /// Only the cached attributes are dropped (the per-room geometries stay).
  void clearAttributeCache() { cache_.clearAttributes(); }
  const hybrid_map::RoomObjectMatrix& kbStar() const { return kb_star_; }

 private:
  hybrid_map::RoomObjectMatrix kb_star_;
  hybrid_map::ObjectProbabilityOptions probability_;
  hybrid_map::RoomAttributeOptions attributes_;
  hybrid_map::AttributeCache cache_;
};

class HybridMapper {
 public:
  /// kb: the knowledge base KB of Eq. 5.1 (data/kb/kb.csv); KB* (Eq. 5.12) is made from it
  /// with options.probability.n_v. Throws std::invalid_argument on bad options.
  HybridMapper(const HybridMapperOptions& options,
               std::shared_ptr<const mapping::RoomTypeSensorModel> room_type_model,
               const hybrid_map::RoomObjectMatrix& kb);

  // ---- data in, routed to the current room (the thesis' MappingManager) -----------------
  /// The first scan starts room 0 with its map frame at the odometry pose of that scan.
  /// Then every scan goes to the current room's mapper; after it, the best particle's pose
  /// is tested against each doorway of the current room (6.5.2 hysteresis) and on a pass
  /// the room is switched (see RoomTransition; this same scan is the new room's first).
  /// Returns true when the scan was processed by the SLAM (RoomMapper::addScan).
  bool addScan(const slam::RangeScan& scan, const slam::Pose2& odometry, double stamp,
               std::int64_t scan_index = -1);
  /// false (counted in staleDrops()) before the first scan or for data stamped before the
  /// current room was entered (it belongs to the room left); else true. `stats` / `cells`
  /// get RoomMapper's figures.
  bool processCloud(const mapping::PreparedCloud& cloud, double stamp,
                    const slam::Pose2& odometry_at_stamp,
                    mapping::CloudUpdateStats* stats = nullptr);
  /// Throws std::invalid_argument (RoomMapper's) on wrong probability counts.
  /// `room_type_skips`: the particles whose room-type update it skipped (the image showed
  /// another room, RoomMapper::processVision).
  bool processVision(const mapping::VisionInput& vision, double stamp,
                     const slam::Pose2& odometry_at_stamp, std::size_t* cells = nullptr,
                     std::size_t* room_type_skips = nullptr);
  /// Detections in the robot frame (facing the robot's +x, i.e. out of the room). After
  /// the room's doorway maps took them, each doorway of the best particle's map either
  /// lies within doorway.association_distance of a topology doorway of the current room
  /// (the same doorway: its pose is updated in the topology when it moved and faces the
  /// same way, within 90 deg) or is new: TopologicalMap::addDoorway at once and a
  /// DoorwayFound event.
  bool processDoorways(const std::vector<slam::Pose2>& detections, double stamp,
                       const slam::Pose2& odometry_at_stamp);

  // ---- events, each reported once ------------------------------------------------------
  std::vector<DoorwayFound> takeDoorwayEvents();
  std::vector<RoomTransition> takeRoomTransitions();

  // ---- state -------------------------------------------------------------------------
  bool initialized() const { return !mappers_.empty(); }
  int currentRoom() const { return topology_.currentRoom(); }
  const hybrid_map::TopologicalMap& topology() const { return topology_; }
  /// The mapper of a visited room, nullptr for an unvisited or unknown one.
  const mapping::RoomMapper* roomMapper(int room) const;
  /// The current room's mapper; throws std::logic_error before the first scan.
  const mapping::RoomMapper& currentMapper() const;
  /// map -> odom of the current room's best particle (identity before the first scan):
  /// continuous except at an announced room switch.
  slam::Pose2 mapToOdom() const;
  /// The best particle's pose in the current room's frame.
  slam::Pose2 robotPose() const;
  /// Navigation map of the current room's best particle (empty before the first scan).
  slam::TernaryMap navigationMap() const;
  /// Incremented whenever a map of the room changes (processed scan, cloud, vision,
  /// doorways, switch); 0 for a room without a mapper.
  std::uint64_t revision(int room) const;
  /// Marks the room's maps changed (its revision bumped, as a processed scan does), so the
  /// next answers rebuild its snapshot and recompute it: the service timing of
  /// mapping_offline --hybrid-report and the tests. std::out_of_range for a room without a
  /// mapper.
  void markChanged(int room);
  /// Clouds, vision results and doorway messages dropped as stale (see processCloud).
  std::size_t staleDrops() const { return stale_drops_; }
  /// New doorway detections turned round to face away from the robot (processDoorways).
  std::size_t doorwaysTurnedAway() const { return doorways_turned_away_; }
  /// Switches into an unvisited room that entered a known room instead (checkRoomSwitch):
  /// each removed a room and shifted the room ids above it.
  std::size_t roomsJoined() const { return rooms_joined_; }
  /// Doorways into an unvisited room that led into a known room, seen from this side only
  /// (roomSeenBehind): each removed a room and shifted the room ids above it.
  std::size_t roomsSeenBehind() const { return rooms_seen_behind_; }
  /// Switches into an unvisited room refused because the robot stood where it stood in the
  /// current room: the doorway faced the wrong way and was turned round (checkRoomSwitch;
  /// once per doorway, so the doorways turned since the last restore).
  std::size_t doorwaysTurnedAtSwitch() const { return turned_at_switch_.size(); }
  /// Rooms removed from the topology so far (a loop closed at a new doorway, or a switch
  /// that joined a known room): whenever it grows, room ids have shifted.
  std::size_t roomsRemoved() const { return rooms_removed_; }

  // ---- planner input -------------------------------------------------------------------
  /// exploration_finished: marks the room explored (Eq. 5.18, 5.20, 5.22). Throws
  /// std::out_of_range for an unknown room.
  void setExplored(int room, bool explored = true);
  /// The current room's doorways as virtual walls of probability.doorway_block_half_width
  /// (the node draws them into /map while the high-level task explores, 6.5.2).
  std::vector<DoorwayBlock> doorwaysToBlock() const;

  // ---- services ----------------------------------------------------------------------
  /// The room's best particle maps as a RoomSnapshot with its topology doorways, robot
  /// pose (current room only; the last pose otherwise) and revision; cached per (room,
  /// object) while nothing changed; for another object of an unchanged room, a cached
  /// snapshot's copy with the Object-Map replaced (snapshotForObject) where it can. Throws std::out_of_range for an unknown room or
  /// object, std::invalid_argument for an unvisited room.
  std::shared_ptr<const hybrid_map::RoomSnapshot> snapshot(int room, int object_id) const;
  /// Topology plus a snapshot of every visited room: hand it to a MapQueries on the
  /// service thread.
  MapCapture capture(int object_id) const;
  /// capture() answered by this mapper's own MapQueries (for callers that hold the lock
  /// anyway, and the tests).
  hybrid_map::TopologicalMapAnswer topologicalMapAnswer(int object_id);
  hybrid_map::ObjectProbabilityMap objectProbabilityMap(int room, int object_id);
  const hybrid_map::RoomObjectMatrix& kbStar() const { return queries_.kbStar(); }
  const HybridMapperOptions& options() const { return options_; }
  const std::shared_ptr<const mapping::RoomTypeSensorModel>& roomTypeModel() const { return model_; }

  // ---- save and restore (map_store.h) ---------------------------------------------------
  /// Replaces the whole map: the topology and one RoomMapper per visited room (key = room
  /// id). Every revision is bumped, caches and queued events dropped; data of any stamp is
  /// accepted afterwards. std::invalid_argument (the map unchanged) when the visited rooms
  /// and the mappers do not match.
  void restore(hybrid_map::TopologicalMap topology,
               std::map<int, std::unique_ptr<mapping::RoomMapper>> mappers);

 private:
  mapping::RoomMapper& mutableMapper(int room);
  bool stale(double stamp);
  void bump(int room);
  void checkRoomSwitch(const slam::RangeScan& scan, const slam::Pose2& odometry, double stamp,
                       std::int64_t scan_index);
  void associateDoorways(double stamp);
  /// The visited room in whose map `pose` (in `room`'s frame, the robot passing `doorway`
  /// into an unvisited room) lies within topology.known_room_distance of the best
  /// particle's path, in sight and with no doorway's opening between (the room's own
  /// doorways and the passed one); for `room` itself its path before the robot came within
  /// map_switch.max_distance of the doorway (only when `current_room`). The nearest such
  /// room, -1 if none.
  int knownRoomAt(int room, const slam::Pose2& pose, int doorway, bool current_room) const;
  /// The best particle's path of visited room `id`, without its poses beyond one of
  /// `exits` up to map_switch.max_distance (the way out into the room behind) and, with
  /// `way_in`, without its last poses within map_switch.max_distance of that doorway.
  std::vector<slam::Pose2> pathOutside(int id, const std::vector<slam::Pose2>& exits,
                                       const slam::Pose2* way_in = nullptr) const;
  /// Beyond the loop rule: the visited room (not `room`) into which `doorway` of `room`
  /// leads though that room never saw it. `doorway` must lead into an unvisited room with
  /// no other doorway; carried through the chain of room transforms, its far side (each of
  /// kSeenBehindDepths behind it) must be a free cell of the room's best SLAM map, in sight
  /// of its path (pathOutside its own doorways) within topology.known_room_sight with no
  /// opening of its doorways or of this one between, and no doorway of its own within
  /// doorway.association_distance of it. The room with the nearest farthest sample; -1 if
  /// none (and always for known_room_sight 0).
  int roomSeenBehind(int room, int doorway) const;
  /// roomSeenBehind of the current room's `doorway`, joined (TopologicalMap::joinKnownRoom,
  /// the placeholder removed, ids shifted): the removed room's id, or -1. `announce`: queue
  /// a DoorwayFound (loop_closed, removed_room) for a doorway announced before with its
  /// placeholder (the turn at a switch); a new doorway's own event says it instead.
  int joinRoomSeenBehind(int doorway, double stamp, bool announce);
  static constexpr double kSeenBehindDepths[] = {0.25, 0.5, 0.75};  ///< [m]
  void reindexAfterRemoval(int removed_room);
  /// Queued doorway events after the removal of `removed`: ids above it shift down, and an
  /// event naming it names `replacement` (an id after the shift) instead.
  void shiftDoorwayEvents(int removed, int replacement);

  HybridMapperOptions options_;
  std::shared_ptr<const mapping::RoomTypeSensorModel> model_;
  hybrid_map::TopologicalMap topology_;
  std::map<int, std::unique_ptr<mapping::RoomMapper>> mappers_;  // visited rooms
  std::map<int, std::uint64_t> revisions_;
  std::uint64_t next_revision_ = 1;
  double entered_stamp_ = -1e300;  // stamp of the scan that entered the current room
  std::size_t stale_drops_ = 0;
  std::size_t doorways_turned_away_ = 0;
  std::size_t rooms_joined_ = 0;
  std::size_t rooms_seen_behind_ = 0;
  std::size_t rooms_removed_ = 0;
  /// Doorways turned round at a switch: once only (a second pass is a switch; the robot may
  /// have been beyond the doorway before it was found). Not saved with the map.
  std::set<int> turned_at_switch_;
  std::vector<DoorwayFound> doorway_events_;
  std::vector<RoomTransition> transitions_;
  struct CachedSnapshot {
    std::uint64_t revision = 0;
    std::shared_ptr<const hybrid_map::RoomSnapshot> snapshot;
    SnapshotBounds bounds;
    std::uint64_t last_used = 0;
  };
  /// Snapshots of one room kept for this many objects at most (the least recently used
  /// dropped; a snapshot of an older revision is dropped at once: it never becomes valid
  /// again). A home-sized room's snapshot holds about 10 MB (its Room-Type layer).
  static constexpr std::size_t kSnapshotsPerRoom = 3;
  void keepSnapshots(int room, std::uint64_t revision) const;
  mutable std::uint64_t snapshot_clock_ = 0;
  mutable std::map<std::pair<int, int>, CachedSnapshot> snapshots_;  // (room, object)
  MapQueries queries_;
};

}  // namespace hybrid_mapper
}  // namespace aos
