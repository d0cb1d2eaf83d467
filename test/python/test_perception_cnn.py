"""CNN backend pieces (thesis 6.4.1, 6.4.2): darknet cfg/weights round trip in the real
file format, YOLO box decoding and NMS on hand-made tensors, Places checkpoints."""
import math
import os

import numpy as np
import pytest
import torch

from active_object_search.core import vocab
from active_object_search.perception.backend import Frame
from active_object_search.perception.cnn.darknet import (Darknet, DarknetError,
                                                         load_weights, parse_cfg,
                                                         parse_cfg_text, weight_count,
                                                         yolov3_cfg_text)
from active_object_search.perception.cnn.places import (VGG16, PlacesClassifier,
                                                        PlacesPreprocess, ResNet18,
                                                        read_categories, room_type_indices)
from active_object_search.perception.cnn.yolo import (decode_yolo, iou_matrix,
                                                      nms_per_class, to_corners)
from active_object_search.perception.cnn_backend import CnnBackend, CnnOptions

TINY_CFG = """
[net]
width=64
height=64
channels=3

[convolutional]
batch_normalize=1
filters=8
size=3
stride=1
pad=1
activation=leaky

[convolutional]
batch_normalize=1
filters=16
size=3
stride=2
pad=1
activation=leaky

[convolutional]
batch_normalize=1
filters=8
size=1
stride=1
pad=1
activation=leaky

[convolutional]
batch_normalize=1
filters=16
size=3
stride=1
pad=1
activation=leaky

[shortcut]
from=-3
activation=linear

[maxpool]
size=2
stride=2

[convolutional]
size=1
stride=1
pad=1
filters=255
activation=linear

[yolo]
mask = 3,4,5
anchors = 10,14,  23,27,  37,58,  81,82,  135,169,  344,319
classes=80
num=6

[route]
layers = -3

[upsample]
stride=2

[route]
layers = -1, 4

[convolutional]
size=1
stride=1
pad=1
filters=255
activation=linear

[yolo]
mask = 0,1,2
anchors = 10,14,  23,27,  37,58,  81,82,  135,169,  344,319
classes=80
num=6
"""

# (filters, in channels, size, batch norm) of the tiny cfg's convolutions, in cfg order
TINY_CONVS = [(8, 3, 3, True), (16, 8, 3, True), (8, 16, 1, True), (16, 8, 3, True),
              (255, 16, 1, False), (255, 32, 1, False)]


def write_tiny_weights(path, rng):
    """Darknet .weights written here independently of the package's writer."""
    blobs = []
    with open(path, "wb") as f:
        np.array([0, 2, 5], np.int32).tofile(f)
        np.array([123456], np.int64).tofile(f)
        for n, c, k, bn in TINY_CONVS:
            layer = {}
            if bn:
                layer["beta"] = rng.normal(size=n).astype(np.float32)
                layer["gamma"] = rng.uniform(0.5, 1.5, n).astype(np.float32)
                layer["mean"] = rng.normal(size=n).astype(np.float32)
                layer["var"] = rng.uniform(0.5, 2.0, n).astype(np.float32)
                # a dead channel: darknet's sqrt(var) + 1e-6 and torch's
                # sqrt(var + 1e-5) differ by a factor of 3 here
                layer["var"][0] = 1e-6
                order = ["beta", "gamma", "mean", "var"]
            else:
                layer["bias"] = rng.normal(size=n).astype(np.float32)
                order = ["bias"]
            layer["w"] = (rng.normal(size=(n, c, k, k)) * 0.1).astype(np.float32)
            for key in order + ["w"]:
                layer[key].tofile(f)
            blobs.append(layer)
    return blobs


@pytest.fixture
def tiny_files(tmp_path):
    cfg = tmp_path / "tiny.cfg"
    cfg.write_text(TINY_CFG)
    weights = tmp_path / "tiny.weights"
    blobs = write_tiny_weights(str(weights), np.random.default_rng(3))
    return str(cfg), str(weights), blobs


