"""What a fault episode measures (issue 17 item 3; docs/reliability.md, "fault_benchmark"),
ROS-free: node deaths, restarts and tracebacks read from the launch log, the map before
and after a fault and whether it shrank, the scenario moved to the benchmark's fault
time, and the benchmark's per-scenario table and last line.

Definitions (the docs give them in words):

- **crash**: a node of the stack that died (``process has died`` / ``has finished
  cleanly`` / ``REQUIRED process ... has died`` in the launch log before the search
  ended) other than a death the driver caused with ``kill_node``; a node that was up when
  the search started and does not answer at its end (a killed node that did not come
  back included); a Python traceback in the launch log; the launch ending by itself.
- **map_loss**: the map after a fault smaller than before it (fewer rooms, doorways,
  visited or explored rooms, or the visited rooms' mapped extent, the sum of their T_r,
  below ``1 - AREA_TOLERANCE`` of before while no doorway was found in between), or a
  mapping node restarted during the search
  that did not load its saved map.
- **completed**: the search ended SUCCEEDED (found, or every room searched and reported
  not found) and, when not found, the robot entered every room of the world (a stack
  that never found a doorway searches "all 1 rooms" of a 3-room home: not completed),
  every fault of the scenario took place before that end, and the scenario's own check
  held (an unknown class refused with the valid classes named).
- **overhead**: the task's time (sim seconds of the simulator's own clock from the
  first search goal to the final result) over the median of the fault-free runs'.
"""
from __future__ import annotations

import copy
import dataclasses
import math
import re
import statistics
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

#: a visited rooms' summed T_r this much below its value before a fault is a loss (the
#: best particle, whose map the answer is, may change between two answers)
AREA_TOLERANCE = 0.1

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]|\x1b\][^\x07]*\x07")   # colours, window titles
_PROC = r"\[(?P<proc>[^\]\[\s]+)-(?P<n>\d+)\]"
_DIED = re.compile(_PROC + r" process has (?:died(?: without exit code)?(?: \[pid "
                   r"(?P<pid>\d+), exit code (?P<code>-?\d+))?|finished cleanly)")
_REQUIRED = re.compile(r"REQUIRED process \[(?P<proc>[^\]\[\s]+)-(?P<n>\d+)\] has died")
_RESTART = re.compile(_PROC + r" restarting process")
TRACEBACK = "Traceback (most recent call last)"


@dataclasses.dataclass(frozen=True)
class LogEvent:
    """One line of roslaunch's process monitor: ``kind`` died / restarted."""
    kind: str
    node: str          # the process' node name (``mapping_node``)
    exit_code: Optional[int]
    line: int


def launch_log_events(text: str) -> Tuple[List[LogEvent], List[int]]:
    """(process deaths and restarts, line numbers of Python tracebacks) in a launch log."""
    events: List[LogEvent] = []
    tracebacks: List[int] = []
    for i, line in enumerate(text.splitlines()):
        line = _ANSI.sub("", line)
        m = _REQUIRED.search(line)
        if m:
            events.append(LogEvent("died", m.group("proc"), None, i))
            continue
        m = _DIED.search(line)
        if m:
            code = m.group("code")
            events.append(LogEvent("died", m.group("proc"),
                                   int(code) if code is not None else
                                   (0 if "finished cleanly" in line else None), i))
            continue
        m = _RESTART.search(line)
        if m:
            events.append(LogEvent("restarted", m.group("proc"), None, i))
            continue
        if TRACEBACK in line:
            tracebacks.append(i)
    return events, tracebacks


def completed(succeeded: bool, all_rooms: bool, found: bool, rooms_entered: int,
              world_rooms: int, faults_reached: bool, unknown_ok: Optional[bool]) -> bool:
    """The ``completed`` judgement of one fault episode (module docstring): the search's
    own SUCCEEDED counts only when it found the object or the robot entered all
    ``world_rooms``; an episode stopped once every room was entered (``all_rooms``)
    counts as well."""
    covered = all_rooms or (succeeded and (found or rooms_entered >= world_rooms))
    return bool(covered and faults_reached and unknown_ok is not False)


def base_name(node: str) -> str:
    """``/mapping_node`` -> ``mapping_node`` (roslaunch names processes by the base)."""
    return node.strip("/").split("/")[-1]


def count_crashes(events: Sequence[LogEvent], tracebacks: Sequence[int],
                  killed: Mapping[str, int], missing: Iterable[str] = (),
                  launch_ended: bool = False) -> Tuple[int, List[str]]:
    """(crashes, what each was). ``killed``: node base name -> how many times the driver
    SIGKILLed it (each of its deaths up to that number is expected); ``missing``: nodes
    up at the search's start that did not answer at its end."""
    reasons: List[str] = []
    expected = dict(killed)
    for ev in events:
        if ev.kind != "died":
            continue
        if expected.get(ev.node, 0) > 0:
            expected[ev.node] -= 1
            continue
        reasons.append("%s died (exit code %s, log line %d)" % (
            ev.node, "?" if ev.exit_code is None else ev.exit_code, ev.line + 1))
    for name in sorted(set(missing)):
        reasons.append("%s not running at the end" % name)
    if tracebacks:
        reasons.append("%d traceback(s) in the launch log (first at line %d)"
                       % (len(tracebacks), tracebacks[0] + 1))
    if launch_ended:
        reasons.append("the launch ended during the search")
    return len(reasons), reasons


