#!/usr/bin/env python3
"""A stand-in for the mapping node's /mapping/object_probability_map (until issue 12's
node exists): a 3D grid over the home in the SLAM map frame (world = start 1 * map) with
probability 0.3 in the two voxel layers over the dining table's top (z 0.7-0.9 m) and 0
elsewhere, for any object; room_id must be -1 (the current room)."""
import numpy as np
import rospy

from active_object_search.srv import ObjectProbabilityMap, ObjectProbabilityMapResponse

START = (3.6, 3.05)                      # home start 1, yaw 0
TABLE = ((2.6, 4.0), (1.15, 2.05))       # dining table footprint in the world
RES = 0.1


def grid():
    ox, oy = -0.5 - START[0], -0.5 - START[1]
    sx, sy, sz = 80, 100, 20
    i, j, k = np.meshgrid(np.arange(sx), np.arange(sy), np.arange(sz), indexing="ij")
    wx = ox + (i + 0.5) * RES + START[0]
    wy = oy + (j + 0.5) * RES + START[1]
    z = (k + 0.5) * RES
    on = ((wx > TABLE[0][0]) & (wx < TABLE[0][1]) & (wy > TABLE[1][0]) & (wy < TABLE[1][1])
          & (z > 0.7) & (z < 0.9))
    data = np.where(on, 0.3, 0.0)
    # index x + size_x * (y + size_y * z)
    return (ox, oy), (sx, sy, sz), data.transpose(2, 1, 0).ravel()


def main():
    rospy.init_node("fake_object_probability_map")
    origin, size, data = grid()

    def answer(req):
        r = ObjectProbabilityMapResponse()
        if req.room_id != -1:
            r.ok, r.message = False, "fake map: only room -1"
            return r
        r.ok, r.frame_id, r.resolution = True, "map", RES
        r.origin.x, r.origin.y, r.origin.z = origin[0], origin[1], 0.0
        r.size_x, r.size_y, r.size_z = size
        r.data = data.tolist()
        return r

    rospy.Service("/mapping/object_probability_map", ObjectProbabilityMap, answer)
    rospy.spin()


if __name__ == "__main__":
    main()
