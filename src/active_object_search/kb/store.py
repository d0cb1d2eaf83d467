"""The shipped knowledge-base files in ``data/kb/``: paths, the one rebuild, loaders.

``rebuild(out_dir)`` makes every shipped matrix from the sources in ``data/kb/`` with the
default options; ``scripts/kb rebuild`` calls it and the checksum test checks that it
reproduces the shipped bytes.
"""
from __future__ import annotations

import dataclasses
import functools
import hashlib
import os
from typing import Dict, List, Optional, Tuple

import numpy as np

from active_object_search import data_path
from active_object_search.core.vocab import objects, room_types
from active_object_search.kb.build import KbBuild, build_from_detections
from active_object_search.kb.embeddings import read_embeddings
from active_object_search.kb.equations import kb_star_eq_5_12
from active_object_search.kb.matrix_io import KbFileError, read_matrix, read_rows, write_matrix
from active_object_search.kb.options import KbBuildOptions, KbStarOptions, RelatednessOptions
from active_object_search.kb.relatedness import (combined_similarity, embedding_similarity,
                                                 profile_similarity, sensor_model_eq_5_9)
from active_object_search.kb.sources import read_detections, read_kin, read_scene_mapping

KB_FILE = "kb.csv"
ROOM_INFO_FILE = "kb_room_types.csv"
KB_STAR_FILE = "kb_star.csv"
SIMILARITY_FILE = "room_similarity.csv"
SENSOR_MODEL_FILE = "room_type_sensor_model.csv"
EMBEDDINGS_FILE = "room_name_embeddings.npy"
CHECKSUM_FILE = "SHA256SUMS"
GENERATED = (KB_FILE, ROOM_INFO_FILE, KB_STAR_FILE, SIMILARITY_FILE, SENSOR_MODEL_FILE)

KB_FORMAT = "%.6e"
KB_STAR_FORMAT = "%.6e"
RELATEDNESS_FORMAT = "%.8f"


def kb_dir(*parts: str) -> str:
    return data_path("kb", *parts)


@dataclasses.dataclass(frozen=True)
class SourcePaths:
    detections: str = kb_dir("sources", "indoor_scene_coco80_detections.csv")
    mapping: str = kb_dir("scene_to_room_type.tsv")
    kin: str = kb_dir("estimation_kin.tsv")
    embeddings: str = kb_dir(EMBEDDINGS_FILE)


def build_shipped_kb(paths: SourcePaths = SourcePaths(),
                     options: KbBuildOptions = KbBuildOptions()) -> KbBuild:
    return build_from_detections(read_detections(paths.detections),
                                 read_scene_mapping(paths.mapping), read_kin(paths.kin),
                                 options)


def write_kb(build: KbBuild, out_dir: str) -> None:
    rooms, objs = room_types(), objects()
    write_matrix(os.path.join(out_dir, KB_FILE), "room_type", rooms.names, objs.names,
                 build.kb, KB_FORMAT)
    lines = ["room_type,images,estimated,kin"]
    for r, name in enumerate(rooms.names):
        kin = ";".join(rooms.name(k) for k in build.kin.get(r, ())) if build.estimated[r] \
            else ""
        lines.append("%s,%.1f,%d,%s" % (name, build.images[r], int(build.estimated[r]), kin))
    with open(os.path.join(out_dir, ROOM_INFO_FILE), "w", encoding="utf-8",
              newline="\n") as handle:
        handle.write("\n".join(lines) + "\n")


def write_kb_star(kb: np.ndarray, out_path: str, options: KbStarOptions) -> np.ndarray:
    star = kb_star_eq_5_12(kb, options.n_v)
    write_matrix(out_path, "room_type", room_types().names, objects().names, star,
                 KB_STAR_FORMAT)
    return star


def relatedness_matrices(kb: np.ndarray, embeddings: np.ndarray,
                         options: RelatednessOptions) -> Tuple[np.ndarray, np.ndarray]:
    """(similarity S, Eq. 5.9 matrix) from the KB and the name embeddings."""
    similarity = combined_similarity(embedding_similarity(embeddings), profile_similarity(kb),
                                     options.embedding_weight)
    return similarity, sensor_model_eq_5_9(similarity, options)


def write_relatedness(kb: np.ndarray, embeddings: np.ndarray, out_dir: str,
                      options: RelatednessOptions) -> None:
    names = room_types().names
    similarity, model = relatedness_matrices(kb, embeddings, options)
    write_matrix(os.path.join(out_dir, SIMILARITY_FILE), "room_type", names, names,
                 similarity, RELATEDNESS_FORMAT)
    write_matrix(os.path.join(out_dir, SENSOR_MODEL_FILE), "image_room_type", names, names,
                 model, RELATEDNESS_FORMAT)


def sha256(path: str) -> str:
    with open(path, "rb") as handle:
        return hashlib.sha256(handle.read()).hexdigest()


def write_checksums(out_dir: str, embeddings_path: str) -> None:
    lines = ["%s  %s" % (sha256(os.path.join(out_dir, f)), f) for f in GENERATED]
    lines.append("%s  %s" % (sha256(embeddings_path), EMBEDDINGS_FILE))
    with open(os.path.join(out_dir, CHECKSUM_FILE), "w", encoding="utf-8",
              newline="\n") as handle:
        handle.write("\n".join(lines) + "\n")


def read_checksums(path: str = kb_dir(CHECKSUM_FILE)) -> Dict[str, str]:
    out = {}
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            if line.strip():
                digest, name = line.split()
                out[name] = digest
    return out


