// makeRoomSnapshot: one particle's semantic room map copied into the plain RoomSnapshot of
// the hybrid-map layer (6.5.2 "copy the interesting data from the mapping structure").
#include <algorithm>
#include <limits>
#include <cmath>
#include <stdexcept>
#include <string>

#include "active_object_search/hybrid_mapper/hybrid_mapper.h"
#include "active_object_search/mapping/navigation_map.h"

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
  return makeRoomSnapshot(mapper, particle, object_id, nullptr);
}

namespace {

void checkIds(const mapping::RoomMapper& mapper, std::size_t particle, int object_id) {
  if (particle >= mapper.particleCount())
    throw std::out_of_range("makeRoomSnapshot: particle " + std::to_string(particle) + " of " +
                            std::to_string(mapper.particleCount()));
  if (object_id < 0 || object_id >= hybrid_map::kNumObjects)
    throw std::out_of_range("makeRoomSnapshot: object id " + std::to_string(object_id) +
                            " outside [0, " + std::to_string(hybrid_map::kNumObjects) + ")");
}

// The grid bounds: `b` (maps) extended by every touched voxel of the object's map.
void extendByObjectMap(const mapping::ObjectMap& om, int* b) {
  om.forEach([&](const mapping::VoxelKey& k, double) {
    b[0] = std::min(b[0], k.x), b[1] = std::min(b[1], k.y), b[2] = std::min(b[2], k.z);
    b[3] = std::max(b[3], k.x + 1), b[4] = std::max(b[4], k.y + 1), b[5] = std::max(b[5], k.z + 1);
  });
}

// The class's Object-Map voxels inside the grid [b0, b1) of geometry g.
void fillObjectMap(const mapping::ObjectMap& om, const int* b, const hybrid_map::VoxelGridGeometry& g,
                   std::vector<hybrid_map::ObjectVoxel>* out) {
  om.forEach([&](const mapping::VoxelKey& k, double v) {
    if (!(k.x >= b[0] && k.x < b[3] && k.y >= b[1] && k.y < b[4] && k.z >= b[2] && k.z < b[5]))
      return;
    out->push_back({g.index(static_cast<std::uint32_t>(k.x - b[0]),
                            static_cast<std::uint32_t>(k.y - b[1]),
                            static_cast<std::uint32_t>(k.z - b[2])),
                    static_cast<float>(v)});
  });
}

}  // namespace

bool snapshotForObject(const RoomSnapshot& other, const SnapshotBounds& bounds,
                       const mapping::RoomMapper& mapper, std::size_t particle, int object_id,
                       RoomSnapshot* out) {
  checkIds(mapper, particle, object_id);
  const mapping::ObjectMap& om = mapper.maps(particle).objects.map(object_id);
  int b[6];
  std::copy(bounds.maps, bounds.maps + 6, b);
  extendByObjectMap(om, b);
  if (!std::equal(b, b + 6, bounds.grid)) return false;
  *out = other;
  out->object_id = object_id;
  out->object_map.clear();
  fillObjectMap(om, b, out->voxels, &out->object_map);
  return true;
}

