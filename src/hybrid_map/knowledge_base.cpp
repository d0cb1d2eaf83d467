#include "active_object_search/hybrid_map/knowledge_base.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aos {
namespace hybrid_map {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream s(line);
  while (std::getline(s, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

RoomObjectMatrix loadRoomObjectCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("knowledge base: cannot open " + path);
  auto fail = [&](int line, const std::string& what) {
    throw std::runtime_error("knowledge base " + path + " line " + std::to_string(line) +
                             ": " + what);
  };
  std::string line;
  if (!std::getline(in, line)) fail(1, "empty file, expected a header");
  if (splitCsv(line).size() != static_cast<std::size_t>(kNumObjects + 1))
    fail(1, "header has " + std::to_string(splitCsv(line).size()) + " fields, expected " +
                std::to_string(kNumObjects + 1));
  RoomObjectMatrix m;
  int r = 0;
  for (int lineno = 2; std::getline(in, line); ++lineno) {
    if (line.empty()) continue;
    if (r >= kNumRoomTypes) fail(lineno, "more than " + std::to_string(kNumRoomTypes) + " rows");
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() != static_cast<std::size_t>(kNumObjects + 1))
      fail(lineno, std::to_string(f.size()) + " fields, expected " +
                       std::to_string(kNumObjects + 1));
    for (int o = 0; o < kNumObjects; ++o) {
      const std::string& v = f[static_cast<std::size_t>(o + 1)];
      char* end = nullptr;
      const double x = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !std::isfinite(x) || x < 0.0 || x > 1.0)
        fail(lineno, "value '" + v + "' is not a probability");
      m.at(r, o) = x;
    }
    ++r;
  }
  if (r != kNumRoomTypes)
    fail(r + 1, std::to_string(r) + " rows, expected " + std::to_string(kNumRoomTypes));
  return m;
}

// Eq. 5.12.
double kbStarEntry(double kb, double n_v) { return 1.0 - std::pow(1.0 - kb, 1.0 / n_v); }

RoomObjectMatrix kbStar(const RoomObjectMatrix& kb, double n_v) {
  if (!(n_v >= 1.0)) throw std::invalid_argument("kbStar: n_v must be >= 1");
  RoomObjectMatrix out;
  for (std::size_t i = 0; i < kb.values.size(); ++i)
    out.values[i] = kbStarEntry(kb.values[i], n_v);
  return out;
}

}  // namespace hybrid_map
}  // namespace aos
