"""Bad flags and output paths are answered before any work, with exit 2 and one line
naming the flag (a part of issue 11's cases), and memory is guarded before it is spent."""

import json

import pytest

from asymdyn.cli import main

RANGE = ["--param", "bodies.body.cog.y", "--range", "-0.1", "0.1"]
CASES = [
    (["simulate", "paper-9dof", "bump-left", "--limit", "nan"], "--limit"),
    (["simulate", "paper-9dof", "bump-left", "--limit", "-1"], "--limit"),
    (["run", "--limit", "0"], "--limit"),
    (["simulate", "paper-9dof", "bump-left", "--limit", "1.5"], "--limit"),  # a ratio above 1 is never reached
    (["twist", "paper-9dof", "--limit", "2"], "--limit"),
    (["asymmetry", "paper-9dof", "bump-left", *RANGE, "--resume"], "--resume"),  # nothing to resume from
    (["asymmetry", "paper-9dof", "bump-left", *RANGE, "--workers", "2", "--scheduler", "tcp://h:1"], "--workers"),
    (["asymmetry", "paper-9dof", "bump-left", *RANGE, "--grid", "0"], "--grid"),
    (["asymmetry", "paper-9dof", "bump-left", *RANGE, "--grid", "-5"], "--grid"),
    (["asymmetry", "paper-9dof", "bump-left", *RANGE, "--workers", "0"], "--workers"),
    (
        [
            "asymmetry",
            "paper-9dof",
            "bump-left",
            *RANGE,
            "--param",
            "left.height",
            "--range",
            "0",
            "0.1",
            "--grid",
            "100000",
        ],
        "--grid",
    ),
    (["asymmetry", "paper-9dof", "bump-left", "--param", "speed", "--range", "-10", "40"], "speed"),
    (["frf", "paper-9dof", "--fmax", "inf"], "--fmax"),
    (["carrier", "simulate", "examples/vibrating_table/table.toml", "--duration", "1e9"], "--duration"),
    (["simulate", "paper-9dof", "bump-left", "--plot", "run.xyz"], "--plot"),
    (["modes", "paper-9dof", "--plot", "/proc/no/such/m.png"], "--plot"),
    (["simulate", "paper-9dof", "bump-left", "--out", "/proc/x/run.nc"], "--out"),
    (["twist", "paper-9dof", "--bogie-twist", "nan"], "--bogie-twist"),
]


@pytest.mark.parametrize("args, field", CASES, ids=[" ".join(a[:1] + a[-2:]) for a, _ in CASES])
def test_bad_flag_is_one_line_and_exit_2(args, field, capsys):
    with pytest.raises(SystemExit) as exc:
        main(args)
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert "Traceback" not in err and err.count("\n") == 1
    assert err.startswith(f"asymdyn: error: {field}")


def test_a_plot_under_a_file_is_refused_before_the_work(tmp_path, capsys):
    (tmp_path / "f").write_text("x")
    with pytest.raises(SystemExit) as exc:
        main(
            [
                "simulate",
                "paper-9dof",
                "bump-left",
                "--plot",
                str(tmp_path / "f" / "p.png"),
                "--out",
                str(tmp_path / "new" / "run.nc"),
            ]
        )
    assert exc.value.code == 2 and "is a file" in capsys.readouterr().err
    assert not (tmp_path / "new").exists()  # the --out probe left nothing behind


def test_duration_shorter_than_the_step_is_refused(tmp_path, capsys):
    (tmp_path / "s.toml").write_text('speed = 30.0\ndt = 0.01\nduration = 0.001\n[left]\nshape = "flat"\n')
    with pytest.raises(SystemExit) as exc:
        main(["simulate", "paper-9dof", str(tmp_path / "s.toml"), "--json"])
    assert exc.value.code == 2 and "shorter than one output step" in capsys.readouterr().err


