// makeRoomSnapshot: one particle's semantic room map copied into the plain RoomSnapshot of
// the hybrid-map layer (6.5.2 "copy the interesting data from the mapping structure").
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_object_search/hybrid_mapper/hybrid_mapper.h"

namespace aos {
namespace hybrid_mapper {

using hybrid_map::RoomSnapshot;

namespace {

// Cells of `from` (same resolution, cell corners on the same lattice) set where
// `from` is known, on `to`'s geometry.
std::vector<std::uint8_t> knownMask(const slam::TernaryMap& from, const slam::TernaryMap& to) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(to.width) * to.height, 0);
  if (from.width <= 0 || from.height <= 0 || to.resolution <= 0.0) return mask;
  const int dx = static_cast<int>(std::lround((from.origin_x - to.origin_x) / to.resolution));
  const int dy = static_cast<int>(std::lround((from.origin_y - to.origin_y) / to.resolution));
  for (int y = 0; y < from.height; ++y) {
    const int ty = y + dy;
    if (ty < 0 || ty >= to.height) continue;
    for (int x = 0; x < from.width; ++x) {
      const int tx = x + dx;
      if (tx < 0 || tx >= to.width) continue;
      if (from.data[static_cast<std::size_t>(y) * from.width + x] != -1)
        mask[static_cast<std::size_t>(ty) * to.width + tx] = 1;
    }
  }
  return mask;
}

}  // namespace

