#include "hybrid_report.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <sys/stat.h>

#include "active_object_search/hybrid_map/grid_paths.h"
#include "active_object_search/mapping/map_export.h"
#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_attributes.h"
#include "active_object_search/hybrid_map/room_region.h"

namespace aos {
namespace mapping {

namespace {

double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * ts.tv_sec + 1e-6 * ts.tv_nsec;
}

double wallMs() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Comparison helpers: each returns the difference found (empty: equal).
std::string diffValue(const std::string& path, double a, double b, double tol) {
  const bool both_nan = std::isnan(a) && std::isnan(b);
  if (both_nan || a == b || std::fabs(a - b) <= tol) return "";
  return path + ": " + num(a) + " vs " + num(b);
}

template <class T>
std::string diffVector(const std::string& path, const std::vector<T>& a, const std::vector<T>& b,
                       double tol) {
  if (a.size() != b.size())
    return path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " values";
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string d = diffValue(path + "[" + std::to_string(i) + "]", a[i], b[i], tol);
    if (!d.empty()) return d;
  }
  return "";
}

std::string diffPose(const std::string& path, const geometry_msgs::Pose& a,
                     const geometry_msgs::Pose& b, double tol) {
  const std::vector<double> va = {a.position.x, a.position.y, a.position.z, a.orientation.x,
                                  a.orientation.y, a.orientation.z, a.orientation.w};
  const std::vector<double> vb = {b.position.x, b.position.y, b.position.z, b.orientation.x,
                                  b.orientation.y, b.orientation.z, b.orientation.w};
  return diffVector(path + "(x y z qx qy qz qw)", va, vb, tol);
}

}  // namespace

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(values.size()));
  const std::size_t k = static_cast<std::size_t>(std::max(1.0, rank)) - 1;
  return values[std::min(k, values.size() - 1)];
}

std::string topologicalMapDifference(const active_object_search::TopologicalMap::Response& a,
                                     const active_object_search::TopologicalMap::Response& b,
                                     double tol) {
  std::string d;
  if (a.ok != b.ok) return "ok: " + std::to_string(a.ok) + " vs " + std::to_string(b.ok);
  if (a.message != b.message) return "message: '" + a.message + "' vs '" + b.message + "'";
  if (!(d = diffValue("current_room", a.current_room, b.current_room, 0)).empty()) return d;
  if (a.rooms.size() != b.rooms.size())
    return "rooms: " + std::to_string(a.rooms.size()) + " vs " + std::to_string(b.rooms.size());
  for (std::size_t i = 0; i < a.rooms.size(); ++i) {
    const auto &ra = a.rooms[i], &rb = b.rooms[i];
    const std::string p = "rooms[" + std::to_string(i) + "].";
    if (!(d = diffValue(p + "id", ra.id, rb.id, 0)).empty()) return d;
    if (!(d = diffValue(p + "object_probability", ra.object_probability, rb.object_probability, tol)).empty()) return d;
    if (!(d = diffVector(p + "doorways", ra.doorways, rb.doorways, 0)).empty()) return d;
    if (!(d = diffVector(p + "to_doorway_times", ra.to_doorway_times, rb.to_doorway_times, tol)).empty()) return d;
    if (!(d = diffValue(p + "search_time", ra.search_time, rb.search_time, tol)).empty()) return d;
    if (!(d = diffValue(p + "expected_search_time", ra.expected_search_time, rb.expected_search_time, tol)).empty()) return d;
    if (!(d = diffValue(p + "explored", ra.explored, rb.explored, 0)).empty()) return d;
    if (!(d = diffValue(p + "visited", ra.visited, rb.visited, 0)).empty()) return d;
    if (!(d = diffValue(p + "dominant_room_type", ra.dominant_room_type, rb.dominant_room_type, 0)).empty()) return d;
    if (!(d = diffVector(p + "room_type_probabilities", ra.room_type_probabilities, rb.room_type_probabilities, tol)).empty()) return d;
  }
  if (a.doorways.size() != b.doorways.size())
    return "doorways: " + std::to_string(a.doorways.size()) + " vs " +
           std::to_string(b.doorways.size());
  for (std::size_t i = 0; i < a.doorways.size(); ++i) {
    const auto &da = a.doorways[i], &db = b.doorways[i];
    const std::string p = "doorways[" + std::to_string(i) + "].";
    if (!(d = diffValue(p + "room1", da.room1, db.room1, 0)).empty()) return d;
    if (!(d = diffValue(p + "room2", da.room2, db.room2, 0)).empty()) return d;
    if (!(d = diffPose(p + "door1_pose", da.door1_pose, db.door1_pose, tol)).empty()) return d;
    if (!(d = diffPose(p + "door2_pose", da.door2_pose, db.door2_pose, tol)).empty()) return d;
    if (!(d = diffVector(p + "traverse_times", da.traverse_times, db.traverse_times, tol)).empty()) return d;
  }
  return "";
}

