"""planner_benchmark on small room counts: one line per count and the summary line, with
every method agreeing with brute force (figures are not asserted: benchmarks print them)."""
import re

import pytest

from active_object_search.planning.high_level.benchmark import main


def test_benchmark_summary_line(capsys):
    main(["--rooms", "3,6", "--instances", "2", "--seed", "4"])
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 3
    assert lines[0].startswith("rooms= 3 instances=2 greedy")
    assert re.fullmatch(r"rooms_max=6 exact_ms_at_12=nan exact_ms_at_20=nan "
                        r"bnb_ms_at_12=nan greedy_gap_mean=\d+\.\d{4} agree=1", lines[2])


@pytest.mark.parametrize("argv", [["--rooms", "x"], ["--rooms", "0"], ["--rooms", "30"],
                                  ["--instances", "0"]])
def test_benchmark_rejects_bad_arguments(argv):
    with pytest.raises(SystemExit) as err:
        main(argv)
    assert err.value.code == 2
