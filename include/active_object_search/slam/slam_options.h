// slam_gmapping's parameter names mapped onto SlamOptions (one place for names + defaults).
#pragma once

#include <string>
#include <vector>

#include "active_object_search/slam/rbpf_slam.h"

namespace aos {
namespace slam {

/// The numeric filter parameters, by slam_gmapping name: particles delta maxRange maxUrange
/// sigma kernelSize lstep astep iterations lsigma ogain lskip srr srt str stt linearUpdate
/// angularUpdate temporalUpdate resampleThreshold minimumScore, and this package's matcher
/// switches matchAnyHit freeCellTest (0 or 1; see ScanMatcherOptions).
const std::vector<std::string>& slamOptionNames();

/// Sets the named option; throws std::invalid_argument for an unknown name (the message
/// lists the valid ones) or a non-integer value for an integer option.
void setSlamOption(SlamOptions* options, const std::string& name, double value);

/// The option's current value.
double getSlamOption(const SlamOptions& options, const std::string& name);

}  // namespace slam
}  // namespace aos
