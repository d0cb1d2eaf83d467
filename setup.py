# Installs the Python package src/active_object_search through catkin_python_setup().
# Do not run directly; catkin calls it.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(
    packages=["active_object_search"],
    package_dir={"": "src"},
))
