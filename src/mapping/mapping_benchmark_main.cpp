// mapping_benchmark_core: the cost of the semantic room maps (issue 11 item 2). Drives a
// RoomMapper through an analytic room (walls, floor, a table top) with the simulator's
// sensor rates (LIDAR 10 Hz, camera cloud 5 Hz, a VisionResult per cloud) on one thread and
// prints the time per cloud per particle, per vision result per particle, the points and
// cells involved, and the real-time factor, ending with one key=value line.
//
//   mapping_benchmark_core [--particles N] [--seconds S] [--leaf M] [--max-points N]
//                          [--cloud-interval S] [--vision-interval S] [--kb FILE] [--seed S]
// Defaults are the node's (config/mapping.yaml, mapping_node section): 10 particles, 0.1 m
// leaf, 500 points, clouds and vision results at most every 0.4 s.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include <sys/resource.h>
#include <time.h>

#include "active_object_search/mapping/cloud_preparation.h"
#include "active_object_search/mapping/room_mapper.h"

using namespace aos;
using namespace aos::mapping;

namespace {

struct Box {
  double x0, y0, z0, x1, y1, z1;
};
const Box kRoom{-2.0, -2.0, 0.0, 4.0, 3.0, 2.5};
const Box kTable{1.5, -0.4, 0.71, 2.3, 0.4, 0.75};
const Box kShelf{-1.6, 2.4, 0.0, -0.6, 3.0, 1.8};

// distance along a ray to a box (inside: to its exit; outside: to its entry), inf if missed
double rayBox(const Point3& o, const Point3& d, const Box& b, bool inside) {
  double tmin = -std::numeric_limits<double>::infinity(), tmax = -tmin;
  const double oo[3] = {o.x, o.y, o.z}, dd[3] = {d.x, d.y, d.z};
  const double lo[3] = {b.x0, b.y0, b.z0}, hi[3] = {b.x1, b.y1, b.z1};
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(dd[k]) < 1e-12) {
      if (oo[k] < lo[k] || oo[k] > hi[k]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = (lo[k] - oo[k]) / dd[k], c = (hi[k] - oo[k]) / dd[k];
    if (a > c) std::swap(a, c);
    tmin = std::max(tmin, a);
    tmax = std::min(tmax, c);
  }
  if (tmin > tmax) return std::numeric_limits<double>::infinity();
  if (inside) return tmax;
  return tmin > 0 ? tmin : std::numeric_limits<double>::infinity();
}

double castWorld(const Point3& o, const Point3& d) {
  return std::min({rayBox(o, d, kRoom, true), rayBox(o, d, kTable, false),
                   rayBox(o, d, kShelf, false)});
}

slam::RangeScan scanAt(const slam::Pose2& p, int beams = 667) {
  slam::RangeScan s;
  s.angle_min = -120.0 * M_PI / 180.0 + 0.5 * 0.36 * M_PI / 180.0;
  s.angle_increment = 0.36 * M_PI / 180.0;
  for (int i = 0; i < beams; ++i) {
    const double a = p.theta + s.angle_min + i * s.angle_increment;
    const double r = castWorld({p.x, p.y, 0.15}, {std::cos(a), std::sin(a), 0.0});
    s.ranges.push_back(r > 4.0 ? 3.99 : r);
  }
  return s;
}

// the main camera (config/simulator.yaml): 160 x 120, 58 x 45 deg, 1.0 m up, 7.5 deg down
Rigid3 baseFromCamera() {
  const double pitch = 7.5 * M_PI / 180.0, c = std::cos(pitch), s = std::sin(pitch);
  Rigid3 link;
  link.r = {c, 0, s, 0, 1, 0, -s, 0, c};
  link.t = {0.0, 0.0, 1.0};
  Rigid3 optical;  // z forward, x right, y down
  optical.r = {0, 0, 1, -1, 0, 0, 0, -1, 0};
  return link * optical;
}

std::vector<Point3> cloudAt(const slam::Pose2& p, const Rigid3& base_from_camera,
                            std::mt19937& rng) {
  const int w = 160, h = 120;
  const double fx = (w / 2.0) / std::tan(29.0 * M_PI / 180.0),
               fy = (h / 2.0) / std::tan(22.5 * M_PI / 180.0);
  const Rigid3 world_from_camera = fromPose2(p) * base_from_camera;
  const Point3 o{world_from_camera.t[0], world_from_camera.t[1], world_from_camera.t[2]};
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<Point3> cloud;
  cloud.reserve(w * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Point3 dc{(u + 0.5 - w / 2.0) / fx, (v + 0.5 - h / 2.0) / fy, 1.0};
      const Point3 dw = world_from_camera.rotate(dc);
      const double t = castWorld(o, dw);  // depth z = t because dc.z = 1
      if (!(t >= 0.55 && t <= 3.5)) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        cloud.push_back({nan, nan, nan});
        continue;
      }
      const double z = t + 0.0015 * t * t * noise(rng);
      cloud.push_back({dc.x * z, dc.y * z, z});
    }
  return cloud;
}

