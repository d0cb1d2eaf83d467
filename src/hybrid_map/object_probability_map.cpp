#include "active_object_search/hybrid_map/object_probability_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace aos {
namespace hybrid_map {

// Eq. 5.10.
RoomTypeDistribution averageRoomType(const std::vector<float>& room_types,
                                     const std::vector<std::uint8_t>& mask,
                                     std::size_t* cells_used) {
  RoomTypeDistribution avg{};
  std::size_t used = 0;
  for (std::size_t c = 0; c < mask.size(); ++c) {
    if (!mask[c]) continue;
    const float* p = &room_types[c * kNumRoomTypes];
    for (int r = 0; r < kNumRoomTypes; ++r) avg[static_cast<std::size_t>(r)] += p[r];
    ++used;
  }
  if (cells_used) *cells_used = used;
  for (double& v : avg) v = used ? v / static_cast<double>(used) : 1.0 / kNumRoomTypes;
  return avg;
}

// Eq. 5.11, written as P_avg + G * (P(R_c2) - P_avg)[c2 seen by camera]: G sums to 1, so
// every cell not seen by the camera (and every cell beyond the grid) contributes P_avg.
std::vector<double> estimateRoomTypes(int width, int height, const std::vector<float>& room_types,
                                      const std::vector<std::uint8_t>& camera_seen,
                                      const RoomTypeDistribution& p_avg, double sigma_cells,
                                      const std::vector<std::uint8_t>& want) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  constexpr int R = kNumRoomTypes;
  std::vector<double> out(n * R, 0.0);
  if (n == 0) return out;
  const int radius = std::max(0, static_cast<int>(std::ceil(3.0 * sigma_cells)));
  std::vector<double> g(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  for (int k = -radius; k <= radius; ++k) {
    const double v = sigma_cells > 0.0 ? std::exp(-0.5 * k * k / (sigma_cells * sigma_cells))
                                       : (k == 0 ? 1.0 : 0.0);
    g[static_cast<std::size_t>(k + radius)] = v;
    sum += v;
  }
  for (double& v : g) v /= sum;
  // Cells whose horizontal pass is needed: within the kernel's reach above or below a
  // wanted cell of the same column.
  std::vector<std::uint8_t> needed(n, 0);
  for (int x = 0; x < width; ++x) {
    int last_want = -1000000;
    for (int y = 0; y < height; ++y) {
      if (want[static_cast<std::size_t>(y) * width + x]) last_want = y;
      if (y - last_want <= radius) needed[static_cast<std::size_t>(y) * width + x] = 1;
    }
    last_want = 1000000;
    for (int y = height - 1; y >= 0; --y) {
      if (want[static_cast<std::size_t>(y) * width + x]) last_want = y;
      if (last_want - y <= radius) needed[static_cast<std::size_t>(y) * width + x] = 1;
    }
  }
  // Differences D = P - P_avg on camera cells (float, contiguous over the 60 types so that
  // the inner loops vectorise).
  std::vector<float> g32(g.begin(), g.end());
  float avg32[R];
  for (int r = 0; r < R; ++r) avg32[r] = static_cast<float>(p_avg[static_cast<std::size_t>(r)]);
  // Horizontal pass (gathered at the needed cells).
  std::vector<float> hpass(n * R, 0.0f);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * width + x;
      if (!needed[c]) continue;
      float* dst = &hpass[c * R];
      for (int k = std::max(0, x - radius); k <= std::min(width - 1, x + radius); ++k) {
        const std::size_t src_cell = static_cast<std::size_t>(y) * width + k;
        if (!camera_seen[src_cell]) continue;
        const float wk = g32[static_cast<std::size_t>(k - x + radius)];
        const float* p = &room_types[src_cell * R];
        for (int r = 0; r < R; ++r) dst[r] += wk * (p[r] - avg32[r]);
      }
    }
  // Vertical pass, only where wanted.
  float acc[R];
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t c = static_cast<std::size_t>(y) * width + x;
      if (!want[c]) continue;
      for (int r = 0; r < R; ++r) acc[r] = 0.0f;
      for (int k = std::max(0, y - radius); k <= std::min(height - 1, y + radius); ++k) {
        const float wk = g32[static_cast<std::size_t>(k - y + radius)];
        const float* src = &hpass[(static_cast<std::size_t>(k) * width + x) * R];
        for (int r = 0; r < R; ++r) acc[r] += wk * src[r];
      }
      double* dst = &out[c * R];
      for (int r = 0; r < R; ++r)
        dst[r] = std::max(0.0, p_avg[static_cast<std::size_t>(r)] + static_cast<double>(acc[r]));
    }
  }
  return out;
}

