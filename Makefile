# active_object_search: one-command setup, build, tests and demo.
#   make setup   Debian ROS 1 packages (only the missing ones), the venv, the catkin build
#   make test    setup if needed, then every suite (pytest, gtest, rostest) + summary
#   make build   (re)build the catkin workspace .ws/ (serialised with a lock)
#   make demo    setup if needed, then one whole search for the spoon in the simulated home
#                (setting 7, start 1): progress lines, a result line, demo_output/trajectory.png
# Everything is idempotent; a second `make setup` with nothing changed takes seconds.

SHELL := /bin/bash
ROOT := $(abspath $(dir $(lastword $(MAKEFILE_LIST))))
VENV := $(ROOT)/.venv
WS := $(ROOT)/.ws
SYS_PYTHON := /usr/bin/python3

# The Debian 12 packages that make up the ROS 1 side (DESIGN.md section 3).
APT_PACKAGES := ros-base-dev python3-rospy python3-actionlib libactionlib-dev \
  python3-tf2-ros libtf2-ros-dev python3-rostest python3-rosbag ros-nav-msgs \
  libnav-msgs-dev python3-nav-msgs ros-move-base-msgs python3-move-base-msgs \
  libmove-base-msgs-dev liboctomap-dev python3-sensor-msgs libsensor-msgs-dev \
  python3-geometry-msgs catkin python3-catkin-pkg rosbash python3-rostopic \
  python3-rosservice python3-rosnode python3-roslaunch python3-rosmsg libgtest-dev \
  python3-diagnostic-msgs libdiagnostic-msgs-dev zlib1g-dev \
  python3-venv python3-dev g++ cmake

.PHONY: setup apt venv build test demo clean distclean

setup: apt venv build

apt:
	@missing=$$(for p in $(APT_PACKAGES); do \
	    dpkg-query -W -f='$${Status}\n' $$p 2>/dev/null | grep -q '^install ok installed' || echo $$p; \
	  done); \
	if [ -n "$$missing" ]; then \
	  echo "[setup] installing Debian packages:" $$missing; \
	  SUDO=$$( [ "$$(id -u)" = 0 ] || echo sudo ); \
	  $$SUDO apt-get update -q && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -q --no-install-recommends $$missing; \
	else echo "[setup] Debian packages: all present"; fi

# The venv sees Debian's rospy & co (--system-site-packages); pip pins in requirements.txt.
$(VENV)/bin/python:
	$(SYS_PYTHON) -m venv --system-site-packages $(VENV)

$(VENV)/.requirements.stamp: requirements.txt | $(VENV)/bin/python
	$(VENV)/bin/pip install -q --disable-pip-version-check -r requirements.txt
	@touch $@

venv: $(VENV)/.requirements.stamp
	@echo "[setup] venv: $(VENV) up to date"

build: | $(VENV)/bin/python
	@# Builds everything, gtest binaries included ('tests'), so a changed test never runs
	@# stale. The package in the workspace is a folder of links to the repository's
	@# top-level entries (not one link to the root, which would contain .ws itself and
	@# send rosrun's `find -L` round a file-system loop).
	@[ ! -L $(WS)/src/active_object_search ] || rm $(WS)/src/active_object_search
	@mkdir -p $(WS)/src/active_object_search
	@find $(WS)/src/active_object_search -maxdepth 1 -xtype l -delete
	@for f in $(ROOT)/*; do ln -sfn "$$f" $(WS)/src/active_object_search/; done
	@cd $(WS) && flock $(WS)/.build.lock \
	  catkin_make all tests -DPYTHON_EXECUTABLE=$(SYS_PYTHON) -DCMAKE_BUILD_TYPE=Release \
	    -DCATKIN_ENABLE_TESTING=ON > $(WS)/build.log 2>&1 \
	  || { tail -n 60 $(WS)/build.log; echo "[build] FAILED, full log: .ws/build.log"; exit 1; }
	@echo "[build] catkin workspace .ws built"

test: setup
	@bash test/run_all.sh

# Exits non-zero when the spoon is not found (search_episode's exit status).
demo: setup
	@$(ROOT)/scripts/ros_env rosrun active_object_search search_episode --world home \
	  --setting 7 --out $(ROOT)/demo_output

clean:
	rm -rf $(WS)/build $(WS)/devel

distclean:
	rm -rf $(WS) $(VENV)
