"""The scenario as a state machine over relayed messages (ROS-free; the fault_injector
node feeds it and publishes what it returns).

Each relayed topic has a pipeline of the scenario's message faults on it, in file
order; a message enters with its sim time ``t`` (its stamp) and each stage passes it on,
changes it, drops it, repeats it or holds it back. :meth:`FaultInjector.tick` is called
with the raw clock (the simulator's, before any clock jump) and releases what stages
hold whose time has come (delays, the last group of a reorder window). Every message
that goes out is finally moved back in time by the clock jumps whose start it is past.
Every fault has a count (``counts()``, keyed by ``Fault.label``); the node publishes
them on /diagnostics.
"""
from __future__ import annotations

import collections
import math
from typing import Any, Callable, Deque, Dict, List, Optional, Tuple

from active_object_search.faults import mangle
from active_object_search.faults.scenario import (NONFINITE_VALUES, TOPICS, Fault,
                                                  Scenario)

NOT_APPLICABLE = " (not applicable)"


class _Stage:
    """One fault on one topic; ``count`` is called once per affected message."""

    def __init__(self, fault: Fault, topic: str, count: Callable[[str, int], None]):
        self.fault = fault
        self.topic = topic
        self._count = count
        self.seen = 0          # messages inside the window so far

    def count(self, n: int = 1) -> None:
        self._count(self.fault.label, n)

    def due(self) -> bool:
        """For ``every``: whether the current message in the window is affected."""
        every = int(self.fault.params.get("every", 1))
        hit = self.seen % every == 0
        self.seen += 1
        return hit

    def feed(self, t: float, msg: Any, now: float) -> List[Any]:
        raise NotImplementedError

    def tick(self, now: float) -> List[Any]:
        return []


class _Mangle(_Stage):
    """nan_burst, empty, truncate, wrong_size."""

    def apply(self, msg: Any) -> Any:
        f, p = self.fault, self.fault.params
        payload = TOPICS[self.topic].payload
        if f.kind == "nan_burst":
            value = NONFINITE_VALUES[p["value"]]
            if payload == "scan":
                return mangle.scan_nonfinite(msg, p["first"], p["last"], value)
            return mangle.cloud_nonfinite(msg, p["first"], p["last"], value, p["fields"])
        if f.kind == "empty":
            return {"scan": mangle.scan_empty, "cloud": mangle.cloud_empty,
                    "image": mangle.image_empty}[payload](msg)
        if f.kind == "truncate":
            fn = mangle.scan_truncate if payload == "scan" else mangle.bytes_truncate
            return fn(msg, p["fraction"], p["count"])
        if f.kind == "wrong_size":
            if payload == "scan":
                return mangle.scan_wrong_size(msg, p["delta"], p["fill"])
            if payload == "cloud":
                return mangle.cloud_wrong_size(msg, p["delta"])
            return mangle.image_wrong_size(msg, p["delta"])
        raise AssertionError(f.kind)

    def feed(self, t, msg, now):
        if not self.fault.active(t) or not self.due():
            return [msg]
        try:
            out = self.apply(msg)
        except (ValueError, AttributeError, TypeError) as err:
            self._count(self.fault.label + NOT_APPLICABLE, 1)
            self.last_error = err
            return [msg]
        self.count()
        return [out]


class _Silence(_Stage):
    def feed(self, t, msg, now):
        if not self.fault.active(t):
            return [msg]
        if self.topic == "tf" and self.fault.params.get("child_frames"):
            sel, rest = mangle.tf_split(msg, self.fault.params["child_frames"])
            if not sel.transforms:
                return [msg]
            self.count()
            return [rest] if rest.transforms else []
        self.count()
        return []


class _Duplicate(_Stage):
    def feed(self, t, msg, now):
        if not self.fault.active(t) or not self.due():
            return [msg]
        self.count()
        return [msg] * (1 + int(self.fault.params["copies"]))


class _Reorder(_Stage):
    """Messages in the window are held in groups of ``group`` and each full group is
    delivered reversed; an incomplete group goes out reversed when the window ends (at
    the next message or tick past it)."""

    def __init__(self, *args):
        super().__init__(*args)
        self.held: List[Any] = []

    def _flush(self) -> List[Any]:
        out = self.held[::-1]
        if len(out) > 1:
            self.count(len(out))
        self.held = []
        return out

    def feed(self, t, msg, now):
        if not self.fault.active(t):
            return self._flush() + [msg]
        self.held.append(msg)
        if len(self.held) >= int(self.fault.params["group"]):
            return self._flush()
        return []

    def tick(self, now):
        if self.held and now >= self.fault.end:
            return self._flush()
        return []


class _Delay(_Stage):
    """Messages in the window (tf: the transforms of child_frames) are held until the
    raw clock reaches their time + delay; later ones queue behind them, so the order
    is kept and the delay fades out after the window."""

    def __init__(self, *args):
        super().__init__(*args)
        self.queue: Deque[Tuple[float, Any]] = collections.deque()

    def _release(self, now: float) -> List[Any]:
        out = []
        while self.queue and self.queue[0][0] <= now:
            out.append(self.queue.popleft()[1])
        return out

    def feed(self, t, msg, now):
        out = self._release(now)
        frames = self.fault.params.get("child_frames") if self.topic == "tf" else None
        if frames:
            sel, rest = mangle.tf_split(msg, frames)
            if rest.transforms:
                out.append(rest)
            if not sel.transforms:
                return out
            msg = sel
        if self.fault.active(t):
            release = t + float(self.fault.params["delay"])
            if self.queue:
                release = max(release, self.queue[-1][0])
            self.queue.append((release, msg))
            self.count()
        elif self.queue:
            self.queue.append((self.queue[-1][0], msg))
        else:
            out.append(msg)
        return out

    def tick(self, now):
        return self._release(now)


