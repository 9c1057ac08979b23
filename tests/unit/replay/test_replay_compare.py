"""The comparison of a replay's outputs with the recorded ones (engine/replay_compare.py) on
hand-made records: event matching, the tolerance, stream field differences."""

from __future__ import annotations

from hybrid_sitl.engine.record import Record
from hybrid_sitl.engine.replay_compare import compare, format_table

MS = 1_000_000
TYPES = {"/fc/events": "hybrid_msgs/msg/FlightEvent", "/fc/state": "hybrid_msgs/msg/FlightState"}


def event(t_ms: int, name: str) -> Record:
    return Record("/fc/events", t_ms * MS, {"header": {"stamp": t_ms * MS, "frame_id": ""},
                                            "name": name, "detail": ""})


def state(t_ms: int, altitude: float, phase: int = 0, armed: bool = False) -> Record:
    return Record("/fc/state", t_ms * MS, {"header": {"stamp": t_ms * MS, "frame_id": ""},
                                           "altitude_m": altitude, "phase": phase,
                                           "armed": armed})


def test_events_matched_by_name_and_occurrence() -> None:
    recorded = [event(10, "A"), event(20, "X"), event(30, "B"), event(40, "X"), event(50, "C")]
    new = [event(10, "A"), event(20, "X"), event(34, "B"), event(48, "X"), event(60, "D")]
    cmp = compare(recorded, new, TYPES, tolerance_ns=5 * MS)
    got = [(e.name, e.recorded_ns, e.new_ns, e.status(cmp.tolerance_ns)) for e in cmp.events]
    assert got == [("A", 10 * MS, 10 * MS, "same"), ("X", 20 * MS, 20 * MS, "same"),
                   ("B", 30 * MS, 34 * MS, "within"), ("X", 40 * MS, 48 * MS, "moved"),
                   ("C", 50 * MS, None, "disappeared"), ("D", None, 60 * MS, "appeared")]
    assert [e.name for e in cmp.failures] == ["X", "C", "D"] and not cmp.ok
    assert compare(recorded, recorded, TYPES, 0).identical


def test_table_rows_and_result_line() -> None:
    cmp = compare([event(10, "A"), event(30, "B")], [event(10, "A"), event(20, "B")],
                  TYPES, 10 * MS)
    text = format_table(cmp, lambda times: [100.0 * t for t in times])
    rows = [line.split() for line in text.splitlines() if line.startswith("  ")]
    assert rows[0] == ["A", "0.010", "0.010", "0.000", "1.0", "/", "1.0"]
    assert rows[1] == ["B", "0.030", "0.020", "-0.010", "3.0", "/", "2.0", "WITHIN"]
    assert text.endswith("result: no event differs by more than the tolerance (0.01 s)")


def test_state_fields_largest_difference() -> None:
    recorded = [state(0, 0.0), state(10, 1.0), state(20, 2.0, 1), state(30, 3.0, 1)]
    new = [state(0, 0.0), state(10, 1.5), state(20, 1.0, 2, True), state(40, 4.0, 1)]
    [st] = compare(recorded, new, TYPES, 0).streams
    assert (st.recorded, st.new, st.compared) == (4, 4, 3)
    assert st.only_recorded == (30 * MS,) and st.only_new == (40 * MS,)
    fields = {f.field: f for f in st.fields}
    assert sorted(fields) == ["altitude_m", "armed", "phase"]
    alt = fields["altitude_m"]
    assert (alt.largest, alt.at_ns, alt.recorded, alt.new, alt.differing) == \
        (1.0, 20 * MS, 2.0, 1.0, 2)
    assert fields["phase"].largest == 1 and fields["phase"].numeric
    armed = fields["armed"]
    assert (armed.numeric, armed.differing, armed.recorded, armed.new) == (False, 1, False, True)
    assert st.fields_total == 5 and not st.identical
    text = format_table(compare(recorded, new, TYPES, 0))
    assert "/fc/state: 4 messages recorded, 4 new, 3 compared; 2 of 5 fields identical" in text
    assert "1 only in the recording (first at 0.030 s)" in text


def test_bit_for_bit_means_the_sign_of_zero_too() -> None:
    assert compare([state(0, 0.0)], [state(0, 0.0)], TYPES, 0).identical
    assert not compare([state(0, 0.0)], [state(0, -0.0)], TYPES, 0).identical
    nan = float("nan")
    assert compare([state(0, nan)], [state(0, nan)], TYPES, 0).identical
    [st] = compare([state(0, nan)], [state(0, 1.0)], TYPES, 0).streams
    assert st.fields[0].largest == float("inf")
