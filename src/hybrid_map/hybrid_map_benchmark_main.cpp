// Benchmark of the hybrid-map layer on home-sized rooms (docs/hybrid_map.md): times the
// room region, the Object-Probability-Map, the room attributes and the whole
// TopologicalMap answer (every room recomputed, then only the current one, as after a
// mapping update). Usage: hybrid_map_benchmark [--rooms N] [--cells W] [--repeats R]
// [--kb data/kb/kb.csv]. Ends with one key=value summary line.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "active_object_search/hybrid_map/knowledge_base.h"
#include "active_object_search/hybrid_map/object_probability_map.h"
#include "active_object_search/hybrid_map/room_attributes.h"
#include "active_object_search/hybrid_map/room_region.h"
#include "active_object_search/hybrid_map/topological_map_answer.h"

namespace hm = aos::hybrid_map;
using aos::slam::Pose2;

namespace {

// A square room of `cells` x `cells` navigation cells (0.05 m) with walls, furniture
// blocks, doorways in its walls, 70 % of it seen by the camera, a 2 m high 3D map.
hm::RoomSnapshot makeRoom(int id, int cells, const std::vector<Pose2>& doors, std::mt19937& rng) {
  hm::RoomSnapshot s;
  s.room_id = id;
  s.revision = 1;
  s.navigation.width = s.navigation.height = cells;
  s.navigation.resolution = 0.05;
  const std::size_t n = static_cast<std::size_t>(cells) * cells;
  s.navigation.data.assign(n, 0);
  auto set = [&](int x, int y, std::int8_t v) {
    if (x >= 0 && y >= 0 && x < cells && y < cells)
      s.navigation.data[static_cast<std::size_t>(y) * cells + x] = v;
  };
  for (int i = 0; i < cells; ++i) {
    set(i, 0, 100);
    set(i, cells - 1, 100);
    set(0, i, 100);
    set(cells - 1, i, 100);
  }
  std::uniform_int_distribution<int> pos(10, cells - 30);
  for (int b = 0; b < 12; ++b) {  // furniture
    const int x0 = pos(rng), y0 = pos(rng);
    for (int y = y0; y < y0 + 16; ++y)
      for (int x = x0; x < x0 + 16; ++x) set(x, y, 100);
  }
  for (const Pose2& d : doors) {  // openings of 0.9 m in the walls
    const int cx = static_cast<int>(d.x / 0.05), cy = static_cast<int>(d.y / 0.05);
    for (int k = -9; k <= 9; ++k) {
      if (std::fabs(std::cos(d.theta)) > 0.5) set(cx, cy + k, 0); else set(cx + k, cy, 0);
    }
    s.doorways.push_back({static_cast<int>(s.doorways.size()), d});
  }
  s.camera_seen.assign(n, 0);
  s.room_types.assign(n * hm::kNumRoomTypes, 0.0f);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    if ((i % cells) > static_cast<std::size_t>(cells * 0.7)) continue;
    s.camera_seen[i] = 1;
    float sum = 0.0f;
    for (int r = 0; r < hm::kNumRoomTypes; ++r) sum += (s.room_types[i * 60 + r] = u(rng));
    for (int r = 0; r < hm::kNumRoomTypes; ++r) s.room_types[i * 60 + r] /= sum;
  }
  s.voxels.resolution = 0.1;
  s.voxels.size_x = s.voxels.size_y = static_cast<std::uint32_t>(cells / 2);
  s.voxels.size_z = 20;
  for (std::uint32_t y = 0; y < s.voxels.size_y; ++y)
    for (std::uint32_t x = 0; x < s.voxels.size_x; ++x) {
      const std::int8_t nav = s.navigation.data[static_cast<std::size_t>(2 * y) * cells + 2 * x];
      for (std::uint32_t z = 0; z < s.voxels.size_z; ++z) {
        if (z == 0) { s.occupancy.push_back({s.voxels.index(x, y, z), 0.2f, true, 3}); continue; }
        if (nav == 100 && z < 8) s.occupancy.push_back({s.voxels.index(x, y, z), 0.8f, false, 5});
        else if ((x + y + z) % 3 == 0) s.occupancy.push_back({s.voxels.index(x, y, z), 0.3f, false, 2});
      }
      if (nav == 100 && u(rng) < 0.2f) s.object_map.push_back({s.voxels.index(x, y, 3), u(rng)});
    }
  s.object_id = 25;
  s.robot_pose = Pose2{cells * 0.05 / 2, cells * 0.05 / 2 + 0.3, 0.0};
  return s;
}

double ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

// CPU time of this thread [ms]: on a loaded machine wall time overstates the cost.
double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::ceil(q * v.size()) - 1))];
}

}  // namespace

