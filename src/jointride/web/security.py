"""What keeps one request from knocking the browser app over, or another site from using it.

* :func:`check_sweep_budget` -- the per-request CPU budget of ``/api/sweep``: the
  time-domain simulations of all its rows together may run at most
  :data:`jointride.budget.WEB_MAX_SIMULATED_SAMPLES` samples (about a second).
* :class:`GuardMiddleware` -- every response carries a Content-Security-Policy that
  forbids inline script (:data:`CSP`); a request whose ``Host`` is not one the
  server was started for (DNS rebinding) gets 421 (misdirected request), a POST
  whose ``Origin`` is another site gets 403 (a cross-site form post); a POST with no
  ``Origin`` (curl, scripts) is accepted.
* :func:`allowed_hosts` -- the ``Host`` names of ``jointride serve --host``.
* :func:`header_deadline_protocol` and :class:`BodyDeadlineMiddleware` -- read timeouts: a
  request's line and headers must arrive within :data:`READ_TIMEOUT_S` of the connection
  (or of the previous answer), else 408 and the connection is closed; its body must keep
  up an average of :data:`BODY_MIN_RATE` bytes a second after that grace, else 408.
  uvicorn's ``timeout_keep_alive`` covers only an idle connection between requests, and
  ``h11_max_incomplete_event_size`` only the size of the headers, not their pace.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterable
from typing import Any

#: Seconds a request's line and headers may take to arrive, and the grace of its body. [s]
READ_TIMEOUT_S = 10.0
#: Least average pace of a request body after the grace :data:`READ_TIMEOUT_S`: a 500 MB
#: upload may take 14 h, a body trickled a byte a second is closed after about 10 s. [bytes/s]
BODY_MIN_RATE = 10_000.0


def _one_line(status: int, reason: str, detail: str, field: str) -> bytes:
    """A complete HTTP/1.1 answer with a one-line JSON body, closing the connection."""
    body = json.dumps({"detail": detail, "field": field}).encode()
    return (f"HTTP/1.1 {status} {reason}\r\ncontent-type: application/json\r\n"
            f"content-length: {len(body)}\r\nconnection: close\r\n\r\n").encode() + body


def header_deadline_protocol(timeout: float = READ_TIMEOUT_S) -> type:
    """uvicorn's h11 protocol with a deadline for each request's line and headers.

    The clock starts when the connection opens and again when an answer has been sent
    (a keep-alive connection's next request); when the headers are not complete by
    ``timeout``, the server answers 408 and closes the connection.  Pass the class as
    ``uvicorn.run(..., http=...)``.

    Parameters
    ----------
    timeout : float
        Seconds the request line and headers may take (> 0). [s]

    Returns
    -------
    type
        A subclass of ``uvicorn.protocols.http.h11_impl.H11Protocol``.

    Raises
    ------
    jointride.errors.InputError
        For a timeout that is not a positive number of seconds.
    """
    from uvicorn.protocols.http.h11_impl import H11Protocol

    if not (isinstance(timeout, int | float) and 0 < timeout < 1e6):
        from ..errors import InputError

        raise InputError(f"timeout={timeout!r}: expected seconds > 0 for the request headers")
    message = _one_line(408, "Request Timeout", f"request headers not complete within "
                        f"{timeout:g} s (jointride serve --read-timeout)", "headers")

    class HeaderDeadlineProtocol(H11Protocol):  # type: ignore[misc]
        """H11Protocol whose requests must send their headers within ``timeout``."""

        header_timeout = float(timeout)
        _header_timer: Any = None
        _armed_scope: Any = None

        def _arm(self) -> None:
            self._disarm()
            self._armed_scope = self.scope
            self._header_timer = self.loop.call_later(self.header_timeout, self._expired)

        def _disarm(self) -> None:
            if self._header_timer is not None:
                self._header_timer.cancel()
                self._header_timer = None

        def _expired(self) -> None:
            self._header_timer = None
            if not self.transport.is_closing():
                self.transport.write(message)
                self.transport.close()

        def connection_made(self, transport: Any) -> None:
            super().connection_made(transport)
            self._arm()

        def connection_lost(self, exc: Exception | None) -> None:
            self._disarm()
            super().connection_lost(exc)

        def handle_events(self) -> None:
            super().handle_events()
            if self.scope is not self._armed_scope:  # a request's headers are in
                self._disarm()

        def on_response_complete(self) -> None:
            self._arm()  # before the next request's events are handled (pipelining)
            super().on_response_complete()

    return HeaderDeadlineProtocol


class BodyTimeout(Exception):
    """A request body that did not keep up the pace of :class:`BodyDeadlineMiddleware`.

    Parameters
    ----------
    received : int
        Bytes received when it was given up. [bytes]
    """

    def __init__(self, received: int) -> None:
        super().__init__(received)
        self.received = received


class BodyDeadlineMiddleware:
    """ASGI middleware: a request body must arrive at a least average pace, else 408.

    The body's deadline is ``start + grace + received / min_rate``: after the grace it
    must average ``min_rate`` bytes a second.  When a body chunk is late, the app's read
    is stopped and, if no answer has started, 408 with one line is sent and the
    connection closed.

    Parameters
    ----------
    app : ASGI application
        The app.
    grace : float
        Seconds before the pace counts (:data:`READ_TIMEOUT_S`). [s]
    min_rate : float
        Least average pace after the grace (:data:`BODY_MIN_RATE`). [bytes/s]
    clock : callable, optional
        Monotonic clock [s] (tests pass their own).
    """

    def __init__(self, app: Any, grace: float = READ_TIMEOUT_S,
                 min_rate: float = BODY_MIN_RATE, clock: Any = None) -> None:
        self.app = app
        self.grace = float(grace)
        self.min_rate = float(min_rate)
        self.clock = clock or time.monotonic

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        import asyncio

        start = self.clock()
        state = {"received": 0, "started": False, "done": False}

        async def timed_receive() -> Any:
            if state["done"] or state["started"]:  # the body is in: a wait for disconnect
                return await receive()
            left = start + self.grace + state["received"] / self.min_rate - self.clock()
            try:
                message = await asyncio.wait_for(receive(), timeout=max(left, 0.001))
            except TimeoutError:
                raise BodyTimeout(state["received"]) from None
            state["received"] += len(message.get("body", b""))
            state["done"] = not message.get("more_body", False)
            return message

        async def watched_send(message: Any) -> None:
            if message["type"] == "http.response.start":
                state["started"] = True
            await send(message)

        try:
            await self.app(scope, timed_receive, watched_send)
        except BodyTimeout as exc:
            if state["started"]:
                raise
            body = json.dumps({"detail": f"request body too slow: {exc.received} bytes in "
                               f"{self.clock() - start:.0f} s (at least {self.min_rate:g} "
                               f"bytes/s after {self.grace:g} s)", "field": "body"}).encode()
            await send({"type": "http.response.start", "status": 408,
                        "headers": [(b"content-type", b"application/json"),
                                    (b"content-length", str(len(body)).encode()),
                                    (b"connection", b"close")]})
            await send({"type": "http.response.body", "body": body})

#: Content-Security-Policy of every response: scripts from the app's own files only (no
#: inline script, no inline event handler), no plugins, no framing by another site. The
#: plotly.js bundle compiles some functions at run time (``new Function``), hence
#: ``'unsafe-eval'``: it lets the app's own scripts evaluate strings, never markup put in
#: the page run. Plotly draws into ``style`` attributes, hence ``style-src
#: 'unsafe-inline'`` (styles run no code).
CSP = ("default-src 'self'; script-src 'self' 'unsafe-eval'; "
       "style-src 'self' 'unsafe-inline'; "
       "img-src 'self' data: blob:; object-src 'none'; base-uri 'none'; "
       "frame-ancestors 'none'; form-action 'self'")


def check_sweep_budget(parameter: str, params: dict[str, Any]) -> int:
    """Samples the time-domain rows of a sweep would simulate, refused above the web budget.

    Parameters
    ----------
    parameter : str
        The swept parameter (``fault``, ``slab-length``, ...).
    params : dict
        ``jointride sweep``'s options as click parsed them (SI).

    Returns
    -------
    int
        Samples simulated (0 without ``time_domain``). [-]

    Raises
    ------
    jointride.errors.InputError
        ``values=...: would create ... samples ...`` naming the limit and how many
        values fit, before anything runs.
    """
    from ..budget import WEB_MAX_SIMULATED_SAMPLES, check_count
    from ..model.joints import steady_state_samples
    from ..model.records import SWEEP_KINDS, SWEEP_RANGES, parse_values

    if not params.get("time_domain"):
        return 0
    key = parameter.replace("-", "_")  # the library's names of the swept parameters
    values = parse_values(params["values_text"], SWEEP_KINDS[key], "--values",
                          SWEEP_RANGES[key])
    width = params.get("joint_width") or 0.01
    slab = params.get("slab_length") or 4.5
    if parameter == "slab-length":
        periods = [v + width for v in values]
    elif parameter == "joint-width":
        periods = [slab + v for v in values]
    else:
        periods = [slab + width] * len(values)
    total = sum(steady_state_samples(p) for p in periods)
    per_row = total / max(1, len(values))
    check_count("values", f"{len(values)} values with time_domain", total,
                WEB_MAX_SIMULATED_SAMPLES, "samples of time-domain simulation in one request",
                f"give at most {int(WEB_MAX_SIMULATED_SAMPLES // per_row)} values, or leave "
                "time_domain off (the command line has no such limit)")
    return total


def allowed_hosts(host: str, port: int | None = None, extra: Iterable[str] = ()) -> list[str]:
    """The ``Host`` header values a server started on ``host`` answers to.

    ``127.0.0.1``, ``localhost`` and ``[::1]`` for a loopback address, the address
    itself otherwise (``0.0.0.0`` or ``::`` answer to any host: the user chose to
    serve the network), plus ``extra`` (``jointride serve --allow-host``).

    Parameters
    ----------
    host : str
        The address the server listens on.
    port : int, optional
        Its port; a ``Host`` may carry it or not.
    extra : iterable of str
        Further host names (a name the machine is reached by).

    Returns
    -------
    list of str
        Lower-case names without port; ``["*"]`` for any.

    Examples
    --------
    >>> allowed_hosts("127.0.0.1")
    ['127.0.0.1', 'localhost', '[::1]', '::1']
    >>> allowed_hosts("0.0.0.0")
    ['*']
    """
    h = host.strip().lower()
    if h in ("0.0.0.0", "::", "[::]", "*"):
        return ["*"]
    names = [h]
    if h in ("127.0.0.1", "localhost", "::1", "[::1]"):
        names = ["127.0.0.1", "localhost", "[::1]", "::1"]
    names += [e.strip().lower() for e in extra if e.strip()]
    return list(dict.fromkeys(names))


def _host_name(value: str) -> str:
    """The host of a ``Host`` header or an origin's authority, without port, lower case."""
    v = value.strip().lower()
    if v.startswith("["):  # [::1]:8050
        return v[: v.find("]") + 1] if "]" in v else v
    return v.rsplit(":", 1)[0] if v.count(":") == 1 else v


class GuardMiddleware:
    """ASGI middleware: Host allow-list, same-origin POSTs, security headers on every answer.

    Parameters
    ----------
    app : ASGI application
        The app guarded.
    hosts : list of str
        Allowed ``Host`` names (:func:`allowed_hosts`); ``["*"]`` allows any.
    """

    def __init__(self, app: Any, hosts: list[str]) -> None:
        self.app = app
        self.hosts = [h.lower() for h in hosts]

    async def _refuse(self, send: Any, status: int, detail: str, field: str) -> None:
        import json

        body = json.dumps({"detail": detail, "field": field}).encode()
        await send({"type": "http.response.start", "status": status,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(body)).encode()),
                                *self._security_headers()]})
        await send({"type": "http.response.body", "body": body})

    @staticmethod
    def _security_headers() -> list[tuple[bytes, bytes]]:
        return [(b"content-security-policy", CSP.encode()),
                (b"x-content-type-options", b"nosniff"),
                (b"referrer-policy", b"same-origin"),
                (b"x-frame-options", b"DENY")]

    async def __call__(self, scope: Any, receive: Any, send: Any) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1")
                   for k, v in scope.get("headers", [])}
        host = _host_name(headers.get("host", ""))
        if "*" not in self.hosts and host not in self.hosts:
            shown = headers.get("host", "")[:80]
            await self._refuse(send, 421, f"Host {shown!r} is not one this server answers to "
                               f"({', '.join(self.hosts)}; jointride serve --allow-host)",
                               "host")
            return
        origin = headers.get("origin")
        if scope.get("method") not in ("GET", "HEAD", "OPTIONS") and origin is not None:
            authority = origin.split("://", 1)[-1]
            if origin == "null" or _host_name(authority) != host or (
                    authority.strip().lower() != headers.get("host", "").strip().lower()):
                await self._refuse(send, 403, f"Origin {origin[:80]!r}: a POST from another "
                                   "site is refused (same-origin only)", "origin")
                return

        async def send_with_headers(message: Any) -> None:
            if message["type"] == "http.response.start":
                have = {k.lower() for k, _ in message.get("headers", [])}
                message = {**message, "headers": [*message.get("headers", []),
                                                  *(h for h in self._security_headers()
                                                    if h[0] not in have)]}
            await send(message)

        await self.app(scope, receive, send_with_headers)


__all__ = ["BODY_MIN_RATE", "CSP", "READ_TIMEOUT_S", "BodyDeadlineMiddleware", "BodyTimeout",
           "GuardMiddleware", "allowed_hosts", "check_sweep_budget", "header_deadline_protocol"]
