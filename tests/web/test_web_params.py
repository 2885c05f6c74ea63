"""The web API reads requests with the option schema the command line is made of.

Every option of ``joint``, ``sweep``, ``max-fault``, ``iri`` and ``faults`` that the web
takes: a bad value gets, over HTTP, the very line ``jointride`` prints for it, and a good
one the same value the command's function receives from click.
"""

import pytest

from jointride import params as schema
from jointride.cli import main
from jointride.cli.model import joint_command, max_fault_command, sweep_command
from jointride.cli.profiles import faults_command, iri_command
from jointride.web.params import OptionError, parse

COMMANDS = {"joint": (joint_command, schema.JOINT, []),
            "sweep": (sweep_command, (*schema.SWEEP, schema.UNITS_OPTION), ["fault"]),
            "max-fault": (max_fault_command, schema.MAX_FAULT, []),
            "iri": (iri_command, schema.IRI, ["a.erd"]),
            "faults": (faults_command, schema.FAULTS, ["a.erd"])}
#: What each command needs besides the option tried (its required options).
REQUIRED = {"sweep": [("values", "0mm,1mm")],
            "max-fault": [("target", "iri_total"), ("limit", "2m/km")]}
#: Bad values tried on every option that takes a value (not a flag, not free text).
BAD = ["3", "-1mm", "1e9m", "x", "nan", ",", "12ft,,13ft", "1000000000000000000000000"]


def cli_error(capsys, args):
    code = main(args)
    out, err = capsys.readouterr()
    assert code == 2 and err.startswith("jointride: error: "), (args, err)
    return err.strip()[len("jointride: error: "):]


def cases():
    for command, (_, options, _) in COMMANDS.items():
        for opt in options:
            if opt.is_flag or (opt.type is None and opt.check is None):
                continue
            for bad in BAD:
                yield pytest.param(command, opt, bad, id=f"{command}-{opt.query}-{bad}")


@pytest.mark.parametrize(("command", "opt", "bad"), list(cases()))
def test_bad_value_same_line_as_the_cli(capsys, command, opt, bad):
    cmd, options, positional = COMMANDS[command]
    items = [*REQUIRED.get(command, []), (opt.query, bad)]
    try:
        parse(options, items)
    except OptionError as exc:
        args = [command, *positional]
        for k, v in items:
            args += [f"--{k.replace('_', '-')}={v}"]
        assert exc.message == cli_error(capsys, args)
        assert exc.field == opt.query
        return
    # accepted: then the command line accepts it too, with the same value
    ctx = cmd.make_context(command, [*positional, *[f"--{k.replace('_', '-')}={v}"
                                                    for k, v in items]])
    assert parse(options, items)[opt.name] == ctx.params[opt.name]


@pytest.mark.parametrize("command", list(COMMANDS))
def test_defaults_are_those_click_gives(command):
    """Nothing given: every option's value is the one the command's function receives."""
    cmd, options, positional = COMMANDS[command]
    items = REQUIRED.get(command, [])
    got = parse(options, items)
    ctx = cmd.make_context(command, [*positional, *[f"--{k.replace('_', '-')}={v}"
                                                    for k, v in items]])
    assert got == {k: ctx.params[k] for k in got}
    assert len(got) == len(options)


def test_flags_and_their_negations():
    assert parse(schema.IRI, [("psi", "false")])["with_psi"] is False
    assert parse(schema.IRI, [("no_psi", "true")])["with_psi"] is False
    assert parse(schema.IRI, [("no-psi", "false")])["with_psi"] is True
    assert parse(schema.JOINT, [("no_time_domain", "")])["no_time_domain"] is True
    with pytest.raises(OptionError, match="expected true or false") as err:
        parse(schema.FAULTS, [("cracks", "maybe")])
    assert err.value.field == "cracks"


def test_repeated_and_repeatable_options():
    """As click: the last of a repeated option wins; --channel collects its values."""
    assert parse(schema.JOINT, [("fault", "1mm"), ("fault", "2mm")])["fault"] == 0.002
    assert parse(schema.IRI, [("channel", "LWP"), ("channel", "RWP")])["channels"] == (
        "LWP", "RWP")


def test_missing_and_unknown_options(capsys):
    with pytest.raises(OptionError) as err:
        parse(schema.MAX_FAULT, [("target", "iri_total")])
    assert err.value.message == cli_error(capsys, ["max-fault", "--target", "iri_total"])
    assert err.value.field == "limit"
    with pytest.raises(OptionError) as err:
        parse(schema.JOINT, [("slab_lenght", "4m")])
    assert err.value.message == cli_error(capsys, ["joint", "--slab-lenght", "4m"])
    with pytest.raises(OptionError, match="not an option of the web API"):
        parse(schema.JOINT, [("xlsx", "a.xlsx")])


MALFORMED = [  # (query, field): each a 422 with one line naming the field
    ("/api/joint?fault=%FF", "fault"), ("/api/joint?fault=3mm&fault=%00", "fault"),
    ("/api/joint?units=x", "units"), ("/api/joint?channel=a", "channel"),
    ("/api/sweep?parameter=&values=1mm", "parameter"), ("/api/sweep?values=1mm", "parameter"),
    ("/api/sweep?parameter=--help&values=1mm", "parameter"),
    ("/api/max-fault?target=iri_total&limit=x", "limit"),
    ("/api/joint/shape?pattern=%E2%80%AE", "pattern"),
    ("/api/joint/workbook?fault=1e400mm", "fault"), ("/api/joint?" + "a=b&" * 2000, "a"),
    ("/api/joint?psi=true", "psi"), ("/api/joint?no_time_domain=maybe", "no_time_domain"),
    ("/api/joint?iri_speed=0km/h", "iri_speed"), ("/api/joint?base_road=Z", "base_road"),
    ("/api/joint/response?vehicle=custom", "vehicle"), ("/api/joint?json=true", "json"),
]


@pytest.mark.parametrize(("url", "field"), MALFORMED, ids=[u[:40] for u, _ in MALFORMED])
def test_malformed_query_is_a_422_naming_the_field(url, field):
    from fastapi.testclient import TestClient

    from jointride.web.app import create_app

    got = TestClient(create_app(long_workers=0)).get(url)
    assert got.status_code == 422, got.text
    assert got.json()["field"] == field and "\n" not in got.json()["detail"]
