"""The /fc/state dict matches hybrid_msgs/msg/FlightState.msg field for field."""

from __future__ import annotations

import re
from pathlib import Path

from hybrid_sitl.components.flight_computer import FlightComputer, Params
from hybrid_sitl.components.flight_phases import Phase
from hybrid_sitl.topics import FC_STATE

MSG = Path(__file__).resolve().parents[3] / "hybrid_msgs" / "msg" / "FlightState.msg"
NUMERIC = {"uint8", "int32", "uint32", "int64", "uint64", "float32", "float64"}


def _parse() -> tuple[dict[str, str], dict[str, int], dict[str, str]]:
    fields, constants, comments = {}, {}, {}
    for line in MSG.read_text().splitlines():
        body, _, comment = line.partition("#")
        parts = body.split()
        if len(parts) != 2:
            continue
        ftype, name = parts
        if "=" in name:
            cname, value = name.split("=")
            constants[cname] = int(value)
        else:
            fields[name] = ftype
            comments[name] = comment
    return fields, constants, comments


def test_state_dict_has_exactly_the_msg_fields() -> None:
    fields, _, _ = _parse()
    fc = FlightComputer(Params())
    state = fc.step(0, {})[FC_STATE][0]
    assert set(state) == set(fields)
    for name, ftype in fields.items():
        value = state[name]
        if ftype == "bool":
            assert isinstance(value, bool), name
        elif ftype == "string":
            assert isinstance(value, str), name
        elif ftype.startswith("float"):
            assert isinstance(value, float), name
        elif ftype.startswith(("uint", "int")):
            assert isinstance(value, int) and not isinstance(value, bool), name


def test_phase_constants_and_units() -> None:
    fields, constants, comments = _parse()
    assert constants.pop("MESSAGE_VERSION") == 2     # version 2: the body rates
    assert constants == {p.name: p.value for p in Phase}
    for name, ftype in fields.items():
        assert re.fullmatch(r"[a-z][a-z0-9_]*", name)
        units = re.findall(r"\[[^\]]+\]", comments[name])
        assert len(units) == (1 if ftype in NUMERIC else 0), name

