"""``hybrid-sitl acs-study``: the USU thesis' minimum-impulse-bit study (section 6.6, Fig.
6.17) and phase-plane trajectories with the switching lines (a Fig. 6.3 analogue), run in
the batch engine from ``params/usu_acs_case4.yaml``.

Two sweeps of the minimum impulse bit J = F t_min (eq. 6.4), as the thesis made them:
- thrust: F in ``THRUSTS_N`` (0.75 ... 30.12 N: its cases 2-5 and the nominal thrust, all
  with the modified 5 ms decay of case 4) at t_min = 1 s;
- minimum activation time: F = 30.12 N with t_min = J / F for J in ``BITS_N_S`` (the J of
  its cases), "the MTAT was modified using Eq. 6.4 and solving for t_min".
One run per point: the motor's ``thrust_scale`` and the controller's torques scale with F,
its ``min_activation_time_s`` is t_min; everything else is case 4. For each run the study
keeps the summary's figures: the measured J (``min_impulse_bit_n_s``) and the maximum
limit-cycle angle, the largest body-axis error over the last 20 s
(``final_window_max_error_deg``: past the first burn, what the limit cycle reaches), and
fits the angle against J with a straight line ("a linear relationship when plotted on
linear axes"). The phase-plane estimate of that slope: a coast of rate w meets the upper
switching line at theta_TE + tau (w_TE - w); the symmetric minimum-impulse cycle coasts at
w_TE / 2 with w_TE = J arm / I (eq. 3.11), so the angle grows as tau arm / (2 I) per N s.

It also flies case 4 with the flight computer's estimate as the attitude source
(``estimate_variant``: a 1 kHz IMU with the sensor model's default noise and turn-on bias,
the FC integrating its gyros from the true initial attitude) and reports what the estimate
costs against the truth source. Progress goes to stderr, one line per run; the results to
``<out>/acs_study.json`` and the figures (``hybrid_sitl.io.acs_study_plots``).
"""

from __future__ import annotations

import copy
import json
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from hybrid_sitl import topics
from hybrid_sitl.engine.batch import run_batch
from hybrid_sitl.engine.record import Record
from hybrid_sitl.models.frames import EulerAttitude
from hybrid_sitl.scenario import load_data

__all__ = ["BITS_N_S", "THRUSTS_N", "PhaseTrack", "StudyPoint", "StudyResult",
           "estimate_variant", "point_scenario", "run_study"]

REPO = Path(__file__).resolve().parents[2]
BASE = REPO / "params" / "usu_acs_case4.yaml"
NOMINAL_N = 30.12                       # thesis section 6.1.1
THRUSTS_N = (0.75, 1.51, 3.0, 7.53, 15.06, 30.12)
BITS_N_S = (0.752, 1.57, 3.0, 7.50, 15.44)
VACUUM_THRUST_N = 31.891                # our eq. 4.13 at P0ss in vacuum (the scenarios)
ARM_M = {"roll": 0.1524, "pitch": 0.2725, "yaw": 0.2725}   # Table 2.1 moment arms
ESTIMATE_IMU_RATE_HZ = 1000.0


def point_scenario(base: Mapping[str, Any], thrust_n: float, t_min_s: float
                   ) -> dict[str, Any]:
    """``base`` (case 4) with ACS thrust ``thrust_n`` and minimum activation time
    ``t_min_s``: the motor's ``thrust_scale`` and the controller's torques scale with the
    thrust."""
    sc = copy.deepcopy(dict(base))
    sc["motor"]["acs"]["thruster"]["thrust_scale"] = thrust_n / VACUUM_THRUST_N
    ctl = sc["acs_controller"]
    for axis, arm in ARM_M.items():
        ctl[axis]["torque_nm"] = thrust_n * arm
    ctl["min_activation_time_s"] = t_min_s
    return sc