# -- the map before and after a fault --------------------------------------------------

@dataclasses.dataclass(frozen=True)
class MapSummary:
    """What one TopologicalMap answer says of the map's size."""
    time: float        # [s] raw sim time of the answer
    rooms: int
    doorways: int
    visited: int
    explored: int
    area: float        # sum of the visited rooms' T_r (search_time, from the occupied
                       # columns): how much of them is mapped

    def as_dict(self) -> Dict[str, float]:
        return dataclasses.asdict(self)


def summarize_map(time: float, rooms: Sequence[Any], doorways: Sequence[Any]) -> MapSummary:
    """A MapSummary of answer fields (RoomMsg-like objects with ``visited``,
    ``explored``, ``search_time``); non-finite T_r count 0."""
    area = 0.0
    for r in rooms:
        if r.visited and math.isfinite(float(r.search_time)):
            area += float(r.search_time)
    return MapSummary(float(time), len(rooms), len(doorways),
                      sum(1 for r in rooms if r.visited),
                      sum(1 for r in rooms if r.explored), area)


def map_shrank(before: MapSummary, after: MapSummary,
               tolerance: float = AREA_TOLERANCE) -> List[str]:
    """What the map lost between the two answers (empty: nothing)."""
    lost = []
    for name in ("rooms", "doorways", "visited", "explored"):
        b, a = getattr(before, name), getattr(after, name)
        if a < b:
            lost.append("%s %d -> %d" % (name, b, a))
    # a doorway found in between cuts its room's region at it: the cells behind it belong
    # to the (unvisited) room beyond now, so the visited extent may shrink without a loss
    # (fault_benchmark at 80aab7c, empty_cloud: one room of 330 s -> two rooms, 170.5 s)
    if after.doorways <= before.doorways and after.area < (1.0 - tolerance) * before.area:
        lost.append("mapped extent (sum of T_r) %.1f -> %.1f s" % (before.area, after.area))
    return lost


def sample_before(samples: Sequence[MapSummary], t: float) -> Optional[MapSummary]:
    """The last answer at or before raw sim time ``t``."""
    best = None
    for s in samples:
        if s.time <= t and (best is None or s.time >= best.time):
            best = s
    return best


def sample_after(samples: Sequence[MapSummary], t: float) -> Optional[MapSummary]:
    """The first answer at or after raw sim time ``t``."""
    best = None
    for s in samples:
        if s.time >= t and (best is None or s.time < best.time):
            best = s
    return best


def judge_map(samples: Sequence[MapSummary], windows: Sequence[Tuple[float, float]]
              ) -> Tuple[Optional[MapSummary], Optional[MapSummary], List[str]]:
    """(before, after, losses) over the fault windows ``(before_t, after_t)``: for each,
    the last answer at or before ``before_t`` against the first at or after
    ``after_t``. The pair of the first window with both answers is returned (the
    losses of every window are)."""
    first: Tuple[Optional[MapSummary], Optional[MapSummary]] = (None, None)
    losses: List[str] = []
    for b_t, a_t in windows:
        b, a = sample_before(samples, b_t), sample_after(samples, a_t)
        if b is None or a is None:
            continue
        if first[0] is None:
            first = (b, a)
        losses += map_shrank(b, a)
    return first[0], first[1], losses


_LOADED = re.compile(r"mapping: saved map \S+ loaded: (\d+) rooms")
_REFUSED = re.compile(r"mapping: saved map refused|no saved map in \S+ yet")


def restores_after(text: str, restart_lines: Sequence[int]) -> List[bool]:
    """For each restart of the mapping node (its log line), whether the node loaded its
    saved map after it (before the next restart)."""
    lines = text.splitlines()
    out = []
    for k, start in enumerate(restart_lines):
        end = restart_lines[k + 1] if k + 1 < len(restart_lines) else len(lines)
        loaded = False
        for line in lines[start:end]:
            if _LOADED.search(line):
                loaded = True
                break
            if _REFUSED.search(line):
                break
        out.append(loaded)
    return out


# -- the scenario at the benchmark's time ------------------------------------------------

