// Per-class detection ranges of the object maps (package addition to Eq. 5.5,
// config/detection_ranges.yaml, docs/mapping.md): class names resolved through
// data/coco_classes.txt as the Python side does (active_object_search.core.vocab), the
// table checked and written into ObjectMapperOptions. ROS-free: mapping_node turns its
// ~detection_ranges XmlRpc struct, mapping_offline the YAML file, into a DetectionRangeTable.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "active_object_search/mapping/mapping_options.h"

namespace aos {
namespace mapping {

/// One row of data/coco_classes.txt.
struct ObjectClassName {
  std::string name;          ///< official COCO name ("dining table")
  std::string darknet_name;  ///< coco.names spelling ("diningtable")
  int object_id = -1;        ///< 0..60 among the used rows in file order, -1 when unused
};

/// Lower case, '-' and '_' as spaces, words joined by single '_' (vocab.normalise_name).
std::string normaliseClassName(const std::string& name);

/// The 80 rows of data/coco_classes.txt (4 tab-separated columns: name, COCO id, darknet
/// name, used 0/1; blank and '#' lines skipped); std::runtime_error naming the file and line
/// for a malformed row or when the used rows are not kObjectClasses.
std::vector<ObjectClassName> readObjectClassNames(const std::string& path);

/// Object id of a used class by its official or darknet name in any mix of case, spaces,
/// '_' and '-' (also without the separators: "diningtable"), as vocab.ObjectVocabulary.
/// std::invalid_argument for an unknown or unused class.
int objectClassId(const std::vector<ObjectClassName>& classes, const std::string& name);

/// class name (or `default`) -> {key -> value}, the keys `near` and `far` [m].
using DetectionRangeTable = std::map<std::string, std::map<std::string, double>>;

/// Writes the table into options->detection_near / detection_far: `default` first for every
/// class (absent: the classes keep their values), then each named class. std::invalid_argument
/// naming `parameter` and the entry for an unknown class, a missing or unknown key, a
/// negative or non-finite value or far < near; options is left unchanged then.
void setDetectionRanges(ObjectMapperOptions* options, const DetectionRangeTable& table,
                        const std::vector<ObjectClassName>& classes,
                        const std::string& parameter = "detection_ranges");

/// A YAML flow mapping of numbers, "{near: 0.6, far: 1.4}" (the shape of the entries of
/// config/detection_ranges.yaml); std::invalid_argument naming `parameter` otherwise.
std::map<std::string, double> parseFlowMapping(const std::string& text, const std::string& parameter);

}  // namespace mapping
}  // namespace aos
