"""``scripts/import_floorplans``: R2V plans (a file, a folder or a .tar.gz) -> world files.

Writes ``<out>/<plan>.yaml`` per imported home and ``<out>/summary.yaml`` (imported and
skipped plans with reasons); prints the skip reasons and ends with one line
``imported=N skipped=N rooms_per_home=X objects_per_home=X``.
"""
from __future__ import annotations

import argparse
import collections
import os
import re
import sys
import tarfile
import zlib
from typing import Iterator, List, Optional, Tuple

import numpy as np
import yaml

from active_object_search.core.params import from_dict
from active_object_search.sim.importer.build import import_plan
from active_object_search.sim.importer.layout import PlanSkipped
from active_object_search.sim.importer.options import ImportOptions, check_options
from active_object_search.sim.importer.r2v import R2VParseError


def plan_name(path: str) -> str:
    """A world name from a plan path: its last folders and file stem, e.g.
    ``.../00/02/09a30b61b563f93faf6a6466ffab/0001.txt`` -> ``r2v_00_02_09a30b61_0001``."""
    parts = path.replace("\\", "/").split("/")
    stem = os.path.splitext(parts[-1])[0]
    folders = [p[:8] for p in parts[-4:-1] if p and p not in (".", "..")]
    return re.sub(r"[^A-Za-z0-9_]", "_", "_".join(["r2v"] + folders + [stem]))


def iter_plans(source: str) -> Iterator[Tuple[str, bytes]]:
    """(path, raw bytes) of every ``.txt`` plan in a file, folder or tar archive, sorted
    (decoded by :func:`decode_plan`, so one undecodable file is a skipped plan, not the
    end of the run)."""
    if os.path.isdir(source):
        paths = sorted(os.path.join(d, f) for d, _, fs in os.walk(source) for f in fs
                       if f.endswith(".txt"))
        for p in paths:
            with open(p, "rb") as handle:
                yield os.path.abspath(p), handle.read()
    elif tarfile.is_tarfile(source):
        with tarfile.open(source) as tar:
            members = sorted((m for m in tar.getmembers()
                              if m.isfile() and m.name.endswith(".txt")), key=lambda m: m.name)
            for m in members:
                handle = tar.extractfile(m)
                if handle is not None:
                    yield m.name, handle.read()
    else:
        with open(source, "rb") as handle:
            yield source, handle.read()


def decode_plan(path: str, raw: bytes) -> str:
    """The text of a plan file; :class:`R2VParseError` when it is not UTF-8 text."""
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise R2VParseError("%s: not a UTF-8 text file (byte %d): %s"
                            % (path, err.start, err.reason)) from None


def run(source: str, out: str, seed: int, opts: ImportOptions, limit: Optional[int] = None,
        stream=None, figures: int = 0) -> dict:
    stream = stream or sys.stdout
    os.makedirs(out, exist_ok=True)
    imported: List[dict] = []
    skipped: List[dict] = []
    bedrooms: List[float] = []   # m2 of bedrooms (without a second label)
    doors: List[float] = []      # m, hinged doors between two rooms
    for k, (path, raw) in enumerate(iter_plans(source)):
        if limit is not None and k >= limit:
            break
        name = plan_name(path)
        plan_seed = (seed * 1000003 + zlib.crc32(name.encode())) % (2 ** 32)
        try:
            result = import_plan(decode_plan(path, raw), name, opts, seed=plan_seed,
                                 source=path)
        except (PlanSkipped, R2VParseError) as err:
            reason = getattr(err, "reason", "parse_error")
            skipped.append({"plan": path, "reason": reason, "detail": str(err)})
            print("skipped %s: %s" % (path, err), file=stream)
            continue
        with open(os.path.join(out, name + ".yaml"), "w", encoding="utf-8") as handle:
            handle.write("# imported from R2V plan %s by scripts/import_floorplans --seed %d\n"
                         "# schema: docs/world_format.md; notes:\n" % (path, seed))
            for note in result.notes:
                handle.write("#   %s\n" % note)
            handle.write("# start poses: %s\n" % ", ".join(
                "%s in %s" % (k, result.loaded.room_at(p.x, p.y).name)
                for k, p in result.loaded.start_poses.items()))
            yaml.safe_dump(result.world, handle, sort_keys=False, default_flow_style=None,
                           width=100)
        if len(imported) < figures:
            _picture(result, os.path.join(out, "figures", name + ".png"))
        bedrooms.extend(r.area_m2 for r in result.loaded.rooms if r.room_type == "bedroom"
                        and not r.areas)
        doors.extend(result.layout.door_widths)
        imported.append({"plan": path, "world": name + ".yaml",
                         "rooms": len(result.loaded.rooms),
                         "objects": len(result.loaded.objects) + len(result.loaded.furniture),
                         "scale": round(result.layout.scale, 5)})
    reasons = collections.Counter(s["reason"] for s in skipped)
    scale_check = _scale_check(bedrooms, doors)
    summary = {"imported": len(imported), "skipped": len(skipped),
               "skip_reasons": dict(sorted(reasons.items())),
               "scale_check": scale_check,
               "imported_plans": imported, "skipped_plans": skipped}
    with open(os.path.join(out, "summary.yaml"), "w", encoding="utf-8") as handle:
        yaml.safe_dump(summary, handle, sort_keys=False)
    for reason, n in sorted(reasons.items(), key=lambda kv: -kv[1]):
        print("skip reason %-18s %d" % (reason, n), file=stream)
    print("scale check: " + " ".join("%s=%s" % kv for kv in scale_check.items()),
          file=stream)
    rooms = sum(i["rooms"] for i in imported) / max(1, len(imported))
    objs = sum(i["objects"] for i in imported) / max(1, len(imported))
    print("imported=%d skipped=%d rooms_per_home=%.2f objects_per_home=%.2f"
          % (len(imported), len(skipped), rooms, objs), file=stream)
    return summary


