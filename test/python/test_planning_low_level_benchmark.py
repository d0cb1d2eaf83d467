"""task_benchmark's ROS-free matching and summary (planning.low_level.benchmark)."""
import math

from active_object_search.planning.low_level.benchmark import (find_correct, matched,
                                                               summary_line)

# two knives 0.064 m apart (home's, data/worlds/home.yaml, until 2026-12-17)
KNIVES = [(0.15, 1.55), (0.19, 1.60)]


def test_a_find_between_two_objects_of_the_class_is_correct():
    # reported at (0.05, 1.40): 0.180 m from one knife, 0.244 m from the other
    assert matched([(0.05, 1.40)], KNIVES, 0.5) == 2
    assert find_correct((0.05, 1.40), KNIVES, 0.5)
    # at the fork, 2.6 m away: wrong
    assert not find_correct((2.75, 1.50), KNIVES, 0.5)
    # 0.5 m from the first knife, 0.452 m from the second: within; 0.6 and 0.551 m: not
    assert find_correct((0.15, 2.05), KNIVES, 0.5)
    assert not find_correct((0.15, 2.15), KNIVES, 0.5)


def test_doorways_matched_once_each():
    doors = [(0.0, 0.0), (3.0, 0.0)]
    assert matched([(0.2, 0.1), (0.3, -0.2), (5.0, 5.0)], doors, 0.5) == 1
    assert matched([], doors, 0.5) == 0


def test_summary_line():
    line = summary_line(0.96349, 49.44, 2, 2, 1, 2, [37.2, 415.4])
    assert line == ("explore_coverage=0.963 explore_s=49.4 doorways_found=2/2 "
                    "search_found=1/2 search_s_mean=226.3")
    assert summary_line(1.0, 0.0, 0, 0, 0, 0, []).endswith("search_s_mean=nan")
    assert math.isnan(float(summary_line(1.0, 0.0, 0, 0, 0, 0, []).split("=")[-1]))
