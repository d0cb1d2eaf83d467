// Reader for CARMEN laser logs (FLASER lines), plain or gzip-compressed.
#pragma once

#include <string>
#include <vector>

#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/scan_matcher.h"

namespace aos {
namespace slam {

struct CarmenScan {
  RangeScan scan;    ///< beams over 180 deg from -90 deg (FLASER convention)
  Pose2 odometry;    ///< the raw odometry pose of the line (x y theta after the ranges)
  double stamp = 0.0;  ///< ipc_timestamp
};

/// Reads every FLASER line in file order (timestamps are not sorted; the Intel log has
/// repeats and backward steps). Lines starting with '#' and other message types are skipped.
/// Throws std::runtime_error naming the line when a FLASER line is malformed.
std::vector<CarmenScan> readCarmenLog(const std::string& path);

/// Parses one FLASER line; false when the line is no FLASER message.
bool parseFlaserLine(const std::string& line, CarmenScan* out);

}  // namespace slam
}  // namespace aos