std::string HybridReport::line() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "rooms=%d doorways=%d switches=%zu topo_srv_ms_p95=%.2f opm_srv_ms_p95=%.2f "
                "save_load_identical=%d",
                rooms, doorways, switches, topo_wall_ms_p95, opm_wall_ms_p95,
                save_load_identical ? 1 : 0);
  return buf;
}

std::string HybridReport::detailLine() const {
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "hybrid_map: visited_rooms=%d topo_calls=%zu per pattern; TopologicalMap wall / "
                "cpu ms p95: changed %.2f / %.2f (max %.2f), cold %.2f / %.2f, new object "
                "%.2f / %.2f, cached %.2f; opm_calls=%zu opm_srv_cpu_ms_p95=%.2f",
                visited_rooms, topo_calls, topo_wall_ms_p95, topo_cpu_ms_p95, topo_wall_ms_max,
                topo_cold_wall_ms_p95, topo_cold_cpu_ms_p95, topo_object_wall_ms_p95,
                topo_object_cpu_ms_p95, topo_cached_wall_ms_p95, opm_calls, opm_cpu_ms_p95);
  return buf;
}

std::string RoomProfile::line() const {
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "hybrid_profile: room=%d particles=%zu nav=%dx%d region_cells=%zu "
                "voxels=%ux%ux%u known_voxels=%zu object_voxels=%zu explored_columns=%zu "
                "camera_cells=%zu doorways=%d objects_same_grid=%d cpu_ms: snapshot=%.2f snapshot_other_object=%.2f "
                "region=%.2f opm_base=%.2f (eq511=%.2f) movement=%.2f object_part=%.2f",
                room, particles, nav_width, nav_height, region_cells, size_x, size_y, size_z,
                known_voxels, object_voxels, explored_columns, camera_cells, doorways,
                objects_same_grid, snapshot_ms, snapshot_object_ms, region_ms, base_ms, estimate_ms, movement_ms,
                object_ms);
  return buf;
}

