"""The carrier's report (``asymdyn carrier run``) in a real browser (Chromium through
Playwright), with its numbers held to the carrier commands' own JSON."""

import json
import os
import re
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

from asymdyn.cli import main

TABLE = "examples/vibrating_table/table.toml"
MOTION = "examples/vibrating_table/motion.toml"
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and not os.environ.get("CI"), reason="Chromium not installed (CI installs it)"
)


def run_cli(args, capsys):
    with pytest.raises(SystemExit) as exc:
        main(args)
    cap = capsys.readouterr()
    return exc.value.code, cap.out, cap.err


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("carrier")
    with pytest.raises(SystemExit) as exc:
        main(["carrier", "run", TABLE, MOTION, "--report", str(d)])
    assert exc.value.code == 0
    return d / "index.html"


def test_the_report_holds_the_commands_numbers(report, capsys):
    html = report.read_text()
    assert "programmed rotation SOLVED" in html and html.count("Plotly.newPlot(") == 3
    assert "<script src" not in html and "<img " not in html
    # K1 of `carrier equations`, the forward run of `carrier simulate` over the motion's 0.1 s
    code, out, _ = run_cli(["carrier", "equations", TABLE, "--json"], capsys)
    K1 = np.array(json.loads(out)["K1"])
    assert f"<td>{K1[0, 0]:.5g}</td>" in html and f"<td>{K1[4, 4]:.5g}</td>" in html
    code, out, _ = run_cli(["carrier", "simulate", TABLE, "--duration", "0.1", "--json"], capsys)
    fwd = json.loads(out)
    assert f"<td>{1e3 * max(fwd['max_abs']['position']):.4g}</td>" in html
    assert f"<td>{max(fwd['max_abs']['mount_force']) / 1e3:.4g}</td>" in html
    # the inverse: residual at the tolerance, forward re-run within 1e-9 m
    m = re.search(r"forward re-run within ([0-9.e+-]+) m and ([0-9.e+-]+) rad", html)
    assert m and float(m.group(1)) < 1e-9 and float(m.group(2)) < 1e-9
    # the table of found initial rates: the true constant ones (the motion was made with them)
    for rate in (120, -120, 110, -110, 100, -100):
        assert re.search(rf"<td>{rate}(\.0+\d*)?</td>", html) or f"<td>{rate:.9g}</td>" in html


@needs_chromium
def test_the_carrier_report_renders_in_chromium(report):
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        page = browser.new_page(viewport={"width": 1200, "height": 900})
        requests, errors = [], []
        page.on("request", lambda r: requests.append(r.url))
        page.on("pageerror", lambda e: errors.append(str(e)))
        page.goto(report.as_uri())
        page.wait_for_function("document.body.getAttribute('data-plots-rendered') !== null", timeout=30_000)
        assert page.evaluate("document.body.getAttribute('data-plots-rendered')") == "3"
        assert errors == [] and all(u.startswith(("file:", "data:", "blob:", "about:")) for u in requests)
        assert "SOLVED" in page.inner_text("#verdict")
        fig = page.locator("#fig-forward")
        fig.scroll_into_view_if_needed()
        box = page.locator("#fig-forward .nsewdrag").first.bounding_box()
        page.mouse.move(box["x"] + 0.5 * box["width"], box["y"] + 0.5 * box["height"])
        page.wait_for_function("document.querySelector('#fig-forward .hoverlayer').textContent.includes('x:')")
        browser.close()


@needs_chromium
def test_without_a_motion_the_static_report_has_the_forward_run_only(tmp_path, capsys):
    code, out, _ = run_cli(
        ["carrier", "run", TABLE, "--duration", "0.2", "--static", "--report", str(tmp_path)], capsys
    )
    assert code == 0 and "report:" in out
    html = (tmp_path / "index.html").read_text()
    assert html.count('src="data:image/png;base64,') == 1 and "Programmed rotation" not in html
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", f"--user-data-dir={tempfile.mkdtemp()}"]
    dom = subprocess.run(
        [CHROMIUM, *flags, "--virtual-time-budget=10000", "--dump-dom", (tmp_path / "index.html").as_uri()],
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout
    assert 'data-images-rendered="1"' in dom


def test_an_unreachable_motion_exits_3_with_the_report_written(tmp_path, capsys):
    """One flywheel cannot make a carrier heave, sway and roll at once: least squares,
    the residual stays above the tolerance, exit 3 -- and the report says NOT SOLVED."""
    (tmp_path / "one.toml").write_text(
        "gravity = [0, 0, 0]\n[carrier]\nmass = 10.0\ninertia = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"
        "[[flywheels]]\nat = [0.1, 0, 0]\naxis = [0, 0]\nmass = 1.0\ncog = [0, 0.01, 0]\n"
        'inertia = [[0.01, 0, 0], [0, 0.006, 0], [0, 0, 0.006]]\nspin = {kind = "constant", rate = 50.0}\n'
    )
    (tmp_path / "shake.toml").write_text(
        'kind = "harmonic"\nduration = 0.05\ndt = 0.001\namplitude = [0.001, 0.001, 0.001, 0.01, 0, 0]\n'
        "frequency = [10, 10, 10, 10, 0, 0]\n"
    )
    code, out, err = run_cli(
        ["carrier", "run", str(tmp_path / "one.toml"), str(tmp_path / "shake.toml"), "--report", str(tmp_path / "r")],
        capsys,
    )
    assert code == 3 and "not solved" in err
    assert "programmed rotation NOT SOLVED" in (tmp_path / "r" / "index.html").read_text()


def test_carrier_run_refuses_an_unreachable_tolerance_before_any_work(tmp_path, capsys):
    code, _, err = run_cli(
        ["carrier", "run", TABLE, MOTION, "--rtol", "1e-20", "--report", str(tmp_path / "r")], capsys
    )
    assert code == 2 and "--rtol" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "r").exists()
