"""MAVLink links: the URL forms the bridge accepts and the byte transports behind them.

URL forms (the names mavutil and MAVProxy use):

- ``udpout:HOST:PORT``: send to a ground station listening there (QGroundControl listens on
  UDP 14550: ``udpout:127.0.0.1:14550``, the default of ``--mavlink``); its replies come
  back to our socket, bound to loopback when HOST is a loopback address.
- ``udpin:[HOST:]PORT``: listen (HOST defaults to 127.0.0.1, loopback only); telemetry goes
  to every ground station heard within the last ``PEER_TIMEOUT_S``.
- ``tcpin:[HOST:]PORT``: TCP server (HOST defaults to 127.0.0.1); each accepted client is a
  connection of its own.
- ``tcp:HOST:PORT``: TCP client to a ground station's server; reconnects every
  ``RECONNECT_S`` after a failure.
- ``serial:DEVICE[:BAUD]``: a serial port or radio (pyserial; BAUD defaults to 57600).

A *connection* is one peer we talk to: each has an id, counted from 1, which the bridge
uses to name one .tlog per connection. Nothing here speaks MAVLink: frames are bytes.
Bad input raises :class:`LinkError` with one line naming the URL and what is allowed.
"""

from __future__ import annotations

import errno
import select
import socket
import time
from dataclasses import dataclass
from typing import Any

SCHEMES = ("udpout", "udpin", "tcpin", "tcp", "serial")
URL_FORMS = ("udpout:HOST:PORT", "udpin:[HOST:]PORT", "tcpin:[HOST:]PORT", "tcp:HOST:PORT",
             "serial:DEVICE[:BAUD]")
DEFAULT_URL = "udpout:127.0.0.1:14550"
LOOPBACK = "127.0.0.1"
DEFAULT_BAUD = 57600
PEER_TIMEOUT_S = 10.0      # a UDP ground station not heard for this long gets no telemetry
RECONNECT_S = 1.0          # tcp: wait between connection attempts
MAX_DATAGRAM = 65535
MAX_TCP_CLIENTS = 8
MAX_TCP_BACKLOG = 256 * 1024   # bytes queued for a slow TCP client before frames are dropped


class LinkError(ValueError):
    """A link URL that cannot be used (malformed, port in use, device missing)."""

    def __init__(self, url: str, why: str) -> None:
        self.url = url
        self.why = why
        super().__init__(f"MAVLink URL {url!r}: {why}")


@dataclass(frozen=True, slots=True)
class LinkSpec:
    """A parsed link URL."""

    scheme: str
    host: str = ""
    port: int = 0
    device: str = ""
    baud: int = DEFAULT_BAUD

    @property
    def url(self) -> str:
        """The URL in its canonical form."""
        if self.scheme == "serial":
            return f"serial:{self.device}:{self.baud}"
        return f"{self.scheme}:{self.host}:{self.port}"

    @property
    def listens(self) -> bool:
        """True for the forms that bind a local port of their own choosing."""
        return self.scheme in ("udpin", "tcpin")


def _bad(url: str, why: str) -> LinkError:
    return LinkError(url, f"{why} (forms: {', '.join(URL_FORMS)})")


def _port(url: str, text: str) -> int:
    if not text.isdigit() or not 1 <= int(text) <= 65535:
        raise _bad(url, f"port {text!r} must be an integer in [1, 65535]")
    return int(text)


def _host(url: str, text: str) -> str:
    """An IPv4 address for ``text`` (a literal or a name such as localhost)."""
    if not text:
        raise _bad(url, "missing host")
    try:
        return str(socket.getaddrinfo(text, None, socket.AF_INET)[0][4][0])
    except (socket.gaierror, UnicodeError):
        raise _bad(url, f"cannot resolve host {text!r}") from None


def parse_url(url: str) -> LinkSpec:
    """Parse and check a link URL (no socket is opened)."""
    scheme, sep, rest = url.strip().partition(":")
    if not sep or scheme not in SCHEMES:
        raise _bad(url, f"unknown scheme {scheme!r}")
    if scheme == "serial":
        device, _, baud = rest.partition(":")
        if not device:
            raise _bad(url, "missing serial device")
        if baud and (not baud.isdigit() or not 50 <= int(baud) <= 4_000_000):
            raise _bad(url, f"baud rate {baud!r} must be an integer in [50, 4000000]")
        return LinkSpec("serial", device=device, baud=int(baud) if baud else DEFAULT_BAUD)
    parts = rest.split(":")
    if len(parts) == 1 and scheme in ("udpin", "tcpin"):
        return LinkSpec(scheme, LOOPBACK, _port(url, parts[0]))
    if len(parts) != 2:
        raise _bad(url, "expected HOST:PORT")
    return LinkSpec(scheme, _host(url, parts[0]), _port(url, parts[1]))