def test_infinite_numbers_in_files_are_refused(tmp_path, capsys):
    """No float of any file may be NaN or infinite (a flywheel rate of inf used to hang)."""
    text = open("examples/vibrating_table/table.toml").read().replace("rate = 120.0", "rate = inf", 1)
    (tmp_path / "t.toml").write_text(text)
    with pytest.raises(SystemExit) as exc:
        main(["carrier", "simulate", str(tmp_path / "t.toml"), "--duration", "0.1"])
    assert exc.value.code == 2 and "flywheels[0].spin.rate" in capsys.readouterr().err


def test_a_scheduler_that_is_no_address(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["asymmetry", "paper-9dof", "bump-left", *RANGE, "--scheduler", "not a url"])
    assert exc.value.code == 2 and capsys.readouterr().err.startswith("asymdyn: error: --scheduler")


@pytest.mark.parametrize(
    "old, new, field",
    [
        ('k = "1220 kN/m"', "k = 1e308", "springs[0] (A111).k: 1e+308 is outside the range the solve can carry"),
        ('mass = "32 t"', "mass = 1e-300", "bodies.body.mass: 1e-300 is outside the range"),
        ("at = [10.78, 1.0]", "at = [1e300, 1.0]", "springs[0] (A111).at: 1e+300 is outside the range"),
        ('mass = "32 t"', "mass = 1e-10", "bodies.body.mass: 1e-10 is 1e13 times below"),
        ('k = "1220 kN/m"', "k = 1e-8", "springs.A111.k: 1e-08 is 1e14 times below"),
    ],
)
def test_numbers_beyond_what_one_solve_resolves_are_named(tmp_path, capsys, old, new, field):
    """A mass or stiffness 1e12 times off the others used to be diagnosed as a free
    rigid-body motion (or crash inside eigh): now the field is named."""
    main_args = ["preset", "paper-9dof", "-o", str(tmp_path / "c.toml")]
    with pytest.raises(SystemExit):
        main(main_args)
    text = (tmp_path / "c.toml").read_text()
    assert old in text
    (tmp_path / "e.toml").write_text(text.replace(old, new, 1))
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:
        main(["modes", str(tmp_path / "e.toml")])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and field in err and "Traceback" not in err, err


@pytest.mark.parametrize("mass", ["1e308", "1e-300"])
def test_a_carrier_mass_beyond_what_one_solve_resolves(tmp_path, capsys, mass):
    text = open("examples/vibrating_table/table.toml").read().replace("mass = 400.0", f"mass = {mass}", 1)
    (tmp_path / "t.toml").write_text(text)
    with pytest.raises(SystemExit) as exc:
        main(["carrier", "simulate", str(tmp_path / "t.toml"), "--duration", "0.1"])
    assert exc.value.code == 2 and "carrier.mass" in capsys.readouterr().err


def test_the_memory_budget_is_a_flag(capsys):
    """--max-memory sets what a request may hold: under 1 MB the bump run (about 1.2 MiB of
    histories) streams, or with --no-stream is refused before it is computed; 2 GB lets it
    through whole; a size that is no size is one line."""
    with pytest.raises(SystemExit) as exc:
        main(["--max-memory", "1 MB", "simulate", "paper-9dof", "bump-left", "--json", "--no-stream"])
    err = capsys.readouterr().err
    assert exc.value.code == 2 and "more than the 977 KiB a request may use (--max-memory)" in err
    with pytest.raises(SystemExit) as exc:
        main(["--max-memory", "1 MB", "simulate", "paper-9dof", "bump-left", "--json"])
    out, err = capsys.readouterr()
    assert exc.value.code == 0 and "streamed" in err and json.loads(out)["stream"]["samples"] > 0
    with pytest.raises(SystemExit) as exc:
        main(["--max-memory", "2 GB", "simulate", "paper-9dof", "bump-left", "--json"])
    assert exc.value.code == 0
    capsys.readouterr()
    for bad in ("lots", "1 kg", "-5 GB"):
        with pytest.raises(SystemExit) as exc:
            main(["--max-memory", bad, "modes", "paper-9dof"])
        assert exc.value.code == 2 and capsys.readouterr().err.startswith("asymdyn: error: --max-memory")
