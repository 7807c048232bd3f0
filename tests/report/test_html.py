"""The main job's HTML report with static figures (``--static``: PNGs), opened in headless
Chromium; the interactive report is tested in test_interactive.py."""

import os
import shutil
import subprocess
import tempfile

import pytest

from asymdyn.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _chromium(*args):
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        f"--user-data-dir={tempfile.mkdtemp()}",
    ]
    return subprocess.run([CHROMIUM, *flags, *args], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("report")
    with pytest.raises(SystemExit) as exc:
        main(["run", "--static", "--report", str(d)])
    assert exc.value.code == 0
    return d / "index.html"


def test_report_is_self_contained(report):
    html = report.read_text()
    assert html.count('src="data:image/png;base64,') == 4
    assert "http://" not in html and "https://" not in html  # nothing to fetch


@pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"), reason="Chromium not installed (CI installs it)")
def test_report_renders_in_chromium_with_figures_and_verdict(report, tmp_path):
    assert CHROMIUM, "CI must install Debian's chromium (.ci/run does)"
    dom = _chromium("--virtual-time-budget=10000", "--dump-dom", report.as_uri()).stdout
    assert 'data-images-rendered="4"' in dom  # every figure decoded and laid out
    assert 'id="verdict"' in dom and ("SAFE" in dom or "UNSAFE" in dom)
    shot = tmp_path / "shot.png"
    _chromium("--window-size=1200,1800", f"--screenshot={shot}", report.as_uri())
    assert shot.read_bytes()[:4] == b"\x89PNG" and shot.stat().st_size > 50_000


@pytest.mark.skipif(CHROMIUM is None and not os.environ.get("CI"), reason="Chromium not installed (CI installs it)")
def test_a_random_scenario_adds_the_risk_section(tmp_path, capsys):
    """On random track the report gains the wheel loads' statistics, each asymmetry at the
    default risk and the figure of the rates; the numbers are those of `asymdyn random`."""
    import json

    scen = tmp_path / "random.toml"
    scen.write_text('speed = "160 km/h"\nduration = 4.0\ndt = 0.002\n[left]\nshape = "ore-b176"\nlevel = "high"\n')
    with pytest.raises(SystemExit) as exc:
        main(["run", "paper-9dof-asymmetric", str(scen), "--static", "--report", str(tmp_path / "r")])
    assert exc.value.code == 0
    html = (tmp_path / "r" / "index.html").read_text()
    dom = _chromium("--virtual-time-budget=10000", "--dump-dom", (tmp_path / "r" / "index.html").as_uri()).stdout
    assert 'id="random"' in dom and 'data-images-rendered="5"' in dom
    assert html.count('src="data:image/png;base64,') == 5
    capsys.readouterr()
    with pytest.raises(SystemExit):
        main(["random", "paper-9dof-asymmetric", str(scen), "--length", "1 km", "--json"])
    doc = json.loads(capsys.readouterr().out)
    worst = next(w for w in doc["wheels"] if w["name"] == doc["worst_wheel"])
    assert f"worst wheel {doc['worst_wheel']}: sigma {worst['sigma_n'] / 1e3:.2f} kN" in html