def rebuild(out_dir: str, paths: SourcePaths = SourcePaths(),
            build_options: KbBuildOptions = KbBuildOptions(),
            star_options: KbStarOptions = KbStarOptions(),
            relatedness_options: RelatednessOptions = RelatednessOptions()) -> List[str]:
    """Every shipped matrix from the sources, written to ``out_dir``; returns the paths."""
    os.makedirs(out_dir, exist_ok=True)
    build = build_shipped_kb(paths, build_options)
    write_kb(build, out_dir)
    # later steps read the KB as written, so that each also runs alone from kb.csv
    kb = load_kb(os.path.join(out_dir, KB_FILE))
    write_kb_star(kb, os.path.join(out_dir, KB_STAR_FILE), star_options)
    write_relatedness(kb, read_embeddings(paths.embeddings), out_dir, relatedness_options)
    write_checksums(out_dir, paths.embeddings)
    return [os.path.join(out_dir, f) for f in GENERATED + (CHECKSUM_FILE,)]


# --- loaders -----------------------------------------------------------------------

def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


@functools.lru_cache(maxsize=8)
def _load_room_object(path: str) -> np.ndarray:
    return _readonly(read_matrix(path, "room_type", room_types().names, objects().names))


@functools.lru_cache(maxsize=8)
def _load_room_room(path: str, corner: str) -> np.ndarray:
    names = room_types().names
    return _readonly(read_matrix(path, corner, names, names))


def load_kb(path: Optional[str] = None) -> np.ndarray:
    """KB[r, o] = P(object o in an image of room type r) (Eq. 5.1), (60 room types x 61
    objects) indexed by room-type id and object id; read-only."""
    kb = _load_room_object(path or kb_dir(KB_FILE))
    if np.any(kb <= 0) or np.any(kb >= 1):
        raise KbFileError("%s: KB entries must lie strictly inside (0, 1)"
                          % (path or kb_dir(KB_FILE)))
    return kb


def load_kb_star(n_v: Optional[float] = None, path: Optional[str] = None,
                 kb_path: Optional[str] = None) -> np.ndarray:
    """KB*[r, o] = P(object o in one cell of room type r) (Eq. 5.12), (60 x 61). With
    ``n_v`` None the shipped file ``path`` (N_v = KbStarOptions().n_v) is read, else KB*
    is computed with that N_v from the KB at ``kb_path`` (default: the shipped KB)."""
    if n_v is None:
        return _load_room_object(path or kb_dir(KB_STAR_FILE))
    return _readonly(kb_star_eq_5_12(load_kb(kb_path), float(n_v)))


def load_room_similarity(path: Optional[str] = None) -> np.ndarray:
    """Room-type similarity S (60 x 60): symmetric, 1 on the diagonal, values in [0, 1]."""
    return _load_room_room(path or kb_dir(SIMILARITY_FILE), "room_type")


def load_relatedness(v_eq: Optional[float] = None, path: Optional[str] = None,
                     temperature: Optional[float] = None) -> np.ndarray:
    """The Eq. 5.9 matrix P(R_c | R_I), rows R_I (image type), columns R_c (cell type):
    V_eq on the diagonal, symmetric, every row and column sums to 1, read-only.

    With ``v_eq`` None the shipped file (V_eq = RelatednessOptions().v_eq) is read. Another
    V_eq needs no recomputation: the matrix is V_eq I + (1 - V_eq) D with D independent of
    V_eq, so it is rescaled from the shipped one. Another ``temperature`` recomputes it
    from the shipped similarity."""
    shipped = _load_room_room(path or kb_dir(SENSOR_MODEL_FILE), "image_room_type")
    if temperature is not None:
        defaults = RelatednessOptions()
        options = dataclasses.replace(
            defaults, v_eq=defaults.v_eq if v_eq is None else float(v_eq),
            temperature=float(temperature))
        return _readonly(sensor_model_eq_5_9(load_room_similarity(), options))
    if v_eq is None:
        return shipped
    return _readonly(with_v_eq(shipped, float(v_eq)))


def with_v_eq(model: np.ndarray, v_eq: float) -> np.ndarray:
    """An Eq. 5.9 matrix with its diagonal changed to ``v_eq``, the off-diagonal part
    scaled to keep every row summing to 1: v I + (1 - v) (M - v0 I) / (1 - v0)."""
    if not 0.0 < v_eq < 1.0:
        raise ValueError("Eq. 5.9: V_eq must be in (0, 1), got %r" % v_eq)
    v0 = float(np.mean(np.diag(model)))
    out = (1.0 - v_eq) / (1.0 - v0) * (model - v0 * np.eye(model.shape[0]))
    np.fill_diagonal(out, v_eq)
    return out


@dataclasses.dataclass(frozen=True)
class RoomInfo:
    name: str
    images: float      # effective images of the type in the source (sum of P_i(r))
    estimated: bool    # True: few images, row estimated from related types
    kin: Tuple[str, ...]


def load_room_info(path: Optional[str] = None) -> List[RoomInfo]:
    """Per room type: how many images backed its KB row and whether it was estimated."""
    path = path or kb_dir(ROOM_INFO_FILE)
    rows = read_rows(path)
    names = room_types().names
    if rows[0] != ["room_type", "images", "estimated", "kin"] or \
            [r[0] for r in rows[1:]] != names:
        raise KbFileError("%s: expected header room_type,images,estimated,kin and the 60 "
                          "room types in order" % path)
    return [RoomInfo(r[0], float(r[1]), r[2] == "1", tuple(k for k in r[3].split(";") if k))
            for r in rows[1:]]
