"""Summaries and figures of a set of search episodes (thesis 7.3.1, table 7.3, figures
7.23 and 7.24). ROS-free: rows are the dicts ``episode.run_episode`` returns.

Definitions (docs/evaluation.md):
- ``time_ratio`` = mean search time of the intelligent episodes / mean of the uninformed
  ones, over all settings; ``path_ratio`` the same for path length. An episode that did not
  find its object counts with the time it ran (its time limit at most), so failures are
  not dropped from the means.
- ``worse_settings``: settings whose mean intelligent search time exceeds the mean
  uninformed one.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Dict, Iterable, List, Mapping, Sequence, Tuple

import numpy as np

CSV_COLUMNS = ("world", "setting", "object", "start", "strategy", "run", "seed", "found",
               "search_s", "path_m", "rooms_visited", "position_error_m", "collisions",
               "detections", "detections_near", "high_confidence", "realtime_factor",
               "wall_s", "outcome", "message", "oracle_s", "time_to_oracle", "in_view_s", "target_room_entered",
               "reason", "t_explore", "t_doorway", "t_peek", "t_search", "t_idle", "home",
               "rooms", "revision", "log")


def _mean(values: Iterable[float]) -> float:
    v = [float(x) for x in values if x is not None and math.isfinite(float(x))]
    return float(np.mean(v)) if v else math.nan


def group(rows: Sequence[Mapping], keys: Sequence[str]) -> Dict[Tuple, List[Mapping]]:
    out: Dict[Tuple, List[Mapping]] = {}
    for r in rows:
        out.setdefault(tuple(str(r[k]) for k in keys), []).append(r)
    return out


def ratios(rows: Sequence[Mapping]) -> Dict[str, float]:
    """time_ratio, path_ratio (intelligent mean / uninformed mean), nan without both."""
    by = group(rows, ["strategy"])
    intel, unin = by.get(("intelligent",), []), by.get(("uninformed",), [])
    out = {}
    for key, col in (("time_ratio", "search_s"), ("path_ratio", "path_m")):
        a, b = _mean(r[col] for r in intel), _mean(r[col] for r in unin)
        out[key] = a / b if b and math.isfinite(a) and math.isfinite(b) else math.nan
    return out


def worse_settings(rows: Sequence[Mapping]) -> List[str]:
    """Settings where the intelligent search was slower on average than the uninformed."""
    out = []
    for (setting,), rs in sorted(group(rows, ["setting"]).items()):
        by = group(rs, ["strategy"])
        a = _mean(r["search_s"] for r in by.get(("intelligent",), []))
        b = _mean(r["search_s"] for r in by.get(("uninformed",), []))
        if math.isfinite(a) and math.isfinite(b) and a > b:
            out.append(setting)
    return out


def summary_line(rows: Sequence[Mapping]) -> str:
    r = ratios(rows)
    return ("episodes=%d found=%d time_ratio=%.3f path_ratio=%.3f worse_settings=%d "
            "realtime_factor=%.2f" % (len(rows), sum(int(x["found"]) for x in rows),
                                      r["time_ratio"], r["path_ratio"],
                                      len(worse_settings(rows)),
                                      _mean(x["realtime_factor"] for x in rows)))


def summary_table(rows: Sequence[Mapping]) -> str:
    """Markdown table: per setting and strategy, found / runs, mean time and path."""
    lines = ["| setting | object | start | strategy | found | mean time [s] | "
             "mean path [m] | runs (time s) |", "|---|---|---|---|---|---|---|---|"]
    keyf = lambda k: (len(k[0]), k[0], k[1])  # noqa: E731
    for (setting, strategy), rs in sorted(group(rows, ["setting", "strategy"]).items(),
                                          key=lambda kv: keyf(kv[0])):
        lines.append("| %s | %s | %s | %s | %d/%d | %.1f | %.1f | %s |" % (
            setting, rs[0]["object"], rs[0]["start"], strategy,
            sum(int(r["found"]) for r in rs), len(rs), _mean(r["search_s"] for r in rs),
            _mean(r["path_m"] for r in rs),
            ", ".join("%.0f" % float(r["search_s"]) if math.isfinite(float(r["search_s"]))
                      else "-" for r in rs)))
    return "\n".join(lines)


def write_csv(rows: Sequence[Mapping], path: Path) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_COLUMNS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in CSV_COLUMNS})


NUMERIC_COLUMNS = ("found", "search_s", "path_m", "rooms_visited", "position_error_m",
                   "collisions", "detections", "detections_near", "high_confidence",
                   "realtime_factor",
                   "wall_s", "oracle_s", "time_to_oracle", "in_view_s",
                   "target_room_entered", "rooms", "run", "seed", "t_explore",
                   "t_doorway", "t_peek", "t_search", "t_idle")


def read_csv(path: Path) -> List[Dict]:
    """The rows of :func:`write_csv`'s file, numbers as floats (an empty cell nan), so
    that a benchmark's summary can be made again from its CSV (also from one stopped
    early: the benchmark rewrites it after every episode)."""
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            out: Dict = dict(r)
            for k in NUMERIC_COLUMNS:
                if k in out:
                    try:
                        out[k] = float(out[k]) if out[k] != "" else math.nan
                    except ValueError:
                        out[k] = math.nan
            for k in ("found", "rooms", "run", "seed", "detections", "detections_near",
                      "high_confidence"):
                if k in out and math.isfinite(out[k]):
                    out[k] = int(out[k])
            rows.append(out)
    return rows


def plot_figures(rows: Sequence[Mapping], out_dir: Path) -> List[Path]:
    """Figure 7.23 (mean search time and path length per strategy) and figure 7.24 (per
    setting: bars for the means, dots for the individual runs)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    out_dir = Path(out_dir)
    colors = {"intelligent": "tab:green", "uninformed": "tab:gray"}
    strategies = [s for s in ("intelligent", "uninformed")
                  if any(r["strategy"] == s for r in rows)]
    paths = []

    fig, axes = plt.subplots(1, 2, figsize=(7, 3.2))
    for ax, col, label in zip(axes, ("search_s", "path_m"), ("search time [s]", "path [m]")):
        means = [_mean(r[col] for r in rows if r["strategy"] == s) for s in strategies]
        ax.bar(strategies, means, color=[colors[s] for s in strategies])
        ax.set_ylabel("mean " + label)
        for i, m in enumerate(means):
            ax.text(i, m, "%.0f" % m if math.isfinite(m) else "-", ha="center", va="bottom")
    fig.suptitle("Average search time and path length (thesis figure 7.23)", fontsize=9)
    fig.tight_layout()
    p = out_dir / "search_means.png"
    fig.savefig(p, dpi=130)
    plt.close(fig)
    paths.append(p)

    settings = sorted({str(r["setting"]) for r in rows}, key=lambda s: (len(s), s))
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    width = 0.8 / max(1, len(strategies))
    for ax, col, label in zip(axes, ("search_s", "path_m"), ("search time [s]", "path [m]")):
        for j, s in enumerate(strategies):
            xs = np.arange(len(settings)) + (j - (len(strategies) - 1) / 2) * width
            by = group([r for r in rows if r["strategy"] == s], ["setting"])
            means = [_mean(r[col] for r in by.get((st,), [])) for st in settings]
            ax.bar(xs, means, width, color=colors[s], alpha=0.7, label=s)
            for x, st in zip(xs, settings):
                vals = [float(r[col]) for r in by.get((st,), [])]
                ax.plot([x] * len(vals), vals, "k.", ms=4)
        ax.set_ylabel(label)
    axes[1].set_xticks(np.arange(len(settings)))
    axes[1].set_xticklabels(settings)
    axes[1].set_xlabel("setting")
    axes[0].legend(fontsize=8)
    fig.suptitle("Search time and path per setting; dots are runs (thesis figure 7.24)",
                 fontsize=9)
    fig.tight_layout()
    p = out_dir / "search_settings.png"
    fig.savefig(p, dpi=130)
    plt.close(fig)
    paths.append(p)
    return paths
