"""What the node-adapter tests share: a stand-in for rospy's clock and logging, so a
node's callbacks run without a master (nodes/diagnostics.py's DropCounter takes it as
``ros``)."""
import types


class FakeRospy:
    """ROS time stands at 0; warnings are kept in ``warnings``."""

    def __init__(self):
        self.warnings = []

    def get_rostime(self):
        return types.SimpleNamespace(to_sec=lambda: 0.0)

    def logwarn(self, text):
        self.warnings.append(text)
