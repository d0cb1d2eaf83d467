"""``scripts/kb``: build, inspect and rebuild the knowledge base (thesis 5.3, 5.5.3).

    kb rebuild                      every shipped matrix in data/kb/ (+ SHA256SUMS)
    kb build                        KB (Eq. 5.1) from the labelled photos
    kb build-coco --annotations A --images DIR (--classifier MOD:FN | --place-probs CSV)
                                    KB (Eq. 5.1) the thesis' way: place CNN over COCO images
    kb kb-star [--n-v N]            KB* (Eq. 5.12)
    kb relatedness [--v-eq V]       room-type similarity and the Eq. 5.9 matrix
    kb embed-names                  room-name embeddings (needs the embedding model)
    kb show --object spoon | --room kitchen [--matrix kb|kb-star|relatedness] [--json]
    kb table --objects fork knife   markdown table of the top room types per object
"""
from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
from typing import Dict, Optional, Sequence, Type, TypeVar

import numpy as np

from active_object_search.core.params import ParameterError, from_dict
from active_object_search.core.vocab import UnknownNameError, objects, room_types
from active_object_search.kb import store
from active_object_search.kb.build import kb_from_sums
from active_object_search.kb.coco import (PlaceClassifier, kb_sums_from_coco,
                                          read_coco_annotations, read_place_probabilities)
from active_object_search.kb.embeddings import embed_phrases, read_embeddings, read_phrases
from active_object_search.kb.matrix_io import KbFileError, write_matrix
from active_object_search.kb.options import KbBuildOptions, KbStarOptions, RelatednessOptions
from active_object_search.kb.sources import KbSourceError, read_kin

T = TypeVar("T")


def _options(cls: Type[T], args: argparse.Namespace, names: Dict[str, str]) -> T:
    """Options ``cls`` from the CLI flags that were given (range-checked)."""
    values = {field: getattr(args, attr) for field, attr in names.items()
              if getattr(args, attr, None) is not None}
    return from_dict(cls, values)


def _add_build_options(p: argparse.ArgumentParser) -> None:
    d = KbBuildOptions()
    p.add_argument("--threshold", type=float, help="detection threshold for P_i(o) "
                   "(default %g)" % d.detection_threshold)
    p.add_argument("--prior-images", type=float,
                   help="pseudo-images of the smoothing prior (default %g)" % d.prior_images)
    p.add_argument("--min-images", type=float, help="fewer effective images: estimated "
                   "(default %g)" % d.min_images)
    p.add_argument("--kin-weight", type=float,
                   help="share of related types in an estimated prior (default %g)"
                   % d.kin_weight)


BUILD_NAMES = {"detection_threshold": "threshold", "prior_images": "prior_images",
               "min_images": "min_images", "kin_weight": "kin_weight"}


def _add_relatedness_options(p: argparse.ArgumentParser) -> None:
    d = RelatednessOptions()
    p.add_argument("--v-eq", type=float, help="diagonal V_eq of Eq. 5.9 (default %g)"
                   % d.v_eq)
    p.add_argument("--embedding-weight", type=float, help="share of the name embeddings "
                   "in the similarity (default %g)" % d.embedding_weight)
    p.add_argument("--temperature", type=float, help="softness of the off-diagonal "
                   "weights (default %g)" % d.temperature)


REL_NAMES = {"v_eq": "v_eq", "embedding_weight": "embedding_weight",
             "temperature": "temperature"}


def cmd_rebuild(args: argparse.Namespace) -> int:
    for path in store.rebuild(args.out):
        print("wrote %s" % path)
    return 0


def cmd_build(args: argparse.Namespace) -> int:
    paths = store.SourcePaths(detections=args.source, mapping=args.mapping, kin=args.kin)
    build = store.build_shipped_kb(paths, _options(KbBuildOptions, args, BUILD_NAMES))
    store.write_kb(build, args.out)
    n_est = int(build.estimated.sum())
    print("wrote %s and %s: %d room types x %d objects, %d room types estimated"
          % (os.path.join(args.out, store.KB_FILE), os.path.join(args.out, store.ROOM_INFO_FILE),
             build.kb.shape[0], build.kb.shape[1], n_est))
    return 0


def _load_classifier(spec: str, arg: Optional[str]) -> PlaceClassifier:
    module_name, sep, attr = spec.partition(":")
    if not sep:
        raise ValueError("--classifier must be MODULE:CALLABLE, got %r" % spec)
    factory = getattr(importlib.import_module(module_name), attr)
    return factory(arg) if arg is not None else factory()


