#include "active_object_search/hybrid_mapper/hybrid_mapper.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "active_object_search/hybrid_map/room_switch.h"

namespace aos {
namespace hybrid_mapper {

using slam::Pose2;

void HybridMapperOptions::validate() const {
  mapping::validate(mapping);
  topology.validate();
  map_switch.validate();
  probability.validate();
  attributes.validate();
  if (std::fabs(probability.object_prior - mapping.object.prior) > 1e-12)
    throw std::invalid_argument(
        "HybridMapperOptions: probability.object_prior (" + std::to_string(probability.object_prior) +
        ") must equal mapping.object.prior (" + std::to_string(mapping.object.prior) +
        "): untouched Object-Map voxels hold the prior");
}

std::size_t drawDoorwayBlocks(slam::TernaryMap* map, const std::vector<DoorwayBlock>& blocks) {
  if (map == nullptr || !(map->resolution > 0.0)) return 0;
  std::size_t changed = 0;
  for (const DoorwayBlock& b : blocks) {
    // sample the segment at a quarter cell so no cell under it is skipped
    const double step = 0.25 * map->resolution;
    const int n = static_cast<int>(std::ceil(2.0 * b.half_width / step));
    const double c = std::cos(b.pose.theta), s = std::sin(b.pose.theta);
    for (int i = 0; i <= n; ++i) {
      const double v = -b.half_width + std::min(2.0 * b.half_width, i * step);
      const double wx = b.pose.x - s * v, wy = b.pose.y + c * v;  // pose (+) (0, v)
      const int x = static_cast<int>(std::floor((wx - map->origin_x) / map->resolution));
      const int y = static_cast<int>(std::floor((wy - map->origin_y) / map->resolution));
      if (x < 0 || y < 0 || x >= map->width || y >= map->height) continue;
      std::int8_t& cell = map->data[static_cast<std::size_t>(y) * map->width + x];
      if (cell != 100) {
        cell = 100;
        ++changed;
      }
    }
  }
  return changed;
}

HybridMapper::HybridMapper(const HybridMapperOptions& options,
                           std::shared_ptr<const mapping::RoomTypeSensorModel> room_type_model,
                           const hybrid_map::RoomObjectMatrix& kb)
    : options_(options),
      model_(std::move(room_type_model)),
      topology_(options.topology),
      queries_(hybrid_map::kbStar(kb, options.probability.n_v), options.probability,
               options.attributes) {
  options_.validate();
  if (!model_) throw std::invalid_argument("HybridMapper: no room-type sensor model");
}

const mapping::RoomMapper* HybridMapper::roomMapper(int room) const {
  const auto it = mappers_.find(room);
  return it == mappers_.end() ? nullptr : it->second.get();
}

mapping::RoomMapper& HybridMapper::mutableMapper(int room) {
  const auto it = mappers_.find(room);
  if (it == mappers_.end())
    throw std::logic_error("HybridMapper: room " + std::to_string(room) + " has no mapper");
  return *it->second;
}

const mapping::RoomMapper& HybridMapper::currentMapper() const {
  const mapping::RoomMapper* m = roomMapper(currentRoom());
  if (m == nullptr) throw std::logic_error("HybridMapper: no scan processed yet");
  return *m;
}

void HybridMapper::bump(int room) { revisions_[room] = next_revision_++; }

void HybridMapper::markChanged(int room) {
  if (roomMapper(room) == nullptr)
    throw std::out_of_range("HybridMapper::markChanged: room " + std::to_string(room) +
                            " has no maps");
  bump(room);
}

std::uint64_t HybridMapper::revision(int room) const {
  const auto it = revisions_.find(room);
  return it == revisions_.end() ? 0 : it->second;
}

bool HybridMapper::stale(double stamp) {
  if (!initialized() || stamp < entered_stamp_) {
    ++stale_drops_;
    return true;
  }
  return false;
}

bool HybridMapper::addScan(const slam::RangeScan& scan, const Pose2& odometry, double stamp,
                           std::int64_t scan_index) {
  if (!initialized()) {
    // room 0's map frame is the odometry frame at the first scan (as slam_node's)
    auto first = std::make_unique<mapping::RoomMapper>(options_.mapping, options_.slam, model_,
                                                       odometry, 0);
    mappers_[0] = std::move(first);
    entered_stamp_ = stamp;
  }
  const int room = currentRoom();
  const bool processed = mutableMapper(room).addScan(scan, odometry, stamp, scan_index);
  if (processed) bump(room);
  checkRoomSwitch(scan, odometry, stamp, scan_index);
  return processed;
}

namespace {

/// Does the segment a-b cross the opening of `doorway` (its y axis, |y| <= half_width)?
bool crossesOpening(const Pose2& doorway, const Pose2& a, const Pose2& b, double half_width) {
  const Pose2 la = slam::relative(doorway, a), lb = slam::relative(doorway, b);
  if ((la.x > 0.0) == (lb.x > 0.0)) return false;
  const double y = la.y + (lb.y - la.y) * la.x / (la.x - lb.x);  // where x = 0
  return std::fabs(y) <= half_width;
}

}  // namespace

double pathDistanceInSight(const slam::TiledGrid& grid, const std::vector<Pose2>& path,
                           const Pose2& point, double max_distance, double occ_thresh,
                           const std::vector<Pose2>& doorways, double half_width) {
  std::vector<std::pair<double, std::size_t>> near;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d = std::hypot(path[i].x - point.x, path[i].y - point.y);
    if (d <= max_distance) near.emplace_back(d, i);
  }
  std::sort(near.begin(), near.end());
  const double step = 0.5 * grid.resolution();
  for (const auto& [d, i] : near) {
    // the segment sampled at half a cell, both ends included
    const int n = std::max(1, static_cast<int>(std::ceil(d / step)));
    bool clear = true;
    for (const Pose2& door : doorways)
      if (crossesOpening(door, point, path[i], half_width)) clear = false;
    for (int k = 0; k <= n && clear; ++k) {
      const double f = static_cast<double>(k) / n;
      const slam::CellIndex c = grid.worldToCell(point.x + f * (path[i].x - point.x),
                                                 point.y + f * (path[i].y - point.y));
      clear = !(grid.occupancy(c.x, c.y) > occ_thresh);
    }
    if (clear) return d;
  }
  return std::numeric_limits<double>::infinity();
}

std::vector<Pose2> HybridMapper::pathOutside(int id, const std::vector<Pose2>& exits,
                                             const Pose2* way_in) const {
  const mapping::RoomMapper& mapper = *mappers_.at(id);
  const std::size_t b = mapper.bestParticleIndex();
  std::vector<Pose2> path;
  for (const slam::TrajectoryNode* n : mapper.slam().trajectory(b)) path.push_back(n->pose);
  path.push_back(mapper.slam().particle(b).pose);
  if (way_in) {
    // the robot's own way to its pose (the poses since it came within the switch distance
    // of the doorway it is passing) is no place it "once stood"
    while (!path.empty() && std::hypot(path.back().x - way_in->x, path.back().y - way_in->y) <=
                                options_.map_switch.max_distance)
      path.pop_back();
  }
  // the poses through one of its doorways, up to the switch distance, were the way out
  // (a switch comes 0.2 m beyond the doorway): the room behind, not this one
  path.erase(std::remove_if(path.begin(), path.end(),
                            [&](const Pose2& q) {
                              for (const Pose2& door : exits) {
                                const Pose2 l = slam::relative(door, q);
                                if (l.x > 0.0 && std::hypot(l.x, l.y) <=
                                                     options_.map_switch.max_distance)
                                  return true;
                              }
                              return false;
                            }),
             path.end());
  return path;
}

int HybridMapper::knownRoomAt(int room, const Pose2& pose, int doorway,
                              bool current_room) const {
  const double reach = options_.topology.known_room_distance;
  if (!(reach > 0.0)) return -1;
  const Pose2 passed = topology_.poseIn(doorway, room);
  int best_room = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [id, mapper] : mappers_) {
    if (id == room && !current_room) continue;
    const std::optional<Pose2> t = topology_.roomTransform(room, id);
    if (!t) continue;
    // no doorway between: the room's own, and the passed one carried into its frame. The
    // passed doorway is the one in question: the current room's poses beyond it stay.
    std::vector<Pose2> doorways, exits;
    for (int d : topology_.room(id).doorways) {
      doorways.push_back(topology_.poseIn(d, id));
      if (id != room || d != doorway) exits.push_back(doorways.back());
    }
    const std::vector<Pose2> path = pathOutside(id, exits, id == room ? &passed : nullptr);
    if (id != room) doorways.push_back(slam::compose(*t, passed));
    const Pose2 p = slam::compose(*t, pose);
    const double d = pathDistanceInSight(mapper->slam().particle(mapper->bestParticleIndex()).grid,
                                         path, p, reach, options_.mapping.occ_thresh_2d,
                                         doorways,
                                         options_.probability.doorway_block_half_width);
    if (d < best) {
      best = d;
      best_room = id;
    }
  }
  return best_room;
}

