"""Options of the R2V floor-plan importer (none of these values come from the thesis:
the thesis used three hand-built environments; every value is this package's choice and
is documented in docs/real_homes.md)."""
from __future__ import annotations

import dataclasses

from active_object_search.core.params import param


@dataclasses.dataclass(frozen=True)
class ImportOptions:
    # --- scale: R2V plans are image pixels of differently sized scans
    scale_mode: str = param("door", "", section="",
                            doc="'door': per plan, so that the median hinged interior door "
                                "(R2V door types 1 and 2) is door_width wide; 'fixed': "
                                "scale_m_per_px for every plan")
    door_width: float = param(0.8, "m", lo=0.5, hi=1.2, section="",
                              doc="median hinged interior door width (real: 0.7-0.9 m)")
    scale_m_per_px: float = param(0.025, "m/px", lo=0.001, hi=0.2, section="",
                                  doc="fixed scale, and the fallback of 'door' mode for a "
                                      "plan without hinged interior doors")
    # --- geometry of the generated world
    wall_thickness: float = param(0.12, "m", lo=0.05, hi=0.4, section="")
    wall_height: float = param(2.5, "m", lo=2.0, hi=4.0, section="")
    lintel_height: float = param(2.0, "m", lo=1.8, hi=2.4, section="")
    max_door_width: float = param(2.4, "m", lo=0.6, hi=3.0, section="",
                                  doc="wider R2V openings (open-plan arches) are clamped")
    max_lintel_width: float = param(1.9, "m", lo=0.3, hi=3.0, section="",
                                    doc="a wider opening gets no lintel (lintel_height = "
                                        "wall_height): a passage inside one room (thesis "
                                        "5.5.3: a kitchen and a living room often share "
                                        "one), not a doorway; below the doorway "
                                        "detection's max_width (2 m) by its measuring "
                                        "error")
    door_min_width: float = param(0.7, "m", lo=0.0, hi=1.2, section="",
                                  doc="a narrower doorway is widened to this, as far as "
                                      "its wall allows (the doorway detection's size "
                                      "rule needs 0.6 m, thesis 6.3, and measures a "
                                      "lintel up to a few cm short); 0: as drawn")
    door_wall_margin: float = param(0.3, "m", lo=0.0, hi=1.0, section="",
                                    doc="a doorway keeps this much of the wall its rooms "
                                        "share beside each jamb, moved along the wall or "
                                        "narrowed (not below door_min_width) where the "
                                        "wall allows: the laser check's green areas need "
                                        "a wall there; neighbouring doorways of the same "
                                        "rooms closer than twice this become one")
    # --- room reconstruction on the pixel raster
    raster_wall: float = param(0.06, "m", lo=0.01, hi=0.3, section="",
                               doc="thickness the wall and door segments are drawn with "
                                   "to separate the rooms")
    close_gaps: float = param(0.1, "m", lo=0.0, hi=0.5, section="",
                              doc="wall end points closer than this to a wall are joined")
    sliver_area: float = param(0.15, "m^2", lo=0.0, hi=2.0, section="",
                               doc="free regions smaller than this (between a door line "
                                   "and its wall, between doubled walls) count as wall")
    simplify: float = param(1.5, "cells", lo=0.0, hi=10.0, section="",
                            doc="cv2.approxPolyDP tolerance of the room outlines, in "
                                "cells of the 2.5 cm reconstruction raster (not plan px)")
    min_room_area: float = param(0.5, "m^2", lo=0.0, hi=10.0, section="",
                                 doc="labelled regions smaller than this are dropped")
    # --- robot and furnishing
    robot_radius: float = param(0.18, "m", lo=0.05, hi=0.5, section="")
    grid_resolution: float = param(0.05, "m", lo=0.01, hi=0.2, section="",
                                   doc="raster of the navigability checks")
    start_clearance: float = param(0.15, "m", lo=0.0, hi=1.0, section="",
                                   doc="a room gets a start pose only where the robot "
                                       "stands this far beyond its radius from every "
                                       "obstacle (a start in a 0.4 m closet's door "
                                       "faced its doorway out of the back wall)")
    start_door_distance: float = param(0.5, "m", lo=0.0, hi=2.0, section="",
                                       doc="a start pose lies at least this far from its "
                                           "room's doorways (the doorway task's approach "
                                           "goal distance): a start in a closet's door "
                                           "left the robot where neither the doorway's "
                                           "detection nor its approach goal worked")
    viewpoint_distance: float = param(1.5, "m", lo=0.3, hi=4.0, section="",
                                      doc="a search target needs a free robot position "
                                          "this close")
    furnish_clearance: float = param(0.25, "m", lo=0.0, hi=1.0, section="",
                                     doc="floor furniture keeps a room's doorways joined "
                                         "with this clearance where the room with its "
                                         "fixtures has it (else robot_radius): the "
                                         "robot's radius + 0.05 m that door_benchmark's "
                                         "route planner needs (sim_drive's FreeSpace), "
                                         "+ 0.02 m for the rasters' rounding")
    door_clearance: float = param(0.9, "m", lo=0.3, hi=2.0, section="",
                                  doc="furniture keeps this square in front of a doorway free")
    door_passage: float = param(0.6, "m", lo=0.0, hi=2.0, section="",
                                doc="furniture and plan fixtures stay out of each doorway's "
                                    "passage: its width by the wall and this far on each "
                                    "side of it (the doorway detection's red area reaches "
                                    "0.5 m beyond the lintel's rectangle, measured up to "
                                    "0.18 m deep for a 0.12 m wall: 0.59 m from the wall's "
                                    "centre line)")
    settings_per_world: int = param(4, "", lo=1, hi=20, section="")
    small_objects_per_receptacle: int = param(4, "", lo=0, hi=20, section="")


def check_options(opts: ImportOptions) -> None:
    if opts.scale_mode not in ("door", "fixed"):
        raise ValueError("ImportOptions.scale_mode: expected 'door' or 'fixed', got %r"
                         % opts.scale_mode)
