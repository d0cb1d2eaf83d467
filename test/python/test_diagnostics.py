"""Drop counting and its /diagnostics status (no master: rospy's logging and clock are
replaced by a fake)."""
import types

from diagnostic_msgs.msg import DiagnosticStatus

from active_object_search.nodes import diagnostics


def test_drop_status_levels_and_values():
    s = diagnostics.drop_status("vision", {"tf": 3, "nan": 0}, {"tf": 1})
    assert s.level == DiagnosticStatus.WARN
    assert s.message == "dropping input: tf (+2)"
    assert [(kv.key, kv.value) for kv in s.values] == [("nan", "0"), ("tf", "3")]
    s = diagnostics.drop_status("vision", {"tf": 3}, {"tf": 3})
    assert s.level == DiagnosticStatus.OK and s.message == "ok"


class FakeRospy:
    def __init__(self):
        self.t = 0.0
        self.warnings = []

    def get_rostime(self):
        return types.SimpleNamespace(to_sec=lambda: self.t)

    def logwarn(self, text):
        self.warnings.append(text)


def counter(fake):
    return diagnostics.DropCounter("node", publish=False, ros=fake)


def test_counts_and_throttled_log_per_reason():
    fake = FakeRospy()
    c = counter(fake)
    assert c.drop("tf", "no map frame") == 1
    fake.t = 1.0
    assert c.drop("tf") == 2          # within 5 s: counted, not logged again
    assert c.drop("nan", n=4) == 4    # another reason logs at once
    fake.t = 6.0
    c.drop("tf")
    assert fake.warnings == ["node: dropped tf (1 so far): no map frame",
                             "node: dropped nan (4 so far)",
                             "node: dropped tf (3 so far)"]
    assert c["tf"] == 3 and c["other"] == 0
    assert c.status().level == DiagnosticStatus.WARN
    assert c.status().level == DiagnosticStatus.OK  # nothing new since the last report