def check_available(spec: LinkSpec) -> None:
    """Fail now (LinkError) if a listening link's port is taken or a device is missing."""
    if spec.listens:
        _bind(spec).close()
    elif spec.scheme == "serial":
        _open_serial(spec).close()


def _bind(spec: LinkSpec) -> socket.socket:
    kind = socket.SOCK_DGRAM if spec.scheme == "udpin" else socket.SOCK_STREAM
    sock = socket.socket(socket.AF_INET, kind)
    try:
        if kind == socket.SOCK_STREAM:   # only lets a port in TIME_WAIT be reused
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((spec.host, spec.port))
    except OSError as exc:
        sock.close()
        why = "port in use" if exc.errno == errno.EADDRINUSE else exc.strerror
        raise LinkError(spec.url, f"cannot bind {spec.host}:{spec.port}: {why}") from None
    return sock


def _open_serial(spec: LinkSpec) -> Any:
    try:
        import serial
    except ImportError:
        raise LinkError(spec.url, "serial links need pyserial (pip install pyserial)") from None
    try:
        return serial.Serial(spec.device, spec.baud, timeout=0, write_timeout=0)
    except (serial.SerialException, OSError, ValueError) as exc:
        raise LinkError(spec.url, f"cannot open {spec.device}: {exc}") from None


class Link:
    """Frames in and out over one transport; ``recv`` returns (connection id, bytes).

    ``datagrams``: each chunk ``recv`` returns holds whole frames (UDP), so a parser starts
    afresh with each; otherwise (TCP, serial) the bytes are a stream.
    """

    datagrams = False

    def __init__(self, spec: LinkSpec) -> None:
        self.spec = spec
        self.connections = 0          # ids handed out so far
        self.opened: list[int] = []   # ids opened since the last ``take_opened``
        self.closed: list[int] = []   # ids closed since the last ``take_closed``

    def _new_connection(self) -> int:
        self.connections += 1
        self.opened.append(self.connections)
        return self.connections

    def take_opened(self) -> list[int]:
        """Connection ids opened since the last call (the bridge opens a tlog for each)."""
        out, self.opened = self.opened, []
        return out

    def take_closed(self) -> list[int]:
        """Connection ids closed since the last call."""
        out, self.closed = self.closed, []
        return out

    def fileno_list(self) -> list[Any]:
        """What ``select`` waits on."""
        raise NotImplementedError

    def recv(self) -> list[tuple[int, bytes]]:
        """Everything readable now, without blocking."""
        raise NotImplementedError

    def send(self, data: bytes) -> list[int]:
        """Send ``data`` to every live connection; return their ids."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the transport."""
        raise NotImplementedError

    def wait(self, timeout_s: float) -> None:
        """Until something is readable or ``timeout_s`` passed."""
        fds = self.fileno_list()
        if not fds:
            time.sleep(timeout_s)
            return
        try:
            select.select(fds, [], [], timeout_s)
        except (OSError, ValueError):
            time.sleep(timeout_s)


class UdpLink(Link):
    """``udpout`` (one fixed peer) and ``udpin`` (peers learned from what they send)."""

    datagrams = True

    def __init__(self, spec: LinkSpec) -> None:
        super().__init__(spec)
        self.peers: dict[tuple[str, int], tuple[int, float]] = {}   # addr -> (id, heard)
        if spec.scheme == "udpin":
            self.sock = _bind(spec)
        else:
            self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            local = LOOPBACK if spec.host.startswith("127.") else ""
            self.sock.bind((local, 0))
            self.peers[(spec.host, spec.port)] = (self._new_connection(), float("inf"))
        self.sock.setblocking(False)

    def fileno_list(self) -> list[Any]:
        return [self.sock]

    def recv(self) -> list[tuple[int, bytes]]:
        out = []
        for _ in range(1000):   # bounded: a flood cannot hold the loop
            try:
                data, addr = self.sock.recvfrom(MAX_DATAGRAM)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:      # ICMP port unreachable of an earlier send, and the like
                continue
            if self.spec.scheme == "udpout":
                if addr != (self.spec.host, self.spec.port):
                    continue     # only the ground station we send to
                cid = self.peers[addr][0]
            else:
                known = self.peers.get(addr)
                cid = known[0] if known else self._new_connection()
                self.peers[addr] = (cid, time.monotonic())
            out.append((cid, data))
        return out

    def send(self, data: bytes) -> list[int]:
        now = time.monotonic()
        sent = []
        for addr, (cid, heard) in list(self.peers.items()):
            if now - heard > PEER_TIMEOUT_S:
                continue
            try:
                self.sock.sendto(data, addr)
            except OSError:      # nobody listening yet (udpout), buffer full: drop the frame
                continue
            sent.append(cid)
        return sent

    def close(self) -> None:
        self.sock.close()


