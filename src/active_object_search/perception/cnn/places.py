"""Place (room-type) classifier in torch (thesis 5.4.2, 6.4.1).

Two architectures, with torchvision's parameter names so that public checkpoints load
unchanged:

- ``vgg16``: VGGNet-16 as used in the thesis for Places205 (Wang et al.); a Caffe model
  converted to a torch ``state_dict`` (``features.N.*``, ``classifier.{0,3,6}.*``);
- ``resnet18``: the public Places365 ResNet-18 (``resnet18_places365.pth.tar``: a dict with
  ``state_dict`` whose keys carry a ``module.`` prefix from DataParallel).

The category list is a file with one ``/k/kitchen 112`` line per output (Places205's
``categoryIndex_places205.txt``, Places365's ``categories_places365.txt``); room types
are matched to it by name, and room types the list lacks get index -1.
"""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Optional, Sequence

import numpy as np
import torch
from torch import nn
import torch.nn.functional as F

from active_object_search.core.vocab import normalise_name


class CheckpointError(ValueError):
    """A checkpoint that does not fit the chosen architecture."""


VGG16_LAYOUT = [64, 64, "M", 128, 128, "M", 256, 256, 256, "M", 512, 512, 512, "M",
                512, 512, 512, "M"]


class VGG16(nn.Module):
    def __init__(self, num_classes: int):
        super().__init__()
        layers: List[nn.Module] = []
        ch = 3
        for v in VGG16_LAYOUT:
            if v == "M":
                layers.append(nn.MaxPool2d(2, 2))
            else:
                layers += [nn.Conv2d(ch, int(v), 3, padding=1), nn.ReLU(inplace=True)]
                ch = int(v)
        self.features = nn.Sequential(*layers)
        self.classifier = nn.Sequential(
            nn.Linear(512 * 7 * 7, 4096), nn.ReLU(inplace=True), nn.Dropout(),
            nn.Linear(4096, 4096), nn.ReLU(inplace=True), nn.Dropout(),
            nn.Linear(4096, num_classes))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.features(x)
        x = F.adaptive_avg_pool2d(x, (7, 7))
        return self.classifier(torch.flatten(x, 1))


class BasicBlock(nn.Module):
    def __init__(self, in_ch: int, out_ch: int, stride: int):
        super().__init__()
        self.conv1 = nn.Conv2d(in_ch, out_ch, 3, stride, 1, bias=False)
        self.bn1 = nn.BatchNorm2d(out_ch)
        self.conv2 = nn.Conv2d(out_ch, out_ch, 3, 1, 1, bias=False)
        self.bn2 = nn.BatchNorm2d(out_ch)
        self.downsample: Optional[nn.Sequential] = None
        if stride != 1 or in_ch != out_ch:
            self.downsample = nn.Sequential(nn.Conv2d(in_ch, out_ch, 1, stride, bias=False),
                                            nn.BatchNorm2d(out_ch))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        identity = x if self.downsample is None else self.downsample(x)
        y = F.relu(self.bn1(self.conv1(x)))
        return F.relu(self.bn2(self.conv2(y)) + identity)


class ResNet18(nn.Module):
    def __init__(self, num_classes: int):
        super().__init__()
        self.conv1 = nn.Conv2d(3, 64, 7, 2, 3, bias=False)
        self.bn1 = nn.BatchNorm2d(64)
        chans = [64, 128, 256, 512]
        ch = 64
        for i, c in enumerate(chans):
            stride = 1 if i == 0 else 2
            setattr(self, "layer%d" % (i + 1),
                    nn.Sequential(BasicBlock(ch, c, stride), BasicBlock(c, c, 1)))
            ch = c
        self.fc = nn.Linear(512, num_classes)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = F.max_pool2d(F.relu(self.bn1(self.conv1(x))), 3, 2, 1)
        for i in range(1, 5):
            x = getattr(self, "layer%d" % i)(x)
        x = F.adaptive_avg_pool2d(x, 1)
        return self.fc(torch.flatten(x, 1))


ARCHITECTURES = {"vgg16": VGG16, "resnet18": ResNet18}


