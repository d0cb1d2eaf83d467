#include "active_object_search/slam/carmen_log.h"

#include <zlib.h>

#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace aos {
namespace slam {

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
  out->scan.angle_min = -M_PI / 2.0;
  out->scan.angle_increment = n > 1 ? M_PI / static_cast<double>(n) : 0.0;
  if (n == 180 || n == 181) out->scan.angle_increment = M_PI / 180.0;
  out->odometry.x = next("x");
  out->odometry.y = next("y");
  out->odometry.theta = next("theta");
  next("odom_x");
  next("odom_y");
  next("odom_theta");
  out->stamp = next("timestamp");
  return true;
}

std::vector<CarmenScan> readCarmenLog(const std::string& path) {
  std::unique_ptr<gzFile_s, int (*)(gzFile)> f(gzopen(path.c_str(), "rb"), gzclose);
  if (!f) throw std::runtime_error("cannot open CARMEN log " + path);
  std::vector<CarmenScan> out;
  std::string line;
  char buf[65536];
  std::size_t line_no = 0;
  while (gzgets(f.get(), buf, sizeof(buf)) != nullptr) {
    line += buf;
    if (line.empty() || line.back() != '\n') {
      if (!gzeof(f.get())) continue;  // a line longer than the buffer: keep reading
    }
    ++line_no;
    CarmenScan s;
    try {
      if (parseFlaserLine(line, &s)) out.push_back(std::move(s));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + e.what());
    }
    line.clear();
  }
  return out;
}

}  // namespace slam
}  // namespace aos