int HybridMapper::roomSeenBehind(int room, int doorway) const {
  const double reach = options_.topology.known_room_sight;
  if (!(reach > 0.0)) return -1;
  const int placeholder = topology_.otherRoom(doorway, room);
  if (topology_.room(placeholder).visited || topology_.room(placeholder).doorways.size() != 1)
    return -1;
  const Pose2 door = topology_.poseIn(doorway, room);
  const double radius = options_.mapping.doorway.association_distance;
  int best_room = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [id, mapper] : mappers_) {
    if (id == room) continue;
    const std::optional<Pose2> t = topology_.roomTransform(room, id);
    if (!t) continue;
    // the doorway as that room would hold it: facing out of it, its side at -x
    const Pose2 there = slam::compose(*t, hybrid_map::flipped(door));
    std::vector<Pose2> doorways;
    bool beside_own = false;
    for (int d : topology_.room(id).doorways) {
      doorways.push_back(topology_.poseIn(d, id));
      beside_own |= std::hypot(doorways.back().x - there.x, doorways.back().y - there.y) <= radius;
    }
    // a doorway of its own there is the loop rule's (TopologicalMap::addDoorway) or another
    // doorway; this rule is for a room that never saw one there
    if (beside_own) continue;
    const std::vector<Pose2> path = pathOutside(id, doorways);
    doorways.push_back(there);
    const slam::TiledGrid& grid = mapper->slam().particle(mapper->bestParticleIndex()).grid;
    double farthest = 0.0;
    for (const double s : kSeenBehindDepths) {
      const Pose2 q = slam::compose(there, Pose2{-s, 0.0, 0.0});
      const slam::CellIndex c = grid.worldToCell(q.x, q.y);
      const double occ = grid.occupancy(c.x, c.y);
      // seen free there, not only unknown
      const double d = occ >= 0.0 && occ <= options_.mapping.occ_thresh_2d
                           ? pathDistanceInSight(grid, path, q, reach,
                                                 options_.mapping.occ_thresh_2d, doorways,
                                                 options_.probability.doorway_block_half_width)
                           : std::numeric_limits<double>::infinity();
      farthest = std::max(farthest, d);
    }
    if (farthest < best) {
      best = farthest;
      best_room = id;
    }
  }
  return best_room;
}