std::vector<RoomProfile> profileRooms(MappingPipeline& pipeline, int object_id, int repeats) {
  namespace hm = hybrid_map;
  std::vector<RoomProfile> out;
  const int n = std::max(1, repeats);
  pipeline.inspectMapper([&](const hybrid_mapper::HybridMapper& mapper) {
    const hm::TopologicalMap& topo = mapper.topology();
    const hm::ObjectProbabilityOptions& po = mapper.options().probability;
    const hm::RoomAttributeOptions& ao = mapper.options().attributes;
    const hm::RoomObjectMatrix& kb_star = mapper.kbStar();
    for (const hm::Room& room : topo.rooms()) {
      if (!room.visited) continue;
      const mapping::RoomMapper* m = mapper.roomMapper(room.id);
      const auto snap = mapper.snapshot(room.id, object_id);
      RoomProfile p;
      p.room = room.id;
      p.particles = m->particleCount();
      p.nav_width = snap->navigation.width;
      p.nav_height = snap->navigation.height;
      p.size_x = snap->voxels.size_x, p.size_y = snap->voxels.size_y, p.size_z = snap->voxels.size_z;
      p.known_voxels = snap->occupancy.size();
      p.object_voxels = snap->object_map.size();
      p.doorways = static_cast<int>(room.doorways.size());
      std::vector<double> t_snap, t_snap_obj, t_region, t_base, t_est, t_move, t_obj;
      std::vector<hm::RoomDoorway> doorways;
      for (int d : room.doorways) doorways.push_back({d, topo.poseIn(d, room.id)});
      const int adjacent = topo.numAdjacentRooms(room.id);
      const int other_object = object_id == 0 ? 1 : 0;
      for (int k = 0; k < n; ++k) {
        double c0 = threadCpuMs();
        hybrid_mapper::SnapshotBounds bounds;
        const hm::RoomSnapshot rebuilt =
            hybrid_mapper::makeRoomSnapshot(*m, m->bestParticleIndex(), object_id, &bounds);
        t_snap.push_back(threadCpuMs() - c0);
        c0 = threadCpuMs();
        hm::RoomSnapshot copy;
        hybrid_mapper::snapshotForObject(rebuilt, bounds, *m, m->bestParticleIndex(),
                                         other_object, &copy);
        t_snap_obj.push_back(threadCpuMs() - c0);
        c0 = threadCpuMs();
        const hm::RoomRegion region = hm::computeRoomRegion(*snap, po);
        t_region.push_back(threadCpuMs() - c0);
        c0 = threadCpuMs();
        const hm::ObjectProbabilityBase base = hm::computeObjectProbabilityBase(*snap, region, po);
        t_base.push_back(threadCpuMs() - c0);
        c0 = threadCpuMs();
        const hm::RoomMovement movement = hm::computeMovementTimes(*snap, region, doorways, ao);
        t_move.push_back(threadCpuMs() - c0);
        c0 = threadCpuMs();
        const hm::ObjectProbabilityMap opm =
            hm::objectProbabilityMapFromBase(base, *snap, kb_star, object_id, po);
        const hm::RoomAttributes a = hm::computeRoomAttributes(
            opm, movement, room.id, room.explored, adjacent, kb_star, object_id, ao);
        t_obj.push_back(threadCpuMs() - c0);
        // the Eq. 5.11 estimate alone, on the same inputs as in the base (every explored
        // column the camera did not see)
        {
          const hm::VoxelGridGeometry& g = snap->voxels;
          const slam::TernaryMap& nav = snap->navigation;
          const std::size_t ncol = g.numColumns();
          std::vector<std::uint8_t> cam(ncol, 0), want(ncol, 0);
          std::vector<float> rt(ncol * hm::kNumRoomTypes, 0.0f);
          for (std::uint32_t y = 0; y < g.size_y; ++y)
            for (std::uint32_t x = 0; x < g.size_x; ++x) {
              const std::size_t col = static_cast<std::size_t>(y) * g.size_x + x;
              if (!base.explored_columns[col] || nav.resolution <= 0) continue;
              int ix = 0, iy = 0;
              hm::cellCoordinate(g.origin_x + (x + 0.5) * g.resolution, nav.origin_x, nav.resolution, &ix);
              hm::cellCoordinate(g.origin_y + (y + 0.5) * g.resolution, nav.origin_y, nav.resolution, &iy);
              const std::size_t c = static_cast<std::size_t>(iy) * nav.width + ix;
              if (!snap->camera_seen.empty() && snap->camera_seen[c]) {
                cam[col] = 1;
                std::copy_n(&snap->room_types[c * hm::kNumRoomTypes], hm::kNumRoomTypes,
                            &rt[col * hm::kNumRoomTypes]);
              } else {
                want[col] = 1;
              }
            }
          c0 = threadCpuMs();
          hm::estimateRoomTypes(static_cast<int>(g.size_x), static_cast<int>(g.size_y), rt, cam,
                                base.average_room_type, po.gaussian_sigma / g.resolution, want);
          t_est.push_back(threadCpuMs() - c0);
        }
        if (k == 0) {
          for (int o = 0; o < hm::kNumObjects; ++o) {
            hm::RoomSnapshot tmp;
            p.objects_same_grid += hybrid_mapper::snapshotForObject(
                rebuilt, bounds, *m, m->bestParticleIndex(), o, &tmp) ? 1 : 0;
          }
          p.region_cells = region.num_cells;
          p.explored_columns = base.num_explored_columns;
          p.camera_cells = base.camera_cells;
        }
        (void)a;
      }
      p.snapshot_ms = percentile(t_snap, 50);
      p.snapshot_object_ms = percentile(t_snap_obj, 50);
      p.region_ms = percentile(t_region, 50);
      p.base_ms = percentile(t_base, 50);
      p.estimate_ms = percentile(t_est, 50);
      p.movement_ms = percentile(t_move, 50);
      p.object_ms = percentile(t_obj, 50);
      out.push_back(p);
    }
  });
  return out;
}

