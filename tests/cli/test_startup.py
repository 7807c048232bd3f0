"""The command line answers at once (issue 25, item 1): parsing, ``--help`` and argument
errors load none of the engines -- no NumPy, SciPy, SymPy, pint, pydantic, xarray, numba,
matplotlib, pyarrow, Dask or plotly -- and ``import asymdyn`` loads neither half. Checked
by the modules a fresh interpreter holds afterwards, not by a clock."""

import json
import subprocess
import sys

import pytest

HEAVY = ["numpy", "scipy", "sympy", "pint", "pydantic", "xarray", "numba", "matplotlib", "pyarrow", "dask", "plotly"]


def loaded_after(code: str) -> dict:
    """The top-level packages and asymdyn modules a fresh interpreter holds after `code`."""
    probe = (
        "import sys, json, contextlib, io\n"
        f"{code}\n"
        "mods = sorted(sys.modules)\n"
        "print(json.dumps({'heavy': sorted({m.split('.')[0] for m in mods} & set(%r)),"
        " 'asymdyn': [m for m in mods if m.startswith('asymdyn')]}))" % HEAVY
    )
    out = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def run_main(args: list[str]) -> str:
    return (
        "from asymdyn.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):\n"
        f"    try:\n        main({args!r})\n    except SystemExit:\n        pass"
    )


@pytest.mark.parametrize(
    "args",
    [["--help"], ["modes"], ["carrier", "--help"], ["asymmetry", "paper-9dof", "--grid", "x"], ["simulate", "--help"]],
    ids=["help", "missing-argument", "carrier-help", "bad-option", "command-help"],
)
def test_parsing_loads_no_engine(args):
    assert loaded_after(run_main(args))["heavy"] == []


def test_importing_the_package_loads_neither_half():
    got = loaded_after("import asymdyn\nassert asymdyn.__version__")
    assert got["heavy"] == [] and not any(m.startswith(("asymdyn.vehicle", "asymdyn.carrier")) for m in got["asymdyn"])


def test_the_check_sees_an_engine():
    """The probe is not blind: running a command does load the engines."""
    assert "numpy" in loaded_after(run_main(["static", "paper-9dof", "--json"]))["heavy"]
