// Room-type map (thesis 5.5.3, Eq. 5.7-5.9, listing 6.8): a 2D grid whose every cell holds
// a distribution over the 60 room types and the number of times the camera updated it.
// Cells are kept in 16 x 16 tiles held by std::shared_ptr (copy-on-write across particles);
// a cell never seen holds the prior 1/60.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/slam/pose2.h"

namespace aos {
namespace mapping {

constexpr int kRoomTypes = 60;  ///< data/places205_indoor.txt

/// P(R_c | R_I), rows R_I (the image's type), columns R_c (the cell's), row-major.
struct RoomTypeSensorModel {
  std::vector<std::string> names;  ///< room types in id order (kRoomTypes when loaded)
  std::vector<double> p;           ///< names.size() squared
  int size() const { return static_cast<int>(names.size()); }
};

/// Reads data/kb/room_type_sensor_model.csv (header `<corner>,<names>`, then
/// `<name>,<values>` per row); std::runtime_error naming the file and what is wrong (missing,
/// wrong shape, row names not matching the header, values outside [0, 1], a row not summing
/// to 1).
RoomTypeSensorModel loadRoomTypeSensorModel(const std::string& path);

/// Eq. 5.9 for a visible cell: P(R_c | I_t, x_t) = sum_{R_I} P(R_I | I_t) P(R_c | R_I).
std::vector<double> roomTypeInverseSensorModel(const std::vector<double>& image_probabilities,
                                               const RoomTypeSensorModel& model);

/// Eq. 5.7 with the normaliser Z of Eq. 5.8: posterior_r = ism_r prev_r / P(R_c) / Z, in place
/// over `p` (prev on entry). prior: P(R_c) = 1/|R|.
void roomTypeUpdate(float* p, const double* ism, int n, double prior);

/// The saturation of 7.2.2: a most likely type above `cap` is set to cap and the others
/// scaled to share 1 - cap in their proportions.
void applySaturationCap(float* p, int n, double cap);

/// Cells whose centre lies in the view cone (5.5.3, figure 5.9): within `range` of the
/// camera at (x, y) and within +-hfov/2 of its heading yaw. Global cell indices at
/// `resolution` (cell i spans [i, i+1) * resolution).
std::vector<std::pair<int, int>> viewConeCells(double x, double y, double yaw, double hfov,
                                               double range, double resolution);

class RoomTypeMapper {
 public:
  RoomTypeMapper(const RoomTypeMapperOptions& options,
                 std::shared_ptr<const RoomTypeSensorModel> model);

  const RoomTypeMapperOptions& options() const { return options_; }
  /// One VisionResult seen from camera_pose (map frame, heading of the optical axis):
  /// Eq. 5.9 once, then Eq. 5.7/5.8 and the cap on every cell of the view cone. Returns the
  /// number of cells updated.
  std::size_t updateMaps(const std::vector<double>& image_probabilities,
                         const slam::Pose2& camera_pose);

  /// The distribution of a cell (the prior for one never seen), kRoomTypes values.
  std::vector<float> distribution(int ix, int iy) const;
  /// Camera updates of a cell.
  int seenCount(int ix, int iy) const;
  /// Both at once, without a copy: the cell's kRoomTypes values (valid until the map
  /// changes) and its camera updates; nullptr (and *seen 0) when its tile was never made.
  const float* cell(int ix, int iy, int* seen) const;
  double resolution() const { return options_.resolution; }
  /// Bounds (inclusive) of the cells ever updated; false when none.
  bool bounds(int* x0, int* y0, int* x1, int* y1) const;
  std::size_t tileCount() const { return tiles_.size(); }
  bool sharesTileWith(const RoomTypeMapper& other, int ix, int iy) const;
  /// Writes one cell's distribution (kRoomTypes values) and seen count (restore; seen >= 1
  /// marks it updated and extends bounds()). std::invalid_argument for a seen count outside
  /// [1, 65535].
  void setCell(int ix, int iy, const float* distribution, int seen);

 private:
  static constexpr int kBits = 4, kSize = 1 << kBits, kMask = kSize - 1;
  struct Tile {
    std::vector<float> p;              // kSize^2 x kRoomTypes
    std::vector<std::uint16_t> seen;   // kSize^2
  };
  static std::uint64_t tileKey(int ix, int iy) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix >> kBits)) << 32) |
           static_cast<std::uint32_t>(iy >> kBits);
  }
  RoomTypeMapperOptions options_;
  std::shared_ptr<const RoomTypeSensorModel> model_;
  std::unordered_map<std::uint64_t, std::shared_ptr<Tile>> tiles_;
  bool any_ = false;
  int x0_ = 0, y0_ = 0, x1_ = -1, y1_ = -1;
};

}  // namespace mapping
}  // namespace aos
