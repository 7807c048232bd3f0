"""The interactive report (plotly) in a real browser: Debian's Chromium driven by
Playwright -- the plots draw, nothing is fetched, hover shows values, and pressing a
mode's play button advances its animation (frames observed in the page)."""

import os
import shutil

import pytest

from asymdyn.cli import main

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
playwright = pytest.importorskip("playwright.sync_api")
needs_chromium = pytest.mark.skipif(
    CHROMIUM is None and not os.environ.get("CI"), reason="Chromium not installed (CI installs it)"
)


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    d = tmp_path_factory.mktemp("interactive")
    with pytest.raises(SystemExit) as exc:
        main(["run", "--report", str(d)])
    assert exc.value.code == 0
    return d / "index.html"


@pytest.fixture(scope="module")
def page(report):
    assert CHROMIUM, "CI must install Debian's chromium (.ci/run does)"
    with playwright.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        pg = browser.new_page(viewport={"width": 1200, "height": 900})
        requests = []
        pg.on("request", lambda r: requests.append(r.url))
        errors = []
        pg.on("pageerror", lambda e: errors.append(str(e)))
        pg.goto(report.as_uri())
        pg.wait_for_function("document.body.getAttribute('data-plots-rendered') !== null", timeout=30_000)
        pg.requests, pg.errors = requests, errors
        yield pg
        browser.close()


def test_the_interactive_report_is_one_file_with_plotly_inside(report):
    html = report.read_text()
    assert html.count("<script src") == 0 and html.count("<img ") == 0
    assert html.count("Plotly.newPlot(") == 3 + 9  # loads, ranges, map, 9 modes
    assert html.count("/*! For license information please see plotly") <= 1  # plotly.js once


@needs_chromium
def test_every_plot_draws_and_nothing_is_fetched(page, report):
    assert page.evaluate("document.body.getAttribute('data-plots-rendered')") == "12"
    assert page.errors == []
    assert all(u.startswith(("file:", "data:", "blob:", "about:")) for u in page.requests), page.requests
    assert "WebGL" not in page.inner_text("body")  # the 3D scenes got a context
    assert "SAFE" in page.inner_text("#verdict")


@needs_chromium
def test_the_mode_animation_advances_when_play_is_pressed(page, tmp_path):
    mode = page.locator("#fig-mode-1")
    mode.scroll_into_view_if_needed()
    before = mode.screenshot()
    assert page.evaluate("document.getElementById('fig-mode-1').getAttribute('data-frame')") is None
    mode.locator(".updatemenu-button").first.click()
    seen = set()
    for _ in range(40):
        page.wait_for_timeout(50)
        seen.add(page.evaluate("document.getElementById('fig-mode-1').getAttribute('data-frame')"))
    seen.discard(None)
    assert len(seen) >= 3, seen  # frames named by phase, several of them passed
    after = mode.screenshot()
    (tmp_path / "mode1.png").write_bytes(after)
    assert after != before  # the picture moved
    # the slider followed the animation
    assert page.evaluate("document.getElementById('fig-mode-1')._fullLayout.sliders[0].active") > 0


@needs_chromium
def test_hover_shows_a_wheel_load_with_time_and_place(page):
    fig = page.locator("#fig-response")
    fig.scroll_into_view_if_needed()
    box = page.locator("#fig-response .nsewdrag").first.bounding_box()
    page.mouse.move(box["x"] + 0.3 * box["width"], box["y"] + 0.5 * box["height"])
    page.wait_for_function(
        "document.querySelector('#fig-response .hoverlayer').textContent.includes('kN')", timeout=5_000
    )
    text = page.locator("#fig-response .hoverlayer").text_content()
    assert "kN at t" in text and " m" in text
    # the x-axis switches to the track position
    page.locator("#fig-response .updatemenu-button").nth(1).click()
    page.wait_for_timeout(300)
    assert "track position" in page.locator("#fig-response .xtitle").text_content()
