"""The HTML notes in a real browser (Debian's chromium through Playwright), fully offline.

Every request that is not a file of the built site is blocked and counted. For each page:
no console error, no blocked request, math typeset by the site's own MathJax (no raw
``$$``, no MathJax error), every image loaded, saved widgets drawn (with the static-copy
note). Search must find "singularity". A full-page screenshot of each page goes to
``test-artifacts/notes/``.
"""
from __future__ import annotations

import atexit
import re
import shutil
from pathlib import Path

import pytest

from test_notes import NOTEBOOKS, REPO, built_site, page_of

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--no-sandbox", "--headless", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]
ARTIFACTS = REPO / "test-artifacts" / "notes"
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"

try:
    from playwright.sync_api import sync_playwright
except ImportError:  # pragma: no cover - CI installs it
    sync_playwright = None


def browser_missing() -> str | None:
    if sync_playwright is None:
        return "playwright is not installed (pip install playwright)"
    if not Path(CHROMIUM).exists() and shutil.which("chromium") is None:
        return f"{CHROMIUM} is not installed (apt-get install chromium)"
    return None


pytestmark = pytest.mark.skipif(browser_missing() is not None, reason=str(browser_missing()))

PAGES = ["index.html", *[page_of(nb) for nb in NOTEBOOKS], "genindex.html"]


@pytest.fixture(scope="session")
def site(tmp_path_factory):
    return built_site(tmp_path_factory)


_SHARED = {}


def shared_browser():
    """One Playwright and one chromium per test process (the sync API allows only one
    Playwright per thread, and test_lab_live.py needs a browser too)."""
    if "browser" not in _SHARED:
        pw = sync_playwright().start()
        exe = CHROMIUM if Path(CHROMIUM).exists() else shutil.which("chromium")
        _SHARED["pw"] = pw
        _SHARED["browser"] = pw.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        atexit.register(_close_shared)
    return _SHARED["browser"]


def _close_shared():
    browser, pw = _SHARED.pop("browser", None), _SHARED.pop("pw", None)
    try:
        if browser is not None:
            browser.close()
    finally:
        if pw is not None:
            pw.stop()


@pytest.fixture(scope="session")
def browser():
    return shared_browser()


class Visit:
    """One page, with its console errors and blocked requests recorded."""

    def __init__(self, browser, site: Path):
        self.site_prefix = site.resolve().as_uri() + "/"
        self.context = browser.new_context(viewport={"width": 1280, "height": 900})
        self.page = self.context.new_page()
        self.errors: list[str] = []
        self.blocked: list[str] = []
        self.context.route("**/*", self._route)
        self.page.on("console", self._console)
        self.page.on("pageerror", lambda exc: self.errors.append(f"page error: {exc}"))
        self.page.on("requestfailed", lambda req: self.errors.append(
            f"request failed: {req.url} ({req.failure})"))

    def _route(self, route):
        url = route.request.url
        if url.startswith(self.site_prefix):
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort()

    def _console(self, msg):
        if msg.type == "error":
            self.errors.append(f"console error: {msg.text}")

    def open(self, rel: str, query: str = ""):
        self.page.goto(self.site_prefix + rel + query, wait_until="load")
        return self.page

    def close(self):
        self.context.close()


@pytest.fixture
def visit(browser, site):
    v = Visit(browser, site)
    yield v
    v.close()


def _settle(page):
    """Wait until MathJax has typeset, widgets are drawn and images have loaded."""
    page.wait_for_function(
        "() => !window.MathJax || (window.MathJax.startup && window.MathJax.startup.promise)",
        timeout=20_000)
    page.evaluate("() => window.MathJax && window.MathJax.startup ? "
                  "window.MathJax.startup.promise.then(() => true) : true")
    views = page.locator(f'script[type="{WIDGET_VIEW}"]').count()
    if views:
        page.wait_for_function(
            f"""() => Array.from(document.querySelectorAll('script[type="{WIDGET_VIEW}"]'))
                   .every(s => s.parentElement.querySelector('.widget-subarea .jupyter-widgets'))""",
            timeout=30_000)
        # widget HTMLMath is typeset after the widgets are drawn
        page.evaluate("() => window.MathJax && MathJax.startup ? MathJax.startup.promise : null")
    page.wait_for_function("() => Array.from(document.images).every(i => i.complete)",
                           timeout=20_000)
    page.wait_for_timeout(300)


def _screenshot(page, rel: str):
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    name = re.sub(r"[^0-9A-Za-z_.-]+", "_", rel.replace(".html", "")) + ".png"
    page.screenshot(path=str(ARTIFACTS / name), full_page=True)


