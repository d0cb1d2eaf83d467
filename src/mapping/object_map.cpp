#include "active_object_search/mapping/object_map.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace aos {
namespace mapping {

double objectSampleModel(double p_sample, double v_hit, double v_miss) {  // Eq. 5.5
  return v_hit * p_sample + v_miss * (1.0 - p_sample);
}

// detection range weight (package addition to Eq. 5.5, config/detection_ranges.yaml)
double detectionRangeWeight(double d, double near, double far) {
  if (d <= near) return 1.0;
  if (d >= far) return 0.0;
  return (far - d) / (far - near);
}

double objectMapUpdate(double prev, double ism, double prior) {  // Eq. 5.3, 5.4
  const double yes = ism * prev / prior;
  const double no = (1.0 - ism) * (1.0 - prev) / (1.0 - prior);
  const double z = yes + no;
  return z > 0.0 ? yes / z : prev;
}

std::uint64_t ObjectMap::blockKey(const VoxelKey& k) {
  const auto bx = static_cast<std::uint64_t>((k.x >> kBits) & 0x1fffff);
  const auto by = static_cast<std::uint64_t>((k.y >> kBits) & 0x1fffff);
  const auto bz = static_cast<std::uint64_t>((k.z >> kBits) & 0x1fffff);
  return (bx << 42) | (by << 21) | bz;
}

double ObjectMap::value(const VoxelKey& k) const {
  const auto it = blocks_.find(blockKey(k));
  if (it == blocks_.end()) return prior_;
  const float v = it->second->v[cellIndex(k)];
  return std::isnan(v) ? prior_ : v;
}

bool ObjectMap::touched(const VoxelKey& k) const {
  const auto it = blocks_.find(blockKey(k));
  return it != blocks_.end() && !std::isnan(it->second->v[cellIndex(k)]);
}

void ObjectMap::set(const VoxelKey& k, double v) {
  float& cell = writableBlock(blockKey(k))->v[cellIndex(k)];
  if (std::isnan(cell)) ++touched_;
  cell = static_cast<float>(v);
}

ObjectMap::Block* ObjectMap::writableBlock(std::uint64_t key) {
  std::shared_ptr<Block>& b = blocks_[key];
  if (!b) {
    b = std::make_shared<Block>();
    b->v.fill(std::numeric_limits<float>::quiet_NaN());
  } else if (b.use_count() > 1) {
    b = std::make_shared<Block>(*b);
  }
  return b.get();
}

void ObjectMap::forEach(const std::function<void(const VoxelKey&, double)>& f) const {
  for (const auto& kv : blocks_) {
    const std::uint64_t key = kv.first;
    // sign-extend the 21-bit block coordinates
    auto unpack = [](std::uint64_t u) {
      const auto s = static_cast<std::int64_t>(u << 43) >> 43;
      return static_cast<int>(s);
    };
    const int bx = unpack((key >> 42) & 0x1fffff), by = unpack((key >> 21) & 0x1fffff),
              bz = unpack(key & 0x1fffff);
    for (int i = 0; i < kSize * kSize * kSize; ++i) {
      const float v = kv.second->v[i];
      if (std::isnan(v)) continue;
      const VoxelKey k{(bx << kBits) | (i & kMask), (by << kBits) | ((i >> kBits) & kMask),
                       (bz << kBits) | ((i >> (2 * kBits)) & kMask)};
      f(k, v);
    }
  }
}

std::size_t ObjectMap::sharedBlockCount() const {
  std::size_t n = 0;
  for (const auto& kv : blocks_) n += kv.second.use_count() > 1;
  return n;
}

ObjectMapper::ObjectMapper(const ObjectMapperOptions& options) : options_(options) {
  if (!(options.prior > 0.0 && options.prior < 1.0))
    throw std::invalid_argument("ObjectMapper: prior must lie in (0, 1)");
  validateDetectionRanges(options);
  for (auto& m : maps_) m = std::make_shared<ObjectMap>(options.resolution, options.prior);
}

std::size_t ObjectMapper::updateMaps(const ObjectSamples& s) {
  const std::size_t n = s.positions.size();
  if (s.probabilities.size() != n * kObjectClasses)
    throw std::invalid_argument("ObjectMapper::updateMaps: " + std::to_string(s.probabilities.size()) +
                                " probabilities for " + std::to_string(n) + " samples (expected " +
                                std::to_string(n * kObjectClasses) + ")");
  const bool ranged = !s.ranges.empty();
  if (ranged && s.ranges.size() != n)
    throw std::invalid_argument("ObjectMapper::updateMaps: " + std::to_string(s.ranges.size()) +
                                " ranges for " + std::to_string(n) + " samples");
  const double prior = options_.prior;
  // Eq. 5.5: per cell and class the maximum over the samples in the cell
  struct CellModel {
    VoxelKey key;
    std::array<float, kObjectClasses> ism;
  };
  std::vector<CellModel> cells;
  std::unordered_map<std::uint64_t, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) {
    const Point3& p = s.positions[i];
    if (!finite(p)) continue;
    const VoxelKey k = voxelKey(p.x, p.y, p.z, options_.resolution);
    const std::uint64_t h = (static_cast<std::uint64_t>(k.x & 0x1fffff) << 42) |
                            (static_cast<std::uint64_t>(k.y & 0x1fffff) << 21) |
                            static_cast<std::uint64_t>(k.z & 0x1fffff);
    auto it = index.find(h);
    if (it == index.end()) {
      it = index.emplace(h, cells.size()).first;
      CellModel c;
      c.key = k;
      c.ism.fill(-1.0f);
      cells.push_back(c);
    }
    const double d = ranged ? static_cast<double>(s.ranges[i]) : 0.0;
    if (ranged && !(d >= 0.0 && std::isfinite(d)))
      throw std::invalid_argument("ObjectMapper::updateMaps: range " + std::to_string(d) +
                                  " of sample " + std::to_string(i) + " is not finite and >= 0");
    CellModel& c = cells[it->second];
    const float* probs = &s.probabilities[i * kObjectClasses];
    for (int o = 0; o < kObjectClasses; ++o) {
      double m = objectSampleModel(probs[o], options_.v_hit, options_.v_miss);
      // a miss only counts as far as the class can be seen; positive evidence is untouched
      if (ranged && m < prior)
        m = prior + detectionRangeWeight(d, options_.detection_near[o], options_.detection_far[o]) *
                        (m - prior);
      const float mf = static_cast<float>(m);
      if (mf > c.ism[o]) c.ism[o] = mf;
    }
  }
  if (cells.empty()) return 0;
  // cells of one block next to each other: one block lookup per block and class
  std::sort(cells.begin(), cells.end(), [](const CellModel& a, const CellModel& b) {
    const int ax = a.key.x >> 2, ay = a.key.y >> 2, az = a.key.z >> 2;
    const int bx = b.key.x >> 2, by = b.key.y >> 2, bz = b.key.z >> 2;
    return ax != bx ? ax < bx : (ay != by ? ay < by : az < bz);
  });
  std::vector<VoxelKey> keys;
  keys.reserve(cells.size());
  for (const CellModel& c : cells) keys.push_back(c.key);
  for (int o = 0; o < kObjectClasses; ++o) {
    std::shared_ptr<ObjectMap>& m = maps_[o];
    if (m.use_count() > 1) m = std::make_shared<ObjectMap>(*m);  // shares the blocks
    m->update(keys, [&](std::size_t i, double prev) {
      return objectMapUpdate(prev, cells[i].ism[o], prior);  // Eq. 5.3
    });
  }
  return cells.size();
}

void ObjectMapper::set(int object_class, const VoxelKey& k, double v) {
  std::shared_ptr<ObjectMap>& m = maps_.at(static_cast<std::size_t>(object_class));
  if (m.use_count() > 1) m = std::make_shared<ObjectMap>(*m);  // shares the blocks
  m->set(k, v);
}

std::size_t ObjectMapper::touchedCells() const {
  std::size_t n = 0;
  for (const auto& m : maps_) n += m->touchedCells();
  return n;
}

}  // namespace mapping
}  // namespace aos
