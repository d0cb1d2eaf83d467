# R2V room label -> room type of this package (one of the 60 in data/places205_indoor.txt),
# used by src/active_object_search/sim/importer/labels.py. A label listed under `drop` names
# space that is not part of the home the robot searches: such a region becomes "outside"
# (no room polygon; its neighbours' outlines still wall it off).
# R2V labels come from LIFULL HOME'S (Japanese) plans; the reasoning is given where the
# choice is not a plain same-name match.
rooms:
  bedroom: bedroom
  kitchen: kitchen
  living_room: living_room
  # Places205 has no bathroom category; a Japanese bathroom (ofuro) is a wet room with a
  # shower and tub, so the nearest of the 60 types is `shower` (as the issue specifies).
  bathroom: shower
  # a separate toilet room; Places205 has no toilet/restroom category either -> shower,
  # the only sanitary room type of the 60.
  restroom: shower
  # senmenjo: the washing/dressing room in front of the bath with the wash basin and the
  # washing machine; part of the bathroom suite -> shower (not laundromat, a shop).
  washing_room: shower
  corridor: corridor
  # genkan: the entrance hall where shoes are left; a short corridor.
  entrance: corridor
  closet: closet
  # an indoor staircase (maisonette); Places205 has `staircase`.
  stairs: staircase
drop:
  # outdoors, reached through a window or a glass door with a sill in these plans: a
  # wheeled robot cannot get there, and it is not where the search happens.
  balcony: "balcony (outdoors, reached through a window)"
  # pipe space: a shaft for plumbing, not enterable.
  PS: "pipe space (a shaft, not a room)"
