"""Bad input to ``hybrid-sitl replay``: one line naming what is wrong, exit 2, and nothing
started (no ROS process: these run before the player would)."""

from __future__ import annotations

import re
import shutil
import socket
from collections.abc import Callable
from pathlib import Path

import pytest

from hybrid_sitl import topics
from hybrid_sitl.cli import main
from hybrid_sitl.io.bags import BagWriter, bag_info
from hybrid_sitl.io.bags.metadata import COMMAND_LINE

from cli_checks import corrupt_chunk, one_line_exit_2

INTO = ("--into", "flight_computer")


def test_missing_bag(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for extra in ((), INTO):
        one_line_exit_2(["replay", str(tmp_path / "nope"), *extra], capsys,
                        f"{tmp_path / 'nope'}: no such bag")


def test_truncated_mcap(main_bag: Path, tmp_path: Path,
                        capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "cut"
    shutil.copytree(main_bag, bag)
    file = bag / f"{main_bag.name}_0.mcap"
    data = file.read_bytes()
    file.write_bytes(data[:len(data) // 2])
    for extra in ((), INTO):
        one_line_exit_2(["replay", str(bag), *extra], capsys, "unreadable MCAP summary",
                        "hybrid-sitl bag recover")


def test_corrupt_chunk_is_named(main_bag: Path, tmp_path: Path,
                                capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "bad"
    shutil.copytree(main_bag, bag)
    file = bag / f"{main_bag.name}_0.mcap"
    at = corrupt_chunk(file, 3)
    one_line_exit_2(["replay", str(bag), *INTO], capsys, f"chunk 3 (at byte {at}) is corrupt",
                    str(file))


def test_unknown_topic(main_bag: Path, capsys: pytest.CaptureFixture[str]) -> None:
    one_line_exit_2(["replay", str(main_bag), "--topics", "/vehicle/odom", "/no/such"],
                    capsys, "no topic /no/such in the bag (topics: /acs/state, ")


def test_bag_without_the_inputs_or_outputs(derived_bag: Callable[..., Path],
                                           capsys: pytest.CaptureFixture[str]) -> None:
    bag = derived_bag("no_imu", drop=[topics.IMU])
    one_line_exit_2(["replay", str(bag), *INTO], capsys,
                    "no /sensors/imu in the bag, which flight_computer subscribes to (a "
                    "replay into flight_computer needs /sensors/imu, /sensors/baro")
    bag = derived_bag("no_events", drop=[topics.FC_EVENTS])
    one_line_exit_2(["replay", str(bag), *INTO], capsys,
                    "no /fc/events in the bag to compare flight_computer's outputs with")


def test_bag_without_messages_on_the_inputs(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    bag = tmp_path / "empty"
    with BagWriter(bag, topics={t: topics.topic(t).type for t in topics.TOPICS}) as w:
        w.write_msg(topics.CLOCK_TOPIC, 0, {"clock": 0})
    one_line_exit_2(["replay", str(bag), *INTO], capsys, "carries no scenario")
    one_line_exit_2(["replay", str(bag), *INTO, "--participant", "/fc"], capsys,
                    "no message on any of flight_computer's inputs (/sensors/imu")


def test_bag_without_its_scenario(derived_bag: Callable[..., Path], main_bag: Path,
                                  tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bag = derived_bag("bare", custom_data={})
    one_line_exit_2(["replay", str(bag), *INTO], capsys,
                    f"{bag}: the bag carries no scenario (custom_data "
                    "hybrid_sitl/scenario_yaml); give the run's parameters with --scenario")
    scenario = tmp_path / "scenario.yaml"
    scenario.write_text(bag_info(main_bag).custom_data["hybrid_sitl/scenario_yaml"])
    assert main(["replay", str(bag), *INTO, "--scenario", str(scenario)]) == 0
    capsys.readouterr()


def test_scenario_of_another_step(main_bag: Path, tmp_path: Path,
                                  capsys: pytest.CaptureFixture[str]) -> None:
    text = bag_info(main_bag).custom_data["hybrid_sitl/scenario_yaml"]
    bus = re.search(r"\n    step_s: ([0-9.]+)", text)
    assert bus is not None and float(bus.group(1)) != 0.005
    scenario = tmp_path / "fast_bus.yaml"
    scenario.write_text(text.replace(bus.group(0), "\n    step_s: 0.005", 1))
    one_line_exit_2(["replay", str(main_bag), *INTO, "--scenario", str(scenario)], capsys,
                    f"{scenario}: step_s = 0.005 s, but the bag's /clock ticks every "
                    f"{float(bus.group(1)):g} s")


def test_manual_run_is_refused(derived_bag: Callable[..., Path], main_bag: Path,
                               capsys: pytest.CaptureFixture[str]) -> None:
    custom = dict(bag_info(main_bag).custom_data)
    custom[COMMAND_LINE] = "hybrid-sitl run params/phoenix_1a_flight.yaml --manual"
    bag = derived_bag("manual", custom_data=custom)
    one_line_exit_2(["replay", str(bag), *INTO], capsys, "flown with --manual")


def test_unknown_component(main_bag: Path, capsys: pytest.CaptureFixture[str]) -> None:
    one_line_exit_2(["replay", str(main_bag), "--into", "fc"], capsys,
                    "--into fc: no such component (registered: oxidiser_feed, motor")
    one_line_exit_2(["replay", str(main_bag), *INTO, "--component", "no_module:Fc"],
                    capsys, "--component no_module:Fc: cannot load it (ModuleNotFoundError")
    one_line_exit_2(["replay", str(main_bag), *INTO, "--component",
                     "hybrid_sitl.topics:Topic"], capsys, "not a hybrid_sitl Component")


@pytest.mark.parametrize(("assignment", "message"), [
    ("flight_computer.recovery.main_altitude_m=-300",
     "--set: flight_computer.recovery.main_altitude_m = -300.0: must be > 0"),
    ("flight_computer.recovery.main_altitude_m=.nan", "main_altitude_m = nan"),
    ("flight_computer.recovery.main_altitude_m=.inf", "main_altitude_m = inf: must be finite"),
    ("flight_computer.recovery.main_altitude=300",
     "--set: flight_computer.recovery.main_altitude = 300: unknown parameter (known: "),
    ("flight_computer.recovery.main_altitude_m=high",
     "main_altitude_m = 'high': must be a number"),
    ("flight_computer.recovery.main_altitude_m.x=1",
     "recovery.main_altitude_m = 4900.0: is a value, not a group"),
    ("motor.grain.length_m=0.5", "only the parameters of flight_computer can change"),
    ("flight_computer=3", "expected NODE.PARAM=VALUE"),
    ("flight_computer.recovery.main_altitude_m=", "expected NODE.PARAM=VALUE"),
])
def test_bad_set(assignment: str, message: str, main_bag: Path,
                 capsys: pytest.CaptureFixture[str]) -> None:
    one_line_exit_2(["replay", str(main_bag), *INTO, "--set", assignment], capsys, message)


@pytest.mark.parametrize(("extra", "message"), [
    (["--set", "flight_computer.a=1"], "--set: only with --into NODE"),
    (["--tolerance", "1"], "--tolerance: only with --into NODE"),
    (["--rate", "-1"], "--rate -1.0: must be a finite number >= 0"),
    (["--rate", "2000"], "--rate 2000.0: must be in [0, 1000]"),
    (["--start", "nan"], "--start nan: must be a finite number >= 0"),
    (["--start", "5", "--end", "1"], "--start 5.0 is after --end 1.0"),
    (["--loop", "--participant", "p"], "--loop: not in lockstep with --participant"),
    ([*INTO, "--start", "3"], "--start: not with --into"),
    ([*INTO, "--topics", "/clock"], "--topics: not with --into"),
    ([*INTO, "--rate", "1"], "--rate/--mavlink: the in-process replay runs without ROS"),
    ([*INTO, "--participant", "/a", "--participant", "/b"], "one --participant"),
    ([*INTO, "--participant", "/a", "--set", "flight_computer.a=1"], "are its own"),
    ([*INTO, "--tolerance", "inf"], "--tolerance inf: must be a finite number >= 0"),
])
def test_bad_options(extra: list[str], message: str, main_bag: Path,
                     capsys: pytest.CaptureFixture[str]) -> None:
    one_line_exit_2(["replay", str(main_bag), *extra], capsys, message)


def test_record_path_must_be_new(main_bag: Path, tmp_path: Path,
                                 capsys: pytest.CaptureFixture[str]) -> None:
    one_line_exit_2(["replay", str(main_bag), *INTO, "--record", str(tmp_path)], capsys,
                    f"--record {tmp_path}: already exists")


@pytest.mark.parametrize(("extra", "message"), [
    (["--mavlink", "bogus:1:2"], "MAVLink URL 'bogus:1:2'"),
    (["--mavlink", "udpout:127.0.0.1:99999"], "port '99999'"),
    (["--mavlink-passphrase", "x"], "--mavlink-key/--mavlink-passphrase: need --mavlink"),
    (["--mavlink", "udpout:127.0.0.1:14550", "--mavlink-key", "/nonexistent.key"],
     "cannot read it"),
])
def test_bad_mavlink_options(extra: list[str], message: str, main_bag: Path,
                             capsys: pytest.CaptureFixture[str]) -> None:
    """Checked before the player or the bridge starts: one line, exit 2."""
    one_line_exit_2(["replay", str(main_bag), *extra], capsys, message)


def test_mavlink_port_in_use(main_bag: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        port = taken.getsockname()[1]
        one_line_exit_2(["replay", str(main_bag), f"--mavlink=udpin:127.0.0.1:{port}"],
                        capsys, "port in use")
