"""A terminated search_episode stops the stack it launched (the launch runs in its own
session, so nothing else would): run_episode in a child process against a stand-in
`roslaunch` that records the signal it gets, then SIGTERM the child."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest


# sigint_ignored: a benchmark started in the background by a shell (nohup ... &) has
# SIGINT ignored, and the stack inherited that: it never saw _stop's SIGINT and was
# killed 20 s later (a clean-clone `make test` started that way failed here)
@pytest.mark.parametrize("sigint_ignored", [False, True])
def test_sigterm_stops_the_launched_stack(tmp_path, sigint_ignored):
    fake = tmp_path / "bin" / "roslaunch"
    fake.parent.mkdir()
    marker = tmp_path / "got"
    fake.write_text(textwrap.dedent("""\
        #!/bin/sh
        echo started > %(m)s.started
        trap 'echo INT > %(m)s; exit 0' INT
        while true; do sleep 0.1; done
        """ % {"m": marker}))
    fake.chmod(0o755)
    env = dict(os.environ, PATH="%s:%s" % (fake.parent, os.environ["PATH"]))
    code = ("import signal\n"
            + ("signal.signal(signal.SIGINT, signal.SIG_IGN)\n" if sigint_ignored else "")
            + "from active_object_search.evaluation.episode import EpisodeSpec, run_episode\n"
            "run_episode(EpisodeSpec(startup_timeout=60.0), %r)\n" % str(tmp_path / "out"))
    child = subprocess.Popen([sys.executable, "-c", code], env=env)
    deadline = time.monotonic() + 30.0
    while not (tmp_path / "got.started").exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert (tmp_path / "got.started").exists(), "the stand-in roslaunch never started"
    child.send_signal(signal.SIGTERM)
    assert child.wait(timeout=30) == 128 + signal.SIGTERM
    deadline = time.monotonic() + 10.0
    while not marker.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert marker.read_text().strip() == "INT"     # _stop sent SIGINT to its group


def test_a_sigterm_swallowed_by_a_ros_call_still_ends_the_episode(tmp_path, monkeypatch):
    # rosgraph's is_master_online catches every exception with a bare except: a SIGTERM
    # landing inside it raised SystemExit there and was swallowed, and the episode waited
    # out its startup timeout (test_sigterm_stops_the_launched_stack failed under load)
    import rosgraph
    from active_object_search.evaluation import episode

    calls = []

    def master_online_eating_the_signal():
        calls.append(1)
        try:
            episode._terminate(signal.SIGTERM, None)
        except BaseException:                 # what rosgraph's bare except does
            pass
        return False

    class Running:
        def poll(self):
            return None

    monkeypatch.setattr(rosgraph, "is_master_online", master_online_eating_the_signal)
    monkeypatch.setitem(episode._SIGNAL, "signum", None)
    with pytest.raises(SystemExit) as stop:
        episode._follow(episode.EpisodeSpec(startup_timeout=2.0), None, Running(), tmp_path,
                        lambda s: None)
    assert stop.value.code == 128 + signal.SIGTERM
    assert len(calls) == 1

