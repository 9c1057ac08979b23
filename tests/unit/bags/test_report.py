"""``hybrid-sitl report BAG --out DIR``: figures, the page's tables and parameters, the ACS
phase plane when the bag has ``/acs/state``, and the page opened in headless Chromium
(Debian's ``chromium``; skipped, saying why, where it is not installed)."""

from __future__ import annotations

import html
import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

from hybrid_sitl import topics
from hybrid_sitl.cli import main
from hybrid_sitl.io.bags import BagWriter, bag_info, read_bag
from hybrid_sitl.io.report_data import ACS_STATE, RunData
from hybrid_sitl.io.run_report import write_report
from hybrid_sitl.summary import summarize

FLIGHT_FIGURES = ["attitude.png", "estimate.png", "propulsion.png", "trajectory.png"]


@pytest.fixture(scope="module")
def report_dir(flight_bag: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("report")
    assert main(["report", str(flight_bag), "--out", str(out)]) == 0
    return out


def _not_blank(png: Path) -> float:
    """Standard deviation of the image's grey levels (0 for a uniform image)."""
    pixels = imread(png)[..., :3].mean(axis=2)
    return float(pixels.std())


def test_report_figures_and_page(report_dir: Path, flight_bag: Path) -> None:
    assert sorted(p.name for p in report_dir.glob("*.png")) == FLIGHT_FIGURES
    page = (report_dir / "index.html").read_text()
    for png in FLIGHT_FIGURES:
        height, width = imread(report_dir / png).shape[:2]
        assert f'src="{png}"' in page and f'width="{width}" height="{height}"' in page
        assert _not_blank(report_dir / png) > 0.05
    summary = summarize(list(read_bag(flight_bag)))
    peak = f"{summary['peak_thrust_n']:.6g}"
    assert re.search(rf"<td>peak thrust</td><td class=\"num\">{re.escape(peak)}</td><td>N</td>",
                     page)
    assert "<td>BURNOUT</td>" in page and "<td>IGNITION</td>" in page
    custom = bag_info(flight_bag).custom_data
    assert html.escape(custom["hybrid_sitl/scenario_yaml"]) in page
    assert html.escape(custom["hybrid_sitl/command_line"]) in page
    assert "acs_phase_plane" not in page                 # no /acs/state in this bag


def test_truth_attitude_numbers(flight_bag: Path) -> None:
    """The report's truth from the odometry: the world vertical velocity R(q) v_body equals
    the time derivative of the CG altitude (to 0.5 m/s, central differences on the bus
    step) during the burn, when the nose is within 90 deg of up; speed is |v_body|."""
    records = list(read_bag(flight_bag))
    data = RunData(records)
    att = data.attitude()
    assert att is not None
    z = data.col(topics.ODOM, "pose", "pose", "position", "z")
    dz = np.gradient(z, att.t_s)
    burn = (att.t_s > 5.0) & (att.t_s < 15.0)
    assert np.max(np.abs(dz[burn] - att.vertical_velocity_m_s[burn])) < 0.5
    assert np.all(att.tilt_deg[burn] < 90.0)
    v = [[r.msg["twist"]["twist"]["linear"][k] for k in "xyz"] for r in records
         if r.topic == topics.ODOM]
    assert np.allclose(att.speed_m_s, np.linalg.norm(v, axis=1))


def test_acs_phase_plane_when_present(tmp_path: Path, library) -> None:
    bag = tmp_path / "acs"
    n = 50
    with BagWriter(bag, "mcap", {ACS_STATE: "hybrid_msgs/msg/AcsState"}, library=library) as w:
        for k in range(n):
            a = 0.2 * math.cos(0.3 * k)
            w.write_msg(ACS_STATE, k * 10_000_000, {
                "header": {"stamp": k * 10_000_000},
                "angle_error_rad": [a, -a, 0.5 * a],
                "rate_error_rad_s": [-0.06 * math.sin(0.3 * k), 0.0, 0.01]})
    data = RunData(list(read_bag(bag)))
    angle, rate = data.acs_phase_plane()
    assert angle.shape == rate.shape == (n, 3)
    assert angle[0, 0] == pytest.approx(math.degrees(0.2))
    assert rate[-1, 2] == pytest.approx(math.degrees(0.01))
    page = write_report(bag, tmp_path / "out")
    assert [p.name for p in (tmp_path / "out").glob("*.png")] == ["acs_phase_plane.png"]
    assert 'src="acs_phase_plane.png"' in page.read_text()
    assert _not_blank(tmp_path / "out" / "acs_phase_plane.png") > 0.05


def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


@pytest.mark.slow
def test_page_renders_in_headless_chromium(report_dir: Path) -> None:
    browser = _chromium()
    if browser is None:
        pytest.skip("Chromium is not installed (Debian: apt-get install chromium; .ci/run "
                    "installs it): the report page was not opened in a browser")
    url = (report_dir / "index.html").resolve().as_uri()
    flags = [browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
             "--virtual-time-budget=10000"]
    dom = subprocess.run([*flags, "--dump-dom", url], capture_output=True, text=True,
                         timeout=120, check=False)
    assert dom.returncode == 0, dom.stderr[-2000:]
    loaded = re.search(r'data-images-loaded="(\d+)/(\d+)"', dom.stdout)
    assert loaded is not None, "the page's load handler did not run"
    assert loaded.groups() == (str(len(FLIGHT_FIGURES)), str(len(FLIGHT_FIGURES)))
    assert "<h1>phoenix_1a_flight: run report</h1>" in dom.stdout
    shot = report_dir / "screenshot.png"
    subprocess.run([*flags, "--window-size=1200,1800", f"--screenshot={shot}", url],
                   capture_output=True, timeout=120, check=False)
    assert shot.is_file() and _not_blank(shot) > 0.05
