"""Whole-search evaluation (thesis 7.3): episode logs, trajectory figures, episode runs."""