def estimate_variant(base: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with the controller on the flight computer's estimate: the vehicle gets a
    1 kHz IMU (``models.sensors.ImuParams`` defaults otherwise), the FC runs as an upper
    stage's estimator (no pad calibration, its attitude at t = 0 the vehicle's, manual
    countdown: it never arms)."""
    sc = copy.deepcopy(dict(base))
    held = sc["vehicle"]["attitude_only"]
    q = EulerAttitude(held["elevation_deg"], held["azimuth_deg"], held["bank_deg"]).quaternion()
    sc["vehicle"]["imu"] = {"rate_hz": ESTIMATE_IMU_RATE_HZ}
    sc["flight_computer"] = {"countdown": {"manual": True},
                             "estimator": {"pad_calibration": False,
                                           "initial_attitude_wxyz": list(q)}}
    sc["acs_controller"]["attitude_source"] = "estimate"
    return sc


@dataclass(frozen=True, slots=True)
class PhaseTrack:
    """One run's pitch-axis phase plane (FLU y) from ``/acs/state`` [deg, deg/s], thinned,
    with its switching-line parameters."""

    angle_deg: list[float]
    rate_deg_s: list[float]
    envelope_rate_deg_s: float
    envelope_angle_deg: float
    time_constant_s: float


@dataclass(frozen=True, slots=True)
class StudyPoint:
    """One run of a sweep."""

    sweep: str                       # "thrust" or "mtat"
    thrust_n: float
    min_activation_time_s: float
    nominal_bit_n_s: float           # F t_min (eq. 6.4)
    min_impulse_bit_n_s: float | None
    limit_cycle_angle_deg: float | None
    max_attitude_deviation_deg: float | None
    acs_burns: int | None
    acs_propellant_used_kg: float | None
    track: PhaseTrack | None = field(default=None, repr=False)


@dataclass
class StudyResult:
    """The sweeps, the fit and the estimate comparison."""

    points: list[StudyPoint]
    slope_deg_per_n_s: float
    intercept_deg: float
    predicted_slope_deg_per_n_s: float
    envelope_deg: float
    estimate: dict[str, Any]
    wall_time_s: float

    def to_json(self) -> dict[str, Any]:
        """The JSON document (tracks left out)."""
        pts = []
        for p in self.points:
            d = asdict(p)
            d.pop("track")
            pts.append(d)
        return {"points": pts, "fit": {"slope_deg_per_n_s": self.slope_deg_per_n_s,
                                       "intercept_deg": self.intercept_deg,
                                       "predicted_slope_deg_per_n_s":
                                           self.predicted_slope_deg_per_n_s,
                                       "envelope_deg": self.envelope_deg},
                "estimate": self.estimate, "wall_time_s": self.wall_time_s}


def _track(records: Sequence[Record], tau_s: float, every: int = 10) -> PhaseTrack | None:
    states = [r.msg for r in records if r.topic == topics.ACS_STATE
              and r.msg["attitude_source"] != 0]
    if not states:
        return None
    last = states[-1]
    return PhaseTrack([math.degrees(m["angle_error_rad"][1]) for m in states[::every]],
                      [math.degrees(m["rate_error_rad_s"][1]) for m in states[::every]],
                      math.degrees(last["envelope_rate_rad_s"][1]),
                      math.degrees(last["envelope_angle_rad"][1]), tau_s)


def _point(sweep: str, thrust_n: float, t_min_s: float, base: Mapping[str, Any],
           t_end_s: float | None) -> StudyPoint:
    res = run_batch(point_scenario(base, thrust_n, t_min_s), t_end_s=t_end_s,
                    scenario_name=f"acs_study_{sweep}")
    s = res.summary
    tr = _track(res.records, float(base["acs_controller"]["time_constant_s"]))
    return StudyPoint(sweep, thrust_n, t_min_s, thrust_n * t_min_s, s["min_impulse_bit_n_s"],
                      s["final_window_max_error_deg"], s["max_attitude_deviation_deg"],
                      s["acs_burns"], s["acs_propellant_used_kg"], tr)


def _estimate_error_deg(records: Sequence[Record]) -> float:
    """The largest angle between the flight computer's attitude and the truth [deg]."""
    odom = {r.t_ns: r.msg["pose"]["pose"]["orientation"] for r in records
            if r.topic == topics.ODOM}
    worst = 0.0
    for r in records:
        if r.topic != topics.FC_STATE or r.t_ns not in odom:
            continue
        q, m = odom[r.t_ns], r.msg
        dot = abs(q["w"] * m["attitude_w"] + q["x"] * m["attitude_x"]
                  + q["y"] * m["attitude_y"] + q["z"] * m["attitude_z"])
        worst = max(worst, 2.0 * math.acos(min(1.0, dot)))
    return math.degrees(worst)


def _compare_estimate(base: Mapping[str, Any], t_end_s: float | None) -> dict[str, Any]:
    keys = ("max_attitude_deviation_deg", "final_window_max_error_deg", "acs_burns",
            "min_impulse_bit_n_s", "acs_propellant_used_kg")
    out: dict[str, Any] = {}
    for label, sc in (("truth", copy.deepcopy(dict(base))), ("estimate", estimate_variant(base))):
        res = run_batch(sc, t_end_s=t_end_s, scenario_name=f"acs_study_{label}")
        out[label] = {k: res.summary[k] for k in keys}
        if label == "estimate":
            out[label]["estimate_error_max_deg"] = _estimate_error_deg(res.records)
    return out


