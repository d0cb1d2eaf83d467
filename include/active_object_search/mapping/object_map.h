// Object maps (thesis 5.5.2, Eq. 5.3-5.6, listing 6.9): per object class a sparse 3D grid
// of P(O_c^o | I_1:t, x_1:t, occ_c), the probability that occupied cell c holds an object of
// class o. Only touched cells are stored, in 4 x 4 x 4 blocks held by std::shared_ptr:
// copies share blocks until one writes (copy-on-write), as the SLAM's TiledGrid does.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <unordered_map>
#include <vector>

#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/mapping/rigid3.h"

namespace aos {
namespace mapping {

struct VoxelKey {
  int x = 0, y = 0, z = 0;
  bool operator==(const VoxelKey& o) const { return x == o.x && y == o.y && z == o.z; }
};

inline VoxelKey voxelKey(double x, double y, double z, double resolution) {
  return {static_cast<int>(std::floor(x / resolution)), static_cast<int>(std::floor(y / resolution)),
          static_cast<int>(std::floor(z / resolution))};
}
inline Point3 voxelCentre(const VoxelKey& k, double resolution) {
  return {(k.x + 0.5) * resolution, (k.y + 0.5) * resolution, (k.z + 0.5) * resolution};
}

/// Eq. 5.5, the term of one sample s: V_hit P(O_s^o | I_t) + V_miss (1 - P(O_s^o | I_t)).
/// The inverse sensor model of a cell is the maximum of this over the samples in it (and
/// the prior where no sample falls).
double objectSampleModel(double p_sample, double v_hit, double v_miss);

/// Weight of a detection-free sample at distance d [m] from the camera: 1 for d <= near,
/// (far - d) / (far - near) between, 0 for d >= far (near == far: a step at near). Package
/// addition to Eq. 5.5 (config/detection_ranges.yaml, docs/mapping.md): a miss only counts
/// as far as the detector can see the class.
double detectionRangeWeight(double d, double near, double far);

/// Eq. 5.3 with the normaliser of Eq. 5.4: the new P(O_c^o | I_1:t, x_1:t, occ_c) from the
/// inverse sensor model ism, the previous value prev and the prior P(O_c^o | occ_c).
double objectMapUpdate(double prev, double ism, double prior);

/// Eq. 5.6: P(O_c^o | I_t, x_t) = P(O_c^o | I_t, x_t, occ_c) P(occ_c | I_t, x_t).
inline double objectProbability(double p_given_occupied, double p_occupied) {
  return p_given_occupied * p_occupied;
}

/// One class's sparse map (listing 6.9's ObjectMap).
class ObjectMap {
 public:
  explicit ObjectMap(double resolution = 0.1, double prior = 0.01)
      : resolution_(resolution), prior_(prior) {}

  double resolution() const { return resolution_; }
  double prior() const { return prior_; }
  /// The cell's probability given occupied; the prior where it was never updated.
  double value(const VoxelKey& k) const;
  bool touched(const VoxelKey& k) const;
  /// Writes one cell (copies a shared block first).
  void set(const VoxelKey& k, double v);
  /// f(value) -> new value for each of `keys` (prior where untouched); one block lookup per
  /// run of keys in the same block (keys sorted by block make that one per block).
  template <typename F>
  void update(const std::vector<VoxelKey>& keys, F f) {
    std::uint64_t last = ~0ull;
    Block* block = nullptr;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::uint64_t bk = blockKey(keys[i]);
      if (bk != last || block == nullptr) {
        block = writableBlock(bk);
        last = bk;
      }
      float& cell = block->v[cellIndex(keys[i])];
      const bool fresh = std::isnan(cell);
      cell = static_cast<float>(f(i, fresh ? prior_ : static_cast<double>(cell)));
      touched_ += fresh;
    }
  }
  /// Every touched cell.
  void forEach(const std::function<void(const VoxelKey&, double)>& f) const;
  std::size_t touchedCells() const { return touched_; }
  std::size_t blockCount() const { return blocks_.size(); }
  /// Blocks held by another map too.
  std::size_t sharedBlockCount() const;

 private:
  static constexpr int kBits = 2, kSize = 1 << kBits, kMask = kSize - 1;
  struct Block {
    std::array<float, kSize * kSize * kSize> v;
  };
  static std::uint64_t blockKey(const VoxelKey& k);
  Block* writableBlock(std::uint64_t key);  // creates, or copies a shared block
  static int cellIndex(const VoxelKey& k) {
    return ((k.z & kMask) << (2 * kBits)) | ((k.y & kMask) << kBits) | (k.x & kMask);
  }
  double resolution_, prior_;
  std::size_t touched_ = 0;
  std::unordered_map<std::uint64_t, std::shared_ptr<Block>> blocks_;
};

/// The samples of one VisionResult in the map frame of one particle.
struct ObjectSamples {
  std::vector<Point3> positions;      ///< map frame
  std::vector<float> probabilities;   ///< positions.size() x kObjectClasses, row-major
  /// Distance camera -> sample [m], one per position (finite, >= 0 where the position is
  /// finite), for the detection range weight; empty: no attenuation.
  std::vector<float> ranges;
};

/// A particle's 61 object maps (listing 6.9's ObjectMapper); copying shares every map.
class ObjectMapper {
 public:
  explicit ObjectMapper(const ObjectMapperOptions& options = {});

  const ObjectMapperOptions& options() const { return options_; }
  /// Eq. 5.3-5.5 for every cell a sample falls in, every class: all-zero samples are the
  /// negative evidence (V_miss). A sample term below the prior (a miss) is pulled towards the
  /// prior by the class' detection range weight at the sample's range (when `ranges` is
  /// given); positive evidence is untouched. Returns the number of cells updated (per class).
  /// std::invalid_argument for a probability or range count that does not match the samples
  /// or a negative / non-finite range of a finite sample.
  std::size_t updateMaps(const ObjectSamples& samples);
  const ObjectMap& map(int object_class) const { return *maps_.at(static_cast<std::size_t>(object_class)); }
  bool sharesMapWith(const ObjectMapper& other, int object_class) const {
    return maps_.at(object_class) == other.maps_.at(object_class);
  }
  std::size_t touchedCells() const;
  /// Writes one cell of one class (restore; the class' map is copied first when shared).
  /// std::out_of_range for a bad class.
  void set(int object_class, const VoxelKey& k, double v);

 private:
  ObjectMapperOptions options_;
  std::array<std::shared_ptr<ObjectMap>, kObjectClasses> maps_;
};

}  // namespace mapping
}  // namespace aos
