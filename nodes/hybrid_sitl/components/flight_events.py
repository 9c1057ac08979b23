"""The flight computer's events: their names, what each detects, and their ``detail`` text.

The names are the contract of hybrid_msgs/FlightEvent.msg (docs/design.md, "Interface
contract"); third-party avionics speak them. Every ``detail`` says in words what was
detected or done and then gives the figures it was detected with as ``key=value`` pairs
(SI, the unit in the key; :func:`event_detail`), so a person reads the words and a program
the pairs (``summary.vehicle.parse_detail``; :func:`detail_words` keeps the words). The
vehicle's truth events on /sim/events (RAIL_EXIT, BURNOUT, APOGEE, DROGUE_DEPLOYED,
MAIN_DEPLOYED, TOUCHDOWN) carry only pairs.

The flight computer's BURNOUT is the end of the burn as its sensors show it: the chamber
pressure below ``mission.burnout_pressure_fraction`` of its peak, or in flight the axial
specific force below ``mission.burnout_accel_m_s2``, or inferred at apogee; its detail
says which. With an N2O feed and the default fraction (0.4) that is the end of the liquid
phase, when thrust and chamber pressure drop and the vapour burns on at lower pressure;
the vehicle's truth BURNOUT (thrust below a fraction of its peak, the summary's
``thrust_end_time_s``) comes at the end of that tail (Phoenix-1A: 16.1 s and 26.4 s).
"""

from __future__ import annotations

from hybrid_sitl.components.flight_computer_params import (
    IgnitionSequenceParams,
    MissionParams,
    RecoveryParams,
)

# /fc/events names (FlightEvent.name) and what each says.
ARMED = "ARMED"                        # arm accepted (countdown or /fc/arm), on the pad
DISARMED = "DISARMED"                  # /fc/disarm accepted
LAUNCH_COMMANDED = "LAUNCH_COMMANDED"  # ignition sequence started (countdown or /fc/launch)
IGNITER_FIRED = "IGNITER_FIRED"        # igniter commanded on
VALVE_OPENED = "VALVE_OPENED"          # main valve commanded open (sequence)
VALVE_CLOSED = "VALVE_CLOSED"          # main valve commanded closed (abort, burn end, landed)
IGNITION = "IGNITION"                  # chamber pressure held above the ignition threshold
LAUNCH_DETECTED = "LAUNCH_DETECTED"    # lift-off: axial acceleration or estimated altitude
BURNOUT = "BURNOUT"                    # chamber pressure fell or axial acceleration low (the
#                                        end of an N2O liquid phase), or inferred at apogee:
#                                        NOT the end of thrust (the vehicle's truth BURNOUT)
APOGEE = "APOGEE"                      # estimated vertical velocity held at or below 0
DROGUE_DEPLOYED = "DROGUE_DEPLOYED"    # drogue commanded (apogee plus its delay)
MAIN_DEPLOYED = "MAIN_DEPLOYED"        # main commanded (estimated altitude, descending)
LANDED = "LANDED"                      # at rest: 1 g and a flat barometric altitude
ABORT = "ABORT"                        # aborted; detail is the reason (abort_reason)
COUNTDOWN_HOLD = "COUNTDOWN_HOLD"      # a countdown step was refused; detail says why
STATIC_FIRE_COMPLETE = "STATIC_FIRE_COMPLETE"  # test stand: valve closed, disarmed


def event_detail(words: str, **figures: float) -> str:
    """A ``detail``: ``words`` (no ``=`` in them), then ``key=value`` for each figure."""
    return " ".join((words, *(f"{key}={value:.6g}" for key, value in figures.items())))


def detail_words(detail: str) -> str:
    """The words of a ``detail`` without its trailing ``key=value`` figures."""
    words = detail.split()
    while words and "=" in words[-1]:
        words.pop()
    return " ".join(words)


# ---- one detail per detection (the parameters say what the thresholds were)
def launch_commanded(by: str, ignition: IgnitionSequenceParams) -> str:
    """LAUNCH_COMMANDED: the sequence started ``by`` the countdown or /fc/launch."""
    return event_detail(f"ignition sequence started by {by}: igniter now, main valve in "
                        f"{ignition.valve_delay_s:g} s", valve_delay_s=ignition.valve_delay_s)


def igniter_fired(ignition: IgnitionSequenceParams) -> str:
    """IGNITER_FIRED."""
    return event_detail(f"igniter commanded on for {ignition.igniter_on_s:g} s",
                        igniter_on_s=ignition.igniter_on_s)