def test_tiny_cfg_structure_and_weight_count(tiny_files):
    cfg, _, _ = tiny_files
    model = Darknet(parse_cfg(cfg))
    # 8*3*9+4*8 + 16*8*9+4*16 + 8*16+4*8 + 16*8*9+4*16 + 255*16+255 + 255*32+255
    assert weight_count(model) == 15590
    assert [h.layer for h in model.heads] == [7, 12]
    np.testing.assert_array_equal(model.heads[0].anchors, [[81, 82], [135, 169], [344, 319]])
    heads = model(torch.zeros(1, 3, 64, 64))
    assert [tuple(h.shape) for h in heads] == [(1, 255, 16, 16), (1, 255, 32, 32)]


def test_darknet_weights_round_trip(tiny_files, tmp_path):
    cfg, weights, blobs = tiny_files
    model = Darknet(parse_cfg(cfg))
    assert load_weights(model, weights) == (0, 2, 5, 123456)
    convs = model.conv_layers()
    np.testing.assert_array_equal(convs[0].bn.weight.detach().numpy(), blobs[0]["gamma"])
    np.testing.assert_array_equal(convs[0].bn.bias.detach().numpy(), blobs[0]["beta"])
    np.testing.assert_array_equal(convs[0].bn.running_var.numpy(), blobs[0]["var"])
    np.testing.assert_array_equal(convs[5].conv.bias.detach().numpy(), blobs[5]["bias"])
    np.testing.assert_array_equal(convs[3].conv.weight.detach().numpy(), blobs[3]["w"])
    # first layer at pixel (5, 7), hand-computed: conv, darknet's batch norm
    # (x - mean) / (sqrt(var) + 1e-6) * scale + bias (blas.c normalize_cpu), leaky 0.1
    x = np.random.default_rng(4).uniform(size=(1, 3, 64, 64)).astype(np.float32)
    out = convs[0](torch.from_numpy(x)).detach().numpy()
    b = blobs[0]
    patch = x[0, :, 4:7, 6:9]
    conv = (b["w"] * patch[None]).sum(axis=(1, 2, 3))
    y = b["gamma"] * (conv - b["mean"]) / (np.sqrt(b["var"]) + 1e-6) + b["beta"]
    y = np.where(y > 0, y, 0.1 * y)
    np.testing.assert_allclose(out[0, :, 5, 7], y, rtol=1e-4, atol=1e-5)
    # the package's writer produces the same bytes
    from active_object_search.perception.cnn.darknet import save_weights
    again = tmp_path / "again.weights"
    save_weights(model, str(again), version=(0, 2, 5), seen=123456)
    assert again.read_bytes() == open(weights, "rb").read()


def test_weights_of_the_wrong_size_are_rejected(tiny_files, tmp_path):
    cfg, weights, _ = tiny_files
    short = tmp_path / "short.weights"
    short.write_bytes(open(weights, "rb").read()[:-8])
    with pytest.raises(DarknetError, match="needs 15590"):
        load_weights(Darknet(parse_cfg(cfg)), str(short))


def test_bad_cfg_errors_name_the_line():
    with pytest.raises(DarknetError, match="must start with"):
        parse_cfg_text("[convolutional]\nfilters=3")
    with pytest.raises(DarknetError, match="line 5"):
        Darknet(parse_cfg_text("[net]\nwidth=32\nheight=32\n\n[crnn]\n"))
    with pytest.raises(DarknetError, match="multiples of 32"):
        Darknet(parse_cfg_text(TINY_CFG), 100, 64)


def test_full_yolov3_structure():
    with torch.device("meta"):               # shapes only: no 250 MB of parameters
        model = Darknet(parse_cfg_text(yolov3_cfg_text(416, 416)), 64, 96)
    assert len(model.layers) == 107
    assert [h.layer for h in model.heads] == [82, 94, 106]
    # the published yolov3.weights file is 248007048 bytes = 20 header + 4 x 62001757
    assert weight_count(model) == 62001757
    with torch.no_grad():
        heads = model(torch.zeros(1, 3, 96, 64, device="meta"))
    assert [tuple(h.shape[1:]) for h in heads] == [(255, 3, 2), (255, 6, 4), (255, 12, 8)]


