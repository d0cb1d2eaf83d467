// slam_offline: runs the RBPF SLAM over a CARMEN log as fast as it can, and writes the
// best particle's trajectory (its processed scans, final "smoothed" poses), every scan's
// online pose estimate, and the final map. Used by scripts/slam_benchmark.
//
//   slam_offline --log LOG[.gz] [--seed S] [--trajectory FILE] [--online FILE]
//                [--map FILE.pgm] [--refined FILE] [--occ-thresh 0.25] [--angle-min-deg DEG]
//                [--angle-increment-deg DEG] [--initial-x X --initial-y Y --initial-theta T]
//                [--NAME VALUE ...]
// where NAME is a slam_gmapping parameter (particles, delta, maxUrange, srr, ...). The beam
// angles follow from the FLASER beam count (flaserBeamLayout: 180/181 beams 1 deg apart,
// 360/361 0.5 deg apart from -90 deg, ...); --angle-min-deg / --angle-increment-deg
// override them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>

#include "active_object_search/slam/carmen_log.h"
#include "active_object_search/slam/occupancy_map.h"
#include "active_object_search/slam/rbpf_slam.h"
#include "active_object_search/slam/slam_options.h"

namespace {

using aos::slam::Pose2;

void writePgm(const aos::slam::TernaryMap& m, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "P5\n# resolution " << m.resolution << " origin " << m.origin_x << " " << m.origin_y
    << "\n" << m.width << " " << m.height << "\n255\n";
  for (int y = m.height - 1; y >= 0; --y)  // PGM rows go top (north) down
    for (int x = 0; x < m.width; ++x) {
      const int v = m.data[static_cast<std::size_t>(y) * m.width + x];
      const unsigned char c = v < 0 ? 205 : (v == 100 ? 0 : 254);
      f.put(static_cast<char>(c));
    }
}

int run(int argc, char** argv) {
  std::string log, trajectory_path, online_path, map_path, refined_path;
  double refine_s = 0.0;
  double refine_sigma = -1.0;  // < 0: the filter's sigma
  double occ_thresh = 0.25;
  // NaN: the layout inferred from the beam count (flaserBeamLayout)
  double angle_increment_deg = std::numeric_limits<double>::quiet_NaN();
  double angle_min_deg = std::numeric_limits<double>::quiet_NaN();
  Pose2 initial;                      // map-frame pose of the first scan
  aos::slam::SlamOptions options;
  // The Intel log's SICK reports 81.83 m for "no return": readings above maxRange are
  // ignored; maxUrange (slam_gmapping default 80) bounds what a beam may clear.
  options.matcher.max_range = 81.0;
  options.matcher.max_urange = 80.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || i + 1 >= argc)
      throw std::invalid_argument("expected --name value pairs, got '" + a + "'");
    const std::string v = argv[++i];
    const std::string name = a.substr(2);
    if (name == "log") log = v;
    else if (name == "trajectory") trajectory_path = v;
    else if (name == "online") online_path = v;
    else if (name == "map") map_path = v;
    else if (name == "refined") refined_path = v;
    else if (name == "refine-sigma") refine_sigma = std::stod(v);
    else if (name == "occ-thresh") occ_thresh = std::stod(v);
    else if (name == "angle-increment-deg") angle_increment_deg = std::stod(v);
    else if (name == "angle-min-deg") angle_min_deg = std::stod(v);
    else if (name == "initial-x") initial.x = std::stod(v);
    else if (name == "initial-y") initial.y = std::stod(v);
    else if (name == "initial-theta") initial.theta = std::stod(v);
    else if (name == "seed") options.seed = std::stoull(v);
    else aos::slam::setSlamOption(&options, name, std::stod(v));
  }
  if (log.empty()) throw std::invalid_argument("--log is required");

  const auto t_read = std::chrono::steady_clock::now();
  std::vector<aos::slam::CarmenScan> scans = aos::slam::readCarmenLog(log);
  const double read_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_read).count();
  if (scans.empty()) throw std::runtime_error("no FLASER lines in " + log);
  const std::size_t beams = scans.front().scan.ranges.size();
  for (const auto& s : scans)
    if (s.scan.ranges.size() != beams)
      throw std::runtime_error(log + ": a FLASER line has " + std::to_string(s.scan.ranges.size()) +
                               " beams, the first had " + std::to_string(beams));
  if (!(std::isnan(angle_increment_deg) || angle_increment_deg > 0.0) ||
      !(std::isnan(angle_min_deg) || std::isfinite(angle_min_deg)))
    throw std::invalid_argument("--angle-increment-deg must be > 0 and --angle-min-deg finite");
  const aos::slam::FlaserBeamLayout layout = aos::slam::flaserBeamLayout(beams);
  const double angle_min =
      std::isnan(angle_min_deg) ? layout.angle_min : angle_min_deg * M_PI / 180.0;
  const double angle_increment = std::isnan(angle_increment_deg)
                                     ? layout.angle_increment
                                     : angle_increment_deg * M_PI / 180.0;
  if (!layout.known && (std::isnan(angle_min_deg) || std::isnan(angle_increment_deg)))
    std::cerr << "slam_offline: warning: " << beams << " beams is no known FLASER layout; "
              << "assumed 180 deg from -90 deg (" << angle_increment * 180.0 / M_PI
              << " deg apart); pass --angle-min-deg and --angle-increment-deg if that is wrong"
              << std::endl;
  for (auto& s : scans) {
    s.scan.angle_min = angle_min;
    s.scan.angle_increment = angle_increment;
  }

  std::vector<Pose2> online(scans.size());
  std::vector<char> processed(scans.size(), 0);
  aos::slam::RbpfSlam slam(options, initial);
  Pose2 map_to_odom;
  std::size_t last_best = 0, best_switches = 0;
  const std::clock_t c0 = std::clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < scans.size(); ++i) {
    processed[i] = slam.addScan(scans[i].scan, scans[i].odometry, scans[i].stamp,
                                static_cast<std::int64_t>(i));
    // What slam_node publishes: map -> odom of the best particle, updated at processed
    // scans, applied to the odometry.
    if (processed[i]) {
      const std::size_t b = slam.bestParticleIndex();
      // A change of best particle not explained by resampling moves map -> odom abruptly.
      const bool same = slam.resampledLastUpdate()
                            ? slam.lastResampleIndices()[b] == last_best
                            : b == last_best;
      if (!same && slam.processedScans() > 1) ++best_switches;
      last_best = b;
      map_to_odom = slam.mapToOdom(b);
    }
    online[i] = aos::slam::compose(map_to_odom, scans[i].odometry);
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;

  const std::size_t best = slam.bestParticleIndex();
  if (!trajectory_path.empty()) {
    std::ofstream f(trajectory_path);
    f.precision(10);
    for (const aos::slam::TrajectoryNode* n : slam.trajectory(best))
      f << n->scan_index << " " << n->stamp << " " << n->pose.x << " " << n->pose.y << " "
        << n->pose.theta << "\n";
  }
  if (!online_path.empty()) {
    std::ofstream f(online_path);
    f.precision(10);
    for (std::size_t i = 0; i < scans.size(); ++i)
      f << i << " " << scans[i].stamp << " " << online[i].x << " " << online[i].y << " "
        << online[i].theta << " " << static_cast<int>(processed[i]) << "\n";
  }
  if (!refined_path.empty()) {
    // Offline refinement (this package's addition, not GMapping's): every unprocessed scan,
    // started from the blended fill-in, is scan-matched against the best particle's final
    // re-registered map.
    const auto t_ref = std::chrono::steady_clock::now();
    const aos::slam::TiledGrid final_map = slam.renderTrajectoryMap(best);
    aos::slam::ScanMatcherOptions refine_options = slam.options().matcher;
    if (refine_sigma > 0.0) refine_options.sigma = refine_sigma;
    const aos::slam::ScanMatcher matcher(refine_options);
    const auto path = slam.trajectory(best);
    std::vector<Pose2> refined(scans.size());
    std::vector<double> motion(scans.size(), 0.0);  // update-trigger motion measure, summed
    for (std::size_t i = 1; i < scans.size(); ++i) {
      const Pose2 d = aos::slam::relative(scans[i - 1].odometry, scans[i].odometry);
      motion[i] = motion[i - 1] + std::hypot(d.x, d.y) / std::max(1e-9, options.linear_update) +
                  std::fabs(d.theta) / std::max(1e-9, options.angular_update);
    }
    std::size_t k = 0;  // path[k] is the last processed scan at or before i
    for (std::size_t i = 0; i < scans.size(); ++i) {
      while (k + 1 < path.size() && static_cast<std::size_t>(path[k + 1]->scan_index) <= i) ++k;
      const auto a = static_cast<std::size_t>(path[k]->scan_index);
      if (a == i) {
        refined[i] = path[k]->pose;
        continue;
      }
      Pose2 start = aos::slam::compose(path[k]->pose,
                                       aos::slam::relative(scans[a].odometry, scans[i].odometry));
      if (k + 1 < path.size()) {
        const auto b = static_cast<std::size_t>(path[k + 1]->scan_index);
        const Pose2 back = aos::slam::compose(
            path[k + 1]->pose, aos::slam::relative(scans[b].odometry, scans[i].odometry));
        const double span = motion[b] - motion[a];
        const double f = span > 1e-12 ? (motion[i] - motion[a]) / span
                                       : static_cast<double>(i - a) / static_cast<double>(b - a);
        start = {(1 - f) * start.x + f * back.x, (1 - f) * start.y + f * back.y,
                 aos::slam::wrapAngle(start.theta + f * aos::slam::wrapAngle(back.theta - start.theta))};
      }
      const aos::slam::PreparedScan ps = matcher.prepare(scans[i].scan, options.delta);
      const aos::slam::MatchResult m = matcher.optimize(final_map, start, ps);
      refined[i] = m.score > options.minimum_score ? m.pose : start;
    }
    std::ofstream f(refined_path);
    f.precision(10);
    for (std::size_t i = 0; i < scans.size(); ++i)
      f << i << " " << scans[i].stamp << " " << refined[i].x << " " << refined[i].y << " "
        << refined[i].theta << "\n";
    refine_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_ref).count();
  }
  if (!map_path.empty()) writePgm(aos::slam::toTernaryMap(slam.renderTrajectoryMap(best), occ_thresh), map_path);

  std::size_t tiles = 0, unique_tiles = 0;
  for (const auto& p : slam.particles()) {
    tiles += p.grid.tileCount();
    unique_tiles += p.grid.tileCount() - p.grid.sharedTileCount();
  }
  std::cout << "scans=" << scans.size() << " processed=" << slam.processedScans()
            << " resamplings=" << slam.resamplings() << " particles=" << options.particles
            << " read_s=" << read_s << " processing_wall_s=" << wall_s
            << " processing_cpu_s=" << cpu_s << " beams=" << beams
            << " angle_min_deg=" << angle_min * 180.0 / M_PI
            << " angle_increment_deg=" << angle_increment * 180.0 / M_PI << " refine_s=" << refine_s << " best_switches=" << best_switches << " tile_refs=" << tiles
            << " unshared_tile_refs=" << unique_tiles << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "slam_offline: " << e.what() << std::endl;
    return 2;
  }
}
