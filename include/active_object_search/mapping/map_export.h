// Files of the mapping output directory (docs/mapping.md): map_server PGM + YAML, numpy
// .npy arrays (format 1.0, little endian, C order). Each written to a temporary name and
// renamed, so a reader never sees half a file. std::runtime_error naming the path on failure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "active_object_search/slam/occupancy_map.h"

namespace aos {
namespace mapping {

/// map_server's trinary PGM: 0 occupied, 254 free, 205 unknown; row 0 is the top (largest y).
void writePgm(const std::string& path, const slam::TernaryMap& map);
/// map_server's YAML beside it (image, resolution, origin [x, y, 0], negate 0,
/// occupied_thresh 0.65, free_thresh 0.196).
void writeMapYaml(const std::string& path, const std::string& image, const slam::TernaryMap& map);

/// A .npy file of float32 values with the given shape (C order).
void writeNpy(const std::string& path, const std::vector<float>& data,
              const std::vector<std::size_t>& shape);
/// A .npy file of uint8 values with the given shape (C order).
void writeNpy(const std::string& path, const std::vector<std::uint8_t>& data,
              const std::vector<std::size_t>& shape);

/// The header of a .npy file (magic, version 1.0, padded dict) for dtype descr, e.g. "<f4".
std::string npyHeader(const std::string& descr, const std::vector<std::size_t>& shape);

/// Writes `content` to path atomically (temporary file, then rename).
void writeFileAtomic(const std::string& path, const std::string& content);

}  // namespace mapping
}  // namespace aos
