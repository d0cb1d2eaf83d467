#include "active_object_search/mapping/octo_mapper.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace aos {
namespace mapping {

OctoMapper::OctoMapper(const OctoMapperOptions& options)
    : options_(options), tree_(std::make_shared<octomap::OcTree>(options.resolution)) {
  tree_->setProbHit(options.prob_hit);
  tree_->setProbMiss(options.prob_miss);
  tree_->setClampingThresMin(options.clamp_min);
  tree_->setClampingThresMax(options.clamp_max);
  tree_->setOccupancyThres(options.occupancy_threshold);
}

void OctoMapper::setTree(std::shared_ptr<octomap::OcTree> tree) {
  if (!tree) throw std::invalid_argument("OctoMapper::setTree: no tree");
  if (std::fabs(tree->getResolution() - options_.resolution) > 1e-9)
    throw std::invalid_argument("OctoMapper::setTree: tree resolution " +
                                std::to_string(tree->getResolution()) + " differs from " +
                                std::to_string(options_.resolution));
  tree->setProbHit(options_.prob_hit);
  tree->setProbMiss(options_.prob_miss);
  tree->setClampingThresMin(options_.clamp_min);
  tree->setClampingThresMax(options_.clamp_max);
  tree->setOccupancyThres(options_.occupancy_threshold);
  tree_ = std::move(tree);
}

OctoUpdateStats OctoMapper::processCloud(const PreparedCloud& cloud, const Rigid3& map_from_base) {
  OctoUpdateStats stats;
  if (cloud.obstacles.empty() && cloud.clear_only.empty()) return stats;
  if (tree_.use_count() > 1) {  // shared with another particle: copy before writing
    tree_ = std::make_shared<octomap::OcTree>(*tree_);
    stats.copied = true;
  }
  const Point3 o = map_from_base.apply(cloud.origin);
  const octomap::point3d origin(static_cast<float>(o.x), static_cast<float>(o.y),
                                static_cast<float>(o.z));
  auto toCloud = [&](const std::vector<Point3>& pts) {
    octomap::Pointcloud pc;
    pc.reserve(pts.size());
    for (const Point3& p : pts) {
      const Point3 m = map_from_base.apply(p);
      pc.push_back(static_cast<float>(m.x), static_cast<float>(m.y), static_cast<float>(m.z));
    }
    return pc;
  };
  // liboctomap's ray casting: free voxels along each ray, occupied voxels at the ends
  octomap::KeySet free_cells, occupied_cells, ground_free, ground_end;
  tree_->computeUpdate(toCloud(cloud.obstacles), origin, free_cells, occupied_cells,
                       options_.max_range);
  tree_->computeUpdate(toCloud(cloud.clear_only), origin, ground_free, ground_end,
                       options_.max_range);
  free_cells.insert(ground_free.begin(), ground_free.end());
  free_cells.insert(ground_end.begin(), ground_end.end());  // ground ends clear, never occupy
  for (const octomap::OcTreeKey& k : occupied_cells) {
    free_cells.erase(k);  // a voxel holding an obstacle point is occupied (octomap_server)
    tree_->updateNode(k, true);  // inner nodes updated on the way (no full-tree pass)
  }
  for (const octomap::OcTreeKey& k : free_cells) tree_->updateNode(k, false);
  stats.occupied_cells = occupied_cells.size();
  stats.free_cells = free_cells.size();
  return stats;
}

double OctoMapper::occupancy(double x, double y, double z) const {
  const octomap::OcTreeNode* n = tree_->search(x, y, z);
  return n == nullptr ? -1.0 : n->getOccupancy();
}

void OctoMapper::forEachOccupiedLeaf(
    double max_z, const std::function<void(double, double, double, double, double)>& f) const {
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    const double p = it->getOccupancy();
    if (!(p > options_.occupancy_threshold)) continue;
    if (!(it.getZ() < max_z)) continue;
    f(it.getX(), it.getY(), it.getZ(), it.getSize(), p);
  }
}

}  // namespace mapping
}  // namespace aos