int writeRoomFigureData(MappingPipeline& pipeline, const std::string& dir,
                        const std::vector<int>& objects) {
  namespace hm = hybrid_map;
  if (objects.empty()) throw std::invalid_argument("room figure data: no object");
  // the TopologicalMap answers first (they take the mapping lock themselves)
  std::vector<active_object_search::TopologicalMap::Response> answers;
  for (int o : objects) {
    answers.push_back(pipeline.answerTopologicalMap(o));
    if (!answers.back().ok)
      throw std::runtime_error("room figure data: TopologicalMap for object " +
                               std::to_string(o) + " refused: " + answers.back().message);
  }
  int written = 0;
  std::string error;
  ::mkdir(dir.c_str(), 0755);
  pipeline.inspectMapper([&](const hybrid_mapper::HybridMapper& mapper) {
    try {
      const hm::TopologicalMap& topo = mapper.topology();
      const hm::ObjectProbabilityOptions& po = mapper.options().probability;
      for (const hm::Room& room : topo.rooms()) {
        if (!room.visited) continue;
        const std::string rd = dir + "/room_" + std::to_string(room.id);
        ::mkdir(rd.c_str(), 0755);
        const auto snap = mapper.snapshot(room.id, objects.front());
        const hm::RoomRegion region = hm::computeRoomRegion(*snap, po);
        const slam::TernaryMap& nav = snap->navigation;
        const std::size_t H = static_cast<std::size_t>(nav.height);
        const std::size_t W = static_cast<std::size_t>(nav.width);
        writePgm(rd + "/navigation_map.pgm", nav);
        writeMapYaml(rd + "/navigation_map.yaml", "navigation_map.pgm", nav);
        writeNpy(rd + "/region.npy", region.in_room, {H, W});
        std::vector<std::uint8_t> best(H * W, 255);
        for (std::size_t c = 0; c < H * W && !snap->camera_seen.empty(); ++c) {
          if (!snap->camera_seen[c]) continue;
          const float* p = &snap->room_types[c * hm::kNumRoomTypes];
          best[c] = static_cast<std::uint8_t>(std::max_element(p, p + hm::kNumRoomTypes) - p);
        }
        writeNpy(rd + "/room_type_best.npy", best, {H, W});
        std::string y = "# per-room data of the Object-Probability-Map figures (hybrid_report.h)\n";
        char buf[512];
        std::snprintf(buf, sizeof buf,
                      "room: %d\ncurrent: %s\nexplored: %s\nrobot_pose: [%.17g, %.17g, %.17g]\n"
                      "navigation: {resolution: %.17g, origin: [%.17g, %.17g], width: %d, "
                      "height: %d}\n",
                      room.id, room.id == topo.currentRoom() ? "true" : "false",
                      room.explored ? "true" : "false", snap->robot_pose.x, snap->robot_pose.y,
                      snap->robot_pose.theta, nav.resolution, nav.origin_x, nav.origin_y,
                      nav.width, nav.height);
        y += buf;
        y += "doorways:\n";
        for (const hm::SnapshotDoorway& d : snap->doorways) {
          const hm::Doorway& td = topo.doorway(d.id);
          const int other = td.room1 == room.id ? td.room2 : td.room1;
          std::snprintf(buf, sizeof buf,
                        "  - {id: %d, pose: [%.17g, %.17g, %.17g], other_room: %d}\n", d.id,
                        d.pose.x, d.pose.y, d.pose.theta, other);
          y += buf;
        }
        std::vector<hm::ObjectProbabilityMap> opms;
        for (int o : objects)
          opms.push_back(hm::computeObjectProbabilityMap(*mapper.snapshot(room.id, o), region,
                                                         mapper.kbStar(), o, po));
        y += "camera_cells: " + std::to_string(opms.front().camera_cells) + "\n";
        y += "explored_columns: " + std::to_string(opms.front().num_explored_columns) +
             "\ncandidate_columns: " + std::to_string(opms.front().num_candidate_columns) + "\n";
        y += "average_room_type: [";
        for (int r = 0; r < hm::kNumRoomTypes; ++r) {
          std::snprintf(buf, sizeof buf, "%s%.9g", r ? ", " : "",
                        opms.front().average_room_type[static_cast<std::size_t>(r)]);
          y += buf;
        }
        y += "]\nobjects:\n";
        for (std::size_t k = 0; k < objects.size(); ++k) {
          const int o = objects[k];
          const hm::ObjectProbabilityMap& opm = opms[k];
          const std::string name = "opm_" + std::to_string(o) + ".npy";
          writeNpy(rd + "/" + name, opm.data_2d,
                   {static_cast<std::size_t>(opm.geometry.size_y),
                    static_cast<std::size_t>(opm.geometry.size_x)});
          const auto& ra = answers[k].rooms[static_cast<std::size_t>(room.id)];
          std::snprintf(buf, sizeof buf,
                        "  - {id: %d, file: %s, object_probability: %.17g, search_time: %.17g, "
                        "expected_search_time: %.17g, voxels: {resolution: %.17g, origin: "
                        "[%.17g, %.17g, %.17g], size: [%u, %u, %u]}}\n",
                        o, name.c_str(), ra.object_probability, ra.search_time,
                        ra.expected_search_time, opm.geometry.resolution, opm.geometry.origin_x,
                        opm.geometry.origin_y, opm.geometry.origin_z, opm.geometry.size_x,
                        opm.geometry.size_y, opm.geometry.size_z);
          y += buf;
        }
        writeFileAtomic(rd + "/room.yaml", y);
        ++written;
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
  });
  if (!error.empty()) throw std::runtime_error("room figure data: " + error);
  return written;
}

HybridReport hybridReport(MappingPipeline& pipeline, const sensor_msgs::LaserScan& first_scan,
                          const tf2::BufferCore& tf, const std::string& dir, int object_id,
                          int repeats) {
  if (!pipeline.initialized()) throw std::runtime_error("hybrid report: no scan was processed");
  HybridReport r;
  pipeline.takeRoomTransitions();  // roomSwitches() counts the transitions taken
  r.switches = pipeline.roomSwitches();
  const int n = std::max(1, repeats);
  active_object_search::TopologicalMap::Response topo;
  std::vector<double> wall, cpu;
  auto call = [&](int object) {
    const double w0 = wallMs(), c0 = threadCpuMs();
    auto res = pipeline.answerTopologicalMap(object);
    wall.push_back(wallMs() - w0);
    cpu.push_back(threadCpuMs() - c0);
    if (!res.ok) throw std::runtime_error("hybrid report: TopologicalMap refused: " + res.message);
    return res;
  };
  // cold: every room recomputed (a new map)
  for (int k = 0; k < n; ++k) {
    pipeline.clearAnswerCache();
    topo = call(object_id);
  }
  r.topo_cold_wall_ms_p95 = percentile(wall, 95);
  r.topo_cold_cpu_ms_p95 = percentile(cpu, 95);
  wall.clear(), cpu.clear();
  // changed: the current room's maps changed before each call (the node after the tour)
  for (int k = 0; k < n; ++k) {
    pipeline.markCurrentRoomChanged();
    topo = call(object_id);
  }
  r.topo_calls = wall.size();
  r.topo_wall_ms_max = *std::max_element(wall.begin(), wall.end());
  r.topo_wall_ms_p95 = percentile(wall, 95);
  r.topo_cpu_ms_p95 = percentile(cpu, 95);
  wall.clear(), cpu.clear();
  // new object: another object each call, the maps unchanged
  for (int k = 0, o = 0; k < n; ++k, ++o) {
    if (o == object_id) ++o;
    call(o % hybrid_map::kNumObjects);
  }
  r.topo_object_wall_ms_p95 = percentile(wall, 95);
  r.topo_object_cpu_ms_p95 = percentile(cpu, 95);
  wall.clear(), cpu.clear();
  // cached: the same map and object again
  for (int k = 0; k < n; ++k) topo = call(object_id);
  r.topo_cached_wall_ms_p95 = percentile(wall, 95);
  r.rooms = static_cast<int>(topo.rooms.size());
  r.doorways = static_cast<int>(topo.doorways.size());
  wall.clear();
  cpu.clear();
  for (const auto& room : topo.rooms) {
    if (!room.visited) continue;
    ++r.visited_rooms;
    for (int k = 0; k < n; ++k) {
      pipeline.clearAnswerCache();
      const double w0 = wallMs(), c0 = threadCpuMs();
      const auto opm = pipeline.answerObjectProbabilityMap(room.id, object_id);
      wall.push_back(wallMs() - w0);
      cpu.push_back(threadCpuMs() - c0);
      if (!opm.ok)
        throw std::runtime_error("hybrid report: ObjectProbabilityMap of room " +
                                 std::to_string(room.id) + " refused: " + opm.message);
    }
  }
  r.opm_calls = wall.size();
  r.opm_wall_ms_p95 = percentile(wall, 95);
  r.opm_cpu_ms_p95 = percentile(cpu, 95);
  // save, load into a fresh pipeline (set up by a first scan, as loadMap needs), compare
  try {
    pipeline.saveMap(dir);
    MappingPipeline fresh(pipeline.options());
    if (!fresh.handleScan(first_scan, tf))
      throw std::runtime_error("the fresh pipeline did not take the first scan");
    fresh.loadMap(dir);
    r.difference = topologicalMapDifference(topo, fresh.answerTopologicalMap(object_id));
  } catch (const std::exception& e) {
    r.difference = std::string("save + load failed: ") + e.what();
  }
  r.save_load_identical = r.difference.empty();
  return r;
}

}  // namespace mapping
}  // namespace aos