RoomSnapshot makeRoomSnapshot(const mapping::RoomMapper& mapper, std::size_t particle,
                              int object_id, SnapshotBounds* bounds) {
  checkIds(mapper, particle, object_id);
  const mapping::ParticleMaps& maps = mapper.maps(particle);
  const mapping::MappingOptions& o = mapper.options();
  RoomSnapshot s;
  s.room_id = mapper.roomId();
  s.object_id = object_id;
  s.robot_pose = mapper.slam().particle(particle).pose;

  // ---- 2D layers on the navigation grid ----------------------------------------------------
  // (RoomMapper::navigationMap is projectDown of slamMap: the SLAM grid made ternary once)
  const slam::TernaryMap slam_map = mapper.slamMap(particle);
  s.navigation = mapping::projectDown(slam_map, maps.octo, o.octo.robot_height);
  const slam::TernaryMap& nav = s.navigation;
  s.lidar_seen = knownMask(slam_map, nav);
  const std::size_t cells = static_cast<std::size_t>(nav.width) * nav.height;
  s.camera_seen.assign(cells, 0);
  const mapping::RoomTypeMapper& rt = maps.room_types;
  // ---- 3D grid: navigation bounds plus the tree's, at the OctoMap resolution ----------------
  const octomap::OcTree& tree = maps.octo.tree();
  const double res = o.octo.resolution;
  double x0 = nav.origin_x, y0 = nav.origin_y;
  double x1 = nav.origin_x + nav.width * nav.resolution, y1 = nav.origin_y + nav.height * nav.resolution;
  double z0 = 0.0, z1 = o.octo.robot_height;
  // The tree's leaves once (getMetricMin / getMetricMax of a const tree each walk every
  // leaf; the same bounds: leaf centre -+ half its size).
  struct Leaf {
    double x, y, z, size;
    float p;
  };
  std::vector<Leaf> leaves;
  leaves.reserve(tree.size() / 2 + 1);
  double mx = std::numeric_limits<double>::max(), my = mx, mz = mx;
  double Mx = -std::numeric_limits<double>::max(), My = Mx, Mz = Mx;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const double size = it.getSize(), half = size / 2.0;
    const double lx = it.getX(), ly = it.getY(), lz = it.getZ();
    mx = std::min(mx, lx - half), my = std::min(my, ly - half), mz = std::min(mz, lz - half);
    Mx = std::max(Mx, lx + half), My = std::max(My, ly + half), Mz = std::max(Mz, lz + half);
    leaves.push_back({lx, ly, lz, size, static_cast<float>(it->getOccupancy())});
  }

  // C_seen of Eq. 5.10: cells the Room-Type-Map updated whose column the 3D map knows. The
  // view cone of Eq. 5.9 has no walls, the OctoMap's rays stop at the first surface: a
  // cone cell behind a wall is not seen by the camera (before, such cells let the room
  // region run through gaps in the walls, docs/hybrid_mapper.md). Without a 3D map yet
  // the cone is all there is.
  std::vector<std::uint8_t> column_known;
  if (!leaves.empty() && cells > 0) {
    column_known.assign(cells, 0);
    for (const Leaf& l : leaves) {
      const double half = l.size / 2.0;
      const int cx0 = std::max(0, static_cast<int>(std::floor((l.x - half - nav.origin_x) / nav.resolution + 1e-9)));
      const int cx1 = std::min(nav.width - 1, static_cast<int>(std::ceil((l.x + half - nav.origin_x) / nav.resolution - 1e-9)) - 1);
      const int cy0 = std::max(0, static_cast<int>(std::floor((l.y - half - nav.origin_y) / nav.resolution + 1e-9)));
      const int cy1 = std::min(nav.height - 1, static_cast<int>(std::ceil((l.y + half - nav.origin_y) / nav.resolution - 1e-9)) - 1);
      if (cx0 > cx1 || cy0 > cy1) continue;  // outside the navigation grid
      for (int y = cy0; y <= cy1; ++y)
        std::fill(column_known.begin() + static_cast<std::ptrdiff_t>(y) * nav.width + cx0,
                  column_known.begin() + static_cast<std::ptrdiff_t>(y) * nav.width + cx1 + 1, 1);
    }
  }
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
        if (ix < rx0 || ix > rx1) continue;
        int seen = 0;
        const float* p = rt.cell(ix, iy, &seen);
        if (seen <= 0) continue;
        const std::size_t c = static_cast<std::size_t>(y) * nav.width + x;
        if (!column_known.empty() && !column_known[c]) continue;
        if (s.room_types.empty()) s.room_types.assign(cells * hybrid_map::kNumRoomTypes, 0.0f);
        s.camera_seen[c] = 1;
        std::copy(p, p + hybrid_map::kNumRoomTypes, s.room_types.begin() + c * hybrid_map::kNumRoomTypes);
      }
    }
  }

  if (!leaves.empty()) {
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
  int b[6] = {kx0, ky0, kz0, kx1, ky1, kz1};
  if (bounds) std::copy(b, b + 6, bounds->maps);
  extendByObjectMap(om, b);
  if (bounds) std::copy(b, b + 6, bounds->grid);
  kx0 = b[0], ky0 = b[1], kz0 = b[2], kx1 = b[3], ky1 = b[4], kz1 = b[5];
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
  for (const Leaf& leaf : leaves) {
    const double size = leaf.size, half = 0.5 * size;
    const int n = std::max(1, static_cast<int>(std::lround(size / res)));
    const int lx = static_cast<int>(std::lround((leaf.x - half) / res));
    const int ly = static_cast<int>(std::lround((leaf.y - half) / res));
    const int lz = static_cast<int>(std::lround((leaf.z - half) / res));
    const float p = leaf.p;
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
  fillObjectMap(om, b, g, &s.object_map);
  return s;
}

}  // namespace hybrid_mapper
}  // namespace aos
