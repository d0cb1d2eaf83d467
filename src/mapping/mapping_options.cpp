#include "active_object_search/mapping/mapping_options.h"

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>

namespace aos {
namespace mapping {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Field {
  double lo, hi;
  bool lo_open, hi_open, integer;
  std::function<void(MappingOptions*, double)> set;
  std::function<double(const MappingOptions&)> get;
};

#define AOS_FIELD(LO, HI, LO_OPEN, HI_OPEN, INT, MEMBER)                                  \
  Field {                                                                                 \
    LO, HI, LO_OPEN, HI_OPEN, INT,                                                        \
        [](MappingOptions* o, double v) { o->MEMBER = static_cast<decltype(o->MEMBER)>(v); }, \
        [](const MappingOptions& o) { return static_cast<double>(o.MEMBER); }             \
  }

const std::map<std::string, Field>& fields() {
  static const std::map<std::string, Field> f = {
      {"particles", AOS_FIELD(1, 1000, false, false, true, particles)},
      {"resolution_2d", AOS_FIELD(0.005, 1.0, false, false, false, resolution_2d)},
      {"occ_thresh_2d", AOS_FIELD(0.0, 1.0, true, true, false, occ_thresh_2d)},
      {"resolution_3d", AOS_FIELD(0.01, 1.0, false, false, false, octo.resolution)},
      {"occupancy_threshold", AOS_FIELD(0.0, 1.0, false, false, false, octo.occupancy_threshold)},
      {"ground_margin", AOS_FIELD(0.0, 0.5, false, false, false, octo.ground_margin)},
      {"robot_height", AOS_FIELD(0.1, 3.0, false, false, false, octo.robot_height)},
      {"cloud_max_range", AOS_FIELD(0.1, kInf, false, true, false, octo.max_range)},
      {"downsample_leaf", AOS_FIELD(0.0, 1.0, false, false, false, octo.downsample_leaf)},
      {"max_points", AOS_FIELD(1, 1e7, false, false, true, octo.max_points)},
      {"octomap_prob_hit", AOS_FIELD(0.5, 1.0, true, true, false, octo.prob_hit)},
      {"octomap_prob_miss", AOS_FIELD(0.0, 0.5, true, true, false, octo.prob_miss)},
      {"octomap_clamp_min", AOS_FIELD(0.0, 1.0, true, true, false, octo.clamp_min)},
      {"octomap_clamp_max", AOS_FIELD(0.0, 1.0, true, true, false, octo.clamp_max)},
      {"object_prior", AOS_FIELD(0.0, 1.0, true, true, false, object.prior)},
      {"v_hit", AOS_FIELD(0.0, 1.0, false, false, false, object.v_hit)},
      {"v_miss", AOS_FIELD(0.0, 1.0, false, false, false, object.v_miss)},
      {"v_eq", AOS_FIELD(0.0, 1.0, true, false, false, room_type.v_eq)},
      {"room_type_view_range", AOS_FIELD(0.1, kInf, false, true, false, room_type.view_range)},
      {"room_type_hfov", AOS_FIELD(0.0, 3.14159265358979, true, false, false, room_type.hfov)},
      {"room_type_cap", AOS_FIELD(0.0, 1.0, true, false, false, room_type.cap)},
      {"room_type_min_room_share",
       AOS_FIELD(0.0, 1.0, false, false, false, room_type.min_room_share)},
      {"doorway_association_distance",
       AOS_FIELD(0.0, kInf, false, true, false, doorway.association_distance)},
      {"doorway_orientation_weight",
       AOS_FIELD(0.0, kInf, false, true, false, doorway.orientation_weight)},
      {"doorway_average_window", AOS_FIELD(1, 1e6, false, false, true, doorway.average_window)},
  };
  return f;
}

#undef AOS_FIELD

void check(const std::string& name, const Field& f, double v) {
  const bool below = f.lo_open ? !(v > f.lo) : !(v >= f.lo);
  const bool above = f.hi_open ? !(v < f.hi) : !(v <= f.hi);
  if (!std::isfinite(v) || below || above || (f.integer && v != std::floor(v)))
    throw std::invalid_argument("mapping parameter " + name + " = " + std::to_string(v) +
                                " outside " + (f.lo_open ? "(" : "[") + std::to_string(f.lo) +
                                ", " + std::to_string(f.hi) + (f.hi_open ? ")" : "]") +
                                (f.integer ? " or not an integer" : ""));
}

}  // namespace

const std::vector<std::string>& mappingOptionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& kv : fields()) n.push_back(kv.first);
    return n;
  }();
  return names;
}

void setMappingOption(MappingOptions* options, const std::string& name, double value) {
  const auto it = fields().find(name);
  if (it == fields().end())
    throw std::invalid_argument("unknown mapping parameter " + name);
  check(name, it->second, value);
  it->second.set(options, value);
  if (name == "resolution_2d") options->room_type.resolution = value;
  if (name == "resolution_3d") options->object.resolution = value;
}

void validateDetectionRanges(const ObjectMapperOptions& o) {
  for (int c = 0; c < kObjectClasses; ++c) {
    const double near = o.detection_near[c], far = o.detection_far[c];
    const std::string id = "mapping: detection range of object id " + std::to_string(c);
    if (std::isnan(near) || std::isnan(far) || near < 0.0 || far < 0.0)
      throw std::invalid_argument(id + ": near = " + std::to_string(near) + ", far = " +
                                  std::to_string(far) + " must be >= 0");
    if (far < near)
      throw std::invalid_argument(id + ": far = " + std::to_string(far) + " below near = " +
                                  std::to_string(near));
  }
}

void validate(const MappingOptions& o) {
  for (const auto& kv : fields()) check(kv.first, kv.second, kv.second.get(o));
  if (!(o.octo.clamp_min < o.octo.clamp_max))
    throw std::invalid_argument("mapping parameters octomap_clamp_min must be below "
                                "octomap_clamp_max");
  if (!(o.octo.ground_margin < o.octo.robot_height))
    throw std::invalid_argument("mapping parameter ground_margin must be below robot_height");
  if (o.object.resolution != o.octo.resolution)
    throw std::invalid_argument("mapping: object maps must use the OctoMap resolution "
                                "(resolution_3d)");
  validateDetectionRanges(o.object);
}

}  // namespace mapping
}  // namespace aos
