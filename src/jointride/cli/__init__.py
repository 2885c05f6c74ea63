"""The ``jointride`` command line: a thin layer over the library.

Values take units (``3mm``, ``0.12in``, ``4.5m``, ``15ft``, ``80km/h``,
``50mph``, ``220kPa``, ``32psi``, ``4kN``); results are SI by default
(m, m/km, m/s^3) and US customary with ``--units us`` (in, in/mi).
Errors print one line naming the option and the value, and exit with 2.
Exit status (all commands): 0 done; 1 some input files failed; 2 invalid
command line or option value; 3 an output could not be written; 130 interrupted.
"""

from __future__ import annotations

import importlib
from typing import Any

import click

from ..batch import EXIT_INTERRUPTED, EXIT_OUTPUT, EXIT_STATUS_HELP
from ..errors import FormatError, InputError, as_option

#: ``jointride --help`` lists the commands in these groups, in this order.
COMMAND_GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Joint model (Liu & Wang: PSI and IRI from the joint geometry)",
     ("joint", "sweep", "max-fault", "random-faults", "smooth", "calibrate", "demo")),
    ("Measured profiles (ERD, TxDOT PRO or CSV files)",
     ("iri", "faults", "psd", "straightedge", "profilograph", "compare", "grind")),
    ("Both in the browser", ("serve",)),
)


#: Where each command is defined: name -> (module of this package, attribute).  A module
#: is imported when one of its commands runs or a listing needs it, so ``jointride iri``
#: does not import the joint model's commands, the analyses, the runs or the web app.
COMMAND_MODULES: dict[str, tuple[str, str]] = {
    "joint": ("model", "joint_command"),
    "sweep": ("model", "sweep_command"),
    "max-fault": ("model", "max_fault_command"),
    "random-faults": ("model", "random_faults_command"),
    "smooth": ("model", "smooth_command"),
    "calibrate": ("model", "calibrate_command"),
    "demo": ("model", "demo_command"),
    "iri": ("profiles", "iri_command"),
    "faults": ("profiles", "faults_command"),
    "psd": ("analyses", "psd_command"),  # analyses.register
    "straightedge": ("analyses", "straightedge_command"),
    "profilograph": ("analyses", "profilograph_command"),
    "compare": ("runs", "compare_command"),  # runs.register
    "grind": ("runs", "grind_command"),
    "serve": ("serve", "serve_command"),  # the browser app (needs the web extra to run)
}


class _GroupedHelp(click.Group):
    """A click group whose help lists the commands by :data:`COMMAND_GROUPS`, each with
    its whole one-line summary (click cuts them at 45 characters), and whose commands
    are imported on first use (:data:`COMMAND_MODULES`); :attr:`commands` imports them
    all."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._commands: dict[str, click.Command] = {}
        super().__init__(*args, **kwargs)

    @property  # type: ignore[override]
    def commands(self) -> dict[str, click.Command]:
        """Every command by name (imports every command module)."""
        for name in COMMAND_MODULES:
            self._load(name)
        return self._commands

    @commands.setter
    def commands(self, value: dict[str, click.Command]) -> None:
        self._commands = dict(value)

    def _load(self, name: str) -> click.Command | None:
        if name not in self._commands and name in COMMAND_MODULES:
            module, attribute = COMMAND_MODULES[name]
            command = getattr(importlib.import_module(f"{__name__}.{module}"), attribute)
            self._commands[name] = command
        return self._commands.get(name)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        return self._load(cmd_name)

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*COMMAND_MODULES, *self._commands})

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        listed: set[str] = set()
        sections = [(title, list(names)) for title, names in COMMAND_GROUPS]
        sections.append(("Other commands", [n for n in self.list_commands(ctx)
                                            if not any(n in g for _, g in COMMAND_GROUPS)]))
        for title, names in sections:
            rows = []
            for name in names:
                command = self.get_command(ctx, name)
                if command is None or command.hidden or name in listed:
                    continue
                listed.add(name)
                rows.append((name, command.get_short_help_str(limit=1000)))
            if rows:
                with formatter.section(title):
                    formatter.write_dl(rows)


@click.group(cls=_GroupedHelp, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=EXIT_STATUS_HELP)
@click.version_option(package_name="jointride")
def cli() -> None:
    """Ride quality (PSI) and roughness (IRI) of jointed concrete pavements."""


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI; one line on stderr and exit 2 for bad input.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status (:data:`jointride.batch.EXIT_STATUS_HELP`).
    """
    try:
        cli.main(args=argv, prog_name="jointride", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return int(exc.exit_code)
    except click.Abort:  # Ctrl-C: 128 + SIGINT, as a shell reports it
        click.echo("jointride: aborted", err=True)
        return EXIT_INTERRUPTED
    except click.ClickException as exc:
        click.echo(f"jointride: error: {exc.format_message()}", err=True)
        return 2
    except InputError as exc:
        # the library names its parameters (fault=...); a file's error names the file
        message = str(exc) if isinstance(exc, FormatError) else as_option(str(exc))
        click.echo(f"jointride: error: {message}", err=True)
        return 2
    except OSError as exc:  # the commands here read no files: an output was not written
        click.echo(f"jointride: error: output not written: {exc}", err=True)
        return EXIT_OUTPUT
    return 0


__all__ = ["as_option", "cli", "main"]
