// Save and restore of the topology (rooms, doorways with their poses in both rooms,
// visited / explored flags, current room), beyond the thesis' session-only map (7.3.2).
// The format is a small YAML document (docs/hybrid_map.md "Save and restore"), written
// atomically and protected by a checksum so a partial or corrupt file is refused.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "active_object_search/hybrid_map/hybrid_map_options.h"
#include "active_object_search/hybrid_map/topological_map.h"

namespace aos {
namespace hybrid_map {

/// A topology file that cannot be used; what() names the file, the line and the problem.
class MapFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The document for `map` (ends with its checksum line).
std::string serializeTopology(const TopologicalMap& map);

/// Parses a document; `name` (a file name) goes into the error messages. Throws
/// MapFormatError for anything but a complete, unmodified, consistent document.
TopologicalMap parseTopology(const std::string& text, const std::string& name,
                             const TopologyOptions& options = TopologyOptions());

/// FNV-1a 64-bit hash of `bytes`: the checksum of the topology file and of the saved map
/// directory's manifest and files (hybrid_mapper/map_store.h).
std::uint64_t fnv1a64(const std::string& bytes);

/// Writes `text` to `path` atomically: a temporary file in the same directory, flushed to
/// disk, then renamed over `path`; on failure the temporary is removed, `path` keeps its
/// previous content and std::runtime_error says why.
void writeFileAtomically(const std::string& path, const std::string& text);

void saveTopology(const TopologicalMap& map, const std::string& path);
/// Throws MapFormatError (unreadable, partial, corrupt or inconsistent file).
TopologicalMap loadTopology(const std::string& path,
                            const TopologyOptions& options = TopologyOptions());

}  // namespace hybrid_map
}  // namespace aos