// Eq. 5.13.
double roomTypeObjectProbability(const double* p_room, const RoomObjectMatrix& kb_star,
                                 int object) {
  double p = 0.0;
  for (int r = 0; r < kNumRoomTypes; ++r) p += p_room[r] * kb_star.at(r, object);
  return p;
}

// Eq. 5.14 with Z of Eq. 5.15.
double fuseObjectProbability(double p_room_type, double p_object_map) {
  const double num = p_room_type * p_object_map;
  const double z = num + (1.0 - p_room_type) * (1.0 - p_object_map);
  return z > 0.0 ? num / z : 0.5;
}

namespace {

std::string mapName(int room_id) {
  return "Object-Probability-Map of room " + std::to_string(room_id);
}

void checkObject(const RoomSnapshot& room, int object) {
  const std::string who = mapName(room.room_id);
  if (object < 0 || object >= kNumObjects)
    throw std::invalid_argument(who + ": object id " + std::to_string(object) +
                                " outside [0, " + std::to_string(kNumObjects) + ")");
  if (!room.object_map.empty() && room.object_id != object)
    throw std::invalid_argument(who + ": the snapshot holds the Object-Map of object " +
                                std::to_string(room.object_id) + ", not " +
                                std::to_string(object));
}

}  // namespace

ObjectProbabilityBase computeObjectProbabilityBase(const RoomSnapshot& room,
                                                   const RoomRegion& region,
                                                   const ObjectProbabilityOptions& options) {
  const std::string who = mapName(room.room_id);
  const slam::TernaryMap& nav = room.navigation;
  const std::size_t ncells = nav.data.size();
  if (region.in_room.size() != ncells)
    throw std::invalid_argument(who + ": region does not match the navigation map");
  bool any_camera = false;
  for (std::uint8_t c : room.camera_seen) any_camera = any_camera || c;
  if (any_camera && room.room_types.size() != ncells * kNumRoomTypes)
    throw std::invalid_argument(who + ": room_types has " +
                                std::to_string(room.room_types.size()) + " values, expected " +
                                std::to_string(ncells * kNumRoomTypes));
  const VoxelGridGeometry& geo = room.voxels;
  if (geo.numVoxels() > 0 && !(geo.resolution > 0.0 && std::isfinite(geo.resolution)))
    throw std::invalid_argument(who + ": voxel resolution must be finite and > 0");
  if (!std::isfinite(geo.origin_x) || !std::isfinite(geo.origin_y) ||
      !std::isfinite(geo.origin_z))
    throw std::invalid_argument(who + ": voxel grid origin is not finite");
  if (geo.numVoxels() > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument(who + ": voxel grid too large for 32-bit indexes");

  ObjectProbabilityBase out;
  out.room_id = room.room_id;
  out.geometry = geo;
  const std::size_t nv = geo.numVoxels(), ncol = geo.numColumns();
  out.update_counts.assign(nv, 0);
  out.explored_columns.assign(ncol, 0);
  out.candidate_start.push_back(0);

  // Eq. 5.10 over the room's camera-seen cells.
  std::vector<std::uint8_t> camera_in_room(ncells, 0);
  if (any_camera)
    for (std::size_t i = 0; i < ncells; ++i)
      camera_in_room[i] = room.camera_seen[i] && region.in_room[i];
  out.average_room_type = averageRoomType(room.room_types, camera_in_room, &out.camera_cells);
  if (nv == 0) return out;

  // Dense 3D layers.
  std::vector<float> p_occ(nv, -1.0f);  // -1: unknown
  std::vector<std::uint8_t> ground(nv, 0);
  for (const OccupancyVoxel& v : room.occupancy) {
    if (v.index >= nv)
      throw std::invalid_argument(who + ": occupancy voxel index " + std::to_string(v.index) +
                                  " outside the grid of " + std::to_string(nv));
    if (!(v.p_occ >= 0.0f && v.p_occ <= 1.0f))
      throw std::invalid_argument(who + ": occupancy voxel " + std::to_string(v.index) +
                                  " has P(occ) " + std::to_string(v.p_occ));
    p_occ[v.index] = v.p_occ;
    ground[v.index] = v.ground ? 1 : 0;
    out.update_counts[v.index] = v.updates;
  }

  // 2D layers sampled at the column centres.
  const int sx = static_cast<int>(geo.size_x), sy = static_cast<int>(geo.size_y);
  std::vector<std::int64_t> nav_cell(ncol, -1);
  std::vector<std::uint8_t> cam_col(ncol, 0), want(ncol, 0);
  std::vector<float> rt_col(any_camera ? ncol * kNumRoomTypes : 0, 0.0f);
  for (int y = 0; y < sy; ++y)
    for (int x = 0; x < sx; ++x) {
      const std::size_t col = static_cast<std::size_t>(y) * sx + x;
      if (ncells == 0 || !(nav.resolution > 0.0)) continue;
      const double cx = geo.origin_x + (x + 0.5) * geo.resolution;
      const double cy = geo.origin_y + (y + 0.5) * geo.resolution;
      int ix = -1, iy = -1;
      if (!cellCoordinate(cx, nav.origin_x, nav.resolution, &ix) ||
          !cellCoordinate(cy, nav.origin_y, nav.resolution, &iy))
        continue;
      if (ix < 0 || iy < 0 || ix >= nav.width || iy >= nav.height) continue;
      const std::size_t c = static_cast<std::size_t>(iy) * nav.width + ix;
      if (!region.in_room[c]) continue;
      nav_cell[col] = static_cast<std::int64_t>(c);
      out.explored_columns[col] = 1;
      ++out.num_explored_columns;
      out.columns.push_back(static_cast<std::uint32_t>(col));
      if (nav.data[c] == 100) ++out.num_occupied_columns;
      if (any_camera && room.camera_seen[c]) {
        cam_col[col] = 1;
        std::copy_n(&room.room_types[c * kNumRoomTypes], kNumRoomTypes,
                    &rt_col[col * kNumRoomTypes]);
      } else {
        want[col] = 1;
      }
    }
  // Eq. 5.11 for the explored columns the camera never saw.
  const std::vector<double> estimated =
      estimateRoomTypes(sx, sy, rt_col, cam_col, out.average_room_type,
                        options.gaussian_sigma / geo.resolution, want);
  // P(R_c) per explored column: the camera's (float, exactly as a double) or the estimate.
  out.room_types.resize(out.columns.size() * kNumRoomTypes);
  for (std::size_t k = 0; k < out.columns.size(); ++k) {
    const std::size_t col = out.columns[k];
    double* dst = &out.room_types[k * kNumRoomTypes];
    if (cam_col[col]) {
      for (int r = 0; r < kNumRoomTypes; ++r)
        dst[r] = rt_col[col * kNumRoomTypes + static_cast<std::size_t>(r)];
    } else {
      std::copy_n(&estimated[col * kNumRoomTypes], kNumRoomTypes, dst);
    }
  }
  // Candidate voxels (post-processing of 5.5.5) per explored column, bottom up: the 3D
  // map's band below robot_height (above it points only clear, nothing is ever occupied),
  // never over a free navigation cell ("if there would be an object, the robot would not
  // be able to drive there"), not known free, not ground.
  std::uint32_t nz = 0;
  while (nz < geo.size_z && geo.origin_z + (nz + 0.5) * geo.resolution < options.robot_height) ++nz;
  for (const std::uint32_t col : out.columns) {
    const bool drivable = nav.data[static_cast<std::size_t>(nav_cell[col])] == 0;
    if (!drivable)
      for (std::uint32_t z = 0; z < nz; ++z) {
        const std::size_t i = col + ncol * z;
        const bool known = p_occ[i] >= 0.0f;
        const bool is_free = known && p_occ[i] < options.occupancy_threshold;
        if ((known && ground[i]) || is_free) continue;
        out.candidates.push_back(static_cast<std::uint32_t>(i));
        out.candidate_occupancy.push_back(p_occ[i]);
      }
    if (out.candidates.size() > out.candidate_start.back()) ++out.num_candidate_columns;
    out.candidate_start.push_back(static_cast<std::uint32_t>(out.candidates.size()));
  }
  return out;
}

ObjectProbabilityMap objectProbabilityMapFromBase(const ObjectProbabilityBase& base,
                                                  const RoomSnapshot& room,
                                                  const RoomObjectMatrix& kb_star, int object,
                                                  const ObjectProbabilityOptions& options) {
  checkObject(room, object);
  const std::string who = mapName(room.room_id);
  ObjectProbabilityMap out;
  out.room_id = base.room_id;
  out.object_id = object;
  out.geometry = base.geometry;
  const std::size_t nv = base.geometry.numVoxels(), ncol = base.geometry.numColumns();
  out.data.assign(nv, 0.0f);
  out.update_counts = base.update_counts;
  out.data_2d.assign(ncol, 0.0f);
  out.explored_columns = base.explored_columns;
  out.num_explored_columns = base.num_explored_columns;
  out.num_occupied_columns = base.num_occupied_columns;
  out.num_candidate_columns = base.num_candidate_columns;
  out.average_room_type = base.average_room_type;
  out.camera_cells = base.camera_cells;
  if (nv == 0) return out;
  std::vector<float> p_obj(nv, static_cast<float>(options.object_prior));
  for (const ObjectVoxel& v : room.object_map) {
    if (v.index >= nv)
      throw std::invalid_argument(who + ": object voxel index " + std::to_string(v.index) +
                                  " outside the grid of " + std::to_string(nv));
    if (!(v.p >= 0.0f && v.p <= 1.0f))
      throw std::invalid_argument(who + ": object voxel " + std::to_string(v.index) +
                                  " has probability " + std::to_string(v.p));
    p_obj[v.index] = v.p;
  }
  for (std::size_t k = 0; k < base.columns.size(); ++k) {
    const std::uint32_t b = base.candidate_start[k], e = base.candidate_start[k + 1];
    if (b == e) continue;
    // Eq. 5.13, spread over the column's candidates: the column keeps a_c
    const double a_col =
        roomTypeObjectProbability(&base.room_types[k * kNumRoomTypes], kb_star, object);
    const double a_v = 1.0 - std::pow(1.0 - a_col, 1.0 / static_cast<int>(e - b));
    double log_none = 0.0;
    for (std::uint32_t c = b; c < e; ++c) {
      const std::size_t i = base.candidates[c];
      const float po = base.candidate_occupancy[c];
      const double occ = po >= 0.0f ? po : options.unknown_occupancy;
      const double v = unconditionalObjectProbability(p_obj[i], occ);   // Eq. 5.6
      const double p = std::max(fuseObjectProbability(a_v, v),           // Eq. 5.14
                                options.min_probability_factor * a_v);
      out.data[i] = static_cast<float>(p);
      log_none += std::log1p(-std::min(p, 1.0 - 1e-12));
    }
    out.data_2d[base.columns[k]] = static_cast<float>(-std::expm1(log_none));
  }
  return out;
}

ObjectProbabilityMap computeObjectProbabilityMap(const RoomSnapshot& room,
                                                 const RoomRegion& region,
                                                 const RoomObjectMatrix& kb_star, int object,
                                                 const ObjectProbabilityOptions& options) {
  checkObject(room, object);
  return objectProbabilityMapFromBase(computeObjectProbabilityBase(room, region, options), room,
                                      kb_star, object, options);
}

}  // namespace hybrid_map
}  // namespace aos