def cmd_build_coco(args: argparse.Namespace) -> int:
    annotations = read_coco_annotations(args.annotations)
    if args.classifier:
        sums = kb_sums_from_coco(annotations, args.images,
                                 classifier=_load_classifier(args.classifier,
                                                             args.classifier_arg))
    else:
        sums = kb_sums_from_coco(annotations, args.images,
                                 place_probabilities=read_place_probabilities(args.place_probs))
    for name in sums.dropped:
        print("dropped unreadable image %s" % name, file=sys.stderr)
    out = os.path.join(args.out, store.KB_FILE)
    kin = read_kin(args.kin) if args.kin else {}
    build = kb_from_sums(sums.numerator, sums.denominator, kin,
                         _options(KbBuildOptions, args, BUILD_NAMES))
    if args.exact:
        write_matrix(out, "room_type", room_types().names, objects().names, build.raw,
                     store.KB_FORMAT)
        print("wrote %s: Eq. 5.1 exactly over %d images (%d dropped); NaN rows: no images"
              % (out, len(annotations.file_names), len(sums.dropped)))
        return 0
    store.write_kb(build, args.out)
    print("wrote %s: Eq. 5.1 over %d images (%d dropped), smoothed; %d room types estimated"
          % (out, len(annotations.file_names), len(sums.dropped), int(build.estimated.sum())))
    return 0


def cmd_kb_star(args: argparse.Namespace) -> int:
    options = _options(KbStarOptions, args, {"n_v": "n_v"})
    store.write_kb_star(store.load_kb(args.kb), args.out, options)
    print("wrote %s (N_v = %g)" % (args.out, options.n_v))
    return 0


def cmd_relatedness(args: argparse.Namespace) -> int:
    options = _options(RelatednessOptions, args, REL_NAMES)
    store.write_relatedness(store.load_kb(args.kb), read_embeddings(args.embeddings),
                            args.out, options)
    print("wrote %s and %s (V_eq = %g)"
          % (os.path.join(args.out, store.SIMILARITY_FILE),
             os.path.join(args.out, store.SENSOR_MODEL_FILE), options.v_eq))
    return 0


def cmd_embed_names(args: argparse.Namespace) -> int:
    vectors = embed_phrases(read_phrases(args.phrases))
    np.save(args.out, vectors, allow_pickle=False)
    print("wrote %s (%d x %d)" % (args.out, *vectors.shape))
    return 0


def _matrix(name: str, n_v: Optional[float]) -> np.ndarray:
    if name == "kb":
        return store.load_kb()
    if name == "kb-star":
        return store.load_kb_star(n_v)
    return store.load_room_similarity()


def top_entries(args: argparse.Namespace) -> Dict[str, float]:
    """Name -> value of the ``--top`` largest entries asked for by ``show``."""
    rooms, objs = room_types(), objects()
    matrix = _matrix(args.matrix, args.n_v)
    if args.object is not None:
        if args.matrix == "relatedness":
            raise ValueError("--matrix relatedness relates room types: use --room")
        values, names = matrix[:, objs.object_id(args.object)], rooms.names
    else:
        room = rooms.room_id(args.room)
        values = matrix[room].copy()
        names = rooms.names if args.matrix == "relatedness" else objs.names
        if args.matrix == "relatedness":
            values[room] = -np.inf  # a type's similarity to itself is 1 by definition
    order = np.argsort(-values, kind="stable")[:args.top]
    return {names[i]: float(values[i]) for i in order}


def cmd_show(args: argparse.Namespace) -> int:
    entries = top_entries(args)
    if args.json:
        print(json.dumps(entries))
        return 0
    info = {r.name: r for r in store.load_room_info()}
    label = {"kb": "KB, P(object in an image of the room type) (Eq. 5.1)",
             "kb-star": "KB*, P(object in one cell of the room type) (Eq. 5.12)",
             "relatedness": "room-type similarity (behind Eq. 5.9)"}[args.matrix]
    what = ("room types for %s" % objects().name(objects().object_id(args.object))
            if args.object is not None else
            ("objects in %s" % room_types().name(room_types().room_id(args.room))
             if args.matrix != "relatedness" else
             "room types related to %s" % room_types().name(room_types().room_id(args.room))))
    print("top %d %s, %s:" % (len(entries), what, label))
    fmt = "%.3e" if args.matrix == "kb-star" else "%.4f"
    starred = False
    for name, value in entries.items():
        mark = "*" if name in info and info[name].estimated else " "
        starred |= mark == "*"
        print("  %-24s %s %s" % (name, fmt % value, mark))
    if args.room is not None and info[room_types().name(room_types().room_id(args.room))].estimated:
        print("(%s has few images: its row is estimated from related types)" % args.room)
    if starred:
        print("(* = room type with few images: estimated from related types)")
    return 0