def read_categories(path: str) -> List[str]:
    """Category names in output order from a ``/k/kitchen 112`` list (index column
    optional; without it the line order counts)."""
    entries = []
    with open(path, encoding="utf-8") as handle:
        for number, line in enumerate(handle):
            parts = line.split()
            if not parts:
                continue
            index = int(parts[1]) if len(parts) > 1 else len(entries)
            name = parts[0]
            if name.count("/") >= 2:
                name = name.split("/", 2)[2]
            entries.append((index, name))
    entries.sort()
    if [i for i, _ in entries] != list(range(len(entries))):
        raise ValueError("%s: category indexes must be 0..N-1 without gaps" % path)
    return [name for _, name in entries]


def room_type_indices(categories: Sequence[str], room_names: Sequence[str]) -> np.ndarray:
    """Index of each room type in the category list (-1 where it is missing). A
    category ``dinette/home`` also matches ``dinette``; names compare normalised."""
    by_name: Dict[str, int] = {}
    for i, name in enumerate(categories):
        by_name.setdefault(normalise_name(name.replace("/", " ")), i)
        by_name.setdefault(normalise_name(name.split("/")[0]), i)
    return np.array([by_name.get(normalise_name(n), -1) for n in room_names], np.int64)


def load_state_dict(path: str) -> Dict[str, torch.Tensor]:
    """A torch checkpoint's state_dict: a bare state_dict or ``{"state_dict": ...}``,
    with DataParallel's ``module.`` prefixes removed."""
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many kinds; report the file
        raise CheckpointError("cannot read torch checkpoint %s: %s" % (path, err)) from err
    if isinstance(blob, dict) and "state_dict" in blob:
        blob = blob["state_dict"]
    if not isinstance(blob, dict):
        raise CheckpointError("%s: expected a state_dict, got %s" % (path, type(blob)))
    return {(k[7:] if k.startswith("module.") else k): v for k, v in blob.items()}


@dataclasses.dataclass(frozen=True)
class PlacesPreprocess:
    size: int                  # square input side
    scale: float               # pixel values are divided by this (1 or 255)
    mean: Sequence[float]      # per channel, after scaling, in the model's channel order
    std: Sequence[float]
    bgr: bool                  # feed channels as B, G, R (Caffe models)


class PlacesClassifier:
    """A place CNN plus its category list: ``classify(rgb) -> probabilities``."""

    def __init__(self, architecture: str, checkpoint: str, categories_file: str,
                 preprocess: PlacesPreprocess, threads: int = 0):
        if architecture not in ARCHITECTURES:
            raise CheckpointError("unknown place architecture %r; known: %s"
                                  % (architecture, ", ".join(sorted(ARCHITECTURES))))
        self.categories = read_categories(categories_file)
        self.model = ARCHITECTURES[architecture](len(self.categories))
        state = load_state_dict(checkpoint)
        try:
            self.model.load_state_dict(state, strict=True)
        except RuntimeError as err:
            raise CheckpointError("%s does not fit %s with %d categories: %s"
                                  % (checkpoint, architecture, len(self.categories),
                                     str(err).splitlines()[0])) from err
        self.model.eval()
        self.preprocess = preprocess
        if threads > 0:
            torch.set_num_threads(threads)

    def tensor(self, rgb: np.ndarray) -> torch.Tensor:
        pp = self.preprocess
        x = torch.from_numpy(np.ascontiguousarray(rgb)).float().permute(2, 0, 1)[None]
        if pp.bgr:
            x = x.flip(1)
        x = F.interpolate(x, size=(pp.size, pp.size), mode="bilinear", align_corners=False)
        x = x / pp.scale
        mean = torch.tensor(pp.mean, dtype=torch.float32).view(1, 3, 1, 1)
        std = torch.tensor(pp.std, dtype=torch.float32).view(1, 3, 1, 1)
        return (x - mean) / std

    def classify(self, rgb: np.ndarray) -> np.ndarray:
        """Softmax over the categories for one (H, W, 3) uint8 RGB image."""
        with torch.no_grad():
            logits = self.model(self.tensor(rgb))
        return torch.softmax(logits, dim=1)[0].numpy().astype(np.float64)
