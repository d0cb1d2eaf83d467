"""scripts/ros_env runs its arguments inside the built workspace (needs `make build`)."""
import os
import subprocess

from active_object_search import PACKAGE_ROOT

ROS_ENV = os.path.join(PACKAGE_ROOT, "scripts", "ros_env")


def run(*args):
    return subprocess.run([ROS_ENV, *args], capture_output=True, text=True, timeout=60)


def test_arguments_reach_the_command_not_setup_bash():
    # catkin's setup.bash parses positional parameters such as --extend
    out = run("echo", "--extend", "--help", "x y")
    assert out.returncode == 0, out.stderr
    assert out.stdout == "--extend --help x y\n"


def test_venv_python_with_rospy_and_generated_messages():
    out = run("python3", "-c",
              "import sys, rospy, torch, cv2\n"
              "from active_object_search.msg import VisionResult\n"
              "print(sys.prefix)")
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == os.path.join(PACKAGE_ROOT, ".venv")


def test_package_found_by_rospack():
    out = run("rospack", "find", "active_object_search")
    assert out.returncode == 0, out.stderr
    assert os.path.realpath(os.path.join(out.stdout.strip(), "package.xml")) == \
        os.path.realpath(os.path.join(PACKAGE_ROOT, "package.xml"))


def test_exit_status_is_passed_through():
    assert run("false").returncode == 1
    assert run().returncode == 2
