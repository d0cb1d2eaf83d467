"""A darknet network (``.cfg``) built in torch, with darknet ``.weights`` reading and
writing (thesis 6.4.2: YOLOv3 on Darknet-53 with three detection scales).

Supported layer types: ``[net]``, ``[convolutional]`` (batch-norm or bias, leaky/linear),
``[shortcut]``, ``[route]``, ``[upsample]``, ``[maxpool]`` and ``[yolo]``; anything else
raises :class:`DarknetError` naming the section and line.

Weights file format (darknet's ``save_weights``): int32 major, minor, revision; the
"images seen" counter as int64 when ``major * 10 + minor >= 2`` (else int32); then float32
blobs, convolutional layers in cfg order: with batch norm ``biases, scales,
rolling_mean, rolling_variance, weights``; without ``biases, weights``. Weights are
(out, in, k, k) in C order, which is torch's layout. Batch norm normalises as darknet
does, by ``sqrt(variance) + 1e-6`` (:class:`DarknetBatchNorm`).
"""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
import torch
from torch import nn
import torch.nn.functional as F


class DarknetError(ValueError):
    """A .cfg or .weights file that this reader cannot use."""


@dataclasses.dataclass
class Section:
    kind: str
    options: Dict[str, str]
    line: int

    def get_int(self, key: str, default: Optional[int] = None) -> int:
        if key not in self.options:
            if default is None:
                raise DarknetError("[%s] at line %d: missing %r" % (self.kind, self.line, key))
            return default
        try:
            return int(self.options[key])
        except ValueError as err:
            raise DarknetError("[%s] at line %d: %s=%r is not an integer"
                               % (self.kind, self.line, key, self.options[key])) from err

    def get_ints(self, key: str) -> List[int]:
        try:
            return [int(v) for v in self.options[key].split(",") if v.strip()]
        except (KeyError, ValueError) as err:
            raise DarknetError("[%s] at line %d: %r must be a list of integers"
                               % (self.kind, self.line, key)) from err


def parse_cfg_text(text: str) -> List[Section]:
    """Sections of a darknet cfg, in order (the first must be ``[net]``)."""
    sections: List[Section] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line or line.startswith(";"):
            continue
        if line.startswith("["):
            if not line.endswith("]"):
                raise DarknetError("line %d: malformed section header %r" % (number, raw))
            sections.append(Section(line[1:-1].strip(), {}, number))
        elif "=" in line:
            if not sections:
                raise DarknetError("line %d: option before any section" % number)
            key, value = line.split("=", 1)
            sections[-1].options[key.strip()] = value.strip()
        else:
            raise DarknetError("line %d: expected key=value, got %r" % (number, raw))
    if not sections or sections[0].kind not in ("net", "network"):
        raise DarknetError("a darknet cfg must start with [net]")
    return sections


def parse_cfg(path: str) -> List[Section]:
    with open(path, encoding="utf-8") as handle:
        return parse_cfg_text(handle.read())


class DarknetBatchNorm(nn.BatchNorm2d):
    """Inference-time batch norm exactly as darknet computes it (``normalize_cpu`` in
    blas.c and its GPU kernel): ``scale (x - rolling_mean) / (sqrt(rolling_variance) +
    1e-6) + bias``. torch's BatchNorm2d divides by ``sqrt(var + eps)`` instead, which
    differs noticeably for the near-zero variances of dead channels. Parameter names
    stay torch's (weight = scales, bias = biases)."""

    DARKNET_EPS = 1e-6

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        inv = self.weight / (torch.sqrt(self.running_var) + self.DARKNET_EPS)
        shift = self.bias - self.running_mean * inv
        return x * inv.view(1, -1, 1, 1) + shift.view(1, -1, 1, 1)


class ConvLayer(nn.Module):
    def __init__(self, in_ch: int, section: Section):
        super().__init__()
        filters = section.get_int("filters")
        size = section.get_int("size", 1)
        stride = section.get_int("stride", 1)
        pad = size // 2 if section.get_int("pad", 0) else section.get_int("padding", 0)
        self.batch_normalize = bool(section.get_int("batch_normalize", 0))
        activation = section.options.get("activation", "logistic")
        if activation not in ("leaky", "linear"):
            raise DarknetError("[convolutional] at line %d: activation %r not supported "
                               "(leaky, linear)" % (section.line, activation))
        self.leaky = activation == "leaky"
        self.conv = nn.Conv2d(in_ch, filters, size, stride, pad,
                              bias=not self.batch_normalize)
        self.bn = DarknetBatchNorm(filters) if self.batch_normalize else None

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.conv(x)
        if self.bn is not None:
            x = self.bn(x)
        return F.leaky_relu(x, 0.1) if self.leaky else x


