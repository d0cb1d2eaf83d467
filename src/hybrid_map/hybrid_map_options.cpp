#include "active_object_search/hybrid_map/hybrid_map_options.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace aos {
namespace hybrid_map {
namespace {

void require(bool ok, const char* component, const char* field, double value,
             const char* expected) {
  if (ok && std::isfinite(value)) return;
  std::ostringstream s;
  s << component << ": " << field << " must be " << expected << ", got " << value;
  throw std::invalid_argument(s.str());
}

}  // namespace

void MapSwitchOptions::validate() const {
  require(beyond_threshold >= 0.0, "MapSwitchOptions", "beyond_threshold", beyond_threshold,
          ">= 0 [m]");
  require(max_distance > beyond_threshold, "MapSwitchOptions", "max_distance", max_distance,
          "above beyond_threshold (or no doorway can ever be passed)");
}

void TopologyOptions::validate() const {
  require(loop_association_distance >= 0.0, "TopologyOptions", "loop_association_distance",
          loop_association_distance, ">= 0 [m]");
  require(loop_association_angle >= 0.0 && loop_association_angle <= M_PI, "TopologyOptions",
          "loop_association_angle", loop_association_angle, "in [0, pi] [rad]");
  require(known_room_distance >= 0.0, "TopologyOptions", "known_room_distance",
          known_room_distance, ">= 0 [m]");
  require(known_room_sight >= 0.0, "TopologyOptions", "known_room_sight", known_room_sight,
          ">= 0 [m]");
}

void ObjectProbabilityOptions::validate() const {
  const char* c = "ObjectProbabilityOptions";
  require(gaussian_sigma > 0.0, c, "gaussian_sigma", gaussian_sigma, "> 0 [m]");
  require(n_v >= 1.0, c, "n_v", n_v, ">= 1 [cells]");
  require(min_probability_factor >= 0.0 && min_probability_factor <= 1.0, c,
          "min_probability_factor", min_probability_factor, "in [0, 1]");
  require(object_prior > 0.0 && object_prior < 1.0, c, "object_prior", object_prior,
          "in (0, 1)");
  require(occupancy_threshold >= 0.0 && occupancy_threshold <= 1.0, c, "occupancy_threshold",
          occupancy_threshold, "in [0, 1]");
  require(unknown_occupancy >= 0.0 && unknown_occupancy <= 1.0, c, "unknown_occupancy",
          unknown_occupancy, "in [0, 1]");
  require(robot_height >= 0.0, c, "robot_height", robot_height, ">= 0 [m]");
  require(doorway_block_half_width >= 0.0, c, "doorway_block_half_width",
          doorway_block_half_width, ">= 0 [m]");
  require(room_occupied_margin >= 0.0, c, "room_occupied_margin", room_occupied_margin,
          ">= 0 [m]");
  require(doorway_seed_offset >= 0.0, c, "doorway_seed_offset", doorway_seed_offset,
          ">= 0 [m]");
}

void RoomAttributeOptions::validate() const {
  const char* c = "RoomAttributeOptions";
  require(n_room >= 0, c, "n_room", n_room, ">= 0 [cells]");
  require(n_min >= 0, c, "n_min", n_min, ">= 0 [cells]");
  require(candidate_share > 0.0 && candidate_share <= 1.0, c, "candidate_share",
          candidate_share, "in (0, 1]");
  require(n_adj_corridor >= 0.0, c, "n_adj_corridor", n_adj_corridor, ">= 0");
  require(n_adj_other >= 0.0, c, "n_adj_other", n_adj_other, ">= 0");
  require(t_c >= 0.0, c, "t_c", t_c, ">= 0 [s/cell]");
  require(t_room >= 0.0, c, "t_room", t_room, ">= 0 [s]");
  require(t_min >= 0.0, c, "t_min", t_min, ">= 0 [s]");
  require(time_step > 0.0, c, "time_step", time_step, "> 0 [s]");
  require(average_velocity > 0.0, c, "average_velocity", average_velocity, "> 0 [m/s]");
  require(robot_radius >= 0.0, c, "robot_radius", robot_radius, ">= 0 [m]");
  require(unvisited_to_doorway_time >= 0.0, c, "unvisited_to_doorway_time",
          unvisited_to_doorway_time, ">= 0 [s]");
  require(corridor_room_type >= 0 && corridor_room_type < 60, c, "corridor_room_type",
          corridor_room_type, "a room type id in [0, 60)");
}

}  // namespace hybrid_map
}  // namespace aos
