"""Every class of bad input: one line naming the file, the parameter and what is allowed;
exit code 2; no traceback; nothing started (these run the CLI in-process, no ROS needed)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hybrid_sitl.cli import main

REPO = Path(__file__).resolve().parents[3]
TOY = REPO / "tests/integration/data/toy.yaml"


def run_cli(args: list[str], capsys: pytest.CaptureFixture) -> tuple[int, str]:
    code = main(args)
    err = capsys.readouterr().err
    return code, err


def write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "scenario.yaml"
    path.write_text(text)
    return path


TOY_TEXT = TOY.read_text()


@pytest.mark.parametrize("text, must_contain", [
    ("toy_plant: [1, 2\n", "not valid YAML at line"),
    ("- a\n- b\n", "expected a mapping"),
    ("toy_plant:\n  params: {}\n", "ros__parameters"),
    (TOY_TEXT.replace("noise: 0.3", "noise: 0.3\n    nosie: 1.0"),
     "toy_plant.nosie = 1.0: unknown parameter"),
    (TOY_TEXT.replace("noise: 0.3", "noise: fast"), "toy_plant.noise = 'fast': must be a number"),
    (TOY_TEXT.replace("t_end_s: 5.0", "t_end_s: -1.0"), "sim_clock.t_end_s = -1.0: must be in"),
    (TOY_TEXT.replace("step_s: 0.005", "step_s: 0.5"),
     "/**.step_s = 0.5: must be in [0.0001, 0.1]"),
    (TOY_TEXT.replace("seed: 7", "seed: -3"), "/**.seed = -3: must be a non-negative"),
    (TOY_TEXT.replace("end_on_events: [LANDED]", "end_on_events: [landed]"),
     "sim_clock.end_on_events = 'landed': event names are upper case"),
    (TOY_TEXT + "mystery_node:\n  ros__parameters: {a: 1}\n",
     "unknown node section 'mystery_node'"),
])
def test_bad_scenario_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture,
                                      text: str, must_contain: str) -> None:
    path = write(tmp_path, text)
    code, err = run_cli(["run", str(path), "--engine", "batch", "--no-record"], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert str(path) in lines[0] and must_contain in lines[0], lines[0]
    assert "Traceback" not in err


def test_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, err = run_cli(["run", str(tmp_path / "nope.yaml"), "--no-record"], capsys)
    assert code == 2 and "cannot read scenario file" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize("args, must_contain", [
    (["--without", "motor"], "--without motor: the scenario runs no such node"),
    (["--rtf", "-1"], "--rtf -1.0: must be in [0, 1000]"),
    (["--t-end", "0"], "--t-end 0.0: must be in (0, 1e6] s"),
    (["--seed", "-1"], "--seed -1: must be a non-negative integer"),
])
def test_bad_options(capsys: pytest.CaptureFixture, args: list[str], must_contain: str) -> None:
    code, err = run_cli(["run", str(TOY), "--engine", "batch", "--no-record", *args], capsys)
    assert code == 2 and must_contain in err and len(err.strip().splitlines()) == 1


def test_record_path_exists(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, err = run_cli(["run", str(TOY), "--engine", "batch", "--record", str(tmp_path)], capsys)
    assert code == 2 and "already exists" in err


def test_bad_bag(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    code, err = run_cli(["bag", "info", str(tmp_path / "missing")], capsys)
    assert code == 2 and "no such bag" in err
