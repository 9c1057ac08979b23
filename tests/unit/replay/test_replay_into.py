"""``hybrid-sitl replay BAG --into NODE``: open-loop avionics regression on a recorded
Phoenix-1A flight (batch engine, main at 4900 m so it opens 11 s after apogee).

- An unchanged flight computer reproduces every recorded output message bit for bit (the
  CDR bytes and log times of every /fc/* message), from both storages; so does the motor
  (the machinery is generic over a component's subscribes and publishes).
- A changed main altitude (``--set flight_computer.recovery.main_altitude_m=5000``) moves
  MAIN_DEPLOYED to the time computed here independently: the first recorded /fc/state in
  the drogue phase, at least ``main_min_delay_s`` after DROGUE_DEPLOYED, whose altitude
  estimate is at or below 5000 m while descending (RecoveryParams' rule, applied to the
  recorded estimate). The same rule applied with 4900 m gives the recorded time, and the
  true altitude then is within the README's 40 m target of 5000 m.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from replay_bags import PHOENIX, RECORDED_MAIN_M

from hybrid_sitl import topics
from hybrid_sitl.cli import main
from hybrid_sitl.components.flight_computer_params import RecoveryParams
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.engine.replay_into import plan_into, run_open_loop
from hybrid_sitl.io import cdr
from hybrid_sitl.io.bags import read_bag, read_raw
from hybrid_sitl.params import load_yaml
from hybrid_sitl.timebase import s_to_ns

NEW_MAIN_M = 5000.0
SET_MAIN = f"flight_computer.recovery.main_altitude_m={NEW_MAIN_M}"


def run_cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    code = main(argv)
    out, err = capsys.readouterr()
    return code, out, err


# the recorded flight's bus (the shipped scenario's step_s) and its steps to 56 s
BUS_NS = s_to_ns(load_yaml(PHOENIX)["/**"]["step_s"])
STEPS = 56 * 10**9 // BUS_NS + 1

def by_topic_raw(bag: Path, names: tuple[str, ...]) -> dict[str, list[tuple[int, bytes]]]:
    out: dict[str, list[tuple[int, bytes]]] = {n: [] for n in names}
    for rec in read_raw(bag, list(names)):
        out[rec.topic].append((rec.t_ns, rec.data))
    return out


@pytest.mark.parametrize("storage", ["mcap", "sqlite3"])
def test_unchanged_flight_computer_is_bit_for_bit(storage: str, main_bag: Path,
                                                  main_bag_sqlite: Path) -> None:
    bag = main_bag if storage == "mcap" else main_bag_sqlite
    plan = plan_into(bag, "flight_computer")
    assert plan.inputs == (topics.IMU, topics.BARO, topics.GPS, topics.TANK_PRESSURE,
                           topics.CHAMBER_PRESSURE)
    assert plan.step_ns == BUS_NS and plan.end_ns == 56 * 10**9
    new, _ = run_open_loop(plan)
    recorded = by_topic_raw(bag, plan.outputs)
    assert len(recorded[topics.FC_STATE]) == STEPS            # one per step, t = 0 .. 56 s
    names = [r.msg["name"] for r in new if r.topic == topics.FC_EVENTS]
    assert names[-3:] == ["APOGEE", "DROGUE_DEPLOYED", "MAIN_DEPLOYED"]
    for name in plan.outputs:
        encode = cdr.encoder(plan.types[name])
        mine = [(r.t_ns, encode(r.msg)) for r in new if r.topic == name]
        assert mine == recorded[name], name


def test_unchanged_flight_computer_table(main_bag: Path, tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run_cli(["replay", str(main_bag), "--into", "flight_computer",
                            "--json", str(tmp_path / "cmp.json")], capsys)
    assert code == 0, out
    assert "result: identical: every event at its recorded time" in out
    assert (f"/fc/state: {STEPS} messages recorded, {STEPS} new, {STEPS} compared: "
            "identical") in out
    cmp = json.loads((tmp_path / "cmp.json").read_text())
    assert cmp["identical"] and cmp["ok"] and len(cmp["events"]) == 10
    assert all(e["status"] == "same" and e["difference_s"] == 0.0 for e in cmp["events"])


def expected_main_time_ns(bag: Path, main_altitude_m: float) -> int:
    """RecoveryParams' main rule on the recorded estimate (see the module docstring)."""
    delay_ns = round(RecoveryParams().main_min_delay_s * 1e9)
    [drogue] = [r.msg["header"]["stamp"] for r in read_bag(bag, [topics.FC_EVENTS])
                if r.msg["name"] == "DROGUE_DEPLOYED"]
    for rec in read_bag(bag, [topics.FC_STATE]):
        m = rec.msg
        t = m["header"]["stamp"]
        if t < drogue + delay_ns or m["track_phase"] not in (Phase.DROGUE, Phase.MAIN):
            continue
        if m["altitude_m"] <= main_altitude_m and m["vertical_velocity_m_s"] < 0.0:
            return t
    raise AssertionError("never below the main altitude")


