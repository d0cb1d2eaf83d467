#include "active_object_search/mapping/room_type_map.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace aos {
namespace mapping {
namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

RoomTypeSensorModel loadRoomTypeSensorModel(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("room-type sensor model " + path + ": cannot open");
  auto fail = [&](const std::string& what) {
    throw std::runtime_error("room-type sensor model " + path + ": " + what);
  };
  std::string line;
  if (!std::getline(in, line)) fail("empty file");
  std::vector<std::string> header = splitCsv(line);
  if (header.size() != kRoomTypes + 1)
    fail("header has " + std::to_string(header.size() - 1) + " columns, expected " +
         std::to_string(kRoomTypes));
  RoomTypeSensorModel m;
  m.names.assign(header.begin() + 1, header.end());
  m.p.reserve(kRoomTypes * kRoomTypes);
  int row = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> f = splitCsv(line);
    if (row >= kRoomTypes) fail("more than " + std::to_string(kRoomTypes) + " rows");
    if (f.size() != kRoomTypes + 1)
      fail("row " + std::to_string(row + 1) + " has " + std::to_string(f.size() - 1) + " values");
    if (f[0] != m.names[row]) fail("row " + std::to_string(row + 1) + " is " + f[0] + ", expected " + m.names[row]);
    double sum = 0.0;
    for (int c = 1; c <= kRoomTypes; ++c) {
      char* end = nullptr;
      const double v = std::strtod(f[c].c_str(), &end);
      if (end == f[c].c_str() || *end != '\0' || !(v >= 0.0 && v <= 1.0))
        fail("row " + f[0] + " column " + m.names[c - 1] + ": bad value '" + f[c] + "'");
      m.p.push_back(v);
      sum += v;
    }
    if (std::fabs(sum - 1.0) > 1e-4) fail("row " + f[0] + " sums to " + std::to_string(sum));
    ++row;
  }
  if (row != kRoomTypes) fail(std::to_string(row) + " rows, expected " + std::to_string(kRoomTypes));
  return m;
}

std::vector<double> roomTypeInverseSensorModel(const std::vector<double>& img,
                                               const RoomTypeSensorModel& model) {  // Eq. 5.9
  const int n = model.size();
  if (img.size() != static_cast<std::size_t>(n) || model.p.size() != img.size() * img.size())
    throw std::invalid_argument("roomTypeInverseSensorModel: " + std::to_string(img.size()) +
                                " image probabilities, expected " + std::to_string(n));
  std::vector<double> out(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    if (img[i] == 0.0) continue;
    const double* row = &model.p[static_cast<std::size_t>(i) * n];
    for (int c = 0; c < n; ++c) out[c] += img[i] * row[c];
  }
  return out;
}

void roomTypeUpdate(float* p, const double* ism, int n, double prior) {  // Eq. 5.7, 5.8
  double z = 0.0;
  const double inv_prior = 1.0 / prior;
  for (int r = 0; r < n; ++r) z += ism[r] * p[r] * inv_prior;
  if (!(z > 0.0)) return;  // no type supported at all: keep the old distribution
  const double k = inv_prior / z;
  for (int r = 0; r < n; ++r) p[r] = static_cast<float>(ism[r] * p[r] * k);
}

void applySaturationCap(float* p, int n, double cap) {  // 7.2.2
  int best = 0;
  for (int r = 1; r < n; ++r)
    if (p[r] > p[best]) best = r;
  if (!(p[best] > cap)) return;
  double rest = 0.0;
  for (int r = 0; r < n; ++r)
    if (r != best) rest += p[r];
  for (int r = 0; r < n; ++r) {
    if (r == best) continue;
    p[r] = rest > 0.0 ? static_cast<float>(p[r] / rest * (1.0 - cap))
                      : static_cast<float>((1.0 - cap) / (n - 1));
  }
  p[best] = static_cast<float>(cap);
}

std::vector<std::pair<int, int>> viewConeCells(double x, double y, double yaw, double hfov,
                                               double range, double res) {
  std::vector<std::pair<int, int>> cells;
  const int x0 = static_cast<int>(std::floor((x - range) / res));
  const int x1 = static_cast<int>(std::floor((x + range) / res));
  const int y0 = static_cast<int>(std::floor((y - range) / res));
  const int y1 = static_cast<int>(std::floor((y + range) / res));
  // |angle(d) - yaw| <= hfov / 2  <=>  d . h >= |d| cos(hfov / 2)  (hfov <= 2 pi)
  const double r2 = range * range, cos_half = std::cos(0.5 * hfov);
  const double hx = std::cos(yaw), hy = std::sin(yaw);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const double dx = (ix + 0.5) * res - x, dy = (iy + 0.5) * res - y;
      const double d2 = dx * dx + dy * dy;
      if (d2 > r2) continue;
      if (dx * hx + dy * hy < std::sqrt(d2) * cos_half) continue;
      cells.emplace_back(ix, iy);
    }
  return cells;
}

RoomTypeMapper::RoomTypeMapper(const RoomTypeMapperOptions& options,
                               std::shared_ptr<const RoomTypeSensorModel> model)
    : options_(options), model_(std::move(model)) {
  if (!model_ || model_->size() != kRoomTypes ||
      model_->p.size() != static_cast<std::size_t>(kRoomTypes * kRoomTypes))
    throw std::invalid_argument("RoomTypeMapper: needs a 60 x 60 sensor model");
  for (int i = 0; i < kRoomTypes; ++i)
    if (std::fabs(model_->p[i * kRoomTypes + i] - options_.v_eq) > 1e-6)
      throw std::invalid_argument(
          "mapping parameter v_eq = " + std::to_string(options_.v_eq) +
          " differs from the sensor model's diagonal " +
          std::to_string(model_->p[i * kRoomTypes + i]) + " (rebuild it: scripts/kb relatedness --v-eq)");
}

