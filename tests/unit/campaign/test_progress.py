"""The campaign progress line: counts, rate, time left; live on a terminal, periodic lines
otherwise."""

from __future__ import annotations

import io

from hybrid_sitl.campaign.progress import Progress, clock


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_line_counts_runs_failures_and_time_left(monkeypatch) -> None:
    now = [100.0]
    monkeypatch.setattr("hybrid_sitl.campaign.progress.time.monotonic", lambda: now[0])
    p = Progress(10, done=2, failed=1, stream=io.StringIO())
    now[0] = 160.0
    for ok in (True, False, True):
        p.update(ok)
    line = p.line()
    # 3 runs in this session over 60 s: 3/min; 5 left: 1:40 to go (resumed runs excluded)
    assert "runs 5/10 done, 2 failed, 3.0/min, elapsed 1:00, left 1:40" in line
    assert "[" + "#" * 12 + "." * 12 + "]" in line


def test_terminal_gets_one_live_line_a_log_gets_periodic_lines(monkeypatch) -> None:
    now = [0.0]
    monkeypatch.setattr("hybrid_sitl.campaign.progress.time.monotonic", lambda: now[0])
    tty, log = _Tty(), io.StringIO()
    live, lines = Progress(4, stream=tty), Progress(4, stream=log, interval_s=10.0)
    for t in (1.0, 2.0, 3.0, 15.0):
        now[0] = t
        live.update(True)
        lines.update(True)
    live.message("  run 3 (seed 7) failed: boom")
    live.close()
    lines.close()
    assert "\n" not in tty.getvalue().split("  run 3")[0]      # rewritten in place
    assert tty.getvalue().count("\r") >= 4
    assert "run 3 (seed 7) failed: boom\n" in tty.getvalue()
    # the first update, the one 10 s later, and the closing line
    assert log.getvalue().count("\n") == 3 and "\r" not in log.getvalue()


def test_clock() -> None:
    assert (clock(59.6), clock(61), clock(3725)) == ("1:00", "1:01", "1:02:05")