int HybridMapper::joinRoomSeenBehind(int doorway, double stamp, bool announce) {
  const int here = currentRoom();
  const int known = roomSeenBehind(here, doorway);
  if (known < 0) return -1;
  const int removed = topology_.joinKnownRoom(doorway, known);
  reindexAfterRemoval(removed);
  const int joined = known > removed ? known - 1 : known;
  shiftDoorwayEvents(removed, joined);
  ++rooms_seen_behind_;
  bump(currentRoom());
  bump(joined);
  if (announce) {
    // the doorway was announced with the placeholder behind it: tell of the loop and of
    // the removal (room ids above it shift), as the loop rule's event does
    DoorwayFound e;
    e.doorway = doorway;
    e.room = currentRoom();
    e.other_room = joined;
    e.pose = topology_.poseIn(doorway, e.room);
    e.stamp = stamp;
    e.loop_closed = true;
    e.removed_room = removed;
    doorway_events_.push_back(e);
  }
  return removed;
}

void HybridMapper::checkRoomSwitch(const slam::RangeScan& scan, const Pose2& odometry,
                                   double stamp, std::int64_t scan_index) {
  mapping::RoomMapper& old_mapper = mutableMapper(currentRoom());
  const std::size_t best = old_mapper.bestParticleIndex();
  const Pose2 robot = old_mapper.slam().particle(best).pose;
  std::optional<hybrid_map::SwitchPlan> plan = hybrid_map::planRoomSwitch(
      topology_, robot, old_mapper.slam().mapToOdom(best), options_.map_switch);
  if (!plan) return;
  int joined = -1;
  if (plan->fresh_filter) {
    // beyond the thesis: the robot stands where it stood in a known room, on this side of
    // every doorway. The current room: the doorway faces the wrong way (found only after
    // the robot had passed it unseen, and turned toward the room it was in; R2V home
    // r2v_03_7d_42886ff6_0002): turn it round, no switch. Another room: a loop whose
    // closing doorway that room never saw: enter it instead of mapping it a second time.
    const int known = knownRoomAt(currentRoom(), robot, plan->doorway,
                                  turned_at_switch_.count(plan->doorway) == 0);
    if (known == currentRoom()) {
      const int here = currentRoom();
      topology_.updateDoorwayPose(plan->doorway, here,
                                  hybrid_map::flipped(topology_.poseIn(plan->doorway, here)));
      turned_at_switch_.insert(plan->doorway);
      bump(here);
      // facing the right way now, the room behind may be one the robot has mapped
      joinRoomSeenBehind(plan->doorway, stamp, true);
      return;
    }
    if (known >= 0) {
      joined = topology_.joinKnownRoom(plan->doorway, known);
      reindexAfterRemoval(joined);
      shiftDoorwayEvents(joined, known > joined ? known - 1 : known);
      ++rooms_joined_;
      plan = hybrid_map::planRoomSwitch(topology_, robot, old_mapper.slam().mapToOdom(best),
                                        options_.map_switch);
      if (!plan || plan->fresh_filter)
        throw std::logic_error("HybridMapper: the doorway into the joined room is not passed");
    }
  }
  const int old_room = currentRoom();
  const bool known = mappers_.count(plan->new_room) > 0;
  if (known == plan->fresh_filter)
    throw std::logic_error("HybridMapper: room " + std::to_string(plan->new_room) +
                           (known ? " has a mapper but is unvisited in the topology"
                                  : " is visited in the topology but has no mapper"));
  // 6.5.2: the old room keeps only its best particle (and that particle's maps)
  old_mapper.duplicateParticle(best);
  bump(old_room);
  if (plan->fresh_filter) {
    // a fresh filter: every particle at Eq. 5.16 of the old best pose; this scan is its
    // first, so the new filter's odometry reference is the current odometry and
    // map -> odom = old_to_new (+) the old map -> odom
    slam::SlamOptions so = options_.slam;
    so.seed += static_cast<std::uint64_t>(plan->new_room);
    auto fresh = std::make_unique<mapping::RoomMapper>(options_.mapping, so, model_,
                                                       plan->new_pose, plan->new_room);
    fresh->addScan(scan, odometry, stamp, scan_index);
    mappers_[plan->new_room] = std::move(fresh);
  } else {
    // a known room: its best particle duplicated and moved to the Eq. 5.16 pose
    mutableMapper(plan->new_room).reenter(plan->new_pose, scan, odometry, stamp, scan_index);
  }
  hybrid_map::applyRoomSwitch(topology_, *plan);
  bump(plan->new_room);
  entered_stamp_ = stamp;
  RoomTransition t;
  t.old_room = plan->old_room;
  t.new_room = plan->new_room;
  t.doorway = plan->doorway;
  t.old_to_new = plan->old_to_new;
  t.stamp = stamp;
  t.fresh_room = plan->fresh_filter;
  t.joined_placeholder = joined;
  transitions_.push_back(t);
}

