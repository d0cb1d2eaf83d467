"""Planners of the active object search: high-level (rooms) and low-level (tasks), thesis 5.6-5.7."""
