#include "active_object_search/slam/carmen_log.h"

#ifdef AOS_SLAM_HAVE_ZLIB
#include <zlib.h>
#endif

#include <cmath>
#include <fstream>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace aos {
namespace slam {

FlaserBeamLayout flaserBeamLayout(std::size_t beams) {
  constexpr double kDeg = M_PI / 180.0;
  FlaserBeamLayout l;
  l.known = true;
  switch (beams) {
    case 180: case 181: l.angle_increment = 1.0 * kDeg; break;
    case 360: case 361: l.angle_increment = 0.5 * kDeg; break;
    case 540: case 541:
      l.angle_increment = 0.5 * kDeg;
      l.angle_min = -135.0 * kDeg;
      break;
    case 682: case 683: case 769:
      l.angle_increment = 360.0 / 1024.0 * kDeg;
      l.angle_min = -0.5 * static_cast<double>(beams - 1) * l.angle_increment;
      break;
    default:
      l.known = false;
      l.angle_increment = beams > 1 ? M_PI / static_cast<double>(beams - 1) : 0.0;
  }
  return l;
}

bool parseFlaserLine(const std::string& line, CarmenScan* out) {
  if (line.compare(0, 7, "FLASER ") != 0) return false;
  const char* p = line.c_str() + 7;
  char* end = nullptr;
  const long n = std::strtol(p, &end, 10);
  if (end == p || n <= 0 || n > 100000) throw std::runtime_error("bad FLASER beam count");
  p = end;
  auto next = [&](const char* what) {
    const double v = std::strtod(p, &end);
    if (end == p) throw std::runtime_error(std::string("FLASER line too short at ") + what);
    p = end;
    return v;
  };
  out->scan.ranges.resize(static_cast<std::size_t>(n));
  for (long i = 0; i < n; ++i) out->scan.ranges[static_cast<std::size_t>(i)] = next("range");
  const FlaserBeamLayout layout = flaserBeamLayout(static_cast<std::size_t>(n));
  out->scan.angle_min = layout.angle_min;
  out->scan.angle_increment = layout.angle_increment;
  out->odometry.x = next("x");
  out->odometry.y = next("y");
  out->odometry.theta = next("theta");
  next("odom_x");
  next("odom_y");
  next("odom_theta");
  out->stamp = next("timestamp");
  return true;
}

namespace {
void parseInto(std::vector<CarmenScan>* out, const std::string& line, const std::string& path,
               std::size_t line_no) {
  CarmenScan s;
  try {
    if (parseFlaserLine(line, &s)) out->push_back(std::move(s));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + e.what());
  }
}
}  // namespace

std::vector<CarmenScan> readCarmenLog(const std::string& path) {
  std::vector<CarmenScan> out;
  std::size_t line_no = 0;
#ifdef AOS_SLAM_HAVE_ZLIB
  // gzopen reads plain files too.
  std::unique_ptr<gzFile_s, int (*)(gzFile)> f(gzopen(path.c_str(), "rb"), gzclose);
  if (!f) throw std::runtime_error("cannot open CARMEN log " + path);
  std::string line;
  char buf[65536];
  while (gzgets(f.get(), buf, sizeof(buf)) != nullptr) {
    line += buf;
    // longer than the buffer (an embedded NUL can leave the line empty: no back() then)
    if (!line.empty() && line.back() != '\n' && !gzeof(f.get())) continue;
    parseInto(&out, line, path, ++line_no);
    line.clear();
  }
#else
  if (path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0)
    throw std::runtime_error("built without zlib: decompress " + path + " first");
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open CARMEN log " + path);
  std::string line;
  while (std::getline(f, line)) parseInto(&out, line, path, ++line_no);
#endif
  return out;
}

}  // namespace slam
}  // namespace aos
