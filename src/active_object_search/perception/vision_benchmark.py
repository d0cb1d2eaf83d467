"""Per-image latency of each vision backend on this CPU, for the record (not a test).

YOLOv3 (Darknet-53, the full cfg) at 416x416 and 640x480 including box decoding and
NMS, the place CNNs (VGG16/Places205 and ResNet-18/Places365 at 224x224), the simulated
detector in ``home`` (ray-cast render + detection + places) and the shared
post-processing. The networks carry torch's random initial weights: the latency does
not depend on the values (no weights ship with the package). Last line: ``key=value``.

    python -m active_object_search.perception.vision_benchmark [--repeats 3] [--threads N]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from typing import TYPE_CHECKING, Callable, Optional, Sequence

import numpy as np

from active_object_search import config_path
from active_object_search.core import vocab
from active_object_search.perception.options import options_from
from active_object_search.perception.vision_postprocess import (BackendOutput,
                                                                PostprocessOptions,
                                                                postprocess)

if TYPE_CHECKING:
    import torch


def timed(fn: Callable[[], object], repeats: int) -> float:
    """Median wall time of ``fn`` in ms after one warm-up call."""
    fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * float(np.median(times))


def yolo_ms(width: int, height: int, repeats: int, rng: np.random.Generator) -> float:
    import torch
    import torch.nn.functional as F
    from active_object_search.perception.cnn.darknet import (Darknet, parse_cfg_text,
                                                             yolov3_cfg_text)
    from active_object_search.perception.cnn.yolo import detections_from_heads
    model = Darknet(parse_cfg_text(yolov3_cfg_text(width, height)), width, height).eval()
    # a trained YOLOv3 finds few objects: bias the random heads' objectness down
    # (sigmoid(-7) ~ 1e-3, below the 0.005 threshold) so that decoding and NMS see a
    # realistic number of candidates instead of every one of the ~19k anchors
    with torch.no_grad():
        for head in model.heads:
            conv = model.layers[head.layer - 1].conv
            conv.weight.mul_(0.05)
            conv.bias.view(len(head.anchors), -1)[:, 4] = -7.0
    image = rng.integers(0, 255, (480, 640, 3), dtype=np.uint8)

    def once() -> None:
        x = torch.from_numpy(image).float().permute(2, 0, 1)[None] / 255.0
        x = F.interpolate(x, size=(height, width), mode="bilinear", align_corners=False)
        with torch.no_grad():
            heads = model(x)
        detections_from_heads([h[0].numpy() for h in heads],
                              [hd.anchors for hd in model.heads], (width, height),
                              (640, 480), 80, 0.005, 0.45)
    return timed(once, repeats)


def places_ms(model: torch.nn.Module, repeats: int) -> float:
    import torch
    model.eval()
    x = torch.rand(1, 3, 224, 224)

    def once() -> None:
        with torch.no_grad():
            torch.softmax(model(x), dim=1)
    return timed(once, repeats)


def sim_ms(repeats: int, rng: np.random.Generator) -> float:
    from active_object_search.core.params import from_dict, load_yaml
    from active_object_search.perception.sim_detector import SimDetector, SimDetectorOptions
    from active_object_search.sim.options import CameraOptions
    from active_object_search.sim.scene import Scene
    from active_object_search.sim.sensors import DepthCamera
    from active_object_search.sim.world import load_world
    world = load_world("home")
    cam_cfg = load_yaml(config_path("simulator.yaml")).get("simulator", {}).get(
        "main_camera", {})
    det = SimDetector(Scene(world), DepthCamera(from_dict(CameraOptions, cam_cfg)),
                      options_from(SimDetectorOptions, config_path("sim_detector.yaml"),
                                   "sim_detector", {}), rng)
    poses = [(3.6, 3.05, -1.57), (4.5, 1.8, 0.0), (1.5, 2.0, 3.14), (6.0, 4.0, -1.2)]
    state = {"i": 0}

    def once() -> None:
        state["i"] += 1
        det.detect(*poses[state["i"] % len(poses)], 0.0, (640, 480))
    return timed(once, max(repeats, 8))


def post_ms(repeats: int, rng: np.random.Generator, opts: PostprocessOptions) -> float:
    """Median post-processing time [ms] of one image's output (30 boxes, opts.samples
    depth samples)."""
    rt = vocab.room_types()
    v, u = np.mgrid[0:120, 0:160] + 0.5
    z = rng.uniform(0.6, 3.5, (120, 160))
    cloud = np.stack([(u - 80) / 144 * z, (v - 60) / 144 * z, z], 2).astype(np.float32)
    cloud[rng.uniform(size=(120, 160)) < 0.2] = np.nan
    n = 30
    x1 = rng.uniform(0, 560, n)
    y1 = rng.uniform(0, 400, n)
    boxes = np.stack([x1, y1, x1 + rng.uniform(10, 80, n), y1 + rng.uniform(10, 80, n)], 1)
    probs = rng.uniform(0, 1, (n, 80)) ** 8
    out = BackendOutput(boxes, probs, rng.dirichlet(np.ones(205)),
                        np.array(rt.places205_indices), (640, 480))
    return timed(lambda: postprocess(out, cloud, vocab.objects().darknet_to_object_id,
                                     opts, rng), max(repeats, 8))


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--threads", type=int, default=0, help="torch threads (0: default)")
    parser.add_argument("--skip-vgg", action="store_true", help="VGG16 needs ~0.6 GB")
    parser.add_argument("--skip-yolo", action="store_true",
                        help="leave out the two YOLOv3 timings (the slowest part)")
    parser.add_argument("--config", default=config_path("perception.yaml"),
                        help="perception YAML whose postprocess section is timed")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be at least 1, got %d" % args.repeats)
    if not os.path.isfile(args.config):
        print("vision_benchmark: --config %s: no such file" % args.config, file=sys.stderr)
        return 1
    try:
        post_opts = options_from(PostprocessOptions, args.config, "postprocess", {})
    except (OSError, ValueError, TypeError, KeyError) as err:
        print("vision_benchmark: --config %s: %s" % (args.config,
                                                     str(err).strip().splitlines()[0]),
              file=sys.stderr)
        return 1
    import torch  # after the argument checks: a bad option fails fast
    from active_object_search.perception.cnn.places import ResNet18, VGG16
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    print("torch %s, %d threads" % (torch.__version__, torch.get_num_threads()), flush=True)
    res = {}
    if not args.skip_yolo:
        res["yolov3_416_ms"] = yolo_ms(416, 416, args.repeats, rng)
        print("YOLOv3 416x416 + decode + NMS: %.0f ms" % res["yolov3_416_ms"], flush=True)
        res["yolov3_640x480_ms"] = yolo_ms(640, 480, args.repeats, rng)
        print("YOLOv3 640x480 + decode + NMS: %.0f ms" % res["yolov3_640x480_ms"], flush=True)
    res["resnet18_places365_ms"] = places_ms(ResNet18(365), args.repeats)
    print("ResNet-18 Places365 224x224: %.0f ms" % res["resnet18_places365_ms"], flush=True)
    if not args.skip_vgg:
        res["vgg16_places205_ms"] = places_ms(VGG16(205), args.repeats)
        print("VGG16 Places205 224x224: %.0f ms" % res["vgg16_places205_ms"])
    res["sim_detector_ms"] = sim_ms(args.repeats, rng)
    print("sim detector (160x120 render + detection + places): %.1f ms"
          % res["sim_detector_ms"])
    res["postprocess_ms"] = post_ms(args.repeats, rng, post_opts)
    print("post-processing (%d samples, 30 boxes): %.1f ms"
          % (post_opts.samples, res["postprocess_ms"]), flush=True)
    print(" ".join("%s=%.1f" % kv for kv in res.items())
          + " postprocess_samples=%d" % post_opts.samples)
    return 0


if __name__ == "__main__":
    sys.exit(main())