RoomSnapshot makeRoomSnapshot(const mapping::RoomMapper& mapper, std::size_t particle,
                              int object_id) {
  if (particle >= mapper.particleCount())
    throw std::out_of_range("makeRoomSnapshot: particle " + std::to_string(particle) + " of " +
                            std::to_string(mapper.particleCount()));
  if (object_id < 0 || object_id >= hybrid_map::kNumObjects)
    throw std::out_of_range("makeRoomSnapshot: object id " + std::to_string(object_id) +
                            " outside [0, " + std::to_string(hybrid_map::kNumObjects) + ")");
  const mapping::ParticleMaps& maps = mapper.maps(particle);
  const mapping::MappingOptions& o = mapper.options();
  RoomSnapshot s;
  s.room_id = mapper.roomId();
  s.object_id = object_id;
  s.robot_pose = mapper.slam().particle(particle).pose;

  // ---- 2D layers on the navigation grid ----------------------------------------------------
  s.navigation = mapper.navigationMap(particle);
  const slam::TernaryMap& nav = s.navigation;
  s.lidar_seen = knownMask(mapper.slamMap(particle), nav);
  const std::size_t cells = static_cast<std::size_t>(nav.width) * nav.height;
  s.camera_seen.assign(cells, 0);
  const mapping::RoomTypeMapper& rt = maps.room_types;
  int rx0, ry0, rx1, ry1;
  if (cells > 0 && rt.bounds(&rx0, &ry0, &rx1, &ry1)) {
    const double rres = rt.resolution();
    for (int y = 0; y < nav.height; ++y) {
      const double wy = nav.origin_y + (y + 0.5) * nav.resolution;
      const int iy = static_cast<int>(std::floor(wy / rres));
      if (iy < ry0 || iy > ry1) continue;
      for (int x = 0; x < nav.width; ++x) {
        const double wx = nav.origin_x + (x + 0.5) * nav.resolution;
        const int ix = static_cast<int>(std::floor(wx / rres));
        if (ix < rx0 || ix > rx1 || rt.seenCount(ix, iy) <= 0) continue;
        const std::size_t c = static_cast<std::size_t>(y) * nav.width + x;
        if (s.room_types.empty()) s.room_types.assign(cells * hybrid_map::kNumRoomTypes, 0.0f);
        s.camera_seen[c] = 1;
        const std::vector<float> p = rt.distribution(ix, iy);
        std::copy(p.begin(), p.end(), s.room_types.begin() + c * hybrid_map::kNumRoomTypes);
      }
    }
  }

  // ---- 3D grid: navigation bounds plus the tree's, at the OctoMap resolution ----------------
  const octomap::OcTree& tree = maps.octo.tree();
  const double res = o.octo.resolution;
  double x0 = nav.origin_x, y0 = nav.origin_y;
  double x1 = nav.origin_x + nav.width * nav.resolution, y1 = nav.origin_y + nav.height * nav.resolution;
  double z0 = 0.0, z1 = o.octo.robot_height;
  if (tree.getNumLeafNodes() > 0) {
    double mx, my, mz, Mx, My, Mz;
    tree.getMetricMin(mx, my, mz);
    tree.getMetricMax(Mx, My, Mz);
    if (cells == 0) {
      x0 = mx, y0 = my, x1 = Mx, y1 = My;
    }
    x0 = std::min(x0, mx), y0 = std::min(y0, my), z0 = std::min(z0, mz);
    x1 = std::max(x1, Mx), y1 = std::max(y1, My), z1 = std::max(z1, Mz);
  }
  int kx0 = static_cast<int>(std::floor(x0 / res + 1e-9)), ky0 = static_cast<int>(std::floor(y0 / res + 1e-9));
  int kz0 = static_cast<int>(std::floor(z0 / res + 1e-9));
  int kx1 = static_cast<int>(std::ceil(x1 / res - 1e-9)), ky1 = static_cast<int>(std::ceil(y1 / res - 1e-9));
  int kz1 = static_cast<int>(std::ceil(z1 / res - 1e-9));
  // ... and every touched voxel of the class's Object-Map (same lattice: floor(coord / res))
  const mapping::ObjectMap& om = maps.objects.map(object_id);
  if (std::fabs(om.resolution() - res) > 1e-9)
    throw std::invalid_argument("makeRoomSnapshot: object map resolution " +
                                std::to_string(om.resolution()) + " differs from the OctoMap's " +
                                std::to_string(res));
  om.forEach([&](const mapping::VoxelKey& k, double) {
    kx0 = std::min(kx0, k.x), ky0 = std::min(ky0, k.y), kz0 = std::min(kz0, k.z);
    kx1 = std::max(kx1, k.x + 1), ky1 = std::max(ky1, k.y + 1), kz1 = std::max(kz1, k.z + 1);
  });
  hybrid_map::VoxelGridGeometry& g = s.voxels;
  g.resolution = res;
  g.origin_x = kx0 * res, g.origin_y = ky0 * res, g.origin_z = kz0 * res;
  g.size_x = static_cast<std::uint32_t>(std::max(0, kx1 - kx0));
  g.size_y = static_cast<std::uint32_t>(std::max(0, ky1 - ky0));
  g.size_z = static_cast<std::uint32_t>(std::max(0, kz1 - kz0));
  auto inside = [&](int kx, int ky, int kz) {
    return kx >= kx0 && kx < kx1 && ky >= ky0 && ky < ky1 && kz >= kz0 && kz < kz1;
  };
  auto index = [&](int kx, int ky, int kz) {
    return g.index(static_cast<std::uint32_t>(kx - kx0), static_cast<std::uint32_t>(ky - ky0),
                   static_cast<std::uint32_t>(kz - kz0));
  };
  const double occ_thresh = o.octo.occupancy_threshold, ground_margin = o.octo.ground_margin;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double size = it.getSize(), half = 0.5 * size;
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const int lx = static_cast<int>(std::lround((it.getX() - half) / res));
    const int ly = static_cast<int>(std::lround((it.getY() - half) / res));
    const int lz = static_cast<int>(std::lround((it.getZ() - half) / res));
    const float p = static_cast<float>(it->getOccupancy());
    for (int kz = lz; kz < lz + n; ++kz) {
      // a free voxel reaching below the ground margin holds the floor (ground points only
      // clear, 6.5.2)
      const bool ground = kz * res < ground_margin && !(p > occ_thresh);
      for (int ky = ly; ky < ly + n; ++ky)
        for (int kx = lx; kx < lx + n; ++kx) {
          if (!inside(kx, ky, kz)) continue;
          hybrid_map::OccupancyVoxel v;
          v.index = index(kx, ky, kz);
          v.p_occ = p;
          v.ground = ground;
          v.updates = 0;
          s.occupancy.push_back(v);
        }
    }
  }

  // ---- Object-Map of the class ---------------------------------------------------------------
  om.forEach([&](const mapping::VoxelKey& k, double v) {
    if (!inside(k.x, k.y, k.z)) return;
    s.object_map.push_back({index(k.x, k.y, k.z), static_cast<float>(v)});
  });
  return s;
}

}  // namespace hybrid_mapper
}  // namespace aos