def test_decode_yolo_hand_case():
    # 1 anchor (20 x 10 px), 2 classes, grid 2 x 2 on a 64 x 32 input; all logits 0 but
    # cell (row 1, col 0): t_x = ln 3 (sigmoid 0.75), t_w = ln 2, t_o = 2, class 1 = 1
    raw = np.zeros((7, 2, 2))
    raw[0, 1, 0] = math.log(3.0)
    raw[2, 1, 0] = math.log(2.0)
    raw[4, :, :] = -10.0
    raw[4, 1, 0] = 2.0
    raw[6, 1, 0] = 1.0
    boxes, probs = decode_yolo(raw, np.array([[20.0, 10.0]]), (64, 32), 2, 0.01)
    assert boxes.shape == (1, 4)
    sig = lambda v: 1 / (1 + math.exp(-v))
    np.testing.assert_allclose(boxes[0], [(0 + 0.75) / 2, (1 + 0.5) / 2, 2 * 20 / 64,
                                          10 / 32])
    np.testing.assert_allclose(probs[0], [sig(2) * 0.5, sig(2) * sig(1)])
    # image of 640 x 480: corners in pixels
    np.testing.assert_allclose(to_corners(boxes, (640, 480))[0],
                               [(0.375 - 0.3125) * 640, (0.75 - 0.15625) * 480,
                                (0.375 + 0.3125) * 640, (0.75 + 0.15625) * 480])


def test_iou_and_nms_hand_cases():
    a = np.array([[0, 0, 10, 10], [1, 0, 11, 10], [20, 20, 30, 30], [5, 5, 15, 15]], float)
    iou = iou_matrix(a, a)
    assert iou[0, 1] == pytest.approx(90 / 110)
    assert iou[0, 2] == 0.0
    assert iou[0, 3] == pytest.approx(25 / 175)
    p = np.array([[0.9, 0.0], [0.8, 0.7], [0.6, 0.0], [0.95, 0.0]])
    out = nms_per_class(a, p, 0.45)
    # class 0 in order 3 (0.95), 0 (0.9: IoU 0.14 with 3, kept), 1 (IoU 0.82 with 0:
    # dropped), 2 (kept); class 1 has only box 1, which stays
    np.testing.assert_allclose(out, [[0.9, 0], [0.0, 0.7], [0.6, 0], [0.95, 0]])


def test_places_checkpoint_round_trip(tmp_path):
    cats = tmp_path / "cats.txt"
    cats.write_text("/k/kitchen 1\n/o/office 0\n/d/dinette/home 2\n/a/abbey 3\n")
    assert read_categories(str(cats)) == ["office", "kitchen", "dinette/home", "abbey"]
    idx = room_type_indices(read_categories(str(cats)), ["kitchen", "dinette", "bar"])
    assert idx.tolist() == [1, 2, -1]
    torch.manual_seed(0)
    net = ResNet18(4).eval()
    for m in net.modules():                      # non-trivial running statistics
        if isinstance(m, torch.nn.BatchNorm2d):
            m.running_mean.uniform_(-0.1, 0.1)
            m.running_var.uniform_(0.5, 1.5)
    ckpt = tmp_path / "resnet18_places.pth.tar"
    torch.save({"epoch": 1, "arch": "resnet18",
                "state_dict": {"module." + k: v for k, v in net.state_dict().items()}},
               str(ckpt))
    pp = PlacesPreprocess(64, 255.0, [0.485, 0.456, 0.406], [0.229, 0.224, 0.225], False)
    clf = PlacesClassifier("resnet18", str(ckpt), str(cats), pp)
    img = np.random.default_rng(5).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    probs = clf.classify(img)
    with torch.no_grad():
        expect = torch.softmax(net(clf.tensor(img)), 1)[0].numpy()
    np.testing.assert_allclose(probs, expect, rtol=1e-5)
    assert probs.sum() == pytest.approx(1.0)
    with pytest.raises(ValueError, match="does not fit"):
        PlacesClassifier("vgg16", str(ckpt), str(cats), pp)


