"""Convert the head of a CARMEN log into a ROS bag for the slam_node rostest.

Writes /scan (sensor_msgs/LaserScan, frame ``laser``), /tf (odom -> base_link at every scan
stamp, from the log's odometry) and /tf_static (base_link -> laser, identity). Readings at or
above ``--no-return`` (the Intel log's SICK reports 81.83 m when nothing reflected) become
+inf, the ROS convention for "no return". Timestamps are made strictly increasing (the Intel
log repeats some and steps back on others); the file order is kept. Also writes the ground
truth relations whose both ends lie in the converted stretch, for the test to score against.

    python -m active_object_search.slam_eval.carmen_to_bag --log LOG --relations REL \
        --scans 600 --out data/bags/slam_intel_head.bag
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from .carmen import BeamLayout, read_carmen
from .relations import read_relations


def monotonic_stamps(stamps: np.ndarray, min_step: float = 1e-3) -> np.ndarray:
    """Each stamp at least min_step after the previous one (file order kept)."""
    out = np.array(stamps, dtype=float)
    for i in range(1, len(out)):
        if out[i] < out[i - 1] + min_step:
            out[i] = out[i - 1] + min_step
    return out


def main(argv: list[str] | None = None) -> int:
    import rosbag
    import rospy
    from geometry_msgs.msg import TransformStamped
    from sensor_msgs.msg import LaserScan
    from tf2_msgs.msg import TFMessage

    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--log", required=True)
    ap.add_argument("--relations", required=True)
    ap.add_argument("--scans", type=int, default=600, help="first N scans")
    ap.add_argument("--out", required=True)
    ap.add_argument("--no-return", type=float, default=81.0)
    ap.add_argument("--range-max", type=float, default=50.0)
    ap.add_argument("--angle-min-deg", type=float, default=None,
                    help="first beam's angle (default: inferred from the beam count)")
    ap.add_argument("--angle-increment-deg", type=float, default=None,
                    help="angle between beams (default: inferred from the beam count)")
    args = ap.parse_args(argv)

    log = read_carmen(args.log)
    n = min(args.scans, len(log.stamps))
    orig = log.stamps[:n]
    stamps = monotonic_stamps(orig)
    beams = log.ranges.shape[1]
    layout = log.layout  # from the beam count: 180 -> 1 deg apart from -90 deg, ...
    if args.angle_min_deg is not None or args.angle_increment_deg is not None:
        layout = BeamLayout(
            layout.angle_min if args.angle_min_deg is None else math.radians(args.angle_min_deg),
            layout.angle_increment if args.angle_increment_deg is None
            else math.radians(args.angle_increment_deg), True)
    with rosbag.Bag(args.out, "w", compression=rosbag.Compression.BZ2) as bag:
        static = TransformStamped()
        static.header.stamp = rospy.Time.from_sec(stamps[0])
        static.header.frame_id = "base_link"
        static.child_frame_id = "laser"
        static.transform.rotation.w = 1.0
        bag.write("/tf_static", TFMessage([static]), static.header.stamp)
        for i in range(n):
            t = rospy.Time.from_sec(stamps[i])
            x, y, th = log.odometry[i]
            tf = TransformStamped()
            tf.header.stamp = t
            tf.header.frame_id = "odom"
            tf.child_frame_id = "base_link"
            tf.transform.translation.x = x
            tf.transform.translation.y = y
            tf.transform.rotation.z = math.sin(th / 2)
            tf.transform.rotation.w = math.cos(th / 2)
            bag.write("/tf", TFMessage([tf]), t)
            scan = LaserScan()
            scan.header.stamp = t
            scan.header.frame_id = "laser"
            scan.header.seq = i
            scan.angle_min = layout.angle_min
            scan.angle_increment = layout.angle_increment
            scan.angle_max = scan.angle_min + (beams - 1) * scan.angle_increment
            scan.range_min = 0.0
            scan.range_max = args.range_max
            r = log.ranges[i].astype(np.float32)
            r[r >= args.no_return] = np.inf
            scan.ranges = r.tolist()
            bag.write("/scan", scan, t)
    rel = read_relations(args.relations)
    keep = ((rel.t1 >= orig.min() - 0.05) & (rel.t1 <= orig.max() + 0.05) &
            (rel.t2 >= orig.min() - 0.05) & (rel.t2 <= orig.max() + 0.05))
    rel_out = Path(args.out).with_suffix(".relations")
    with open(rel_out, "w") as f:
        for t1, t2, d in zip(rel.t1[keep], rel.t2[keep], rel.delta[keep]):
            # the bag's stamp for each relation end: the (monotonic) stamp of its nearest scan
            i1 = int(np.argmin(np.abs(orig - t1)))
            i2 = int(np.argmin(np.abs(orig - t2)))
            f.write(f"{stamps[i1]:.6f} {stamps[i2]:.6f} {d[0]:.6f} {d[1]:.6f} 0 0 0 {d[2]:.6f}\n")
    print(f"wrote {args.out} ({n} scans) and {rel_out} ({int(keep.sum())} relations)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
