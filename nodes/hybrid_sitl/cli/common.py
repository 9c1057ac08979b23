"""Helpers shared by the commands: where runs land, how a summary prints."""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from hybrid_sitl.components.flight_events import detail_words

REPO = Path(__file__).resolve().parents[3]


def default_bag(scenario: Path) -> Path:
    """``bags/<scenario>_<date>-<time>`` (with a suffix if that exists)."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    base = REPO / "bags" / f"{scenario.stem}_{stamp}"
    path, i = base, 1
    while path.exists():
        path, i = Path(f"{base}_{i}"), i + 1
    return path


def fmt(value: Any) -> str:
    """A summary value as printed."""
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def print_summary(summary: dict[str, Any]) -> None:
    """The summary table, the events and where the bag and report went."""
    skip = {"events", "parachute_deployments"}
    width = max(len(k) for k in summary)
    print("\n== summary " + "=" * 50)
    for key, value in summary.items():
        if key not in skip:
            print(f"  {key:<{width}}  {fmt(value)}")
    if summary.get("events"):
        print("  flight computer events (what it detected; altitude: truth, above the pad):")
        for ev in summary["events"]:
            alt = ev.get("altitude_m") or 0.0
            words = detail_words(ev.get("detail", ""))
            print(f"    {ev['time_s']:9.3f} s  {ev['name']:<20} {alt:9.1f} m  {words}".rstrip())
    for key in ("bag", "report"):
        if key in summary:
            print(f"{key}: {summary[key]}")


def progress_printer() -> Any:
    """A callable showing ``sim t`` and the real-time factor on a terminal (None: clear)."""
    tty = sys.stdout.isatty()
    wall0 = time.perf_counter()

    def show(t_s: float | None) -> None:
        if not tty:
            return
        if t_s is None:
            sys.stdout.write("\r\033[K")
        else:
            rtf = t_s / max(time.perf_counter() - wall0, 1e-9)
            sys.stdout.write(f"\r  sim t = {t_s:8.2f} s   real-time factor {rtf:.1f}x\033[K")
        sys.stdout.flush()
    return show


# -- MAVLink options (run and replay) ------------------------------------------------------
def add_mavlink_signing(parser: Any) -> None:
    """``--mavlink-key FILE | --mavlink-passphrase TEXT`` on a command with ``--mavlink``."""
    key = parser.add_mutually_exclusive_group()
    key.add_argument("--mavlink-key", type=Path, metavar="FILE",
                     help="sign MAVLink with this 32-byte key; unsigned commands are dropped")
    key.add_argument("--mavlink-passphrase", metavar="TEXT",
                     help="sign MAVLink with sha256(TEXT), as MAVProxy's 'signing key TEXT'")


def mavlink_key(args: Any) -> bytes | None:
    """Check ``--mavlink`` and its signing options before anything starts (a bad URL, a
    port in use, a bad key: ScenarioError, one line); the signing key, or None. Signing
    options without ``--mavlink`` are an error; no ``--mavlink``: None."""
    from hybrid_sitl.params import ScenarioError

    if args.mavlink is None:
        if args.mavlink_key is not None or args.mavlink_passphrase is not None:
            raise ScenarioError("--mavlink-key/--mavlink-passphrase: need --mavlink")
        return None
    from hybrid_sitl.io.mavlink_launch import check_options
    from hybrid_sitl.io.mavlink_link import LinkError
    from hybrid_sitl.io.mavlink_signing import SigningError

    try:
        return check_options(args.mavlink, args.mavlink_key, args.mavlink_passphrase)
    except (LinkError, SigningError) as exc:
        raise ScenarioError(str(exc)) from None
