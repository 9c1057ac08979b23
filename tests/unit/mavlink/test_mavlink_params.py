"""The parameter set: every entry is a real flight-computer parameter, checked by the
component's own rules, and docs/mavlink.md documents exactly this set."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from hybrid_sitl.components.flight_computer_params import Params
from hybrid_sitl.io import mavlink_params as mp

DOC = Path(__file__).resolve().parents[3] / "docs" / "mavlink.md"


def test_every_entry_is_a_flight_computer_parameter() -> None:
    p = Params()
    groups = {f.name for f in dataclasses.fields(Params)}
    for entry in mp.FC_PARAMS:
        group, _, name = entry.ros_name.partition(".")
        assert group in groups and hasattr(getattr(p, group), name), entry.ros_name
        assert len(entry.mavlink_id) <= mp.ID_LEN and entry.mavlink_id.isupper()
    ids = [e.mavlink_id for e in mp.FC_PARAMS]
    assert len(set(ids)) == len(ids)
    assert {e.ros_name.split(".")[0] for e in mp.FC_PARAMS} == {"recovery", "aborts",
                                                                "countdown"}


def test_defaults_are_the_components() -> None:
    d = mp.defaults()
    assert d["recovery.main_altitude_m"] == 457.2
    assert d["aborts.chamber_pressure_limit_pa"] == 60.0e5
    assert d["countdown.manual"] == 0.0


def test_lookup_by_id_and_index() -> None:
    assert mp.index_of(b"RCV_MAIN_ALT\0\0\0\0", -1) == 0
    assert mp.index_of("ABT_PT_MAX", -1) == 4
    assert mp.index_of(b"NOPE", -1) is None
    assert mp.index_of(b"", 3) == 3 and mp.index_of(b"", 99) is None


def test_checks_are_the_components() -> None:
    d = mp.defaults()
    assert mp.check(d, "recovery.main_altitude_m", 300.0) is None
    assert mp.check(d, "recovery.main_altitude_m", -1.0) == \
        "recovery.main_altitude_m = -1.0: must be > 0"
    # launch_time_s must stay after arm_time_s (1 s by default)
    why = mp.check(d, "countdown.launch_time_s", 0.5)
    assert why is not None and "must be > arm_time_s" in why
    assert "must be finite" in mp.check(d, "aborts.tilt_hold_s", float("nan"))
    assert "0 or 1" in mp.check(d, "countdown.manual", 0.5)
    assert mp.typed("countdown.manual", 1.0) is True
    assert mp.typed("recovery.main_altitude_m", 300.0) == 300.0


def test_param_value() -> None:
    m = mp.param_value(0, 457.2)
    assert (m.param_id, m.param_count, m.param_index, m.param_type) == \
        ("RCV_MAIN_ALT", len(mp.FC_PARAMS), 0, 9)
    assert m.param_value == pytest.approx(457.2)


def test_the_doc_lists_exactly_this_set() -> None:
    rows = re.findall(r"^\| `([A-Z_]+)` \| `([a-z_.]+)` \|", DOC.read_text(), re.M)
    assert rows == [(e.mavlink_id, e.ros_name) for e in mp.FC_PARAMS]
