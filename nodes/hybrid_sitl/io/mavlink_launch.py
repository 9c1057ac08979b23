"""Starting the MAVLink bridge next to a graph: its command line, the pad's site from a
scenario, and the readers the container must see before tick 0.

Used by the launcher (``hybrid-sitl run --mavlink``) and meant for ``hybrid-sitl replay BAG
--mavlink URL``: the bridge works from ``/clock`` and the topics alone
(:data:`BRIDGE_TOPICS`), so a bag played back drives it as a live run does. Replay checks
the options first (:func:`check_options`: one line, exit 2), then starts
``bridge_command(url, tlog=f"{BAG}.replay", scenario=yaml.safe_load(text))`` as one more
process, ``text`` being the bag's ``custom_data[io.bags.metadata.SCENARIO_YAML]`` (the
tlog is then ``BAG.replay.tlog``: the run's own ``BAG.tlog`` stays as it was), with
:func:`write_key` for a signing key, and stops it with SIGINT after the player. Commands
and parameters have no flight computer to reach in a replay: they are answered FAILED and
"unavailable".
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hybrid_sitl import topics
from hybrid_sitl.io.mavlink_link import check_available, parse_url
from hybrid_sitl.io.mavlink_signing import key_from_file, key_from_passphrase
from hybrid_sitl.models.atmosphere import AtmosphereParams
from hybrid_sitl.models.sensors import GpsParams

NODE = "mavlink_bridge"
MODULE = "hybrid_sitl.nodes.mavlink_bridge"
LATEST_TOPICS = (topics.ODOM, topics.ENVIRONMENT, topics.IMU, topics.BARO, topics.GPS,
                 topics.MOTOR_STATE, topics.FC_STATE)
EVENT_TOPICS = (topics.FC_EVENTS, topics.SIM_EVENTS)
BRIDGE_TOPICS = LATEST_TOPICS + EVENT_TOPICS   # what the bridge subscribes, besides /clock


def site_parameters(scenario: Mapping[str, Any]) -> dict[str, float]:
    """The bridge's ``pad_*`` parameters from a scenario's ``vehicle`` section (its
    ``gps`` and ``atmosphere`` groups, or their defaults); {} without a vehicle. The
    scenario as loaded (``Scenario.data``) or as the file reads (``ros__parameters``
    under each node, e.g. ``yaml.safe_load`` of a bag's ``scenario_yaml``)."""
    vehicle = scenario.get("vehicle")
    if isinstance(vehicle, Mapping) and "ros__parameters" in vehicle:
        vehicle = vehicle["ros__parameters"]
    if not isinstance(vehicle, Mapping):
        return {}
    gps = vehicle.get("gps") or {}
    atmosphere = vehicle.get("atmosphere") or {}
    g, a = GpsParams(), AtmosphereParams()
    return {"pad_latitude_deg": float(gps.get("latitude_deg", g.latitude_deg)),
            "pad_longitude_deg": float(gps.get("longitude_deg", g.longitude_deg)),
            "pad_ellipsoid_height_m": float(gps.get("ellipsoid_height_m", g.ellipsoid_height_m)),
            "pad_altitude_msl_m": float(atmosphere.get("launch_altitude_m",
                                                       a.launch_altitude_m))}


def check_options(url: str, key_file: str | None = None,
                  passphrase: str | None = None) -> bytes | None:
    """Check a URL (and that a listening port is free) and the signing key before anything
    starts; return the key. LinkError / SigningError name what is wrong."""
    check_available(parse_url(url))
    if key_file:
        return key_from_file(key_file)
    if passphrase is not None:
        return key_from_passphrase(passphrase)
    return None


def write_key(key: bytes, directory: Path) -> Path:
    """The key in a file only we can read (a passphrase never goes on a command line)."""
    path = directory / "mavlink.key"
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
    with os.fdopen(fd, "wb") as fh:
        fh.write(key)
    return path


def bridge_command(url: str, *, tlog: str | Path = "", scenario: Mapping[str, Any] | None = None,
                   key_file: str | Path = "", extra: Mapping[str, Any] | None = None
                   ) -> list[str]:
    """``python -m hybrid_sitl.nodes.mavlink_bridge --ros-args -p ...`` for one bridge.

    ``tlog``: the .tlog base path (the run's bag path: ``BAG.tlog``, ``BAG.2.tlog``, ...).
    Values go through JSON, which ROS reads as YAML: a path stays a string, a float a
    double.
    """
    values: dict[str, Any] = {"url": url, "tlog": str(tlog)}
    if scenario is not None:
        values.update(site_parameters(scenario))
    if key_file:
        values["signing_key_file"] = str(key_file)
    values.update(extra or {})
    cmd = [sys.executable, "-m", MODULE, "--ros-args", "-r", f"__node:={NODE}"]
    for name, value in values.items():
        cmd += ["-p", f"{name}:={json.dumps(value)}"]
    return cmd


def add_bridge_readers(graph: dict[str, Any]) -> None:
    """Count the bridge among the readers the container waits for before tick 0, on the
    topics its hosted nodes publish (so the ground station sees the run from t = 0)."""
    spec = graph.get("container", {})
    hosted = spec.get("nodes", ())
    published = {t for n in hosted for t in graph["nodes"][n]["publishes"]}
    outside = spec.setdefault("outside_readers", {})
    for t in BRIDGE_TOPICS:
        if t in published:
            outside[t] = outside.get(t, 0) + 1


def key_digest(key: bytes) -> str:
    """A short, safe-to-print fingerprint of a key (never the key)."""
    return hashlib.sha256(b"fingerprint:" + key).hexdigest()[:8]