bool HybridMapper::processCloud(const mapping::PreparedCloud& cloud, double stamp,
                                const Pose2& odometry, mapping::CloudUpdateStats* stats) {
  if (stale(stamp)) return false;
  const int room = currentRoom();
  const mapping::CloudUpdateStats s = mutableMapper(room).processCloud(cloud, stamp, odometry);
  if (s.particles > 0) bump(room);
  if (stats) *stats = s;
  return true;
}

bool HybridMapper::processVision(const mapping::VisionInput& vision, double stamp,
                                 const Pose2& odometry, std::size_t* cells,
                                 std::size_t* room_type_skips) {
  if (stale(stamp)) return false;
  const int room = currentRoom();
  mapping::RoomMapper& mapper = mutableMapper(room);
  const std::size_t skipped = mapper.roomTypeViewsSkipped();
  const std::size_t n = mapper.processVision(vision, stamp, odometry);
  if (n > 0) bump(room);
  if (cells) *cells = n;
  if (room_type_skips) *room_type_skips = mapper.roomTypeViewsSkipped() - skipped;
  return true;
}

bool HybridMapper::processDoorways(const std::vector<Pose2>& detections, double stamp,
                                   const Pose2& odometry) {
  if (stale(stamp)) return false;
  if (detections.empty()) return true;
  const int room = currentRoom();
  mapping::RoomMapper& mapper = mutableMapper(room);
  // A doorway faces out of the room whose map holds it. The door camera reports a doorway
  // facing the robot's +x, so a known doorway seen from the far side (just after passing
  // it, or looking back) faces into the room: turn such a detection round before the
  // doorway maps average it with the others.
  // A doorway the topology does not know yet faces away from the robot, which stands in
  // this room: the +x rule alone turns a doorway seen beside the robot (its normal almost
  // across the robot's heading) toward the robot half the time, and the robot then stands
  // "through" it at once (doorwayPassed) and switches into the room behind while still in
  // this one (home, setting 4: a doorway at (0.38, -0.71) facing 84 deg, the robot 0.67 m
  // beyond it).
  std::vector<Pose2> turned = detections;
  Pose2 robot;
  const bool have_robot = mapper.particlePoseAt(mapper.bestParticleIndex(), stamp, odometry, &robot);
  const double radius = options_.mapping.doorway.association_distance;
  for (Pose2& d : turned) {
    bool known = false;
    if (have_robot) {
      const Pose2 in_map = slam::compose(robot, d);
      for (int t : topology_.room(room).doorways) {
        const Pose2 p = topology_.poseIn(t, room);
        if (std::hypot(p.x - in_map.x, p.y - in_map.y) > radius) continue;
        if (std::fabs(slam::wrapAngle(p.theta - in_map.theta)) > M_PI / 2)
          d.theta = slam::wrapAngle(d.theta + M_PI);
        known = true;
        break;
      }
    }
    // the robot (the origin of the detection's frame) on the doorway's +x side: turn it
    if (!known && d.x * std::cos(d.theta) + d.y * std::sin(d.theta) < 0.0) {
      d.theta = slam::wrapAngle(d.theta + M_PI);
      ++doorways_turned_away_;
    }
  }
  mapper.processDoorways(turned, stamp, odometry);
  bump(room);
  associateDoorways(stamp);
  return true;
}