def valve(position: float, why: str) -> str:
    """VALVE_OPENED / VALVE_CLOSED: the new command and why."""
    state = "open" if position > 0.0 else "closed"
    return event_detail(f"main valve commanded {state} ({why})", position=position)


def ignition(ignition: IgnitionSequenceParams, chamber_pressure_pa: float) -> str:
    """IGNITION: the chamber pressure held above the threshold for ``confirm_s``."""
    threshold = ignition.chamber_pressure_threshold_pa
    return event_detail(f"grain lit: chamber pressure above {threshold:g} Pa for "
                        f"{ignition.confirm_s:g} s", chamber_pressure_pa=chamber_pressure_pa,
                        threshold_pa=threshold)


def lift_off(ignition: IgnitionSequenceParams, by_accel: bool, altitude_m: float,
             axial_accel_m_s2: float) -> str:
    """LAUNCH_DETECTED: by the axial specific force, or by the estimated altitude."""
    why = (f"axial specific force above {ignition.launch_accel_m_s2:g} m/s^2 for "
           f"{ignition.launch_hold_s:g} s" if by_accel else
           f"estimated altitude above {ignition.launch_altitude_m:g} m")
    return event_detail(f"lift-off: {why}", altitude_m=altitude_m,
                        axial_accel_m_s2=axial_accel_m_s2)


def low_chamber_pressure(mission: MissionParams, chamber_pressure_pa: float, peak_pa: float,
                         **figures: float) -> str:
    """BURNOUT by the chamber pressure."""
    return event_detail(
        f"chamber pressure below {mission.burnout_pressure_fraction:.0%} of its peak for "
        f"{mission.burnout_hold_s:g} s", chamber_pressure_pa=chamber_pressure_pa,
        peak_chamber_pressure_pa=peak_pa, **figures)


def low_acceleration(mission: MissionParams, axial_accel_m_s2: float,
                     altitude_m: float) -> str:
    """BURNOUT by the axial specific force (flight)."""
    return event_detail(f"axial specific force below {mission.burnout_accel_m_s2:g} m/s^2 "
                        f"for {mission.burnout_hold_s:g} s",
                        axial_accel_m_s2=axial_accel_m_s2, altitude_m=altitude_m)


def burn_end(mission: MissionParams) -> str:
    """BURNOUT on a test stand at the configured burn end."""
    return event_detail(f"configured burn end: {mission.static_fire_burn_s:g} s after the "
                        "valve opened", static_fire_burn_s=mission.static_fire_burn_s)


def burnout_at_apogee(altitude_m: float) -> str:
    """BURNOUT not seen in powered flight, inferred when apogee is detected."""
    return event_detail("not seen in powered flight: inferred at apogee", altitude_m=altitude_m)


def apogee(recovery: RecoveryParams, apogee_m: float) -> str:
    """APOGEE: ``altitude_m`` is the highest estimated altitude."""
    return event_detail(f"estimated vertical velocity at or below 0 for "
                        f"{recovery.apogee_hold_s:g} s; apogee is the highest estimated "
                        "altitude", altitude_m=apogee_m)


def drogue(recovery: RecoveryParams, altitude_m: float, vertical_velocity_m_s: float) -> str:
    """DROGUE_DEPLOYED."""
    delay_s = recovery.drogue_delay_s
    when = f"{delay_s:g} s after apogee" if delay_s > 0.0 else "at apogee"
    return event_detail(f"drogue commanded {when}", altitude_m=altitude_m,
                        vertical_velocity_m_s=vertical_velocity_m_s)


def main(recovery: RecoveryParams, altitude_m: float, vertical_velocity_m_s: float) -> str:
    """MAIN_DEPLOYED."""
    return event_detail(f"main commanded: estimated altitude at or below "
                        f"{recovery.main_altitude_m:g} m while descending",
                        altitude_m=altitude_m, vertical_velocity_m_s=vertical_velocity_m_s)


def landed(recovery: RecoveryParams, altitude_m: float, baro_slope_m_s: float) -> str:
    """LANDED: at rest by the accelerometer and the barometer."""
    return event_detail(f"at rest: specific force within "
                        f"{recovery.landed_accel_tolerance_m_s2:g} m/s^2 of 1 g and barometric "
                        f"altitude changing by less than {recovery.landed_speed_m_s:g} m/s, "
                        f"for {recovery.landed_hold_s:g} s", altitude_m=altitude_m,
                        baro_slope_m_s=baro_slope_m_s)
