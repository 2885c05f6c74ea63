"""``jointride serve``: the browser app (joint calculator, profile report, JSON API).

A thin layer: the app is :func:`jointride.web.api.create_app`, served by uvicorn.
Needs the ``web`` extra (``pip install 'jointride[web]'``).
"""

from __future__ import annotations

import re
from typing import Any

import click

#: Size units of --max-upload: SI (powers of 1000) and binary (powers of 1024). [bytes]
SIZE_UNITS = {"b": 1, "kb": 10**3, "mb": 10**6, "gb": 10**9, "kib": 2**10, "mib": 2**20,
              "gib": 2**30}
_SIZE = re.compile(r"\s*([0-9]+(?:\.[0-9]+)?)\s*([A-Za-z]+)\s*")


class ByteSize(click.ParamType):
    """click parameter type for a size with its unit (``500MB``, ``2GiB``), in bytes.

    Examples
    --------
    >>> ByteSize().convert("500MB", None, None), ByteSize().convert("1KiB", None, None)
    (500000000, 1024)
    """

    name = "size"

    def convert(self, value: Any, param: Any, ctx: Any) -> int:
        """Convert a command-line value (click's ``ParamType.convert``).

        Parameters
        ----------
        value : str or number
            The value as typed (or already converted).
        param : click.Parameter or None
            The option, for the message.
        ctx : click.Context or None
            The context, for the message.

        Returns
        -------
        int
            The size. [bytes]
        """
        if isinstance(value, int) and not isinstance(value, bool):
            return value
        m = _SIZE.fullmatch(str(value))
        unit = m.group(2).lower() if m else ""
        if not m or unit not in SIZE_UNITS:
            self.fail(f"{value!r}: expected a size with a unit, e.g. 500MB, 2GB or 100MiB "
                      f"(units {', '.join(('B', 'kB', 'MB', 'GB', 'KiB', 'MiB', 'GiB'))})",
                      param, ctx)
        size = int(float(m.group(1)) * SIZE_UNITS[unit])
        if size < 1:
            self.fail(f"{value!r}: expected a size of at least 1 B", param, ctx)
        return size


@click.command("serve", short_help="The browser app: joint calculator and profile report.")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to listen on; another than 127.0.0.1 exposes the app to the "
              "network.")
@click.option("--port", type=click.IntRange(1, 65535), default=8050, show_default=True,
              help="Port to listen on.")
@click.option("--max-upload", type=ByteSize(), default="500MB", show_default=True,
              help="Largest profile upload accepted (with unit: 500MB, 2GB); larger ones "
              "are refused with HTTP 413.")
@click.option("--allow-host", "allow_hosts", multiple=True, metavar="NAME",
              help="A further Host name the app answers to (repeatable) [default: the "
              "--host address; 127.0.0.1 and localhost for a loopback one]. Other Host "
              "headers get HTTP 421, which stops DNS-rebinding pages.")
@click.option("--long-workers", type=click.IntRange(0, 256), default=None, metavar="N",
              help="Worker processes for sweeps, uploads and reports; the joint cases run "
              "beside them in the server's threads [default: one fewer than the cores, at "
              "least 1; 0: all in the server's threads].")
@click.option("--read-timeout", type=click.FloatRange(0.1, 3600), default=10.0,
              show_default=True, metavar="SECONDS",
              help="Seconds a request's headers may take (then 408 and the connection is "
              "closed), and the grace after which its body must arrive at 10 kB/s or more.")
def serve_command(host: str, port: int, max_upload: int, allow_hosts: tuple[str, ...],
                  long_workers: int | None, read_timeout: float) -> None:
    """Serve the joint calculator and the profile report at http://HOST:PORT/ (Ctrl-C stops).

    The pages use the JSON API documented at /docs; nothing is loaded from the internet.
    """
    try:
        import uvicorn

        from ..web.api import create_app
        from ..web.security import allowed_hosts, header_deadline_protocol
    except ImportError as exc:
        raise click.ClickException(f"jointride serve needs the web extra ({exc.name} is "
                                   "missing): pip install 'jointride[web]'") from None
    click.echo(f"jointride: serving http://{host}:{port}/ (joint calculator at /joint, "
               f"profile report at /profiles, API at /docs); Ctrl-C stops", err=True)
    app = create_app(max_upload_bytes=max_upload, hosts=allowed_hosts(host, port, allow_hosts),
                     long_workers=long_workers, read_timeout=read_timeout)
    # an idle connection is closed after 5 s; headers sent slowly after --read-timeout
    uvicorn.run(app, host=host, port=port, log_level="warning", timeout_keep_alive=5,
                h11_max_incomplete_event_size=16 * 1024,
                http=header_deadline_protocol(read_timeout))
