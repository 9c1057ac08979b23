"""Link URLs and transports, on loopback."""

from __future__ import annotations

import socket
import time

import pytest

from hybrid_sitl.io.mavlink_link import (
    LinkError,
    LinkSpec,
    check_available,
    open_link,
    parse_url,
)


def free_port(kind: int = socket.SOCK_DGRAM) -> int:
    with socket.socket(socket.AF_INET, kind) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.mark.parametrize(("url", "spec"), [
    ("udpout:127.0.0.1:14550", LinkSpec("udpout", "127.0.0.1", 14550)),
    ("udpout:localhost:14550", LinkSpec("udpout", "127.0.0.1", 14550)),
    ("udpin:14550", LinkSpec("udpin", "127.0.0.1", 14550)),          # loopback by default
    ("udpin:0.0.0.0:14550", LinkSpec("udpin", "0.0.0.0", 14550)),
    ("tcpin:5760", LinkSpec("tcpin", "127.0.0.1", 5760)),
    ("tcp:127.0.0.1:5760", LinkSpec("tcp", "127.0.0.1", 5760)),
    ("serial:/dev/ttyUSB0", LinkSpec("serial", device="/dev/ttyUSB0", baud=57600)),
    ("serial:/dev/ttyACM0:115200", LinkSpec("serial", device="/dev/ttyACM0", baud=115200)),
])
def test_good_urls(url: str, spec: LinkSpec) -> None:
    assert parse_url(url) == spec


@pytest.mark.parametrize(("url", "why"), [
    ("bogus:1:2", "unknown scheme 'bogus'"), ("14550", "unknown scheme"),
    ("udpout:127.0.0.1", "expected HOST:PORT"), ("udpout:127.0.0.1:0", "port '0'"),
    ("udpout:127.0.0.1:70000", "port '70000'"), ("udpin:abc", "port 'abc'"),
    ("tcp:5760", "expected HOST:PORT"), ("udpout:no.such.host.invalid:1", "cannot resolve"),
    ("serial:", "missing serial device"), ("serial:/dev/x:fast", "baud rate 'fast'"),
])
def test_bad_urls_name_the_url_and_the_forms(url: str, why: str) -> None:
    with pytest.raises(LinkError) as err:
        parse_url(url)
    text = str(err.value)
    assert why in text and repr(url) in text and "udpout:HOST:PORT" in text
    assert "\n" not in text


@pytest.mark.parametrize("scheme", ["udpin", "tcpin"])
def test_port_in_use(scheme: str) -> None:
    kind = socket.SOCK_DGRAM if scheme == "udpin" else socket.SOCK_STREAM
    with socket.socket(socket.AF_INET, kind) as other:
        other.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)   # as mavutil does
        other.bind(("127.0.0.1", 0))
        if kind == socket.SOCK_STREAM:
            other.listen(1)
        port = other.getsockname()[1]
        with pytest.raises(LinkError, match="port in use"):
            check_available(parse_url(f"{scheme}:{port}"))


def test_serial_device_missing() -> None:
    with pytest.raises(LinkError, match="cannot open /dev/nonexistent-tty"):
        check_available(parse_url("serial:/dev/nonexistent-tty"))


def recv_until(link, n: int = 1, timeout_s: float = 2.0) -> list[tuple[int, bytes]]:
    out: list[tuple[int, bytes]] = []
    deadline = time.monotonic() + timeout_s
    while len(out) < n and time.monotonic() < deadline:
        link.wait(0.05)
        out += link.recv()
    return out


def test_udpin_learns_peers_and_answers_them() -> None:
    port = free_port()
    link = open_link(parse_url(f"udpin:{port}"))
    a, b = (socket.socket(socket.AF_INET, socket.SOCK_DGRAM) for _ in range(2))
    try:
        assert link.send(b"x") == []                      # nobody heard yet
        a.sendto(b"from a", ("127.0.0.1", port))
        b.sendto(b"from b", ("127.0.0.1", port))
        got = recv_until(link, 2)
        assert sorted(d for _, d in got) == [b"from a", b"from b"]
        assert link.take_opened() == [1, 2]
        assert sorted(link.send(b"hello")) == [1, 2]
        a.settimeout(2.0)
        assert a.recv(100) == b"hello"
    finally:
        a.close()
        b.close()
        link.close()


def test_tcpin_a_connection_per_client() -> None:
    port = free_port(socket.SOCK_STREAM)
    link = open_link(parse_url(f"tcpin:{port}"))
    try:
        for expected in (1, 2):
            with socket.create_connection(("127.0.0.1", port), timeout=2.0) as c:
                c.sendall(b"abc")
                assert recv_until(link) == [(expected, b"abc")]
                assert link.send(b"xyz") == [expected]
                assert c.recv(3) == b"xyz"
            recv_until(link, timeout_s=0.3)               # notices the close
            assert link.take_closed() == [expected]
    finally:
        link.close()


def test_tcp_client_connects_to_a_server() -> None:
    server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    server.bind(("127.0.0.1", 0))
    server.listen(1)
    link = open_link(parse_url(f"tcp:127.0.0.1:{server.getsockname()[1]}"))
    try:
        link.recv()                                       # first attempt connects
        conn, _ = server.accept()
        assert link.send(b"ping") == [1]
        conn.settimeout(2.0)
        assert conn.recv(4) == b"ping"
        conn.sendall(b"pong")
        assert recv_until(link) == [(1, b"pong")]
        conn.close()
    finally:
        link.close()
        server.close()
