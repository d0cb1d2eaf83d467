// mapping_offline: the mapping node's pipeline driven from a bag as fast as it can run
// (cartographer's offline_node), writing the best particle's maps into a directory
// (docs/mapping.md). Messages wait, as behind the node's tf2_ros::MessageFilter, until
// odom -> base is known at their stamp; one thread processes everything in bag order.
//
//   mapping_offline --bag FILE --out DIR [--particles N] [--seed S] [--params YAML]
//                   [--detection-ranges YAML] [--hybrid-report K] [--save-map DIR]
//                   [--load-map DIR] [--rooms-out DIR [--rooms-objects ID,ID...]]
//
// --hybrid-report K: after the replay, the hybrid-map figures of issue 12 (hybrid_report.h):
// the TopologicalMap and, per visited room, the ObjectProbabilityMap of spoon (id 25)
// answered K times each and timed, a save + load into a fresh pipeline compared with the
// answer before; its line is printed last. Before it, one `hybrid_profile:` line per visited
// room: the sizes and the thread-CPU time of each stage of the answer (hybrid_report.h).
// --save-map DIR: after the replay, the whole hybrid map saved into DIR (saveMap).
// --load-map DIR: the bag is replayed only up to its first mapped scan, which sets the
// pipeline up; then DIR (a --save-map or ~save directory) is loaded and the replay stops:
// the output directory and --hybrid-report then describe the loaded map (profiling the
// services without replaying the bag).
// --rooms-out DIR: per visited room, the data of the Object-Probability-Map figures
// (hybrid_report.h writeRoomFigureData) for the objects of --rooms-objects (class ids,
// default 25 = spoon).
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/PoseArray.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "active_object_search/VisionResult.h"
#include "active_object_search/hybrid_map/map_io.h"
#include "hybrid_report.h"
#include "mapping_pipeline.h"

using namespace aos::mapping;

