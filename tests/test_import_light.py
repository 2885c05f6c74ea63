"""The library does not load the command-line framework."""

import subprocess
import sys


def test_library_packages_do_not_import_click():
    code = ("import sys, jointride.profiles.reports, jointride.profiles.faults, "
            "jointride.profiles.survey, jointride.model.sweeps, jointride.units, "
            "jointride.plotting.joints; print('click' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_readers_and_report_do_not_import_pandas():
    """pandas (~0.3 s to import) loads only where a table is built or a small block parsed:
    importing the readers, the roughness report and its JSON record do not need it."""
    code = ("import sys, numpy as np, jointride.io, jointride.profiles.reports as r\n"
            "from jointride.profile import Profile\n"
            "y = 1e-3 * np.sin(np.arange(8001) * 0.01)\n"
            "rep = r.roughness_report(Profile(np.c_[y, y], 0.025, ['left', 'right']))\n"
            "rec = rep.to_dict()\n"
            "assert len(rec['segments']) == 4 * 2  # left, right, MRI, HRI: 200 m = 2 x 100 m\n"
            "print('pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_command_line_start_does_not_import_scipy():
    """The command line's start-up (docs/performance.md) loads no scipy (~1 s): the model's
    records import the base road (scipy.special) only when a call needs it."""
    code = "import sys, jointride.cli; print('scipy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_iri_of_a_small_file_imports_no_pandas_numba_or_scipy():
    """``jointride iri`` on the 500 m example: the numpy block parser, the numpy E1926
    path and the numpy tire envelope; pandas, numba and scipy (0.3-1.5 s each to import
    on a busy machine) stay unloaded."""
    code = ("import sys, io, contextlib\n"
            "from importlib.resources import files\n"
            "from jointride.cli import main\n"
            "example = str(files('jointride') / 'data' / 'example_jcp.erd')\n"
            "buf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n"
            "    try:\n"
            "        main(['iri', example, '--json'])\n"
            "    except SystemExit as exc:\n"
            "        assert exc.code in (0, None), exc.code\n"
            "assert '\"iri_m_per_km\"' in buf.getvalue()\n"
            "print(sorted(m for m in ('pandas', 'numba', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"


def test_iri_of_a_10_km_file_imports_no_numba(tmp_path):
    """A 10 km two-channel ERD (400,001 rows, 9 MB: above the old numpy-block limit and
    above the old kernel threshold of 2^18 intervals) runs without numba, pandas or scipy:
    below :data:`jointride.standards._kernel.JIT_MIN_INTERVALS` and
    :data:`jointride.jit.PARSE_CACHED_MIN_BYTES` a cold single-file run is faster without
    them (docs/performance.md)."""
    import numpy as np

    from jointride.io import write_erd
    from jointride.profile import Profile

    rng = np.random.default_rng(7)
    y = np.cumsum(rng.normal(0.0, 2e-4, (400_001, 2)), axis=0)
    path = tmp_path / "ten_km.erd"
    write_erd(Profile(y, 0.025, ["left", "right"]), path)
    assert path.stat().st_size > 8 << 20
    code = ("import sys, io, contextlib, json\n"
            "from jointride.cli import main\n"
            "buf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n"
            "    try:\n"
            f"        main(['iri', {str(path)!r}, '--json'])\n"
            "    except SystemExit as exc:\n"
            "        assert exc.code in (0, None), exc.code\n"
            "rec = json.loads(buf.getvalue())\n"
            "print(sorted(m for m in ('pandas', 'numba', 'scipy') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env={**__import__('os').environ, "JOINTRIDE_JIT": ""})
    assert out.stdout.strip() == "[]"


def test_a_command_imports_only_its_own_module():
    """The command line imports a command's module when it runs (``COMMAND_MODULES``):
    ``jointride iri`` loads neither the joint model's commands, the analyses, the runs,
    the web app's command nor the plotting package; the help still lists every command."""
    code = ("import sys, io, contextlib\n"
            "from importlib.resources import files\n"
            "from jointride.cli import COMMAND_MODULES, cli, main\n"
            "example = str(files('jointride') / 'data' / 'example_jcp.erd')\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            "    assert main(['iri', example, '--json']) == 0\n"
            "loaded = sorted(m for m in sys.modules if m.startswith(('jointride.cli.',\n"
            "                                                       'jointride.plotting')))\n"
            "print(loaded)\n"
            "assert set(cli.commands) == set(COMMAND_MODULES)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "['jointride.cli.options', 'jointride.cli.profiles', " \
        "'jointride.cli.reports']"