void HybridMapper::associateDoorways(double stamp) {
  const int room = currentRoom();
  const mapping::RoomMapper& mapper = mutableMapper(room);
  const std::vector<mapping::Doorway>& mapped =
      mapper.maps(mapper.bestParticleIndex()).doorways.doorways();
  const double radius = options_.mapping.doorway.association_distance;
  // the mapped doorway nearest each topology doorway (for its pose update)
  std::map<int, std::pair<double, Pose2>> updates;
  for (const mapping::Doorway& d : mapped) {
    const int here = currentRoom();  // a loop may have shifted the current room's id
    int nearest = -1;
    double nearest_distance = std::numeric_limits<double>::infinity();
    for (int t : topology_.room(here).doorways) {
      const Pose2 p = topology_.poseIn(t, here);
      const double dist = std::hypot(p.x - d.pose.x, p.y - d.pose.y);
      if (dist <= radius && dist < nearest_distance) {
        nearest = t;
        nearest_distance = dist;
      }
    }
    if (nearest >= 0) {
      // the same doorway; seen from the far side (just after passing it) it faces the
      // other way: that does not move the pose of the doorway facing out of this room
      const Pose2 p = topology_.poseIn(nearest, here);
      if (std::fabs(slam::wrapAngle(p.theta - d.pose.theta)) >= M_PI / 2) continue;
      auto it = updates.find(nearest);
      if (it == updates.end() || nearest_distance < it->second.first)
        updates[nearest] = {nearest_distance, d.pose};
      continue;
    }
    hybrid_map::AddDoorwayResult r = topology_.addDoorway(here, d.pose);
    if (r.removed_room >= 0) reindexAfterRemoval(r.removed_room);
    // earlier events name rooms by the ids of their time: shift them as the topology did
    if (r.removed_room >= 0) shiftDoorwayEvents(r.removed_room, currentRoom());
    if (!r.loop_closed) {
      // beyond the loop rule: the room behind, mapped, though it never saw this doorway
      const int removed = joinRoomSeenBehind(r.doorway, stamp, false);
      if (removed >= 0) {
        r.loop_closed = true;
        r.removed_room = removed;
        r.loop_room = topology_.otherRoom(r.doorway, currentRoom());
      }
    }
    DoorwayFound e;
    e.doorway = r.doorway;
    e.room = currentRoom();
    e.other_room = r.loop_closed ? r.loop_room : r.new_room;
    e.pose = d.pose;
    e.stamp = stamp;
    e.loop_closed = r.loop_closed;
    e.removed_room = r.removed_room;
    doorway_events_.push_back(e);
    if (r.loop_closed) bump(r.loop_room);
  }
  const int here = currentRoom();
  for (const auto& [doorway, u] : updates) {
    const Pose2 p = topology_.poseIn(doorway, here);
    const Pose2& q = u.second;
    if (p.x == q.x && p.y == q.y && p.theta == q.theta) continue;
    topology_.updateDoorwayPose(doorway, here, q);
  }
}

