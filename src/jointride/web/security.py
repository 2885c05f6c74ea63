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
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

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


__all__ = ["CSP", "GuardMiddleware", "allowed_hosts", "check_sweep_budget"]