namespace {

double cpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double peakRssMb() {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

int usage(const std::string& why) {
  std::cerr << "mapping_offline: " << why
            << "\nusage: mapping_offline --bag FILE --out DIR [--particles N] [--seed S] "
               "[--params YAML] [--detection-ranges YAML] [--hybrid-report K] [--save-map DIR] "
               "[--load-map DIR] [--rooms-out DIR] [--rooms-objects ID,ID...]\n";
  return 2;
}

struct Pending {
  rosbag::MessageInstance msg;
  ros::Time stamp;
};

}  // namespace

int main(int argc, char** argv) {
  ros::Time::init();  // no master: the throttled log messages read the wall clock
  std::string bag_path, out, params, save_map, load_map, rooms_out;
  std::vector<int> rooms_objects;
  std::string ranges = std::string(AOS_SOURCE_DIR) + "/config/detection_ranges.yaml";
  int particles = -1, hybrid_repeats = 0;
  constexpr int kReportObject = 25;  // spoon (data/coco_classes.txt)
  long seed = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage("option " + a + " needs a value");
    const std::string v = argv[++i];
    try {
      if (a == "--bag") bag_path = v;
      else if (a == "--out") out = v;
      else if (a == "--params") params = v;
      else if (a == "--detection-ranges") ranges = v;
      else if (a == "--particles") particles = std::stoi(v);
      else if (a == "--seed") seed = std::stol(v);
      else if (a == "--hybrid-report") hybrid_repeats = std::stoi(v);
      else if (a == "--save-map") save_map = v;
      else if (a == "--load-map") load_map = v;
      else if (a == "--rooms-out") rooms_out = v;
      else if (a == "--rooms-objects") {
        std::size_t pos = 0;
        while (pos <= v.size()) {
          const std::size_t comma = std::min(v.find(',', pos), v.size());
          const int id = std::stoi(v.substr(pos, comma - pos));
          if (id < 0 || id > 60) return usage("--rooms-objects: class id outside 0..60: " + v);
          rooms_objects.push_back(id);
          pos = comma + 1;
        }
      }
      else return usage("unknown option " + a);
    } catch (const std::exception&) {
      return usage("bad value for " + a + ": " + v);
    }
  }
  if (bag_path.empty() || out.empty()) return usage("--bag and --out are required");
  if (hybrid_repeats < 0) return usage("--hybrid-report must be >= 0");
  MappingNodeOptions options;
  options.room_type_model = std::string(AOS_SOURCE_DIR) + "/data/kb/room_type_sensor_model.csv";
  std::unique_ptr<MappingPipeline> pipeline;
  try {
    applyYaml(readFlatYaml(std::string(AOS_SOURCE_DIR) + "/config/mapping.yaml"), &options);
    // per-class detection ranges (package addition to Eq. 5.5), as mapping.launch loads them
    const std::string classes = std::string(AOS_SOURCE_DIR) + "/data/coco_classes.txt";
    applyDetectionRangesYaml(readFlatYaml(ranges), classes, &options);
    if (!params.empty()) {
      const auto yaml = readFlatYaml(params);
      applyYaml(yaml, &options);
      applyDetectionRangesYaml(yaml, classes, &options);
    }
    if (particles != -1) setMappingOption(&options.mapping, "particles", particles);
    options.slam.seed = static_cast<std::uint64_t>(seed);
    pipeline = std::make_unique<MappingPipeline>(options);
  } catch (const std::exception& e) {
    std::cerr << "mapping_offline: bad parameters: " << e.what() << "\n";
    return 2;
  }
  rosbag::Bag bag;
  try {
    bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    std::cerr << "mapping_offline: cannot read bag " << bag_path << ": " << e.what() << "\n";
    return 1;
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const double cpu0 = cpuSeconds();
  tf2::BufferCore tf(ros::Duration(24 * 3600.0));
  std::deque<Pending> pending;
  double first = -1.0, last = -1.0;
  std::size_t skipped_topics = 0;
  std::optional<sensor_msgs::LaserScan> first_scan;  // sets up the pipeline a saved map loads into
  const std::string odom = options.odom_frame, base = options.base_frame;
  bool loaded = false;  // --load-map: loaded at the first mapped scan, the replay stops
  auto process = [&](const Pending& p) {
    if (loaded) return;
    if (auto m = p.msg.instantiate<sensor_msgs::LaserScan>()) {
      if (pipeline->handleScan(*m, tf) && !first_scan) {
        first_scan = *m;
        if (!load_map.empty()) {
          std::printf("%s\n", pipeline->loadMap(load_map).c_str());
          loaded = true;
          return;
        }
      }
      pipeline->takeRoomTransitions();  // as mapping_node does after a scan: counts the switch
    } else if (auto m = p.msg.instantiate<sensor_msgs::PointCloud2>()) {
      if (auto job = pipeline->prepareCloud(*m, tf)) pipeline->integrateCloud(*job);
    } else if (auto m = p.msg.instantiate<active_object_search::VisionResult>()) {
      pipeline->handleVision(*m, tf);
    } else if (auto m = p.msg.instantiate<geometry_msgs::PoseArray>()) {
      pipeline->handleDoorways(*m, tf);
    }
  };
  // ready: odom -> base known at the stamp, or tf has moved on by a second (the message
  // filter would have given up: the lookup fails and counts no_tf)
  auto flush = [&](bool all) {
    while (!pending.empty()) {
      const Pending& p = pending.front();
      bool ready = all;
      if (!ready) {
        std::string err;
        ready = tf.canTransform(odom, base, p.stamp, &err);
        if (!ready) {
          try {
            const ros::Time latest = tf.lookupTransform(odom, base, ros::Time(0)).header.stamp;
            ready = latest > p.stamp + ros::Duration(1.0);
          } catch (const tf2::TransformException&) {
          }
        }
      }
      if (!ready) break;
      process(p);
      pending.pop_front();
    }
  };
  try {
    rosbag::View view(bag);
    for (const rosbag::MessageInstance& m : view) {
      if (loaded) break;
      const std::string& topic = m.getTopic();
      if (topic == "/tf" || topic == "/tf_static") {
        auto t = m.instantiate<tf2_msgs::TFMessage>();
        if (!t) continue;
        for (const auto& tr : t->transforms) {
          try {
            tf.setTransform(tr, "bag", topic == "/tf_static");
          } catch (const std::exception&) {
            pipeline->drop("bad_tf");
          }
        }
        flush(false);
        continue;
      }
      ros::Time stamp;
      if (auto s = m.instantiate<sensor_msgs::LaserScan>()) stamp = s->header.stamp;
      else if (auto c = m.instantiate<sensor_msgs::PointCloud2>()) stamp = c->header.stamp;
      else if (auto v = m.instantiate<active_object_search::VisionResult>()) stamp = v->camera_pose_stamp;
      else if (auto d = m.instantiate<geometry_msgs::PoseArray>()) stamp = d->header.stamp;
      else {
        ++skipped_topics;
        continue;
      }
      if (first < 0.0) first = stamp.toSec();
      last = std::max(last, stamp.toSec());
      pending.push_back({m, stamp});
      flush(false);
    }
    flush(true);
  } catch (const aos::hybrid_map::MapFormatError& e) {
    std::cerr << "mapping_offline: --load-map: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "mapping_offline: cannot read bag " << bag_path << ": " << e.what() << "\n";
    return 1;
  }
  if (!load_map.empty() && !loaded) {
    std::cerr << "mapping_offline: --load-map: the bag has no scan to set the pipeline up\n";
    return 1;
  }
  try {
    pipeline->writeOutputDirectory(out);
  } catch (const std::exception& e) {
    std::cerr << "mapping_offline: " << e.what() << "\n";
    return 1;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = cpuSeconds() - cpu0;
  if (!rooms_out.empty()) {
    try {
      if (rooms_objects.empty()) rooms_objects.push_back(kReportObject);
      const int n = writeRoomFigureData(*pipeline, rooms_out, rooms_objects);
      std::printf("rooms_out: %d visited rooms written to %s\n", n, rooms_out.c_str());
    } catch (const std::exception& e) {
      std::cerr << "mapping_offline: --rooms-out: " << e.what() << "\n";
      return 1;
    }
  }
  if (!save_map.empty()) {
    try {
      std::printf("%s\n", pipeline->saveMap(save_map).c_str());
    } catch (const std::exception& e) {
      std::cerr << "mapping_offline: --save-map: " << e.what() << "\n";
      return 1;
    }
  }
  std::string report_line;
  if (hybrid_repeats > 0) {
    if (!first_scan) {
      std::cerr << "mapping_offline: --hybrid-report: no scan was mapped\n";
      return 1;
    }
    std::string tmpl = (std::filesystem::temp_directory_path() / "mapping_offline_map_XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
      std::cerr << "mapping_offline: --hybrid-report: cannot create a temporary directory\n";
      return 1;
    }
    try {
      const HybridReport r = hybridReport(*pipeline, *first_scan, tf, tmpl + "/map",
                                          kReportObject, hybrid_repeats);
      for (const RoomProfile& p : profileRooms(*pipeline, kReportObject, hybrid_repeats))
        std::printf("%s\n", p.line().c_str());
      std::printf("%s\n", r.detailLine().c_str());
      if (!r.save_load_identical) std::printf("save_load_difference: %s\n", r.difference.c_str());
      report_line = r.line();
    } catch (const std::exception& e) {
      std::cerr << "mapping_offline: " << e.what() << "\n";
      std::error_code ec;
      std::filesystem::remove_all(tmpl, ec);
      return 1;
    }
    std::error_code ec;
    std::filesystem::remove_all(tmpl, ec);
  }
  const double sim = last > first ? last - first : 0.0;
  std::string d = "drops:";
  for (const auto& kv : pipeline->drops()) d += " " + kv.first + "=" + std::to_string(kv.second);
  std::printf("%s\n", d.c_str());
  std::string i = "counts:";
  for (const auto& kv : pipeline->infoCounts()) i += " " + kv.first + "=" + std::to_string(kv.second);
  std::printf("%s other_messages=%zu\n", i.c_str(), skipped_topics);
  std::printf("cpu_s=%.2f cpu_realtime_factor=%.2f\n", cpu, cpu > 0 ? sim / cpu : 0.0);
  std::printf("particles=%d scans=%zu clouds=%zu vision_results=%zu doorway_msgs=%zu sim_s=%.2f "
              "wall_s=%.2f realtime_factor=%.2f peak_rss_mb=%.0f\n",
              options.mapping.particles, pipeline->scans(), pipeline->clouds(),
              pipeline->visionResults(), pipeline->doorwayMessages(), sim, wall,
              wall > 0 ? sim / wall : 0.0, peakRssMb());
  if (!report_line.empty()) std::printf("%s\n", report_line.c_str());
  return 0;
}