void HybridMapper::shiftDoorwayEvents(int removed, int replacement) {
  for (DoorwayFound& old : doorway_events_) {
    if (old.room > removed) --old.room;
    if (old.other_room > removed) --old.other_room;
    else if (old.other_room == removed) old.other_room = replacement;
  }
}

void HybridMapper::reindexAfterRemoval(int removed) {
  ++rooms_removed_;
  // the removed room was an unvisited placeholder: no mapper; ids above it shift down
  std::map<int, std::unique_ptr<mapping::RoomMapper>> mappers;
  for (auto& [id, m] : mappers_) mappers[id > removed ? id - 1 : id] = std::move(m);
  mappers_.swap(mappers);
  std::map<int, std::uint64_t> revisions;
  for (const auto& [id, r] : revisions_)
    if (id != removed) revisions[id > removed ? id - 1 : id] = r;
  revisions_.swap(revisions);
  snapshots_.clear();
  queries_.clearCache();
  for (RoomTransition& t : transitions_) {
    if (t.old_room > removed) --t.old_room;
    if (t.new_room > removed) --t.new_room;
  }
}

void HybridMapper::restore(hybrid_map::TopologicalMap topology,
                           std::map<int, std::unique_ptr<mapping::RoomMapper>> mappers) {
  for (const hybrid_map::Room& r : topology.rooms()) {
    const auto it = mappers.find(r.id);
    const bool has = it != mappers.end() && it->second != nullptr;
    if (r.visited != has)
      throw std::invalid_argument("HybridMapper::restore: room " + std::to_string(r.id) +
                                  (r.visited ? " is visited but has no maps"
                                             : " is unvisited but has maps"));
  }
  for (const auto& kv : mappers)
    if (kv.first < 0 || kv.first >= topology.numRooms())
      throw std::invalid_argument("HybridMapper::restore: maps for room " +
                                  std::to_string(kv.first) + ", which the topology does not have");
  if (!topology.room(topology.currentRoom()).visited)
    throw std::invalid_argument("HybridMapper::restore: the current room is unvisited");
  topology_ = std::move(topology);
  mappers_ = std::move(mappers);
  revisions_.clear();
  for (const auto& kv : mappers_) bump(kv.first);
  snapshots_.clear();
  queries_.clearCache();
  doorway_events_.clear();
  transitions_.clear();
  turned_at_switch_.clear();
  entered_stamp_ = -1e300;
}

