// One particle's 3D map (thesis 5.5.1, 6.5.2, listing 6.7): a liboctomap OcTree updated by
// liboctomap's own ray casting (computeUpdate). Copies share the tree until one of them
// writes (copy-on-write), so the particles after a resampling cost a pointer each.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>

#include <octomap/OcTree.h>

#include "active_object_search/mapping/cloud_preparation.h"
#include "active_object_search/mapping/mapping_options.h"
#include "active_object_search/mapping/rigid3.h"

namespace aos {
namespace mapping {

struct OctoUpdateStats {
  std::size_t occupied_cells = 0;  ///< voxels marked occupied by this cloud
  std::size_t free_cells = 0;      ///< voxels marked free
  bool copied = false;             ///< the tree was shared and had to be copied first
};

class OctoMapper {
 public:
  explicit OctoMapper(const OctoMapperOptions& options = {});

  const OctoMapperOptions& options() const { return options_; }

  /// Inserts a prepared cloud (robot frame) seen from the robot pose map_from_base:
  /// obstacle points end their rays in an occupied voxel, clear-only points (ground,
  /// above the robot) only clear the voxels on their rays and at their ends.
  OctoUpdateStats processCloud(const PreparedCloud& cloud, const Rigid3& map_from_base);

  /// P(occ) of the leaf holding (x, y, z), or -1 where the tree knows nothing.
  double occupancy(double x, double y, double z) const;
  /// Calls f(x, y, z, size, p_occ) for every leaf with p_occ > occupancy_threshold whose
  /// centre lies below max_z (leaves of pruned subtrees may be larger than the resolution).
  void forEachOccupiedLeaf(double max_z,
                           const std::function<void(double, double, double, double, double)>& f) const;

  std::size_t leafCount() const { return tree_->getNumLeafNodes(); }
  std::size_t memoryUsage() const { return tree_->memoryUsage(); }
  const octomap::OcTree& tree() const { return *tree_; }
  bool sharesTreeWith(const OctoMapper& other) const { return tree_ == other.tree_; }
  /// Takes over a tree read from a file (restore): std::invalid_argument for a null tree
  /// or one of another resolution; the options' sensor model and clamping are set on it.
  void setTree(std::shared_ptr<octomap::OcTree> tree);

 private:
  OctoMapperOptions options_;
  std::shared_ptr<octomap::OcTree> tree_;
};

}  // namespace mapping
}  // namespace aos