double peakRssMb() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

}  // namespace

int main(int argc, char** argv) {
  int particles = 10;
  double seconds = 60.0;
  MappingOptions o;
  o.particles = particles;
  std::string kb = "data/kb/room_type_sensor_model.csv";
  int seed = 1;
  double cloud_interval = 0.4, vision_interval = 0.4;
  o.octo.max_points = 500;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--particles") particles = std::atoi(v.c_str());
    else if (a == "--seconds") seconds = std::atof(v.c_str());
    else if (a == "--leaf") o.octo.downsample_leaf = std::atof(v.c_str());
    else if (a == "--max-points") o.octo.max_points = std::atoi(v.c_str());
    else if (a == "--kb") kb = v;
    else if (a == "--cloud-interval") cloud_interval = std::atof(v.c_str());
    else if (a == "--vision-interval") vision_interval = std::atof(v.c_str());
    else if (a == "--seed") seed = std::atoi(v.c_str());
    else {
      std::fprintf(stderr, "unknown option %s\n", a.c_str());
      return 2;
    }
  }
  o.particles = particles;
  slam::SlamOptions so;  // slam_gmapping defaults as slam_node uses them
  so.matcher.max_range = 3.99;
  so.matcher.max_urange = 3.99;
  so.matcher.laser_pose = {0.0, 0.0, 0.0};
  so.seed = static_cast<std::uint64_t>(seed);
  RoomMapper mapper(o, so, std::make_shared<RoomTypeSensorModel>(loadRoomTypeSensorModel(kb)));
  const Rigid3 base_from_camera = baseFromCamera();
  ParticleMaps probe = mapper.maps(0);
  std::mt19937 rng(static_cast<unsigned>(seed));
  // CPU time of this thread: the figures say what one core needs, whatever else runs
  struct clock {
    static double now() {
      timespec ts;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
      return ts.tv_sec + 1e-9 * ts.tv_nsec;
    }
  };
  double t_scan = 0, t_prep = 0, t_cloud = 0, t_vision = 0, t_nav = 0, t_obj = 0, t_rt = 0;
  std::size_t scans = 0, processed = 0, clouds = 0, visions = 0, input_pts = 0, kept = 0,
              occ_cells = 0, free_cells = 0, vision_cells = 0, copies = 0;
  auto secs = [](double a, double b) { return b - a; };
  // a loop around the table: 0.2 m/s, turning 0.15 rad/s
  slam::Pose2 pose{0.0, -1.2, 0.0};
  double last_cloud = -1e9, last_vision = -1e9;
  const double dt = 0.1;
  const int steps = static_cast<int>(seconds / dt);
  for (int k = 0; k <= steps; ++k) {
    const double stamp = k * dt;
    if (k > 0) pose = slam::compose(pose, {0.2 * dt, 0.0, 0.15 * dt});
    const slam::Pose2 odom = pose;  // noiseless odometry: SLAM cost is not what is measured
    auto a = clock::now();
    processed += mapper.addScan(scanAt(pose), odom, stamp, k);
    auto b = clock::now();
    t_scan += secs(a, b);
    ++scans;
    if (k % 2 != 0) continue;  // camera 5 Hz
    const std::vector<Point3> cloud = cloudAt(pose, base_from_camera, rng);
    const bool do_cloud = stamp - last_cloud >= cloud_interval - 1e-9;
    const bool do_vision = stamp - last_vision >= vision_interval - 1e-9;
    if (do_cloud) last_cloud = stamp;
    if (do_vision) last_vision = stamp;
    if (do_cloud) {
      a = clock::now();
      const PreparedCloud pc = prepareCloud(cloud, base_from_camera, o.octo);
      b = clock::now();
      const CloudUpdateStats cs = mapper.processCloud(pc, stamp, odom);
      auto c = clock::now();
      t_prep += secs(a, b);
      t_cloud += secs(b, c);
      ++clouds;
      input_pts += pc.input_points - pc.invalid_points;
      kept += pc.kept_points;
      occ_cells += cs.occupied_cells;
      free_cells += cs.free_cells;
      copies += cs.trees_copied;
    }
    if (k % 10 == 0) {  // the navigation map of the best particle, 1 Hz
      a = clock::now();
      const auto nav = mapper.navigationMap(mapper.bestParticleIndex());
      b = clock::now();
      t_nav += secs(a, b);
      (void)nav;
    }
    if (!do_vision) continue;
    // a VisionResult per cloud: 1000 samples of valid pixels, the table top carrying a class
    VisionInput vi;
    vi.base_from_camera = base_from_camera;
    std::uniform_int_distribution<std::size_t> pick(0, cloud.size() - 1);
    for (int s = 0; s < 4000 && vi.positions.size() < 1000; ++s) {
      const Point3& q = cloud[pick(rng)];
      if (!finite(q)) continue;
      const Point3 qb = base_from_camera.apply(q);
      vi.positions.push_back(qb);
      std::vector<float> pr(kObjectClasses, 0.0f);
      const Point3 w = fromPose2(pose).apply(qb);
      if (w.z > 0.7 && w.z < 0.8) pr[44] = 0.6f;  // something on the table
      vi.probabilities.insert(vi.probabilities.end(), pr.begin(), pr.end());
    }
    vi.room_type_probabilities.assign(kRoomTypes, 0.2 / 59);
    vi.room_type_probabilities[38] = 0.8;
    a = clock::now();
    vision_cells += mapper.processVision(vi, stamp, odom);
    b = clock::now();
    t_vision += secs(a, b);
    {  // the two halves of a vision update, on a probe map of its own (never shared)
      ParticleMaps& copy = probe;
      ObjectSamples os;
      os.probabilities = vi.probabilities;
      for (const Point3& q : vi.positions) os.positions.push_back(fromPose2(pose).apply(q));
      const double c0 = clock::now();
      copy.objects.updateMaps(os);
      const double c1 = clock::now();
      copy.room_types.updateMaps(vi.room_type_probabilities, {pose.x, pose.y, pose.theta});
      const double c2 = clock::now();
      t_obj += c1 - c0;
      t_rt += c2 - c1;
    }
    ++visions;
  }
  const double wall = t_scan + t_prep + t_cloud + t_vision + t_nav;
  const double sim = steps * dt;
  const auto& best = mapper.maps(mapper.bestParticleIndex());
  std::printf("sensor stream: %.0f s, %zu scans (%zu processed, %zu resamplings), %zu clouds, "
              "%zu vision results\n", sim, scans, processed, mapper.slam().resamplings(), clouds, visions);
  std::printf("cloud: %.0f valid points, %.0f after downsampling (leaf %.2f m, cap %d), "
              "%.0f occupied + %.0f free voxels per particle update, %zu tree copies\n",
              double(input_pts) / clouds, double(kept) / clouds, o.octo.downsample_leaf,
              o.octo.max_points, double(occ_cells) / clouds / particles,
              double(free_cells) / clouds / particles, copies);
  std::printf("best particle: %zu octree leaves, %.1f MB octree, %zu object-map cells\n",
              best.octo.leafCount(), best.octo.memoryUsage() / 1e6, best.objects.touchedCells());
  std::printf("CPU time (one thread): scans %.2f s, cloud preparation %.2f s, 3D update %.2f s, vision %.2f s, "
              "navigation map %.2f s\n", t_scan, t_prep, t_cloud, t_vision, t_nav);
  std::printf("vision parts (an unshared map): object maps %.3f ms, room-type map %.3f ms\n",
              1e3 * t_obj / visions, 1e3 * t_rt / visions);
  std::printf("particles=%d cloud_ms_per_particle=%.3f vision_ms_per_particle=%.3f "
              "scan_ms=%.2f points_per_cloud=%.0f realtime_factor=%.2f peak_rss_mb=%.0f\n",
              particles, 1e3 * t_cloud / clouds / particles, 1e3 * t_vision / visions / particles,
              1e3 * t_scan / scans, double(kept) / clouds, sim / wall, peakRssMb());
  return 0;
}