std::vector<DoorwayFound> HybridMapper::takeDoorwayEvents() {
  std::vector<DoorwayFound> out;
  out.swap(doorway_events_);
  return out;
}

std::vector<RoomTransition> HybridMapper::takeRoomTransitions() {
  std::vector<RoomTransition> out;
  out.swap(transitions_);
  return out;
}

Pose2 HybridMapper::mapToOdom() const {
  if (!initialized()) return {};
  const mapping::RoomMapper& m = currentMapper();
  return m.slam().mapToOdom(m.bestParticleIndex());
}

Pose2 HybridMapper::robotPose() const {
  if (!initialized()) return {};
  const mapping::RoomMapper& m = currentMapper();
  return m.slam().particle(m.bestParticleIndex()).pose;
}

slam::TernaryMap HybridMapper::navigationMap() const {
  if (!initialized()) return {};
  const mapping::RoomMapper& m = currentMapper();
  return m.navigationMap(m.bestParticleIndex());
}

void HybridMapper::setExplored(int room, bool explored) {
  topology_.setExplored(room, explored);
}

std::vector<DoorwayBlock> HybridMapper::doorwaysToBlock() const {
  std::vector<DoorwayBlock> out;
  const int room = currentRoom();
  for (int d : topology_.room(room).doorways)
    out.push_back({d, topology_.poseIn(d, room), options_.probability.doorway_block_half_width});
  return out;
}

