"""active_object_search: find an object of a named COCO class in an unknown indoor
environment by reasoning about rooms (port of the thesis in docs/).

Sub-packages hold ROS-free cores (``core``, ``kb``, ``sim``, ``navigation``,
``perception``, ``planning``); ``nodes`` holds the thin rospy adapters.
"""
import os



def _find_package_root() -> str:
    # Under catkin's devel space this file is exec'd by a generated __init__ whose
    # __file__ lies in devel/, so look along __path__ (which catkin extends with the
    # source folder) for the folder that holds data/.
    candidates = list(globals().get("__path__", [])) + [os.path.dirname(__file__)]
    for folder in candidates:
        root = os.path.realpath(os.path.join(folder, "..", ".."))
        if os.path.isfile(os.path.join(root, "data", "coco_classes.txt")):
            return root
    raise RuntimeError("active_object_search: cannot find the package's data/ folder "
                       "along %r" % candidates)


PACKAGE_ROOT = _find_package_root()


def data_path(*parts: str) -> str:
    """Path of a file under the package's ``data/`` folder.

    Works from the source tree (the repository root is the catkin package) and from the
    devel space (catkin's generated ``__init__`` points back at the source package).
    """
    return os.path.join(PACKAGE_ROOT, "data", *parts)


def config_path(*parts: str) -> str:
    """Path of a file under the package's ``config/`` folder."""
    return os.path.join(PACKAGE_ROOT, "config", *parts)
