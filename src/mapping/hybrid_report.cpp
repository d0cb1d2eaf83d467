#include "hybrid_report.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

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
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "hybrid_map: visited_rooms=%d topo_calls=%zu topo_srv_cpu_ms_p95=%.2f "
                "topo_srv_ms_max=%.2f topo_srv_cached_ms_p95=%.2f opm_calls=%zu "
                "opm_srv_cpu_ms_p95=%.2f",
                visited_rooms, topo_calls, topo_cpu_ms_p95, topo_wall_ms_max,
                topo_cached_wall_ms_p95, opm_calls, opm_cpu_ms_p95);
  return buf;
}

HybridReport hybridReport(MappingPipeline& pipeline, const sensor_msgs::LaserScan& first_scan,
                          const tf2::BufferCore& tf, const std::string& dir, int object_id,
                          int repeats) {
  if (!pipeline.initialized()) throw std::runtime_error("hybrid report: no scan was processed");
  HybridReport r;
  pipeline.takeRoomTransitions();  // roomSwitches() counts the transitions taken
  r.switches = pipeline.roomSwitches();
  const int n = std::max(1, repeats);
  std::vector<double> wall, cpu, cached;
  active_object_search::TopologicalMap::Response topo;
  // every room recomputed (the cache cleared before each call): the answer after a change
  // of every room's maps; then the same map again (every room from the cache)
  for (int k = 0; k < 2 * n; ++k) {
    if (k < n) pipeline.clearAnswerCache();
    const double w0 = wallMs(), c0 = threadCpuMs();
    topo = pipeline.answerTopologicalMap(object_id);
    const double w = wallMs() - w0, c = threadCpuMs() - c0;
    if (!topo.ok) throw std::runtime_error("hybrid report: TopologicalMap refused: " + topo.message);
    if (k < n) {
      wall.push_back(w);
      cpu.push_back(c);
    } else {
      cached.push_back(w);
    }
  }
  r.topo_calls = wall.size();
  r.topo_wall_ms_max = *std::max_element(wall.begin(), wall.end());
  r.topo_wall_ms_p95 = percentile(wall, 95);
  r.topo_cpu_ms_p95 = percentile(cpu, 95);
  r.topo_cached_wall_ms_p95 = percentile(cached, 95);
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