std::size_t RoomTypeMapper::updateMaps(const std::vector<double>& image_probabilities,
                                       const slam::Pose2& camera) {
  const std::vector<double> ism = roomTypeInverseSensorModel(image_probabilities, *model_);
  const auto cells = viewConeCells(camera.x, camera.y, camera.theta, options_.hfov,
                                   options_.view_range, options_.resolution);
  const double prior = 1.0 / kRoomTypes;
  std::uint64_t last_key = 0;
  Tile* tile = nullptr;  // no sentinel key: every key is a valid tile (~0 is tile (-1, -1))
  for (const auto& c : cells) {
    const std::uint64_t key = tileKey(c.first, c.second);
    if (tile == nullptr || key != last_key) {
      std::shared_ptr<Tile>& t = tiles_[key];
      if (!t) {
        t = std::make_shared<Tile>();
        t->p.assign(kSize * kSize * kRoomTypes, static_cast<float>(prior));
        t->seen.assign(kSize * kSize, 0);
      } else if (t.use_count() > 1) {
        t = std::make_shared<Tile>(*t);  // shared with another particle: copy first
      }
      tile = t.get();
      last_key = key;
    }
    const int i = ((c.second & kMask) << kBits) | (c.first & kMask);
    float* p = &tile->p[static_cast<std::size_t>(i) * kRoomTypes];
    roomTypeUpdate(p, ism.data(), kRoomTypes, prior);
    applySaturationCap(p, kRoomTypes, options_.cap);
    if (tile->seen[i] < 65535) ++tile->seen[i];
    if (!any_) {
      x0_ = x1_ = c.first;
      y0_ = y1_ = c.second;
      any_ = true;
    }
    x0_ = std::min(x0_, c.first);
    x1_ = std::max(x1_, c.first);
    y0_ = std::min(y0_, c.second);
    y1_ = std::max(y1_, c.second);
  }
  return cells.size();
}

std::vector<float> RoomTypeMapper::distribution(int ix, int iy) const {
  const auto it = tiles_.find(tileKey(ix, iy));
  if (it == tiles_.end()) return std::vector<float>(kRoomTypes, 1.0f / kRoomTypes);
  const int i = ((iy & kMask) << kBits) | (ix & kMask);
  const float* p = &it->second->p[static_cast<std::size_t>(i) * kRoomTypes];
  return std::vector<float>(p, p + kRoomTypes);
}

int RoomTypeMapper::seenCount(int ix, int iy) const {
  const auto it = tiles_.find(tileKey(ix, iy));
  if (it == tiles_.end()) return 0;
  return it->second->seen[((iy & kMask) << kBits) | (ix & kMask)];
}

const float* RoomTypeMapper::cell(int ix, int iy, int* seen) const {
  const auto it = tiles_.find(tileKey(ix, iy));
  if (it == tiles_.end()) {
    *seen = 0;
    return nullptr;
  }
  const int i = ((iy & kMask) << kBits) | (ix & kMask);
  *seen = it->second->seen[static_cast<std::size_t>(i)];
  return &it->second->p[static_cast<std::size_t>(i) * kRoomTypes];
}

bool RoomTypeMapper::bounds(int* x0, int* y0, int* x1, int* y1) const {
  if (!any_) return false;
  *x0 = x0_;
  *y0 = y0_;
  *x1 = x1_;
  *y1 = y1_;
  return true;
}

void RoomTypeMapper::setCell(int ix, int iy, const float* distribution, int seen) {
  if (seen < 1 || seen > 65535)
    throw std::invalid_argument("RoomTypeMapper::setCell: seen count " + std::to_string(seen) +
                                " outside [1, 65535]");
  std::shared_ptr<Tile>& t = tiles_[tileKey(ix, iy)];
  if (!t) {
    t = std::make_shared<Tile>();
    t->p.assign(kSize * kSize * kRoomTypes, static_cast<float>(1.0 / kRoomTypes));
    t->seen.assign(kSize * kSize, 0);
  } else if (t.use_count() > 1) {
    t = std::make_shared<Tile>(*t);
  }
  const int i = ((iy & kMask) << kBits) | (ix & kMask);
  std::copy(distribution, distribution + kRoomTypes, &t->p[static_cast<std::size_t>(i) * kRoomTypes]);
  t->seen[i] = static_cast<std::uint16_t>(seen);
  if (!any_) {
    x0_ = x1_ = ix;
    y0_ = y1_ = iy;
    any_ = true;
  }
  x0_ = std::min(x0_, ix);
  x1_ = std::max(x1_, ix);
  y0_ = std::min(y0_, iy);
  y1_ = std::max(y1_, iy);
}

bool RoomTypeMapper::sharesTileWith(const RoomTypeMapper& other, int ix, int iy) const {
  const auto a = tiles_.find(tileKey(ix, iy));
  const auto b = other.tiles_.find(tileKey(ix, iy));
  return a != tiles_.end() && b != other.tiles_.end() && a->second == b->second;
}

}  // namespace mapping
}  // namespace aos
