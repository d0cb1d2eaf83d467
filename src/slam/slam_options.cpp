#include "active_object_search/slam/slam_options.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace aos {
namespace slam {

namespace {
struct Field {
  const char* name;
  bool integer;
  double* (*get)(SlamOptions*);
  int* (*get_int)(SlamOptions*);
  bool* (*get_bool)(SlamOptions*) = nullptr;  ///< a 0/1 switch
};

const std::vector<Field>& fields() {
  static const std::vector<Field> f = {
      {"particles", true, nullptr, [](SlamOptions* o) { return &o->particles; }},
      {"delta", false, [](SlamOptions* o) { return &o->delta; }, nullptr},
      {"maxRange", false, [](SlamOptions* o) { return &o->matcher.max_range; }, nullptr},
      {"maxUrange", false, [](SlamOptions* o) { return &o->matcher.max_urange; }, nullptr},
      {"sigma", false, [](SlamOptions* o) { return &o->matcher.sigma; }, nullptr},
      {"kernelSize", true, nullptr, [](SlamOptions* o) { return &o->matcher.kernel_size; }},
      {"lstep", false, [](SlamOptions* o) { return &o->matcher.lstep; }, nullptr},
      {"astep", false, [](SlamOptions* o) { return &o->matcher.astep; }, nullptr},
      {"iterations", true, nullptr, [](SlamOptions* o) { return &o->matcher.iterations; }},
      {"lsigma", false, [](SlamOptions* o) { return &o->matcher.lsigma; }, nullptr},
      {"ogain", false, [](SlamOptions* o) { return &o->ogain; }, nullptr},
      {"lskip", true, nullptr, [](SlamOptions* o) { return &o->matcher.lskip; }},
      {"srr", false, [](SlamOptions* o) { return &o->motion.srr; }, nullptr},
      {"srt", false, [](SlamOptions* o) { return &o->motion.srt; }, nullptr},
      {"str", false, [](SlamOptions* o) { return &o->motion.str; }, nullptr},
      {"stt", false, [](SlamOptions* o) { return &o->motion.stt; }, nullptr},
      {"linearUpdate", false, [](SlamOptions* o) { return &o->linear_update; }, nullptr},
      {"angularUpdate", false, [](SlamOptions* o) { return &o->angular_update; }, nullptr},
      {"temporalUpdate", false, [](SlamOptions* o) { return &o->temporal_update; }, nullptr},
      {"resampleThreshold", false, [](SlamOptions* o) { return &o->resample_threshold; }, nullptr},
      {"minimumScore", false, [](SlamOptions* o) { return &o->minimum_score; }, nullptr},
      {"matchAnyHit", true, nullptr, nullptr, [](SlamOptions* o) { return &o->matcher.match_any_hit; }},
      {"freeCellTest", true, nullptr, nullptr, [](SlamOptions* o) { return &o->matcher.free_cell_test; }},
  };
  return f;
}

const Field& find(const std::string& name) {
  for (const Field& f : fields())
    if (name == f.name) return f;
  std::string valid;
  for (const Field& f : fields()) valid += std::string(valid.empty() ? "" : ", ") + f.name;
  throw std::invalid_argument("unknown SLAM option '" + name + "'; valid: " + valid);
}
}  // namespace

const std::vector<std::string>& slamOptionNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const Field& f : fields()) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

void setSlamOption(SlamOptions* options, const std::string& name, double value) {
  const Field& f = find(name);
  if (!std::isfinite(value))
    throw std::invalid_argument("SLAM option '" + name + "' must be finite");
  if (f.integer) {
    if (std::floor(value) != value)
      throw std::invalid_argument("SLAM option '" + name + "' must be an integer");
    // A double outside int's range would make the cast below undefined behaviour.
    if (value < static_cast<double>(std::numeric_limits<int>::min()) ||
        value > static_cast<double>(std::numeric_limits<int>::max()))
      throw std::invalid_argument("SLAM option '" + name + "' is out of the integer range");
    if (f.get_bool != nullptr) {
      if (value != 0.0 && value != 1.0)
        throw std::invalid_argument("SLAM option '" + name + "' must be 0 or 1");
      *f.get_bool(options) = value != 0.0;
    } else {
      *f.get_int(options) = static_cast<int>(value);
    }
  } else {
    *f.get(options) = value;
  }
}

double getSlamOption(const SlamOptions& options, const std::string& name) {
  const Field& f = find(name);
  SlamOptions copy = options;
  if (f.get_bool != nullptr) return *f.get_bool(&copy) ? 1.0 : 0.0;
  return f.integer ? static_cast<double>(*f.get_int(&copy)) : *f.get(&copy);
}

}  // namespace slam
}  // namespace aos