@pytest.mark.parametrize("rel", PAGES)
def test_page_renders_offline(visit, site, rel):
    assert (site / rel).is_file(), f"{rel} was not built"
    page = visit.open(rel)
    _settle(page)
    _screenshot(page, rel)

    assert visit.blocked == [], f"{rel} tried to load from outside the site: {visit.blocked}"
    assert visit.errors == [], f"{rel}: {visit.errors}"

    text = page.inner_text("body")
    prose = page.evaluate(  # the page text outside code blocks (code may hold TeX strings)
        "() => { const b = document.body.cloneNode(true);"
        " b.querySelectorAll('pre, code, script, style, textarea').forEach(e => e.remove());"
        " return b.textContent; }")
    assert "$$" not in prose, f"{rel}: raw $$ left on the page"
    for raw in ("\\tag{", "\\begin{", "\\frac", "\\theta"):
        assert raw not in prose, f"{rel}: untypeset TeX {raw!r} on the page"
    assert page.locator("mjx-merror").count() == 0, f"{rel}: MathJax reported a TeX error"
    has_math = page.locator(".math, .widget-htmlmath").count() > 0
    if has_math:
        assert page.locator("mjx-container").count() > 0, f"{rel}: math was not typeset"
        assert page.evaluate("() => !!(window.MathJax && MathJax.version && MathJax.version[0] === '3')")

    images = page.evaluate(
        "() => Array.from(document.images).map(i => [i.getAttribute('src').slice(0, 60), i.naturalWidth])")
    broken = [src for src, width in images if width == 0]
    assert broken == [], f"{rel}: images that did not load: {broken}"

    if page.locator('script[type="application/vnd.jupyter.widget-state+json"]').count():
        views = page.locator(f'script[type="{WIDGET_VIEW}"]').count()
        assert views > 0
        drawn = page.evaluate(
            f"""() => Array.from(document.querySelectorAll('script[type="{WIDGET_VIEW}"]')).map(s => {{
                   const w = s.parentElement.querySelector('.widget-subarea .jupyter-widgets');
                   return !!w && w.getBoundingClientRect().height > 0; }})""")
        assert all(drawn), f"{rel}: {drawn.count(False)} of {views} widgets not drawn"
        assert "Error displaying widget" not in text
        assert page.locator(".widget-static-note").count() >= 1
        sliders = page.locator(".widget-slider, .widget-hslider")
        if sliders.count():
            assert sliders.first.is_visible()

    if rel.startswith("notebooks/"):
        _check_chapter_page(page, site, rel)


def _check_chapter_page(page, site: Path, rel: str):
    """Equation numbers (3.x) as the chapter's, erratum boxes that stand out, navigation."""
    src = (site / rel).read_text(encoding="utf-8")
    tags = set(re.findall(r"\\tag\{(3\.[0-9]+[a-z]?)\}", src))
    shown = set(page.evaluate(
        "() => Array.from(document.querySelectorAll('mjx-container [id^=\"mjx-eqn\"]'))"
        ".map(e => e.id.replace('mjx-eqn:', ''))"))
    assert tags <= shown, f"{rel}: tags not rendered as (3.x): {sorted(tags - shown)}"
    for tag in tags:  # MathJax names the label cell after the tag; CHTML draws it with CSS
        width = page.locator(f'[id="mjx-eqn:{tag}"]').first.evaluate(
            "e => e.getBoundingClientRect().width")
        assert width > 0, f"{rel}: equation label ({tag}) has no width"

    boxes = page.locator("div.admonition.erratum")
    for i in range(boxes.count()):
        border, background, width, title_bg, title = boxes.nth(i).evaluate(
            "e => { const s = getComputedStyle(e); const t = e.querySelector('.admonition-title');"
            " return [s.borderLeftColor, s.backgroundColor, s.borderLeftWidth,"
            " t ? getComputedStyle(t).backgroundColor : null, t ? t.innerText : ''] }")
        assert border == "rgb(180, 0, 45)" and float(width.rstrip("px")) >= 6, (rel, border, width)
        assert background not in ("rgba(0, 0, 0, 0)", "rgb(255, 255, 255)"), (rel, background)
        assert title_bg == "rgb(180, 0, 45)", (rel, title_bg)
        assert title.strip().lower().startswith("erratum"), (rel, title)

    assert page.locator(".bd-sidenav a").count() >= len(NOTEBOOKS)
    assert page.locator(".prev-next-area a").count() >= 1
    href = page.locator("a.nb-source").first.get_attribute("href")
    assert (site / "notebooks" / href).is_file(), href


def test_search_finds_singularity(visit, site):
    page = visit.open("search.html", "?q=singularity")
    page.wait_for_function(
        "() => document.querySelectorAll('#search-results li').length > 0", timeout=30_000)
    results = page.inner_text("#search-results")
    _screenshot(page, "search_singularity")
    assert visit.blocked == [] and visit.errors == [], (visit.blocked, visit.errors)
    hits = page.locator("#search-results li a").all_inner_texts()
    assert any("singular" in h.lower() for h in hits), results[:500]