def shift_scenario(data: Mapping[str, Any], first_start: float) -> Dict[str, Any]:
    """The scenario mapping (parsed YAML) with every fault's ``start`` moved by one
    offset so that the earliest becomes ``first_start`` (the relative times kept); a
    clock jump whose ``back`` would reach below 1 s is not moved below ``back + 1``, and
    neither is the rest of the scenario with it. The input is not changed."""
    out = copy.deepcopy(dict(data))
    faults = out.get("faults") or []
    starts = [float(f["start"]) for f in faults]
    if not starts:
        return out
    target = float(first_start)
    earliest = min(starts)
    for f in faults:
        if f.get("kind") == "clock_jump":
            target = max(target, float(f["back"]) + 1.0 - (float(f["start"]) - earliest))
    offset = target - earliest
    for f in faults:
        f["start"] = round(float(f["start"]) + offset, 6)
    return out


def fault_windows(scenario, killed_at: Mapping[int, float], restarted_at: Mapping[int, float],
                  autosave_period: float, settle: float = 2.0
                  ) -> List[Tuple[float, float]]:
    """The (before, after) times of each fault for the map judgement: a message fault
    from its start to its end (+ ``settle`` s); a kill from ``autosave_period`` + settle
    before it (the last autosave before the kill holds what was mapped then) to settle
    after its restart (``restarted_at``: fault index -> raw time the node answered
    again; a kill without a restart gives no window: that is a crash); the other driver
    actions change nothing in the map by themselves and give none."""
    out = []
    for f in scenario.faults:
        if f.kind == "kill_node":
            if f.index in killed_at and f.index in restarted_at:
                out.append((killed_at[f.index] - autosave_period - settle,
                            restarted_at[f.index] + settle))
        elif not f.driver:
            end = f.end if math.isfinite(f.end) else f.start
            out.append((f.start, end + settle))
    return out


# -- the benchmark's table and line ------------------------------------------------------

def median(values: Iterable[float]) -> float:
    vals = [float(v) for v in values if v is not None and math.isfinite(float(v))]
    return statistics.median(vals) if vals else math.nan


def scenario_table(rows: Sequence[Mapping[str, Any]], baseline: str = "baseline"
                   ) -> List[Dict[str, Any]]:
    """One entry per scenario (baseline first, then in order of appearance): runs,
    completed, found, crashes, map_loss, median task time and its overhead against the
    baseline's median."""
    order: List[str] = []
    for r in rows:
        if r["scenario"] not in order:
            order.append(r["scenario"])
    if baseline in order:
        order.remove(baseline)
        order.insert(0, baseline)
    base = median(r.get("task_s") for r in rows if r["scenario"] == baseline)
    out = []
    for name in order:
        rs = [r for r in rows if r["scenario"] == name]
        t = median(r.get("task_s") for r in rs)
        out.append({
            "scenario": name, "runs": len(rs),
            "completed": sum(int(r.get("completed", 0)) for r in rs),
            "found": sum(int(r.get("found", 0)) for r in rs),
            "crashes": sum(int(r.get("crashes", 0)) for r in rs),
            "map_loss": sum(int(r.get("map_loss", 0)) for r in rs),
            "task_s": t,
            "overhead": t / base if base > 0 and math.isfinite(t) else math.nan,
            "outcomes": ", ".join(sorted({str(r.get("outcome", "")) for r in rs})),
        })
    return out


def summary_line(rows: Sequence[Mapping[str, Any]], baseline: str = "baseline") -> str:
    """``scenarios=M runs=N completed=N crashes=N map_loss=N overhead_median=X``: M
    scenarios with faults (the baseline not counted), N their runs; the overhead median
    over those scenarios of each one's median task time over the baseline's."""
    table = [t for t in scenario_table(rows, baseline) if t["scenario"] != baseline]
    faulty = [r for r in rows if r["scenario"] != baseline]
    overhead = median(t["overhead"] for t in table)
    return ("scenarios=%d runs=%d completed=%d crashes=%d map_loss=%d overhead_median=%s"
            % (len(table), len(faulty), sum(int(r.get("completed", 0)) for r in faulty),
               sum(int(r.get("crashes", 0)) for r in faulty),
               sum(int(r.get("map_loss", 0)) for r in faulty),
               "nan" if math.isnan(overhead) else "%.2f" % overhead))


def markdown_table(rows: Sequence[Mapping[str, Any]], baseline: str = "baseline") -> str:
    lines = ["| scenario | runs | completed | found | crashes | map_loss | task_s (median) "
             "| overhead | outcomes |", "|---|---|---|---|---|---|---|---|---|"]
    for t in scenario_table(rows, baseline):
        lines.append("| %s | %d | %d | %d | %d | %d | %s | %s | %s |" % (
            t["scenario"], t["runs"], t["completed"], t["found"], t["crashes"],
            t["map_loss"], "-" if math.isnan(t["task_s"]) else "%.1f" % t["task_s"],
            "-" if math.isnan(t["overhead"]) else "%.2f" % t["overhead"], t["outcomes"]))
    return "\n".join(lines)
