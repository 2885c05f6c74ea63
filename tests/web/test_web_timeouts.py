"""Read timeouts against a real server (``jointride serve`` in a subprocess, raw sockets).

A client that sends part of its headers, or trickles its body, is answered 408 and
closed within the stated timeout (``--read-timeout 1``), not held open forever.
"""

import json
import os
import socket
import subprocess
import sys
import time

import pytest

TIMEOUT = 1.0  # --read-timeout [s]
#: Allowance for a loaded machine (2 cores shared): the close may come this much late. [s]
SLACK = 4.0


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    port = free_port()
    proc = subprocess.Popen([sys.executable, "-m", "jointride.cli", "serve", "--port",
                             str(port), "--read-timeout", str(TIMEOUT), "--long-workers", "0"],
                            env=os.environ.copy())
    deadline = time.monotonic() + 60
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1).close()
            break
        except OSError:
            if time.monotonic() > deadline or proc.poll() is not None:
                proc.kill()
                raise RuntimeError("the server did not start") from None
            time.sleep(0.1)
    yield port
    proc.terminate()
    proc.wait(timeout=30)


@pytest.fixture()
def connect(server):
    """Open sockets to the server, closed after the test."""
    opened = []

    def open_one():
        sock = socket.create_connection(("127.0.0.1", server))
        opened.append(sock)
        return sock

    yield open_one
    for sock in opened:
        sock.close()


def read_until_closed(sock, limit):
    """Everything the server sends until it closes, and when it closed. [s]"""
    sock.settimeout(limit)
    data = b""
    while True:
        chunk = sock.recv(4096)
        if not chunk:
            return data, time.monotonic()
        data += chunk


def status_and_body(data):
    head, _, body = data.partition(b"\r\n\r\n")
    return int(head.split(b" ", 2)[1]), json.loads(body)


def test_partial_header_is_closed_within_the_timeout(connect):
    sock = connect()
    t0 = time.monotonic()
    sock.sendall(b"GET /api/joint HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
    data, closed = read_until_closed(sock, TIMEOUT + SLACK)
    assert TIMEOUT * 0.9 <= closed - t0 <= TIMEOUT + SLACK
    status, body = status_and_body(data)
    assert status == 408 and body["field"] == "headers"
    assert "\n" not in body["detail"] and "1 s" in body["detail"]


def test_connection_sending_nothing_is_closed(connect):
    sock = connect()
    t0 = time.monotonic()
    data, closed = read_until_closed(sock, TIMEOUT + SLACK)
    assert closed - t0 <= TIMEOUT + SLACK and data.startswith(b"HTTP/1.1 408 ")


def test_header_trickled_byte_by_byte_is_closed(connect):
    """Each byte resets no clock: the deadline is for the whole of the headers."""
    sock = connect()
    request = b"GET /api/joint HTTP/1.1\r\nHost: 127.0.0.1\r\n" + b"X-A: b\r\n" * 100
    t0 = time.monotonic()
    sock.settimeout(TIMEOUT + SLACK)
    closed = None
    for byte in request:
        try:
            sock.sendall(bytes([byte]))
        except OSError:
            closed = time.monotonic()
            break
        time.sleep(0.05)
        if time.monotonic() - t0 > TIMEOUT + SLACK:
            break
    if closed is None:
        _, closed = read_until_closed(sock, TIMEOUT + SLACK)
    assert closed - t0 <= TIMEOUT + SLACK


def test_trickled_body_gets_408(connect):
    sock = connect()
    sock.sendall(b"POST /api/profiles HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                 b"Content-Type: multipart/form-data; boundary=xyz\r\n"
                 b"Content-Length: 100000\r\n\r\n")
    t0 = time.monotonic()
    sock.settimeout(0.2)
    data = b""
    while time.monotonic() - t0 < TIMEOUT + SLACK:
        try:
            sock.sendall(b"x")
            chunk = sock.recv(4096)
        except TimeoutError:
            continue
        except OSError:
            break
        if not chunk:
            break
        data += chunk
    assert data, "no answer to a trickled body"
    status, body = status_and_body(data)
    assert status == 408 and body["field"] == "body" and "\n" not in body["detail"]


def test_slow_but_timely_request_is_answered(connect):
    """Headers in two parts, within the timeout; then a second request on the connection."""
    sock = connect()
    sock.settimeout(60)
    for _ in range(2):
        sock.sendall(b"GET /api/joint?no_time_domain=true HTTP/1.1\r\n")
        time.sleep(TIMEOUT / 4)
        sock.sendall(b"Host: 127.0.0.1\r\n\r\n")
        data = b""
        while b"\r\n\r\n" not in data:
            data += sock.recv(4096)
        head, _, body = data.partition(b"\r\n\r\n")
        length = int(next(line.split(b":")[1] for line in head.split(b"\r\n")
                          if line.lower().startswith(b"content-length")))
        while len(body) < length:
            body += sock.recv(4096)
        assert head.startswith(b"HTTP/1.1 200 ") and json.loads(body)["fault_mm"] == 0.0
