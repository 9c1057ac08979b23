"""The optimiser's --constraint and --vary expressions: parsed by pattern, never evaluated."""

from __future__ import annotations

import pytest

from hybrid_sitl.campaign.constraints import parse_constraint, parse_vary
from hybrid_sitl.cli import main
from hybrid_sitl.params import ScenarioError


@pytest.mark.parametrize(("text", "figure", "op", "limit"), [
    ("max_acceleration_m_s2<150", "max_acceleration_m_s2", "<", 150.0),
    (" rail_exit_speed_m_s >= 20.5 ", "rail_exit_speed_m_s", ">=", 20.5),
    ("max_q_pa<=4.5e4", "max_q_pa", "<=", 45000.0),
    ("touchdown_east_m>-1e3", "touchdown_east_m", ">", -1000.0),
])
def test_constraints_parse(text: str, figure: str, op: str, limit: float) -> None:
    c = parse_constraint(text)
    assert (c.figure, c.op, c.limit) == (figure, op, limit)


def test_margins_and_satisfaction() -> None:
    below, above = parse_constraint("a<10"), parse_constraint("a>=10")
    assert below.margin(7.0) == 3.0 and below.margin(12.0) == -2.0
    assert above.margin(12.0) == 2.0
    assert below.satisfied(9.99) and below.satisfied(10.0) and not below.satisfied(10.001)
    assert below.satisfied(10.0 + 5e-6)            # on the limit within 1e-6 of its size
    assert above.satisfied(10.0) and not above.satisfied(9.0)
    assert not below.satisfied(None) and not below.satisfied(float("nan"))


@pytest.mark.parametrize("text", [
    "__import__('os').system('true')<1", "max_q_pa<inf", "max_q_pa<nan", "max_q_pa==3",
    "max_q_pa<1+1", "max_q_pa", "<3", "max_q_pa<3; x>2", "Max_q<3", "max_q_pa<1e999",
])
def test_malformed_constraints_are_refused(text: str) -> None:
    with pytest.raises(ScenarioError, match="--constraint"):
        parse_constraint(text)


def test_vary_parses() -> None:
    assert parse_vary("motor.grain.port_diameter_m=0.03:0.045") == (
        "motor.grain.port_diameter_m", 0.03, 0.045)
    assert parse_vary("vehicle.aero.cd_power_off[2]=-1:2.5e0") == (
        "vehicle.aero.cd_power_off[2]", -1.0, 2.5)


@pytest.mark.parametrize(("text", "message"), [
    ("motor.grain.port_diameter_m=0.045:0.03", "LO < HI"),
    ("motor.grain.port_diameter_m=1:1", "LO < HI"),
    ("motor.grain.port_diameter_m=0.03", "expected NAME=LO:HI"),
    ("motor.grain.port_diameter_m=a:b", "expected NAME=LO:HI"),
    ("motor.grain.port_diameter_m=0:1e999", "must be finite"),
])
def test_bad_vary_is_refused(text: str, message: str) -> None:
    with pytest.raises(ScenarioError, match=message):
        parse_vary(text)


@pytest.mark.parametrize(("args", "message"), [
    (["--vary", "vehicle.mass.dry_mass=10:20"], "--vary vehicle.mass.dry_mass: no parameter"),
    (["--vary", "vehicle.mass.dry_mass_kg=20:10"], "LO < HI"),
    (["--vary", "vehicle.mode=1:2"], "is not a number"),
    (["--vary", "vehicle.mass.dry_mass_kg=10:20", "--constraint", "max_q<3"],
     "max_q: not a figure of this scenario's summary"),
    (["--vary", "vehicle.mass.dry_mass_kg=10:20", "--constraint", "max_q_pa!3"],
     "--constraint 'max_q_pa!3'"),
])
def test_cli_refuses_in_one_line(toy_path, capsys, args: list[str], message: str) -> None:
    code = main(["optimise", str(toy_path), "--objective", "apogee_m", *args])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert err[0].startswith("hybrid-sitl: ") and message in err[0]
