"""Regenerate the result tables of docs/ from the tools' own output (never retyped).

    python docs/generate.py [validation] [flights] [performance]     (default: all three)
    make docs                                                          (the same)

- ``validation``: ``hybrid-sitl validate --markdown docs/validation.md`` (every paper case
  in the batch engine; the table between the file's markers, the plots under
  ``reports/validation/``).
- ``flights``: the two full flights in the batch engine (pad to landing, default seed) and
  their figures against the flight computer's targets, into docs/flights.md.
- ``performance``: every benchmark under ``bench/`` run once, its printed output copied
  into docs/performance.md with the date, the machine's cores and its load at the start.

Each part replaces only the text between its ``<!-- BEGIN hybrid-sitl NAME -->`` and
``<!-- END hybrid-sitl NAME -->`` markers; the prose around them is the project's.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
BENCHES = (   # (script, arguments, what it measures)
    ("graph_flight.py", ["--repeat", "2"], "the default flight in the graph and the batch engine"),
    ("lockstep.py", [], "our lockstep against the raw rclpy floor"),
    ("vs_rocketpy.py", [], "our batch engine against RocketPy on the same vehicle"),
    ("propulsion.py", [], "the feed and the motor over the Phoenix-1A flight"),
    ("feed_step.py", [], "one oxidiser-feed step per tank and injector model"),
    ("bag_write.py", [], "encoding and writing bags"),
    ("acs_cases.py", [], "the five USU attitude-control cases"),
    ("campaign.py", [], "Monte Carlo throughput on 1 and 2 Dask workers"),
)
FLIGHTS = ("phoenix_1a_flight", "stanford_3in_flight")


def replace_between(path: Path, name: str, body: str) -> None:
    """Put ``body`` between the ``name`` markers of ``path`` (appended when missing)."""
    begin, end = f"<!-- BEGIN hybrid-sitl {name} -->", f"<!-- END hybrid-sitl {name} -->"
    text = path.read_text() if path.exists() else ""
    block = f"{begin}\n{body.rstrip()}\n{end}"
    if begin in text and end in text:
        head, _, rest = text.partition(begin)
        text = head + block + rest.partition(end)[2]
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    path.write_text(text)


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(REPO / "nodes"), env.get("PYTHONPATH", "")])
    env.setdefault("MPLBACKEND", "Agg")
    return env


def validation() -> None:
    """``hybrid-sitl validate`` writes its own table (its exit code says pass or fail)."""
    subprocess.run([sys.executable, "-m", "hybrid_sitl.cli", "validate", "--markdown",
                    str(DOCS / "validation.md")], env=_env(), check=False)


def _flight_rows(name: str) -> list[tuple[str, str, str]]:
    sys.path.insert(0, str(REPO / "nodes"))
    from hybrid_sitl import notices
    from hybrid_sitl.engine.batch import run_batch
    from hybrid_sitl.scenario import load_data

    notices.install("docs")   # model warnings as the CLI shows them: one line each
    s = run_batch(load_data(REPO / "params" / f"{name}.yaml"), scenario_name=name).summary
    events = {e["name"]: e for e in s["events"]}
    rows = [("apogee (truth, above the pad)", f"{s['apogee_m']:.1f} m", ""),
            ("max speed / Mach", f"{s['max_speed_m_s']:.1f} m/s / {s['max_mach']:.3f}", ""),
            ("max dynamic pressure", f"{s['max_q_pa'] / 1e3:.2f} kPa", ""),
            ("peak thrust / total impulse",
             f"{s['peak_thrust_n']:.0f} N / {s['total_impulse_n_s']:.0f} N s", ""),
            ("liquid depletion", f"{s['liquid_depletion_time_s']:.2f} s", "")]
    if "APOGEE" in events:
        late = events["APOGEE"]["time_s"] - s["apogee_time_s"]
        rows.append(("FC APOGEE after the true apogee", f"{late:+.3f} s", "within 1 s"))
    if s.get("fc_apogee_estimate_m"):
        err = (s["fc_apogee_estimate_m"] - s["apogee_m"]) / s["apogee_m"] * 100
        rows.append(("FC apogee estimate", f"{err:+.4f} %", "within 2 %"))
    if "MAIN_DEPLOYED" in events:
        rows.append(("main deployed (set 457.2 m), true altitude",
                     f"{events['MAIN_DEPLOYED']['altitude_m']:.1f} m", "within 40 m"))
    rows.append(("touchdown speed / distance",
                 f"{s['touchdown_speed_m_s']:.2f} m/s / {s['touchdown_distance_m']:.0f} m", ""))
    rows.append(("run ends", f"{s['end_reason']} at {s['sim_time_s']:.2f} s", ""))
    return rows


def flights() -> None:
    """The figures of both flights, one table each."""
    for name in FLIGHTS:
        rows = _flight_rows(name)
        body = ["| figure | ours | target |", "|---|---|---|"]
        body += [f"| {a} | {b} | {c} |" for a, b, c in rows]
        replace_between(DOCS / "flights.md", name, "\n".join(body))


def performance() -> None:
    """Every benchmark once, its output as printed."""
    load = os.getloadavg()[0]
    head = (f"Generated {time.strftime('%Y-%m-%d %H:%M')} by `python docs/generate.py "
            f"performance` on {os.cpu_count()} cores (load average {load:.1f} at the start).")
    parts = [head]
    for script, args, what in BENCHES:
        t0 = time.perf_counter()
        res = subprocess.run([sys.executable, str(REPO / "bench" / script), *args],
                             env=_env(), capture_output=True, text=True, timeout=3600)
        took = time.perf_counter() - t0
        out = res.stdout.strip("\n").rstrip() or res.stderr.strip()[-2000:]
        status = "" if res.returncode == 0 else f" (exit {res.returncode})"
        parts.append(f"### `bench/{script}`: {what}{status}\n\n({took:.0f} s)\n\n```\n{out}\n```")
        print(f"{script}: {took:.0f} s{status}", flush=True)
    replace_between(DOCS / "performance.md", "performance", "\n\n".join(parts))


def main(argv: list[str]) -> None:
    parts = argv or ["validation", "flights", "performance"]
    for part in parts:
        {"validation": validation, "flights": flights, "performance": performance}[part]()


if __name__ == "__main__":
    main(sys.argv[1:])
