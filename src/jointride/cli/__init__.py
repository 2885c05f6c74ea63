"""The ``jointride`` command line: a thin layer over the library.

Values take units (``3mm``, ``0.12in``, ``4.5m``, ``15ft``, ``80km/h``,
``50mph``, ``220kPa``, ``32psi``, ``4kN``); results are SI by default
(m, m/km, m/s^3) and US customary with ``--units us`` (in, in/mi).
Errors print one line naming the option and the value, and exit with 2.
Exit status (all commands): 0 done; 1 some input files failed; 2 invalid
command line or option value; 3 an output could not be written; 130 interrupted.
"""

from __future__ import annotations

import warnings
from typing import Any

import click

from ..batch import EXIT_INTERRUPTED, EXIT_OUTPUT, EXIT_STATUS_HELP
from ..errors import InputError
from .options import as_option

#: ``jointride --help`` lists the commands in these groups, in this order.
COMMAND_GROUPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("Joint model (Liu & Wang: PSI and IRI from the joint geometry)",
     ("joint", "sweep", "max-fault", "random-faults", "smooth", "calibrate", "demo")),
    ("Measured profiles (ERD, TxDOT PRO or CSV files)",
     ("iri", "faults", "psd", "straightedge", "profilograph", "compare", "grind")),
    ("Both in the browser", ("serve",)),
)


class _GroupedHelp(click.Group):
    """A click group whose help lists the commands by :data:`COMMAND_GROUPS`, each with
    its whole one-line summary (click cuts them at 45 characters)."""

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


def _register() -> None:
    from . import analyses, model, profiles, runs

    for command in (model.joint_command, model.sweep_command, model.max_fault_command,
                    model.random_faults_command, model.smooth_command,
                    model.calibrate_command, model.demo_command,
                    profiles.iri_command, profiles.faults_command):
        cli.add_command(command)
    analyses.register(cli)  # psd, straightedge, profilograph
    runs.register(cli)  # compare, grind
    from .serve import serve_command  # the browser app (needs the web extra to run)

    cli.add_command(serve_command)


_register()


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the CLI; one line on stderr and exit 2 for bad input."""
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
        click.echo(f"jointride: error: {as_option(str(exc))}", err=True)
        return 2
    except OSError as exc:  # the commands here read no files: an output was not written
        click.echo(f"jointride: error: output not written: {exc}", err=True)
        return EXIT_OUTPUT
    return 0


#: Names that lived in the single-module CLI (``jointride.cli``) before 0.2: where they are now.
_MOVED = {
    **dict.fromkeys(("VEHICLES SLAB_LENGTH JOINT_WIDTH FAULT CONTACT TIRE_PRESSURE WHEEL_LOAD "
                     "TIRE_WIDTH TIRE_RADIUS SPEED_RANGE IRI_SPEED IRI IRI_MEASURED JERK SLOPE "
                     "PSI_MEASURED JOINT_COUNT SEED is_psi_index emit geometry_options "
                     "vehicle_options output_options build_geometry vehicle_kwargs").split(),
                    "jointride.cli.options"),
    **dict.fromkeys(("joint_command sweep_command max_fault_command random_faults_command "
                     "smooth_command calibrate_command demo_command SWEEP_KINDS "
                     "SWEEP_RANGES").split(), "jointride.cli.model"),
    # the output helpers are now the one converter of jointride.units (unit_of: key_unit)
    "to_us": "jointride.units", "units_map": "jointride.units", "PSI_UNIT": "jointride.units",
    "unit_of": "jointride.units",
}


def __getattr__(name: str) -> Any:
    """Old names of ``jointride.cli`` (deprecated): re-exported from their new modules."""
    if name in _MOVED:
        import importlib

        new = _MOVED[name]
        attr = "key_unit" if name == "unit_of" else name
        warnings.warn(f"jointride.cli.{name} is deprecated; use {new}.{attr} "
                      "(the old path is removed in 0.3)", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module(new), attr)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["as_option", "cli", "main"]