class MaxPoolLayer(nn.Module):
    def __init__(self, size: int, stride: int):
        super().__init__()
        self.size, self.stride = size, stride

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        # darknet pads size - 1 in total (right/bottom when stride 1 needs it)
        pad = self.size - 1
        x = F.pad(x, (pad // 2, pad - pad // 2, pad // 2, pad - pad // 2),
                  mode="replicate")
        return F.max_pool2d(x, self.size, self.stride)


@dataclasses.dataclass
class YoloHead:
    layer: int
    anchors: np.ndarray      # (A, 2) width, height in network-input pixels
    classes: int


class Darknet(nn.Module):
    """The network of a cfg. ``forward`` returns the raw output of each [yolo] layer."""

    def __init__(self, sections: Sequence[Section], width: Optional[int] = None,
                 height: Optional[int] = None):
        super().__init__()
        net = sections[0]
        self.width = width or net.get_int("width")
        self.height = height or net.get_int("height")
        self.channels = net.get_int("channels", 3)
        if self.width % 32 or self.height % 32:
            raise DarknetError("network input %dx%d: width and height must be multiples "
                               "of 32" % (self.width, self.height))
        self.sections = list(sections[1:])
        self.layers = nn.ModuleList()
        self.heads: List[YoloHead] = []
        out_ch: List[int] = []
        ch = self.channels
        for i, s in enumerate(self.sections):
            if s.kind == "convolutional":
                layer: nn.Module = ConvLayer(ch, s)
                ch = s.get_int("filters")
            elif s.kind == "shortcut":
                src = self._absolute(i, s.get_int("from"), s)
                if out_ch[src] != ch:
                    raise DarknetError("[shortcut] at line %d adds %d to %d channels"
                                       % (s.line, out_ch[src], ch))
                layer = nn.Identity()
            elif s.kind == "route":
                srcs = [self._absolute(i, v, s) for v in s.get_ints("layers")]
                ch = sum(out_ch[j] for j in srcs)
                layer = nn.Identity()
            elif s.kind == "upsample":
                layer = nn.Upsample(scale_factor=s.get_int("stride", 2), mode="nearest")
            elif s.kind == "maxpool":
                layer = MaxPoolLayer(s.get_int("size", 2), s.get_int("stride", 2))
            elif s.kind == "yolo":
                mask = s.get_ints("mask")
                anchors = np.array(s.get_ints("anchors"), dtype=np.float64).reshape(-1, 2)
                classes = s.get_int("classes")
                if ch != len(mask) * (5 + classes):
                    raise DarknetError("[yolo] at line %d: input has %d channels, expected "
                                       "%d = %d anchors x (5 + %d classes)"
                                       % (s.line, ch, len(mask) * (5 + classes),
                                          len(mask), classes))
                self.heads.append(YoloHead(i, anchors[mask], classes))
                layer = nn.Identity()
            else:
                raise DarknetError("[%s] at line %d: layer type not supported"
                                   % (s.kind, s.line))
            self.layers.append(layer)
            out_ch.append(ch)
        if not self.heads:
            raise DarknetError("the cfg has no [yolo] layer")
        self.out_channels = out_ch

    @staticmethod
    def _absolute(i: int, ref: int, s: Section) -> int:
        j = i + ref if ref < 0 else ref
        if not 0 <= j < i:
            raise DarknetError("[%s] at line %d refers to layer %d, which is not before "
                               "layer %d" % (s.kind, s.line, j, i))
        return j

    def conv_layers(self) -> List[ConvLayer]:
        return [m for m in self.layers if isinstance(m, ConvLayer)]

    def forward(self, x: torch.Tensor) -> List[torch.Tensor]:
        outputs: List[torch.Tensor] = []
        heads: List[torch.Tensor] = []
        for i, (s, layer) in enumerate(zip(self.sections, self.layers)):
            if s.kind == "shortcut":
                x = x + outputs[self._absolute(i, s.get_int("from"), s)]
            elif s.kind == "route":
                x = torch.cat([outputs[self._absolute(i, v, s)]
                               for v in s.get_ints("layers")], dim=1)
            elif s.kind == "yolo":
                heads.append(x)
            else:
                x = layer(x)
            outputs.append(x)
        return heads


def weight_count(model: Darknet) -> int:
    """Number of float32 values the .weights file of this network holds."""
    total = 0
    for conv in model.conv_layers():
        n = conv.conv.out_channels
        total += conv.conv.weight.numel() + (4 * n if conv.batch_normalize else n)
    return total


def _blobs(conv: ConvLayer) -> List[torch.Tensor]:
    if conv.bn is not None:
        return [conv.bn.bias, conv.bn.weight, conv.bn.running_mean, conv.bn.running_var,
                conv.conv.weight]
    assert conv.conv.bias is not None
    return [conv.conv.bias, conv.conv.weight]


def load_weights(model: Darknet, path: str) -> Tuple[int, int, int, int]:
    """Fill ``model`` from a darknet .weights file; returns (major, minor, revision, seen).

    Raises DarknetError when the file is shorter or longer than the cfg needs."""
    with open(path, "rb") as handle:
        head = np.fromfile(handle, dtype=np.int32, count=3)
        if head.size != 3:
            raise DarknetError("%s: too short for a darknet weights header" % path)
        major, minor, revision = (int(v) for v in head)
        wide = (major * 10 + minor) >= 2 and major < 1000 and minor < 1000
        seen_arr = np.fromfile(handle, dtype=np.int64 if wide else np.int32, count=1)
        if seen_arr.size != 1:
            raise DarknetError("%s: too short for a darknet weights header" % path)
        data = np.fromfile(handle, dtype=np.float32)
    need = weight_count(model)
    if data.size != need:
        raise DarknetError("%s holds %d weights, the cfg needs %d (wrong cfg for these "
                           "weights?)" % (path, data.size, need))
    offset = 0
    with torch.no_grad():
        for conv in model.conv_layers():
            for blob in _blobs(conv):
                n = blob.numel()
                blob.copy_(torch.from_numpy(data[offset:offset + n].copy()).view_as(blob))
                offset += n
    model.eval()
    return major, minor, revision, int(seen_arr[0])


def save_weights(model: Darknet, path: str, version: Tuple[int, int, int] = (0, 2, 0),
                 seen: int = 0) -> None:
    """Write ``model`` as a darknet .weights file (the format :func:`load_weights` reads)."""
    major, minor, revision = version
    wide = (major * 10 + minor) >= 2 and major < 1000 and minor < 1000
    with open(path, "wb") as handle:
        np.array([major, minor, revision], np.int32).tofile(handle)
        np.array([seen], np.int64 if wide else np.int32).tofile(handle)
        for conv in model.conv_layers():
            for blob in _blobs(conv):
                blob.detach().cpu().numpy().astype(np.float32).ravel().tofile(handle)


def yolov3_cfg_text(width: int = 416, height: int = 416, classes: int = 80) -> str:
    """The YOLOv3 network (Darknet-53 backbone, three [yolo] scales) as cfg text.

    Written out from the published architecture (Redmon & Farhadi 2018): 52 convolutions
    with 23 residual shortcuts, then heads at strides 32, 16, 8 joined by upsampling and
    routes to layers 61 and 36; 9 anchors, 3 per scale. Users normally pass darknet's own
    yolov3.cfg; this text lets tests and tools build the same structure."""
    out = ["[net]", "batch=1", "subdivisions=1", "width=%d" % width, "height=%d" % height,
           "channels=3", ""]

    def conv(filters: int, size: int, stride: int = 1, bn: bool = True,
             act: str = "leaky") -> None:
        out.extend(["[convolutional]"] + (["batch_normalize=1"] if bn else [])
                   + ["filters=%d" % filters, "size=%d" % size, "stride=%d" % stride,
                      "pad=1", "activation=%s" % act, ""])

    def residual(filters: int) -> None:
        conv(filters // 2, 1)
        conv(filters, 3)
        out.extend(["[shortcut]", "from=-3", "activation=linear", ""])

    anchors = "10,13, 16,30, 33,23, 30,61, 62,45, 59,119, 116,90, 156,198, 373,326"

    def yolo(mask: str) -> None:
        out.extend(["[yolo]", "mask=%s" % mask, "anchors=%s" % anchors,
                    "classes=%d" % classes, "num=9", ""])

    conv(32, 3)
    for filters, blocks in ((64, 1), (128, 2), (256, 8), (512, 8), (1024, 4)):
        conv(filters, 3, 2)
        for _ in range(blocks):
            residual(filters)
    head = 3 * (5 + classes)
    for scale, (filters, mask, skip) in enumerate(((512, "6,7,8", None),
                                                  (256, "3,4,5", 61),
                                                  (128, "0,1,2", 36))):
        if skip is not None:
            out.extend(["[route]", "layers=-4", ""])
            conv(filters, 1)
            out.extend(["[upsample]", "stride=2", "", "[route]",
                        "layers=-1, %d" % skip, ""])
        for _ in range(3):
            conv(filters, 1)
            conv(filters * 2, 3)
        conv(head, 1, bn=False, act="linear")
        yolo(mask)
    return "\n".join(out)