def test_vgg16_has_torchvision_parameter_names():
    with torch.device("meta"):
        keys = {k: tuple(v.shape) for k, v in VGG16(205).state_dict().items()}
    convs = [0, 2, 5, 7, 10, 12, 14, 17, 19, 21, 24, 26, 28]
    expect = {"features.%d.%s" % (i, s) for i in convs for s in ("weight", "bias")}
    expect |= {"classifier.%d.%s" % (i, s) for i in (0, 3, 6) for s in ("weight", "bias")}
    assert set(keys) == expect
    assert keys["classifier.0.weight"] == (4096, 25088)
    assert keys["classifier.6.weight"] == (205, 4096)


def test_cnn_backend_end_to_end_on_tiny_network(tiny_files, tmp_path):
    cfg, weights, _ = tiny_files
    torch.manual_seed(1)
    ckpt = tmp_path / "places.pth"
    torch.save(ResNet18(365).state_dict(), str(ckpt))
    backend = CnnBackend(CnnOptions(yolo_cfg=cfg, yolo_weights=weights, input_width=64,
                                    input_height=64, places_checkpoint=str(ckpt)))
    img = np.random.default_rng(6).integers(0, 255, (48, 64, 3), dtype=np.uint8)
    out = backend.process(Frame(img, np.zeros((48, 64, 3), np.float32), 0.0))
    assert out.class_probabilities.shape[1] == 80
    assert out.boxes.shape == (out.class_probabilities.shape[0], 4)
    assert out.place_probabilities.shape == (365,)
    rt = vocab.room_types()
    assert out.room_type_indices[rt.room_id("kitchen")] == rt.places365["kitchen"]
    assert out.room_type_indices[rt.room_id("kitchenette")] == -1
    assert out.image_size == (64, 48)


def test_cnn_backend_without_weights_says_where_to_put_them():
    with pytest.raises(FileNotFoundError, match="perception.yaml"):
        CnnBackend(CnnOptions())


def test_category_files_match_the_vocabulary_for_all_60_room_types():
    # the cnn backend matches room types to its category file by name; for the two
    # shipped lists that must agree with the vocabulary's own Places indexes
    from active_object_search import data_path
    rt = vocab.room_types()
    idx205 = room_type_indices(read_categories(data_path("places",
                                                         "categoryIndex_places205.txt")),
                               rt.names)
    assert idx205.tolist() == list(rt.places205_indices)
    idx365 = room_type_indices(read_categories(data_path("places",
                                                         "categories_places365.txt")),
                               rt.names)
    assert idx365.tolist() == [rt.places365.get(n, -1) for n in rt.names]
    # Places365 lacks five of the types (docs/perception.md)
    assert sorted(rt.name(i) for i in range(len(rt)) if idx365[i] < 0) == [
        "dinette", "game_room", "kitchenette", "parlor", "veranda"]


def test_decode_yolo_picks_the_right_anchor_channels():
    # 2 anchors (10 x 10 and 40 x 20 px), 1 class, grid 2 x 3 on a 96 x 64 input; darknet
    # lays the channels out anchor by anchor: [x y w h obj c] of anchor 0, then anchor 1.
    # Only anchor 1 at row 0, column 2 fires: t_o = 3, t_c = 0, t_x = t_y = t_w = t_h = 0
    raw = np.zeros((12, 2, 3))
    raw[4] = raw[10] = -20.0                 # both objectness maps off ...
    raw[10, 0, 2] = 3.0                      # ... but anchor 1 at (0, 2)
    boxes, probs = decode_yolo(raw, np.array([[10.0, 10.0], [40.0, 20.0]]), (96, 64), 1,
                               0.01)
    sig3 = 1 / (1 + math.exp(-3.0))
    np.testing.assert_allclose(boxes, [[(2 + 0.5) / 3, (0 + 0.5) / 2, 40 / 96, 20 / 64]])
    np.testing.assert_allclose(probs, [[sig3 * 0.5]])
