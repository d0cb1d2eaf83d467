"""package.xml: format 3, and every dependency resolves on Debian 12 — to a ROS package
that rospack finds, or (rosdep system keys) to an installed Debian package."""
import os
import subprocess

import pytest
from catkin_pkg.package import parse_package

from active_object_search import PACKAGE_ROOT

# rosdep keys of the manifest that are not ROS packages, and their Debian 12 packages
SYSTEM_KEYS = {"gtest": "libgtest-dev", "python3-yaml": "python3-yaml", "zlib": "zlib1g-dev"}


def manifest():
    return parse_package(os.path.join(PACKAGE_ROOT, "package.xml"))


def all_dependencies():
    pkg = manifest()
    names = set()
    for group in (pkg.buildtool_depends, pkg.build_depends, pkg.build_export_depends,
                  pkg.exec_depends, pkg.test_depends):
        names.update(d.name for d in group)
    return sorted(names)


def test_format_and_name():
    pkg = manifest()
    assert pkg.package_format == 3
    assert pkg.name == "active_object_search"
    pkg.validate()


@pytest.mark.parametrize("name", all_dependencies())
def test_dependency_resolves_on_debian(name):
    if name in SYSTEM_KEYS:
        status = subprocess.run(["dpkg-query", "-W", "-f=${Status}", SYSTEM_KEYS[name]],
                                capture_output=True, text=True)
        assert "install ok installed" in status.stdout, \
            "%s (rosdep key %s) is not installed" % (SYSTEM_KEYS[name], name)
    else:
        import rospkg
        try:
            rospkg.RosPack().get_path(name)
        except rospkg.ResourceNotFound:
            pytest.fail("dependency %s is neither a ROS package on this system nor a "
                        "known system key" % name)

