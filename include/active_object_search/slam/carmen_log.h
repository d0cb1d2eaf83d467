// Reader for CARMEN laser logs (FLASER lines), plain or gzip-compressed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "active_object_search/slam/pose2.h"
#include "active_object_search/slam/scan_matcher.h"

namespace aos {
namespace slam {

/// Where the beams of a FLASER line point. A FLASER line gives only its beam count, so the
/// angles follow from the count (the same table as GMapping's CARMEN reader,
/// log/carmenconfiguration.cpp):
///   180 / 181 beams: 1 deg apart from -90 deg (SICK LMS at 1 deg; 180: -90..89, the Intel
///                    log's README; 181: -90..+90);
///   360 / 361 beams: 0.5 deg apart from -90 deg (SICK LMS at 0.5 deg over 180 deg; 361:
///                    -90..+90, the MIT CSAIL log);
///   540 / 541 beams: 0.5 deg apart over 270 deg from -135 deg (SICK LMS1xx / S300 class);
///   682 / 683 / 769 beams: 360/1024 deg apart (Hokuyo URG-04LX steps), centred on 0
///                    (683: -119.9..+119.9 deg, 240 deg; 769: +-135 deg);
///   any other count: spread over 180 deg, -90..+90 inclusive (pi / (n - 1) apart), the
///                    FLASER convention; `known` is false so the caller can say so.
struct FlaserBeamLayout {
  double angle_min = -M_PI / 2;  ///< first beam [rad], laser frame
  double angle_increment = 0.0;  ///< between beams [rad]
  bool known = false;            ///< the count is one of the table's
};
FlaserBeamLayout flaserBeamLayout(std::size_t beams);

struct CarmenScan {
  RangeScan scan;    ///< beams laid out by flaserBeamLayout(beam count)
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