int main(int argc, char** argv) {
  int rooms = 4, cells = 200, repeats = 20;
  std::string kb_path = std::string(AOS_SOURCE_DIR) + "/data/kb/kb.csv";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--rooms")) rooms = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--cells")) cells = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--kb")) kb_path = argv[i + 1];
    else { std::fprintf(stderr, "unknown option %s\n", argv[i]); return 2; }
  }
  if (rooms < 1 || cells < 60 || repeats < 1) {
    std::fprintf(stderr, "need --rooms >= 1, --cells >= 60, --repeats >= 1\n");
    return 2;
  }
  const hm::RoomObjectMatrix kb_star = hm::kbStar(hm::loadRoomObjectCsv(kb_path), 400.0);
  const hm::ObjectProbabilityOptions po;
  const hm::RoomAttributeOptions ao;
  std::mt19937 rng(7);
  // A chain of rooms: room i's doorway to room i+1 in its right wall (facing +x), the one
  // back from i+1 in that room's left wall.
  const double side = cells * 0.05;
  hm::TopologicalMap map;
  std::vector<std::vector<Pose2>> doors(static_cast<std::size_t>(rooms));
  for (int r = 0; r + 1 < rooms; ++r) {
    const Pose2 right{side - 0.025, side / 2, 0.0};
    map.addDoorway(r, right);
    doors[static_cast<std::size_t>(r)].push_back(right);
    map.setCurrentRoom(r + 1);
    const Pose2 left{0.025, side / 2, M_PI};
    map.updateDoorwayPose(r, r + 1, left);
    doors[static_cast<std::size_t>(r + 1)].push_back(left);
  }
  std::vector<hm::RoomSnapshot> snaps;
  for (int r = 0; r < rooms; ++r) snaps.push_back(makeRoom(r, cells, doors[static_cast<std::size_t>(r)], rng));
  std::vector<const hm::RoomSnapshot*> ptrs;
  for (const auto& s : snaps) ptrs.push_back(&s);

  std::vector<double> t_region, t_opm, t_attr, t_full, t_one, cpu_full, cpu_one;
  double p_r = 0.0;
  const auto& s0 = snaps.back();
  std::vector<hm::RoomDoorway> rd;
  for (const auto& d : s0.doorways) rd.push_back({d.id, d.pose});
  for (int k = 0; k < repeats; ++k) {
    const double t0 = cpuMs();
    const hm::RoomRegion region = hm::computeRoomRegion(s0, po);
    const double t1 = cpuMs();
    const hm::ObjectProbabilityMap opm = hm::computeObjectProbabilityMap(s0, region, kb_star, 25, po);
    const double t2 = cpuMs();
    const hm::RoomAttributes a =
        hm::computeRoomAttributes(s0, region, opm, false, 1, rd, kb_star, 25, ao);
    const double t3 = cpuMs();
    t_region.push_back(t1 - t0);
    t_opm.push_back(t2 - t1);
    t_attr.push_back(t3 - t2);
    p_r = a.object_probability;

    hm::AttributeCache cache;
    const double c4 = cpuMs();
    auto t4 = std::chrono::steady_clock::now();
    hm::answerTopologicalMap(map, ptrs, kb_star, 25, po, ao, &cache);
    auto t5 = std::chrono::steady_clock::now();
    const double c5 = cpuMs();
    ++snaps.back().revision;  // the current room changed, the others did not
    const double c6 = cpuMs();
    auto t6 = std::chrono::steady_clock::now();
    const hm::TopologicalMapAnswer ans = hm::answerTopologicalMap(map, ptrs, kb_star, 25, po, ao, &cache);
    auto t7 = std::chrono::steady_clock::now();
    cpu_full.push_back(c5 - c4);
    cpu_one.push_back(cpuMs() - c6);
    if (ans.rooms_recomputed != 1) { std::fprintf(stderr, "cache failed\n"); return 1; }
    t_full.push_back(ms(t5 - t4));
    t_one.push_back(ms(t7 - t6));
  }
  std::printf("room %d x %d cells (%.1f m square), voxels %u x %u x %u, %d rooms, %d repeats\n",
              cells, cells, side, s0.voxels.size_x, s0.voxels.size_y, s0.voxels.size_z, rooms,
              repeats);
  std::printf("region_cpu_ms p50 %.2f p95 %.2f\n", percentile(t_region, 0.5), percentile(t_region, 0.95));
  std::printf("opm_cpu_ms p50 %.2f p95 %.2f\n", percentile(t_opm, 0.5), percentile(t_opm, 0.95));
  std::printf("attributes_cpu_ms p50 %.2f p95 %.2f (P_r %.4f)\n", percentile(t_attr, 0.5),
              percentile(t_attr, 0.95), p_r);
  std::printf("topo_all_rooms_ms p50 %.2f p95 %.2f\n", percentile(t_full, 0.5), percentile(t_full, 0.95));
  std::printf("topo_one_changed_ms p50 %.2f p95 %.2f\n", percentile(t_one, 0.5), percentile(t_one, 0.95));
  std::printf("topo_all_rooms_cpu_ms p50 %.2f p95 %.2f\n", percentile(cpu_full, 0.5),
              percentile(cpu_full, 0.95));
  std::printf("topo_one_changed_cpu_ms p50 %.2f p95 %.2f\n", percentile(cpu_one, 0.5),
              percentile(cpu_one, 0.95));
  std::printf("rooms=%d cells=%d room_cpu_ms_p95=%.2f topo_all_ms_p95=%.2f topo_one_changed_ms_p95=%.2f "
              "topo_all_cpu_ms_p95=%.2f topo_one_changed_cpu_ms_p95=%.2f\n",
              rooms, cells,
              percentile(t_region, 0.95) + percentile(t_opm, 0.95) + percentile(t_attr, 0.95),
              percentile(t_full, 0.95), percentile(t_one, 0.95), percentile(cpu_full, 0.95),
              percentile(cpu_one, 0.95));
  return 0;
}