std::shared_ptr<const hybrid_map::RoomSnapshot> HybridMapper::snapshot(int room,
                                                                       int object_id) const {
  const hybrid_map::Room& r = topology_.room(room);  // std::out_of_range for unknown rooms
  if (object_id < 0 || object_id >= hybrid_map::kNumObjects)
    throw std::out_of_range("HybridMapper::snapshot: object id " + std::to_string(object_id) +
                            " outside [0, " + std::to_string(hybrid_map::kNumObjects) + ")");
  const mapping::RoomMapper* m = roomMapper(room);
  if (m == nullptr)
    throw std::invalid_argument("HybridMapper::snapshot: room " + std::to_string(room) +
                                " was never visited (no maps)");
  const std::uint64_t rev = revision(room);
  CachedSnapshot& cached = snapshots_[{room, object_id}];
  // the topology's doorway poses can change without the room's maps (a neighbour's
  // refinement of a shared doorway never does, see updateDoorwayPose): compare them too
  auto sameDoorways = [&](const hybrid_map::RoomSnapshot& s) {
    if (s.doorways.size() != r.doorways.size()) return false;
    for (std::size_t i = 0; i < r.doorways.size(); ++i) {
      const Pose2 p = topology_.poseIn(r.doorways[i], room);
      const hybrid_map::SnapshotDoorway& d = s.doorways[i];
      if (d.id != r.doorways[i] || d.pose.x != p.x || d.pose.y != p.y || d.pose.theta != p.theta)
        return false;
    }
    return true;
  };
  cached.last_used = ++snapshot_clock_;
  if (cached.snapshot && cached.revision == rev && sameDoorways(*cached.snapshot))
    return cached.snapshot;
  const std::size_t best = m->bestParticleIndex();
  // another object's snapshot of the same maps: copied with the Object-Map replaced
  for (const auto& [key, other] : snapshots_) {
    if (key.first != room || key.second == object_id || !other.snapshot ||
        other.revision != rev || !sameDoorways(*other.snapshot))
      continue;
    auto s = std::make_shared<hybrid_map::RoomSnapshot>();
    if (!snapshotForObject(*other.snapshot, other.bounds, *m, best, object_id, s.get())) continue;
    cached.revision = rev;
    cached.snapshot = s;
    cached.bounds = other.bounds;
    keepSnapshots(room, rev);
    return s;
  }
  SnapshotBounds bounds;
  auto s = std::make_shared<hybrid_map::RoomSnapshot>(makeRoomSnapshot(*m, best, object_id, &bounds));
  s->room_id = room;
  s->revision = rev;
  for (int d : r.doorways) s->doorways.push_back({d, topology_.poseIn(d, room)});
  cached.revision = rev;
  cached.snapshot = s;
  cached.bounds = bounds;
  keepSnapshots(room, rev);
  return s;
}

void HybridMapper::keepSnapshots(int room, std::uint64_t revision) const {
  std::size_t kept = 0;
  for (auto it = snapshots_.begin(); it != snapshots_.end();) {
    if (it->first.first == room && it->second.revision != revision)
      it = snapshots_.erase(it);  // an older revision: never valid again
    else
      kept += it++->first.first == room;
  }
  while (kept > kSnapshotsPerRoom) {
    auto oldest = snapshots_.end();
    for (auto it = snapshots_.begin(); it != snapshots_.end(); ++it)
      if (it->first.first == room &&
          (oldest == snapshots_.end() || it->second.last_used < oldest->second.last_used))
        oldest = it;
    snapshots_.erase(oldest);
    --kept;
  }
}

MapCapture HybridMapper::capture(int object_id) const {
  MapCapture c{topology_, {}, object_id};
  for (const hybrid_map::Room& r : topology_.rooms())
    c.snapshots.push_back(r.visited ? snapshot(r.id, object_id) : nullptr);
  return c;
}

hybrid_map::TopologicalMapAnswer HybridMapper::topologicalMapAnswer(int object_id) {
  return queries_.topologicalMap(capture(object_id));
}

hybrid_map::ObjectProbabilityMap HybridMapper::objectProbabilityMap(int room, int object_id) {
  topology_.room(room);
  if (!topology_.room(room).visited)
    throw std::invalid_argument("HybridMapper: room " + std::to_string(room) +
                                " was never visited (no maps)");
  MapCapture c{topology_, {}, object_id};
  c.snapshots.assign(static_cast<std::size_t>(topology_.numRooms()), nullptr);
  c.snapshots[static_cast<std::size_t>(room)] = snapshot(room, object_id);
  return queries_.objectProbabilityMap(c, room);
}

}  // namespace hybrid_mapper
}  // namespace aos