def cmd_table(args: argparse.Namespace) -> int:
    kb, rooms, objs = store.load_kb(), room_types(), objects()
    info = store.load_room_info()
    print("| object | " + " | ".join("%d." % (i + 1) for i in range(args.top)) + " |")
    print("|---|" + "---|" * args.top)
    for name in args.objects:
        column = kb[:, objs.object_id(name)]
        order = np.argsort(-column, kind="stable")[:args.top]
        cells = ["%s%s %.3f" % (rooms.name(i), "*" if info[i].estimated else "", column[i])
                 for i in order]
        print("| %s | %s |" % (objs.name(objs.object_id(name)), " | ".join(cells)))
    return 0


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="kb", description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("rebuild", help="rebuild every shipped matrix (data/kb/)")
    s.add_argument("--out", default=store.kb_dir())
    s.set_defaults(func=cmd_rebuild)

    s = sub.add_parser("build", help="KB (Eq. 5.1) from the labelled photos")
    paths = store.SourcePaths()
    s.add_argument("--source", default=paths.detections, help="detections CSV")
    s.add_argument("--mapping", default=paths.mapping, help="scene -> room type mapping")
    s.add_argument("--kin", default=paths.kin, help="related types for estimation")
    s.add_argument("--out", default=store.kb_dir(), help="output folder")
    _add_build_options(s)
    s.set_defaults(func=cmd_build)

    s = sub.add_parser("build-coco", help="KB (Eq. 5.1) from COCO-style annotations and a "
                       "place classifier (the thesis' pipeline)")
    s.add_argument("--annotations", required=True, help="COCO instances JSON")
    s.add_argument("--images", required=True, help="folder of the images")
    src = s.add_mutually_exclusive_group(required=True)
    src.add_argument("--classifier", help="MODULE:CALLABLE returning a place classifier "
                     "(image RGB uint8 -> 60 room-type or 205 Places205 probabilities)")
    src.add_argument("--place-probs", help="CSV of precomputed classifier outputs "
                     "(file_name, probabilities)")
    s.add_argument("--classifier-arg", help="one argument for the classifier factory "
                   "(e.g. a weights file)")
    s.add_argument("--exact", action="store_true", help="write Eq. 5.1 without smoothing")
    s.add_argument("--kin", help="related types for estimation (default: none)")
    s.add_argument("--out", required=True, help="output folder")
    _add_build_options(s)
    s.set_defaults(func=cmd_build_coco)

    s = sub.add_parser("kb-star", help="KB* (Eq. 5.12)")
    s.add_argument("--kb", default=store.kb_dir(store.KB_FILE))
    s.add_argument("--n-v", type=float, help="N_v, cells seen in a typical image "
                   "(default %g)" % KbStarOptions().n_v)
    s.add_argument("--out", default=store.kb_dir(store.KB_STAR_FILE))
    s.set_defaults(func=cmd_kb_star)

    s = sub.add_parser("relatedness", help="room-type similarity and Eq. 5.9 matrix")
    s.add_argument("--kb", default=store.kb_dir(store.KB_FILE))
    s.add_argument("--embeddings", default=paths.embeddings)
    s.add_argument("--out", default=store.kb_dir())
    _add_relatedness_options(s)
    s.set_defaults(func=cmd_relatedness)

    s = sub.add_parser("embed-names", help="embed the room-type phrases (needs "
                       "data/kb/sources/requirements-embeddings.txt installed)")
    s.add_argument("--phrases", default=store.kb_dir("room_type_phrases.tsv"))
    s.add_argument("--out", default=paths.embeddings)
    s.set_defaults(func=cmd_embed_names)

    s = sub.add_parser("show", help="top room types for an object, or top objects (or "
                       "related room types) for a room type")
    what = s.add_mutually_exclusive_group(required=True)
    what.add_argument("--object", help="object class, e.g. spoon")
    what.add_argument("--room", help="room type, e.g. kitchen")
    s.add_argument("--matrix", choices=("kb", "kb-star", "relatedness"), default="kb")
    s.add_argument("--n-v", type=float, help="N_v for --matrix kb-star (default: shipped)")
    s.add_argument("--top", type=int, default=5)
    s.add_argument("--json", action="store_true", help="print one JSON object name -> value")
    s.set_defaults(func=cmd_show)

    s = sub.add_parser("table", help="markdown table: top room types of each object")
    s.add_argument("--objects", nargs="+", required=True)
    s.add_argument("--top", type=int, default=5)
    s.set_defaults(func=cmd_table)
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = parser().parse_args(argv)
    if getattr(args, "top", 1) is not None and getattr(args, "top", 1) < 1:
        print("kb: error: --top must be >= 1", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except (UnknownNameError, KbSourceError, KbFileError, ParameterError, ValueError) as err:
        print("kb: error: %s" % err, file=sys.stderr)
        return 2