def _fit(points: Sequence[StudyPoint]) -> tuple[float, float]:
    xs = [p.min_impulse_bit_n_s for p in points
          if p.min_impulse_bit_n_s is not None and p.limit_cycle_angle_deg is not None]
    ys = [p.limit_cycle_angle_deg for p in points
          if p.min_impulse_bit_n_s is not None and p.limit_cycle_angle_deg is not None]
    if len(xs) < 2:
        return math.nan, math.nan
    slope, intercept = np.polyfit(np.asarray(xs), np.asarray(ys), 1)
    return float(slope), float(intercept)


def run_study(out_dir: Path, *, thrusts_n: Sequence[float] = THRUSTS_N,
              bits_n_s: Sequence[float] = BITS_N_S, t_end_s: float | None = None,
              estimate: bool = True, stream: TextIO | None = None,
              progress: Callable[[str], None] | None = None) -> StudyResult:
    """Run both sweeps (and the estimate comparison), write the JSON and the figures."""
    out = stream or sys.stdout
    say = progress or (lambda line: print(line, file=sys.stderr, flush=True))
    base = load_data(BASE)
    curve = base["motor"]["thrust_curve"]     # relative to the repository, wherever we run
    curve["file"] = str(REPO / curve["file"])
    jobs = [("thrust", f, 1.0) for f in thrusts_n] + [
        ("mtat", NOMINAL_N, b / NOMINAL_N) for b in bits_n_s]
    wall0 = time.perf_counter()
    points = []
    for i, (sweep, f, t_min) in enumerate(jobs, 1):
        t0 = time.perf_counter()
        p = _point(sweep, f, t_min, base, t_end_s)
        points.append(p)
        say(f"[{i}/{len(jobs)}] {sweep:6s} F = {f:6.2f} N, t_min = {t_min:6.3f} s: J = "
            f"{_num(p.min_impulse_bit_n_s)} N s, limit-cycle angle "
            f"{_num(p.limit_cycle_angle_deg)} deg ({time.perf_counter() - t0:.1f} s)")
    slope, intercept = _fit(points)
    ctl = base["acs_controller"]
    predicted = math.degrees(ctl["time_constant_s"] * ARM_M["pitch"]
                             / (2.0 * ctl["pitch"]["inertia_kg_m2"]))
    comparison: dict[str, Any] = {}
    if estimate:
        say("[+] case 4 with the attitude from the truth and from the flight computer")
        comparison = _compare_estimate(base, t_end_s)
    result = StudyResult(points, slope, intercept, predicted, float(ctl["angle_limit_deg"]),
                         comparison, time.perf_counter() - wall0)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "acs_study.json").write_text(json.dumps(result.to_json(), indent=2) + "\n")
    from hybrid_sitl.io.acs_study_plots import plot_impulse_bit, plot_phase_planes
    figures = [plot_impulse_bit(out_dir / "acs_impulse_bit.png", result),
               plot_phase_planes(out_dir / "acs_phase_plane.png", result)]
    print(format_result(result), file=out)
    print("figures: " + ", ".join(str(f) for f in figures), file=out)
    return result


def _num(v: float | None) -> str:
    return "-" if v is None or not math.isfinite(v) else f"{v:.3g}"


def format_result(result: StudyResult) -> str:
    """The sweep table, the fit and the estimate comparison as text."""
    rows = ["sweep   F [N]   t_min [s]  F t_min [N s]  J [N s]  limit cycle [deg]  "
            "max deviation [deg]  burns"]
    for p in result.points:
        rows.append(f"{p.sweep:6s} {p.thrust_n:7.2f} {p.min_activation_time_s:10.3f} "
                    f"{p.nominal_bit_n_s:14.3f} {_num(p.min_impulse_bit_n_s):>8s} "
                    f"{_num(p.limit_cycle_angle_deg):>18s} "
                    f"{_num(p.max_attitude_deviation_deg):>20s} {p.acs_burns!s:>6s}")
    rows.append(f"limit-cycle angle = {result.intercept_deg:.3g} deg + "
                f"{result.slope_deg_per_n_s:.3g} deg/(N s) x J (least squares); phase-plane "
                f"estimate {result.envelope_deg:g} deg + "
                f"{result.predicted_slope_deg_per_n_s:.3g} deg/(N s) x J")
    est = result.estimate
    if est:
        for label in ("truth", "estimate"):
            e = est[label]
            rows.append(f"case 4, attitude from the {label}: max deviation "
                        f"{_num(e['max_attitude_deviation_deg'])} deg, last 20 s "
                        f"{_num(e['final_window_max_error_deg'])} deg, burns {e['acs_burns']}"
                        + (f", estimate off the truth by up to "
                           f"{_num(e['estimate_error_max_deg'])} deg"
                           if label == "estimate" else ""))
    return "\n".join(rows)
