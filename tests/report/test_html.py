"""The main job's HTML report, opened in headless Chromium."""

import os
import shutil
import subprocess
import tempfile

import pytest

from asymdyn.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _chromium(*args):
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={tempfile.mkdtemp()}"]
    return subprocess.run([CHROMIUM, *flags, *args], capture_output=True, text=True, timeout=120)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("report")
    with pytest.raises(SystemExit) as exc:
        main(["run", "--report", str(d)])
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