def _picture(result, path: str) -> None:
    """The simulator's top-down render_world picture of an imported home."""
    import matplotlib.pyplot as plt
    from active_object_search.sim.render import render_world

    os.makedirs(os.path.dirname(path), exist_ok=True)
    w = result.loaded
    fig = render_world(w, path, title="%s: %d rooms, %d doorways, %d furniture, %d objects"
                       % (w.name, len(w.rooms), len(w.doorways), len(w.furniture),
                          len(w.objects)), dpi=80)
    plt.close(fig)


def _scale_check(bedrooms: List[float], doors: List[float]) -> dict:
    """Real-size check of the scale: bedroom areas (real: 6-15 m2) and hinged door
    widths (real: 0.7-0.9 m) of the imported homes."""
    out: dict = {"bedrooms": len(bedrooms), "doors": len(doors)}
    if bedrooms:
        b = np.asarray(bedrooms)
        out.update({"bedroom_m2_p25": round(float(np.percentile(b, 25)), 1),
                    "bedroom_m2_median": round(float(np.median(b)), 1),
                    "bedroom_m2_p75": round(float(np.percentile(b, 75)), 1),
                    "bedrooms_6_15m2_pct": round(100.0 * float(((b >= 6) & (b <= 15)).mean()), 1)})
    if doors:
        d = np.asarray(doors)
        out.update({"door_m_p25": round(float(np.percentile(d, 25)), 2),
                    "door_m_median": round(float(np.median(d)), 2),
                    "door_m_p75": round(float(np.percentile(d, 75)), 2),
                    "doors_0.7_0.9m_pct": round(100.0 * float(((d >= 0.7) & (d <= 0.9)).mean()), 1)})
    return out


def main(argv: Optional[List[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--r2v", required=True, help="plan .txt, folder of plans or .tar.gz")
    parser.add_argument("--out", required=True, help="output folder for the world files")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--limit", type=int, default=None, help="import only the first N")
    parser.add_argument("--config", default=None,
                        help="YAML mapping of ImportOptions fields (docs/real_homes.md)")
    parser.add_argument("--scale-mode", choices=("door", "fixed"), default=None)
    parser.add_argument("--scale", type=float, default=None, help="m per pixel (fixed mode)")
    parser.add_argument("--figures", type=int, default=0,
                        help="draw the first N imported homes into <out>/figures/")
    args = parser.parse_args(argv)
    values = {}
    if args.config:
        try:
            with open(args.config, encoding="utf-8") as handle:
                values = yaml.safe_load(handle) or {}
        except (OSError, yaml.YAMLError) as err:
            parser.error("--config %s: %s" % (args.config, err))
        if not isinstance(values, dict):
            parser.error("--config %s: expected a mapping of ImportOptions fields, got %s"
                         % (args.config, type(values).__name__))
    if args.scale_mode:
        values["scale_mode"] = args.scale_mode
    if args.scale is not None:
        values["scale_m_per_px"] = args.scale
    try:
        opts = from_dict(ImportOptions, values)
        check_options(opts)
    except (TypeError, ValueError) as err:
        parser.error("options: %s" % err)
    if args.limit is not None and args.limit < 1:
        parser.error("--limit must be at least 1, got %d" % args.limit)
    if not os.path.exists(args.r2v):
        print("import_floorplans: --r2v %s: no such file or folder" % args.r2v, file=sys.stderr)
        return 1
    try:
        run(args.r2v, args.out, args.seed, opts, args.limit, figures=args.figures)
    except (OSError, tarfile.TarError, EOFError, zlib.error) as err:
        # an unwritable --out (OSError names the path), a truncated or corrupt archive
        where = "" if isinstance(err, OSError) and err.filename else "--r2v %s: " % args.r2v
        print("import_floorplans: %s%s"
              % (where, (str(err).strip().splitlines() or [repr(err)])[0]), file=sys.stderr)
        return 1
    return 0
