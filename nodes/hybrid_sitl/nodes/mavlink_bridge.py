"""mavlink_bridge: the simulated rocket as a MAVLink 2 vehicle for ground-station software.

Not a lockstep participant: it runs free on ``/clock`` (it never sends StepDone, so the run
never waits for it) and keeps the latest message of each topic, taken from its readers at
``DATA_PERIOD_S`` of wall time; the MAVLink side (``io/mavlink_session.py``) sends telemetry
at wall-clock rates, so a run faster than real time is decimated. The data readers are
BEST_EFFORT with depth 1, so the lockstep's fences (``wait_for_all_acked``) never wait for
them; the event readers are RELIABLE, so no event is lost.

Subscribes (topic registry ``hybrid_sitl.topics``):
- ``/clock`` rosgraph_msgs/Clock: sim time of the telemetry [ns].
- ``/vehicle/odom`` nav_msgs/Odometry: position ENU from the pad [m], attitude body FLU ->
  world ENU, twist in the body [m/s, rad/s]; ``/vehicle/environment`` hybrid_msgs/
  Environment: MSL altitude [m], airspeed [m/s], air temperature [K].
- ``/sensors/imu`` sensor_msgs/Imu [m/s^2, rad/s, FLU], ``/sensors/baro``
  sensor_msgs/FluidPressure [Pa], ``/sensors/gps`` sensor_msgs/NavSatFix [deg, m above the
  ellipsoid].
- ``/motor/state`` hybrid_msgs/MotorState: thrust [N], O/F [1]; ``/fc/state``
  hybrid_msgs/FlightState: phase, armed, estimate [m], pressure readings [Pa], valve [1].
- ``/fc/events``, ``/sim/events`` hybrid_msgs/FlightEvent: one STATUSTEXT each.
Publishes: nothing on ROS; MAVLink on the link ``url`` (see ``io/mavlink_telemetry.py``).
Calls: ``/fc/arm``, ``/fc/disarm``, ``/fc/launch``, ``/fc/abort`` (std_srvs/Trigger) for
COMMAND_LONG/INT, and ``FC/list_parameters``, ``FC/get_parameters``,
``FC/set_parameters`` (rcl_interfaces) for the parameter protocol, all asynchronously: the
loop never blocks on them.

Parameters:
- ``url`` [string]: ``udpout:127.0.0.1:14550`` (default), ``udpin:[HOST:]PORT``,
  ``tcpin:[HOST:]PORT``, ``tcp:HOST:PORT``, ``serial:DEVICE[:BAUD]``
  (``io/mavlink_link.py``); listening forms bind 127.0.0.1 unless HOST says otherwise.
- ``system_id``, ``component_id`` [1]: the vehicle's MAVLink ids (1, 1).
- ``signing_key_file`` [path] (32 bytes) or ``signing_passphrase`` [string] (sha256):
  MAVLink 2 signing; empty: none.
- ``tlog`` [path]: base of the .tlog files (``BASE.tlog``, then ``BASE.2.tlog`` ... one per
  connection); empty: none.
- ``pad_latitude_deg``, ``pad_longitude_deg`` [deg], ``pad_ellipsoid_height_m``,
  ``pad_altitude_msl_m`` [m]: the pad's site; NaN (default): read from the vehicle node's
  ``gps.*`` and ``atmosphere.launch_altitude_m`` parameters.
- ``flight_computer``, ``vehicle`` [node names]: whose parameters to use
  (``/flight_computer``, ``/vehicle``).
- ``live_parameters`` [bool]: forward PARAM_SET to SetParameters (false, the default: our
  flight computer reads its parameters at start-up, so a set is answered with the value in
  force).
- ``service_timeout_s`` [s, wall]: longest wait for a service (discovery included) and its
  answer (10).
Exit 2 with one line on a bad URL, a port in use or a bad signing key. A second bridge
next to one already running should get a name of its own (``--ros-args -r __node:=NAME``;
ROS 2 tools and the log topic tell nodes apart by name).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from functools import partial
from typing import Any

import rclpy
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy

from hybrid_sitl import topics
from hybrid_sitl.io import mavlink_launch as launch
from hybrid_sitl.io.mavlink_commands import SERVICES
from hybrid_sitl.io.mavlink_frames import Site
from hybrid_sitl.io.mavlink_link import LinkError, open_link, parse_url
from hybrid_sitl.io.mavlink_session import Session, SessionConfig
from hybrid_sitl.io.mavlink_signing import SigningError, key_from_file, key_from_passphrase
from hybrid_sitl.models.errors import ParameterError
from hybrid_sitl.nodes import qos
from hybrid_sitl.nodes.convert import clock_ns, from_ros, message_class
from hybrid_sitl.nodes.lockstep import take_all
from hybrid_sitl.nodes.runtime import raise_if_stopped, run

DATA_PERIOD_S = 0.02       # how often the latest data is taken from the readers (wall)
LOOP_WAIT_S = 0.005        # longest wait for MAVLink input per loop
SITE_RETRY_S = 2.0
RETRY_S = 1.0              # an idempotent service request without an answer is sent again
LATEST = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                    reliability=ReliabilityPolicy.BEST_EFFORT)
PARAMETERS = (("url", "udpout:127.0.0.1:14550"), ("system_id", 1), ("component_id", 1),
              ("signing_key_file", ""), ("signing_passphrase", ""), ("tlog", ""),
              ("pad_latitude_deg", math.nan), ("pad_longitude_deg", math.nan),
              ("pad_ellipsoid_height_m", math.nan), ("pad_altitude_msl_m", math.nan),
              ("flight_computer", "/flight_computer"), ("vehicle", "/vehicle"),
              ("live_parameters", False), ("service_timeout_s", 10.0))
SITE_PARAMS = {"pad_latitude_deg": "gps.latitude_deg", "pad_longitude_deg": "gps.longitude_deg",
               "pad_ellipsoid_height_m": "gps.ellipsoid_height_m",
               "pad_altitude_msl_m": "atmosphere.launch_altitude_m"}


def _value(v: Any) -> Any:
    """An rcl_interfaces/ParameterValue as Python (None: not set)."""
    return {1: v.bool_value, 2: v.integer_value, 3: v.double_value}.get(v.type)


class MavlinkBridge(Node):
    """See the module docstring."""

    def __init__(self) -> None:
        super().__init__(launch.NODE)
        for name, default in PARAMETERS:
            self.declare_parameter(name, default)
        p = {name: self.get_parameter(name).value for name, _ in PARAMETERS}
        self.timeout_s = float(p["service_timeout_s"])
        key = self._key(p["signing_key_file"], p["signing_passphrase"])
        for name in ("system_id", "component_id"):
            if not 1 <= p[name] <= 255:
                raise ParameterError(name, p[name], "must be in [1, 255]")
        self.site_given = {k: float(p[k]) for k in SITE_PARAMS if not math.isnan(p[k])}
        site = self._site_from(None)
        url = p["url"]
        try:
            link = open_link(parse_url(url))
        except LinkError as exc:
            raise ParameterError("url", url, exc.why) from None
        config = SessionConfig(p["system_id"], p["component_id"], key, p["tlog"],
                               bool(p["live_parameters"]))
        self.session = Session(link, self, config)
        self.session.telemetry.site = site
        self.fc, self.vehicle = p["flight_computer"].rstrip("/"), p["vehicle"].rstrip("/")
        self.next_site = 0.0
        # calls in flight: [client, request, future (None: waiting for the server), deadline,
        # done, retry, sent at]
        self.pending: list[list[Any]] = []
        self.callers: dict[tuple[str, str], Any] = {}
        # Readers on a node no executor spins: taken when the loop wants them, never one
        # callback per message (a fast run publishes thousands of messages a second).
        # (not renamed by a process-wide ``__node:=`` remapping)
        self.readers = rclpy.create_node(f"{self.get_name()}_readers", context=self.context,
                                         start_parameter_services=False,
                                         use_global_arguments=False)
        self.clock_sub = self._reader(topics.CLOCK_TOPIC, LATEST)
        self.latest_subs = {t: self._reader(t, LATEST) for t in launch.LATEST_TOPICS}
        self.event_subs = {t: self._reader(t, qos.DATA) for t in launch.EVENT_TOPICS}
        self.next_data = 0.0
        self._discover()
        signing = "signed" if key else "unsigned"
        self.get_logger().info(f"MAVLink 2 on {link.spec.url} as system {config.system_id}, "
                               f"{signing}; tlog {config.tlog_base or 'off'}")

    def _key(self, key_file: str, passphrase: str) -> bytes | None:
        try:
            if key_file:
                return key_from_file(key_file)
            return key_from_passphrase(passphrase) if passphrase else None
        except SigningError as exc:
            name = "signing_key_file" if key_file else "signing_passphrase"
            raise ParameterError(name, key_file or "***", exc.why) from None

    def _reader(self, topic: str, profile: QoSProfile) -> Any:
        cls = message_class(topics.topic(topic).type) if topic != topics.CLOCK_TOPIC else \
            message_class("rosgraph_msgs/msg/Clock")
        return self.readers.create_subscription(cls, topic, lambda m: None, profile)

    # -- the site ---------------------------------------------------------------------------
    def _site_from(self, vehicle: dict[str, Any] | None) -> Site | None:
        """The pad: ``pad_*`` parameters given win, the rest from the vehicle's parameters
        (one it does not declare has the model's default); None while neither is known."""
        if len(self.site_given) < len(SITE_PARAMS) and vehicle is None:
            return None
        values = launch.site_parameters({"vehicle": {}})   # the models' defaults
        for name, ros_name in SITE_PARAMS.items():
            if vehicle and vehicle.get(ros_name) is not None:
                values[name] = float(vehicle[ros_name])
        values.update(self.site_given)
        return Site(values["pad_latitude_deg"], values["pad_longitude_deg"],
                    values["pad_ellipsoid_height_m"], values["pad_altitude_msl_m"])

    def _resolve_site(self, now: float) -> None:
        if self.session.telemetry.site is not None or now < self.next_site:
            return
        self.next_site = math.inf     # one request at a time

        def done(values: dict[str, Any] | None) -> None:
            self.next_site = time.monotonic() + SITE_RETRY_S
            if values is not None and self.session.telemetry.site is None:
                self.session.telemetry.site = self._site_from(values)

        self._get(self.vehicle, list(SITE_PARAMS.values()), done)

    # -- Host (io/mavlink_session.py) -------------------------------------------------------
    def _discover(self) -> None:
        """Every client now: discovering a server takes seconds on a loaded machine, which
        a client made at the first command would spend waiting."""
        from rcl_interfaces.srv import GetParameters, ListParameters, SetParameters
        from std_srvs.srv import Trigger

        for service in SERVICES:
            self._client(Trigger, service)
        for node in (self.fc, self.vehicle):
            self._client(ListParameters, f"{node}/list_parameters")
            self._client(GetParameters, f"{node}/get_parameters")
        self._client(SetParameters, f"{self.fc}/set_parameters")

    def _client(self, kind: Any, name: str) -> Any:
        key = (kind.__name__, name)
        if key not in self.callers:
            self.callers[key] = self.create_client(kind, name)
        return self.callers[key]

    def _call(self, kind: Any, name: str, request: Any, done: Callable[[Any], None],
              retry: bool = True) -> None:
        """Call a service without blocking; ``done(response or None)`` from the loop. A
        server not discovered yet is waited for until the deadline; an idempotent request
        (``retry``) is sent again every ``RETRY_S`` without an answer (a server that has
        not matched a new client's reply reader yet drops the reply)."""
        client = self._client(kind, name)
        self.pending.append([client, request, None, time.monotonic() + self.timeout_s, done,
                             retry, 0.0])

    def call_trigger(self, service: str, done: Callable[[bool | None, str], None]) -> None:
        """Host: a std_srvs/Trigger call."""
        from std_srvs.srv import Trigger

        def answered(response: Any) -> None:
            if response is None:
                done(None, f"no answer from {service}")
            else:
                done(bool(response.success), response.message)

        self._call(Trigger, service, Trigger.Request(), answered, retry=False)

    def _get(self, node: str, names: Sequence[str],
             done: Callable[[dict[str, Any] | None], None]) -> None:
        """``names`` of ``node``: those it does not declare are None. rclpy answers a
        GetParameters naming one undeclared parameter with no values at all, so the
        declared ones are listed first (ListParameters), then read."""
        from rcl_interfaces.srv import GetParameters, ListParameters

        def listed(response: Any) -> None:
            if response is None:
                done(None)
                return
            declared = [n for n in names if n in set(response.result.names)]
            if not declared:
                done(dict.fromkeys(names))
                return

            def answered(got: Any) -> None:
                if got is None or len(got.values) != len(declared):
                    done(None)
                    return
                out: dict[str, Any] = dict.fromkeys(names)
                out.update({n: _value(v) for n, v in zip(declared, got.values, strict=True)})
                done(out)

            self._call(GetParameters, f"{node}/get_parameters",
                       GetParameters.Request(names=declared), answered)

        prefixes = sorted({n.rpartition(".")[0] for n in names})
        self._call(ListParameters, f"{node}/list_parameters",
                   ListParameters.Request(prefixes=prefixes), listed)

    def read_fc_parameters(self, names: Sequence[str],
                       done: Callable[[dict[str, Any] | None], None]) -> None:
        """Host: the flight computer's parameters."""
        self._get(self.fc, names, done)

    def write_fc_parameter(self, name: str, value: bool | float,
                      done: Callable[[bool, str], None]) -> None:
        """Host: set one flight-computer parameter."""
        from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
        from rcl_interfaces.srv import SetParameters

        pv = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=value) \
            if isinstance(value, bool) else \
            ParameterValue(type=ParameterType.PARAMETER_DOUBLE, double_value=float(value))

        def answered(response: Any) -> None:
            if response is None or not response.results:
                done(False, f"no answer from {self.fc}")
            else:
                done(bool(response.results[0].successful), response.results[0].reason)

        self._call(SetParameters, f"{self.fc}/set_parameters",
                   SetParameters.Request(parameters=[Parameter(name=name, value=pv)]), answered)

    def _serve_pending(self, now: float) -> None:
        keep = []
        for call in self.pending:
            client, request, future, deadline, done, retry, sent = call
            if future is not None and future.done():
                done(future.result())
                continue
            if now > deadline:
                if future is not None:
                    future.cancel()
                what = "no answer" if future is not None else "no server"
                self.get_logger().warning(f"{client.srv_name}: {what} within "
                                          f"{self.timeout_s:g} s")
                done(None)
                continue
            resend = future is not None and retry and now - sent > RETRY_S
            if (future is None or resend) and client.service_is_ready():
                if future is not None:
                    future.cancel()
                call[2], call[6] = client.call_async(request), now
            keep.append(call)
        self.pending = keep

    # -- the loop ---------------------------------------------------------------------------
    def _take(self, now: float) -> None:
        session = self.session
        for topic, sub in self.event_subs.items():
            take_all(sub, partial(_event, session, topic))
        if now < self.next_data:
            return
        self.next_data = now + DATA_PERIOD_S
        last: list[Any] = []
        take_all(self.clock_sub, last.append)
        if last:
            session.clock(clock_ns(last[-1]))
        for topic, sub in self.latest_subs.items():
            last.clear()
            take_all(sub, last.append)
            if last:
                session.update(topic, from_ros(last[-1]))

    def loop(self, executor: Any) -> None:
        """Until SIGINT/SIGTERM: MAVLink in and out, the data, the service answers."""
        while True:
            raise_if_stopped()
            now = time.monotonic()
            self._take(now)
            self.session.poll(LOOP_WAIT_S)
            executor.spin_once(timeout_sec=0.0)
            self._serve_pending(time.monotonic())
            self._resolve_site(now)

    def close(self) -> None:
        """The last events, the counts, the tlogs."""
        for topic, sub in self.event_subs.items():
            take_all(sub, partial(_event, self.session, topic))
        c = self.session.counts
        files = ", ".join(str(p) for p in self.session.tlog_files()) or "none"
        self.get_logger().info(
            f"MAVLink: sent {c['sent']} messages, received {c['received']}; dropped "
            f"{c['unsigned']} unsigned, {c['bad_signature']} wrongly signed, {c['replayed']} "
            f"replayed, {c['malformed']} malformed; tlog: {files}")
        self.session.close()
        self.readers.destroy_node()


def _event(session: Session, topic: str, msg: Any) -> None:
    """One event message into the session."""
    session.event(topic, from_ros(msg))


def main() -> None:
    """Entry point ``mavlink_bridge``."""
    run(MavlinkBridge, lambda node, executor: node.loop(executor))


if __name__ == "__main__":
    main()