class _OdomJump(_Stage):
    def __init__(self, fault, topic, count, parent: str, child: str):
        super().__init__(fault, topic, count)
        self.parent, self.child = parent, child
        p = fault.params
        self.jump = (p["dx"], p["dy"], math.radians(p["dyaw_deg"]))

    def feed(self, t, msg, now):
        if not self.fault.active(t):
            return [msg]
        if self.topic == "odom":
            self.count()
            return [mangle.odometry_jump(msg, *self.jump)]
        out, n = mangle.tf_jump(msg, self.parent, self.child, *self.jump)
        if n:
            self.count()
        return [out]


_STAGES = {"nan_burst": _Mangle, "empty": _Mangle, "truncate": _Mangle,
           "wrong_size": _Mangle, "silence": _Silence, "duplicate": _Duplicate,
           "reorder": _Reorder, "delay": _Delay}


class FaultInjector:
    """The scenario's message faults over the relayed topics (see the module doc)."""

    def __init__(self, scenario: Scenario, odom_frame: str = "odom",
                 base_frame: str = "base_footprint"):
        self.scenario = scenario
        self._counts: Dict[str, int] = collections.OrderedDict(
            (f.label, 0) for f in scenario.faults)
        self.pipelines: Dict[str, List[_Stage]] = {a: [] for a in TOPICS}
        for f in scenario.message_faults:
            if f.kind == "odom_jump":
                for topic in ("odom", "tf"):
                    self.pipelines[topic].append(
                        _OdomJump(f, topic, self._add, odom_frame, base_frame))
            elif f.kind in _STAGES:
                self.pipelines[f.topic].append(_STAGES[f.kind](f, f.topic, self._add))
        self.clock_jumps = [f for f in scenario.message_faults if f.kind == "clock_jump"]
        self.now = -math.inf       # the raw clock, last tick
        self._announced: Dict[Tuple[int, str], bool] = {}
        self._events: List[Dict[str, Any]] = []

    # ---------------------------------------------------------------- counts
    def _add(self, label: str, n: int) -> None:
        self._counts[label] = self._counts.get(label, 0) + n

    def count(self, label: str, n: int = 1) -> None:
        """Count ``n`` under ``label`` (the node's own counts, e.g. publish errors)."""
        self._add(label, n)

    def counts(self) -> Dict[str, int]:
        return dict(self._counts)

    # ---------------------------------------------------------------- time
    def time_shift(self, t: float) -> float:
        """Seconds every output at raw time ``t`` goes back (clock jumps past)."""
        return sum(f.params["back"] for f in self.clock_jumps if t >= f.start)

    def _out(self, topic: str, msgs: List[Any], t: Optional[float]) -> List[Any]:
        out = []
        for m in msgs:
            mt = mangle.message_time(m)
            shift = self.time_shift(mt if mt is not None else
                                    (t if t is not None else self.now))
            out.append(mangle.shift_stamps(m, shift) if shift else m)
        return out

    # ---------------------------------------------------------------- messages
    def feed(self, topic: str, msg: Any, t: Optional[float] = None) -> List[Any]:
        """What to publish on ``topic`` now for the incoming ``msg`` (raw sim time ``t``,
        default its stamp or else the last tick), in order."""
        if t is None:
            t = mangle.message_time(msg)
            if t is None:
                t = self.now
        msgs = [msg]
        for stage in self.pipelines[topic]:
            nxt: List[Any] = []
            for m in msgs:
                nxt.extend(stage.feed(t, m, self.now))
            msgs = nxt
        return self._out(topic, msgs, t)

    def tick(self, now: float) -> List[Tuple[str, Any]]:
        """Advance the raw clock to ``now``; returns (topic, message) pairs that held
        stages release, each passed through the rest of its pipeline, and records the
        scenario events (a fault's start and end) that ``now`` passes."""
        self.now = now
        self._record_events(now)
        released: List[Tuple[str, Any]] = []
        for topic, stages in self.pipelines.items():
            for i, stage in enumerate(stages):
                msgs = stage.tick(now)
                for later in stages[i + 1:]:
                    nxt: List[Any] = []
                    for m in msgs:
                        mt = mangle.message_time(m)
                        nxt.extend(later.feed(mt if mt is not None else now, m, now))
                    msgs = nxt
                released.extend((topic, m) for m in self._out(topic, msgs, None))
        return released

    # ---------------------------------------------------------------- events
    def _record_events(self, now: float) -> None:
        for f in self.scenario.faults:
            marks = [("start", f.start)]
            if math.isfinite(f.end) and f.end > f.start:
                marks.append(("end", f.end))
            for what, at in marks:
                if now >= at and not self._announced.get((f.index, what)):
                    self._announced[(f.index, what)] = True
                    ev = {"fault": f.index, "kind": f.kind, "event": what, "time": at,
                          "topic": f.topic, "driver": f.driver, "params": f.params}
                    self._events.append(ev)
                    if f.kind == "clock_jump" or (f.driver and what == "start"):
                        self._add(f.label, 1)

    def pop_events(self) -> List[Dict[str, Any]]:
        """The events recorded since the last call (the node publishes them)."""
        out, self._events = self._events, []
        return out