class TcpLink(Link):
    """``tcpin`` (a server accepting clients) and ``tcp`` (a client that reconnects)."""

    def __init__(self, spec: LinkSpec) -> None:
        super().__init__(spec)
        self.clients: dict[int, socket.socket] = {}
        self.backlog: dict[int, bytes] = {}     # what a client's socket did not take yet
        self.server: socket.socket | None = None
        self.next_attempt = 0.0
        if spec.scheme == "tcpin":
            self.server = _bind(spec)
            self.server.listen(MAX_TCP_CLIENTS)
            self.server.setblocking(False)

    def _connect(self) -> None:
        now = time.monotonic()
        if self.clients or now < self.next_attempt:
            return
        self.next_attempt = now + RECONNECT_S
        sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        sock.settimeout(0.2)
        try:
            sock.connect((self.spec.host, self.spec.port))
        except OSError:
            sock.close()
            return
        self._add(sock)

    def _add(self, sock: socket.socket) -> None:
        sock.setblocking(False)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        cid = self._new_connection()
        self.clients[cid] = sock
        self.backlog[cid] = b""

    def fileno_list(self) -> list[Any]:
        return [*([self.server] if self.server else []), *self.clients.values()]

    def recv(self) -> list[tuple[int, bytes]]:
        if self.server is not None:
            while len(self.clients) < MAX_TCP_CLIENTS:
                try:
                    sock, _ = self.server.accept()
                except (BlockingIOError, InterruptedError):
                    break
                self._add(sock)
        else:
            self._connect()
        out = []
        for cid, sock in list(self.clients.items()):
            try:
                data = sock.recv(MAX_DATAGRAM)
            except (BlockingIOError, InterruptedError):
                continue
            except OSError:
                data = b""
            if not data:        # closed by the peer
                self._drop(cid)
                continue
            out.append((cid, data))
        return out

    def _drop(self, cid: int) -> None:
        self.backlog.pop(cid, None)
        sock = self.clients.pop(cid, None)
        if sock is not None:
            sock.close()
            self.closed.append(cid)

    def send(self, data: bytes) -> list[int]:
        sent = []
        for cid, sock in list(self.clients.items()):
            pending = self.backlog[cid]
            if len(pending) + len(data) > MAX_TCP_BACKLOG:
                continue             # a client that does not read loses whole frames
            pending += data
            try:
                pending = pending[sock.send(pending):]
            except (BlockingIOError, InterruptedError):
                pass
            except OSError:
                self._drop(cid)
                continue
            self.backlog[cid] = pending
            sent.append(cid)
        return sent

    def close(self) -> None:
        for cid in list(self.clients):
            self._drop(cid)
        if self.server is not None:
            self.server.close()


class SerialLink(Link):
    """``serial``: one connection for the life of the port."""

    def __init__(self, spec: LinkSpec) -> None:
        super().__init__(spec)
        self.port = _open_serial(spec)
        self.cid = self._new_connection()

    def fileno_list(self) -> list[Any]:
        return [self.port.fileno()]

    def recv(self) -> list[tuple[int, bytes]]:
        data = self.port.read(4096)
        return [(self.cid, bytes(data))] if data else []

    def send(self, data: bytes) -> list[int]:
        try:
            self.port.write(data)
        except Exception:  # noqa: BLE001 - pyserial's write timeout: the frame is lost
            return []
        return [self.cid]

    def close(self) -> None:
        self.port.close()


def open_link(spec: LinkSpec) -> Link:
    """The transport of ``spec`` (LinkError if it cannot be opened)."""
    if spec.scheme in ("udpin", "udpout"):
        return UdpLink(spec)
    if spec.scheme in ("tcpin", "tcp"):
        return TcpLink(spec)
    return SerialLink(spec)
