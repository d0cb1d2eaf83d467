"""Helpers shared by the mapping node's rostests (mapping_node_check.py,
bag_pipeline_check.py): the cells of a published grid that lie in a world box."""
import numpy as np

# world x0, y0, x1, y1 of home's dining table top (data/worlds/home.yaml: centre 3.3, 1.6,
# 1.4 x 0.9 m, top at 0.75 m)
HOME_TABLE = (2.6, 1.15, 4.0, 2.05)


def cells_in(grid, start, box):
    """Values of the cells of the OccupancyGrid ``grid`` whose centre lies in the world
    box (x0, y0, x1, y1); the grid's frame is the world shifted by ``start`` (x, y, yaw
    0: the map frame is the start pose in both tests)."""
    info = grid.info
    data = np.asarray(grid.data, dtype=np.int16).reshape(info.height, info.width)
    xs = info.origin.position.x + (np.arange(info.width) + 0.5) * info.resolution + start[0]
    ys = info.origin.position.y + (np.arange(info.height) + 0.5) * info.resolution + start[1]
    inx = (xs >= box[0]) & (xs <= box[2])
    iny = (ys >= box[1]) & (ys <= box[3])
    return data[np.ix_(iny, inx)]