def true_altitude_m(bag: Path, t_ns: int) -> float:
    odom = [(r.t_ns, r.msg["pose"]["pose"]["position"]["z"])
            for r in read_bag(bag, [topics.ODOM])]
    t, z = np.array(odom).T
    return float(np.interp(t_ns, t, z))


def test_changed_main_altitude_is_reported(main_bag: Path, tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    recorded_main = expected_main_time_ns(main_bag, RECORDED_MAIN_M)
    [stamp] = [r.msg["header"]["stamp"] for r in read_bag(main_bag, [topics.FC_EVENTS])
               if r.msg["name"] == "MAIN_DEPLOYED"]
    assert stamp == recorded_main                           # the rule reproduces the record
    expected = expected_main_time_ns(main_bag, NEW_MAIN_M)
    assert abs(true_altitude_m(main_bag, expected) - NEW_MAIN_M) < 40.0
    out_bag = tmp_path / "new"
    code, out, _ = run_cli(["replay", str(main_bag), "--into", "flight_computer", "--set",
                            SET_MAIN, "--json", str(tmp_path / "cmp.json"),
                            "--record", str(out_bag)], capsys)
    assert code == 1, out
    cmp = json.loads((tmp_path / "cmp.json").read_text())
    moved = [e for e in cmp["events"] if e["status"] != "same"]
    assert [e["name"] for e in moved] == ["MAIN_DEPLOYED"]
    assert moved[0]["status"] == "moved"
    assert moved[0]["new_s"] == expected / 1e9
    assert moved[0]["difference_s"] == (expected - recorded_main) / 1e9
    assert f"changed: {SET_MAIN}" in out
    row = next(line for line in out.splitlines() if line.strip().startswith("MAIN_DEPLOYED"))
    assert row.split()[:4] == ["MAIN_DEPLOYED", f"{recorded_main / 1e9:.3f}",
                               f"{expected / 1e9:.3f}",
                               f"{(expected - recorded_main) / 1e9:.3f}"]
    assert row.endswith("MOVED")
    assert f"result: 1 event(s) differ by more than the tolerance ({BUS_NS / 1e9:g} s): " \
           "MAIN_DEPLOYED " \
           f"moved {(expected - recorded_main) / 1e9:+.3f} s" in out
    [state] = [s for s in cmp["streams"] if s["topic"] == topics.FC_STATE]
    fields = {f["field"]: f for f in state["fields"]}
    assert sorted(fields) == ["main_deployed", "phase", "track_phase"]
    assert fields["phase"]["at_s"] == expected / 1e9
    assert (fields["phase"]["recorded"], fields["phase"]["new"]) == (Phase.DROGUE, Phase.MAIN)
    assert fields["main_deployed"]["differing"] == (recorded_main - expected) // BUS_NS
    new_events = {r.msg["name"]: r.t_ns for r in read_bag(out_bag, [topics.FC_EVENTS])}
    assert new_events["MAIN_DEPLOYED"] == expected


@pytest.mark.parametrize(("margin_s", "code"), [(0.05, 0), (-0.05, 1)])
def test_tolerance(margin_s: float, code: int, main_bag: Path,
                   capsys: pytest.CaptureFixture[str]) -> None:
    """MAIN_DEPLOYED moves by |d| (the rule on the recorded estimate): within a tolerance of
    |d| + 0.05 s, not within |d| - 0.05 s."""
    move_s = abs(expected_main_time_ns(main_bag, NEW_MAIN_M)
                 - expected_main_time_ns(main_bag, RECORDED_MAIN_M)) / 1e9
    assert move_s > 0.1
    tolerance = f"{move_s + margin_s:.3f}"
    got, out, _ = run_cli(["replay", str(main_bag), "--into", "flight_computer", "--set",
                           SET_MAIN, "--tolerance", tolerance], capsys)
    assert got == code, out
    if code == 0:
        assert f"result: no event differs by more than the tolerance ({float(tolerance):g} s)" \
            in out
        assert "WITHIN" in out


def test_motor_is_bit_for_bit_too(main_bag: Path) -> None:
    """The machinery is generic: the motor replayed on its recorded (per-step) inputs
    gives its recorded outputs (first 4 s: ignition and the start of the burn)."""
    plan = plan_into(main_bag, "motor", end_s=4.0)
    assert topics.FEED_STATE in plan.inputs and topics.MOTOR_STATE in plan.outputs
    new, _ = run_open_loop(plan)
    recorded = by_topic_raw(main_bag, plan.outputs)
    for name in plan.outputs:
        encode = cdr.encoder(plan.types[name])
        mine = [(r.t_ns, encode(r.msg)) for r in new if r.topic == name]
        assert mine == [(t, d) for t, d in recorded[name] if t <= 4 * 10**9], name
    thrust = [r.msg["thrust_n"] for r in new if r.topic == topics.MOTOR_STATE]
    assert max(thrust) > 1000.0           # the motor really burnt


def test_user_component_class(main_bag: Path, tmp_path: Path,
                              capsys: pytest.CaptureFixture[str]) -> None:
    """--component brings another class; its events are judged the same way."""
    scenario = tmp_path / "user.yaml"
    scenario.write_text(f"/**:\n  ros__parameters:\n    step_s: {BUS_NS / 1e9:g}\n"
                        "flight_computer:\n  ros__parameters:\n    apogee_drop_m: 20.0\n")
    code, out, _ = run_cli(["replay", str(main_bag), "--into", "flight_computer",
                            "--component", "user_fc:BaroApogeeFc", "--scenario",
                            str(scenario), "--end", "50"], capsys)
    assert code == 1, out
    assert "(user_fc:BaroApogeeFc)" in out
    rows = {line.split()[0]: line.split() for line in out.splitlines()
            if line.startswith("  ") and len(line.split()) > 3}
    assert rows["ARMED"][-1] == "DISAPPEARED"
    assert rows["BARO_APOGEE"][1] == "-" and rows["BARO_APOGEE"][-1] == "APPEARED"
    t_new = float(rows["BARO_APOGEE"][2])
    assert 42.63 < t_new < 50.0           # after the true apogee, once 20 m below it


def test_acs_controller_replays_bit_for_bit(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    """``--into acs_controller``: the attitude controller of a recorded USU case 4 (batch,
    first 5 s: the first burns) reproduces its /acs/thruster_cmd and /acs/state exactly."""
    bag = tmp_path / "case4"
    scenario = PHOENIX.parent / "usu_acs_case4.yaml"
    assert main(["run", str(scenario), "--engine", "batch", "--t-end", "5", "--record",
                 str(bag), "--no-report"]) == 0
    capsys.readouterr()
    code, out, _ = run_cli(["replay", str(bag), "--into", "acs_controller"], capsys)
    assert code == 0, out
    assert "result: identical" in out
    assert "/acs/thruster_cmd:" in out and "/acs/state:" in out
