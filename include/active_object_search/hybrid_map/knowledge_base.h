// The commonsense knowledge base (thesis 5.3) as the hybrid map uses it: KB of Eq. 5.1
// loaded from data/kb/kb.csv and KB* of Eq. 5.12.
#pragma once

#include <string>
#include <vector>

#include "active_object_search/hybrid_map/room_snapshot.h"

namespace aos {
namespace hybrid_map {

/// A kNumRoomTypes x kNumObjects matrix, row-major (room type r, object o).
struct RoomObjectMatrix {
  std::vector<double> values = std::vector<double>(kNumRoomTypes * kNumObjects, 0.0);
  double at(int r, int o) const { return values[static_cast<std::size_t>(r * kNumObjects + o)]; }
  double& at(int r, int o) { return values[static_cast<std::size_t>(r * kNumObjects + o)]; }
};

/// Reads a data/kb matrix CSV (header `<corner>,<61 object names>`, then 60 rows
/// `<room type>,<61 values>`, values in [0, 1]). Throws std::runtime_error naming the file
/// and line for anything else.
RoomObjectMatrix loadRoomObjectCsv(const std::string& path);

/// Eq. 5.12 for one entry: KB*_{r,o} = 1 - (1 - KB_{r,o})^(1 / N_v).
double kbStarEntry(double kb, double n_v);

/// Eq. 5.12 for the whole matrix. N_v counts 2D columns (cells of the Object-Probability-
/// Map's horizontal grid, 0.1 m) seen in a typical dataset image, so KB* is the probability
/// of the object in one column of room type r (docs/hybrid_map.md).
RoomObjectMatrix kbStar(const RoomObjectMatrix& kb, double n_v);

}  // namespace hybrid_map
}  // namespace aos
