"""The HTML notes in a real browser (Debian's chromium through Playwright), fully offline.

Every request that is not a file of the built site is blocked and counted. For each page:
no console error, no blocked request, math typeset by the site's own MathJax (no raw
``$$``, no MathJax error), every image loaded, saved widgets drawn (with their note).
Search must find "singularity". A full-page screenshot of each page goes to
``test-artifacts/notes/``.

The explorers are driven live in a site built from a notebook that shows each of them
(site_helpers.explorer_site): sliders are moved, every number shown is compared with
course_lib evaluated here at the same joint values (1e-9), the drawing must change, the 3D
view is dragged, and update times are printed. Explorers on the chapter pages are driven too.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

from site_helpers import EXPLORER_CELLS, NOTEBOOKS, REPO, WIDGET_VIEW, browser_missing, explorer_site, page_of

ARTIFACTS = REPO / "test-artifacts" / "notes"

pytestmark = pytest.mark.skipif(browser_missing() is not None, reason=str(browser_missing()))

PAGES = ["index.html", *[page_of(nb) for nb in NOTEBOOKS], "genindex.html"]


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



# ================================================================ live explorers in the site
import json  # noqa: E402
import statistics  # noqa: E402

import numpy as np  # noqa: E402

import course_lib as cl  # noqa: E402

TOL = 1e-9
UPDATE_TIMES: dict[str, list[float]] = {}


@pytest.fixture(scope="module")
def explorers(browser, tmp_path_factory):
    """The explorer page, opened once; yields {key: locator of its .rc-explorer} and the visit."""
    site = explorer_site(tmp_path_factory)
    v = Visit(browser, site)
    page = v.open("notebooks/01-explorers.html")
    _settle(page)
    page.wait_for_function(f"() => document.querySelectorAll('.rc-explorer').length === {len(EXPLORER_CELLS)}",
                           timeout=30_000)
    roots = page.locator(".rc-explorer")
    yield {key: roots.nth(i) for i, key in enumerate(EXPLORER_CELLS)}, v
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / "explorers_after_driving.png"), full_page=True)
    v.close()
    if UPDATE_TIMES:
        print("\nexplorer update times in chromium (ms, input event -> DOM updated and laid out):")
        for key, times in UPDATE_TIMES.items():
            print(f"  {key:14s} median {statistics.median(times):6.2f}  max {max(times):6.2f}  (n={len(times)})")


def _set(root, name, value):
    """Move the slider ``name`` to ``value`` as a reader does (an input event); returns the
    time from the event to the explorer's DOM being updated and laid out, in ms."""
    return root.evaluate(
        """(root, [name, value]) => {
             const input = root.querySelector(`input.rc-slider[data-name="${name}"]`);
             const t0 = performance.now();
             input.value = value;
             input.dispatchEvent(new Event("input", { bubbles: true }));
             root.getBoundingClientRect();
             return performance.now() - t0;
           }""", [name, value])


def _timed_set(key, root, name, value):
    ms = _set(root, name, value)
    UPDATE_TIMES.setdefault(key, []).append(ms)
    return ms


def _values(root, selector):
    return root.evaluate(
        "(root, sel) => Array.from(root.querySelectorAll(sel)).map(e => Number(e.getAttribute('data-value')))",
        selector)


def _attr(root, selector, name):
    return root.locator(selector).first.get_attribute(name)


def _q(root):
    return np.array(json.loads(root.get_attribute("data-q")))


def _drawing(root):
    """Everything that moves in the explorer's SVG, as text (to see that it changed)."""
    return root.evaluate("root => Array.from(root.querySelectorAll('.rc-moving polyline, .rc-moving circle, "
                         ".rc-moving rect, .rc-moving line, circle.rc-marker'))"
                         ".map(e => e.getAttribute('points') || [e.getAttribute('cx'), e.getAttribute('cy'), "
                         "e.getAttribute('x'), e.getAttribute('width'), e.getAttribute('x2')].join()).join(';')")


def _check_axes(root, selector, J_rows):
    """The drawn ellipse's semi-axes are the singular values of those rows of J."""
    axes = np.array(json.loads(_attr(root, selector, "data-axes")))
    got = np.sort(np.linalg.norm(axes, axis=1))[::-1]
    want = np.linalg.svd(J_rows, compute_uv=False)
    want = np.concatenate([want, np.zeros(len(got) - len(want))])
    np.testing.assert_allclose(got, want, rtol=0, atol=TOL)


def _arm_matches_course_lib(root, arm, rows, singular_ratio=0.05):
    q = _q(root)
    J = np.asarray(arm.jacobian(q))
    Jb = J[rows]
    shown = np.array(_values(root, "table.robocourse-J td")).reshape(Jb.shape)
    np.testing.assert_allclose(shown, Jb, rtol=0, atol=TOL)
    det_attr = _attr(root, ".robocourse-detj-value", "data-value")
    if len(rows) == arm.n:
        assert abs(float(det_attr) - np.linalg.det(Jb)) < TOL
        assert f"det J = {np.linalg.det(Jb):.4f}".replace("-0.0000", "0.0000") in root.inner_text()
    else:
        assert det_attr is None and "not square" in root.locator(".robocourse-detj").inner_text()
    man = float(_attr(root, ".robocourse-manipulability", "data-value"))
    assert abs(man - cl.manipulability(Jb)) < TOL
    sv = np.linalg.svd(Jb, compute_uv=False)
    ratio = float(_attr(root, ".robocourse-manipulability", "data-ratio"))
    assert abs(ratio - sv[-1] / sv[0]) < TOL
    near = _attr(root, ".robocourse-singular", "data-near") == "1"
    assert near == (sv[-1] / sv[0] < singular_ratio)
    warning = root.locator(".robocourse-singular").inner_text()
    assert ("near a singularity" in warning) == near
    return q, J


ARMS = {
    "rr": (cl.robots.planar_rr(0.5, 0.5), [0, 1], [("q0", [20.0, -60.0, 135.0]), ("q1", [-30.0, 30.0, 1.0, 0.0])]),
    "3r": (cl.robots.planar_3r(0.5, 0.5, 0.1), [0, 1, 5], [("q1", [90.0, 45.0, 0.3, 0.0]), ("q2", [-30.0, 60.0])]),
    "elbow": (cl.robots.elbow(0.5, 0.5), [0, 1, 2], [("q2", [-60.0, 0.0, 35.0]), ("q0", [-120.0, 10.0])]),
    "rrp": (cl.robots.rrp_spherical(), [0, 1, 2], [("q2", [0.8, 0.05, 0.0]), ("q1", [20.0, 0.0, -45.0])]),
}


@pytest.mark.parametrize("key", list(ARMS))
def test_arm_explorer_is_live_offline_and_equals_course_lib(explorers, key):
    roots, v = explorers
    root = roots[key]
    arm, rows, moves = ARMS[key]
    q0 = _q(root)
    _, J0 = _arm_matches_course_lib(root, arm, rows)
    before = _drawing(root)
    prismatic = dict(zip((f"q{i}" for i in range(arm.n)), arm.joint_types))
    seen_near = set()
    for name, values in moves:
        for value in values:
            _timed_set(key, root, name, value)
            q = _q(root)
            j = int(name[1:])
            expect = value if prismatic[name] == "P" else np.radians(value)
            assert abs(q[j] - expect) < 1e-12, (name, value, q)
            _, J = _arm_matches_course_lib(root, arm, rows)
            selector = ".rc-ellipse"
            _check_axes(root, selector, J[:2] if arm.n == 2 or rows == [0, 1, 5] else J[:3])
            seen_near.add(_attr(root, ".robocourse-singular", "data-near"))
            after = _drawing(root)
            assert after != before, f"{key}: the drawing did not change for {name} = {value}"
            before = after
    assert not np.allclose(_q(root), q0)
    assert seen_near == {"0", "1"}, f"{key}: the moves should pass near a singularity and away from it"
    assert v.blocked == [] and v.errors == [], (v.blocked, v.errors)


def test_arm_explorer_slider_drag_with_the_mouse(explorers):
    roots, v = explorers
    root = roots["3r"]
    slider = root.locator('input.rc-slider[data-name="q0"]')
    slider.scroll_into_view_if_needed()
    before_q, before = _q(root), _drawing(root)
    box = slider.bounding_box()
    page = root.page
    page.mouse.move(box["x"] + box["width"] * 0.5, box["y"] + box["height"] / 2)
    page.mouse.down()
    page.mouse.move(box["x"] + box["width"] * 0.8, box["y"] + box["height"] / 2, steps=6)
    page.mouse.up()
    q = _q(root)
    assert q[0] != before_q[0] and _drawing(root) != before
    _arm_matches_course_lib(root, ARMS["3r"][0], ARMS["3r"][1])
    assert root.locator('.rc-readout').first.inner_text() == f"{np.degrees(q[0]):.1f}"


def test_elbow_3d_view_rotates_by_dragging(explorers):
    roots, v = explorers
    root = roots["elbow"]
    view = root.locator("svg.rc-view3d")
    view.scroll_into_view_if_needed()
    az0, el0 = float(view.get_attribute("data-az")), float(view.get_attribute("data-el"))
    q0, before = _q(root), _drawing(root)
    box = view.bounding_box()
    page = root.page
    x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(x, y)
    page.mouse.down()
    page.mouse.move(x + 80, y + 30, steps=8)
    page.mouse.up()
    az, el = float(view.get_attribute("data-az")), float(view.get_attribute("data-el"))
    assert abs(az - (az0 - 40)) < 1e-6 and abs(el - (el0 + 15)) < 1e-6, (az0, az, el0, el)
    assert _drawing(root) != before                     # the projection changed ...
    np.testing.assert_array_equal(_q(root), q0)          # ... not the arm
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    root.screenshot(path=str(ARTIFACTS / "elbow_explorer_rotated.png"))
    assert v.errors == []


def test_repeatability_explorer_is_live_offline_and_equals_course_lib(explorers):
    roots, v = explorers
    root = roots["repeatability"]
    a = (0.5, 0.5, 0.1)
    arm = cl.robots.planar_3r(*a)
    before = _drawing(root)
    moves = [("e0", 0.2), ("e2", 0.05), ("x", 0.3), ("y", 0.6), ("phi", 60), ("x", -0.4)]
    for name, value in moves:
        _timed_set("repeatability", root, name, value)
        pose = json.loads(root.get_attribute("data-pose"))
        q_ik = cl.ik_planar_3r(pose["x"], pose["y"], pose["phi"], *a, elbow=pose["elbow"])
        q = _q(root)
        np.testing.assert_allclose(q, q_ik, rtol=0, atol=TOL)
        J = cl.reduce(arm.jacobian(q), "planar")
        res = cl.repeatability(J, np.array(pose["e"]))
        shown = np.array(_values(root, "tr.rc-sign-row td[data-value]")).reshape(8, 3)
        np.testing.assert_allclose(shown, res.table, rtol=0, atol=TOL)
        bound = np.array(json.loads(_attr(root, ".robocourse-bounds", "data-value")))
        np.testing.assert_allclose(bound, res.bound, rtol=0, atol=TOL)
        assert f"{1000 * res.bound[0]:.3f} mm" in root.locator(".robocourse-bounds").inner_text()
        after = _drawing(root)
        assert after != before, f"the drawing did not change for {name} = {value}"
        before = after
    root.locator('button.rc-toggle[data-value="up"]').click()
    q = _q(root)
    assert q[1] < 0
    _set(root, "x", 1.1)                                        # out of reach
    assert _q(root) is not None and root.get_attribute("data-q") == "null"
    assert "out of reach" in root.locator(".robocourse-bounds").inner_text()
    assert v.blocked == [] and v.errors == [], (v.blocked, v.errors)


def test_singularity_approach_is_live_offline_and_equals_course_lib(explorers):
    roots, v = explorers
    root = roots["singularity"]
    arm = cl.robots.planar_rr(0.5, 0.5)
    before = _drawing(root)
    for deg in (-60.0, -30.0, -10.0, -2.0, -0.5):
        _timed_set("singularity", root, "theta2", deg)
        q = _q(root)
        np.testing.assert_allclose(q, [-np.radians(deg) / 2, np.radians(deg)], rtol=0, atol=1e-15)
        J = arm.jacobian(q)[:2]
        assert abs(float(_attr(root, ".robocourse-detj-value", "data-value")) - np.linalg.det(J)) < TOL
        qd = np.array(json.loads(_attr(root, ".robocourse-qdot", "data-value")))
        np.testing.assert_allclose(qd, cl.joint_velocities(J, [1.0, 0.0]), rtol=TOL, atol=TOL)
        after = _drawing(root)
        assert after != before
        before = after
    _set(root, "theta2", -90.0)
    root.locator("button.rc-play").click()                      # the play button moves theta2
    root.page.wait_for_function("r => JSON.parse(r.getAttribute('data-q'))[1] > -1.4", arg=root.element_handle(),
                                timeout=10_000)
    root.locator("button.rc-play").click()                      # pause
    assert v.blocked == [] and v.errors == [], (v.blocked, v.errors)


def test_nullspace_explorer_is_live_offline_and_equals_course_lib(explorers):
    roots, v = explorers
    root = roots["nullspace"]
    a = (0.5, 0.4, 0.3)
    arm = cl.robots.planar_3r(*a)
    tool_px, elbows = set(), []
    for deg in (-60.0, -20.0, 25.0, 70.0):
        _timed_set("nullspace", root, "phi", deg)
        pose = json.loads(root.get_attribute("data-pose"))
        q = _q(root)
        np.testing.assert_allclose(q, cl.ik_planar_3r(pose["x"], pose["y"], np.radians(deg), *a), rtol=0, atol=TOL)
        np.testing.assert_allclose(arm.fkine(q)[:2, 3], [pose["x"], pose["y"]], atol=1e-12)
        J = cl.reduce(arm.jacobian(q), "xy")
        np.testing.assert_allclose(np.array(_values(root, "table.robocourse-J td")).reshape(2, 3), J, rtol=0, atol=TOL)
        P = np.eye(3) - np.linalg.pinv(J) @ J
        n = P[:, 2] / np.linalg.norm(P[:, 2])
        np.testing.assert_allclose(_values(root, "table.robocourse-null td"), n, rtol=0, atol=TOL)
        np.testing.assert_allclose(json.loads(_attr(root, "table.robocourse-null", "data-projector")), P, atol=TOL)
        np.testing.assert_allclose(json.loads(_attr(root, ".robocourse-jn", "data-value")), [0, 0], atol=1e-12)
        assert abs(float(_attr(root, ".robocourse-manipulability", "data-value")) - cl.manipulability(J)) < TOL
        pts = _attr(root, ".rc-links", "points").split()
        tool_px.add(pts[-1])
        elbows.append(pts[1])
    assert len(tool_px) == 1, f"the tool point moved: {tool_px}"
    assert len(set(elbows)) == 4, "the elbow did not move"
    assert v.blocked == [] and v.errors == [], (v.blocked, v.errors)


def test_updates_fit_in_a_frame(explorers):
    """Speed: the median update of every explorer is printed; the hard figure (16 ms) is in
    benchmarks/run.py, here only a generous bound against a regression by a factor."""
    roots, v = explorers
    for key, name, values in (("3r", "q1", np.linspace(30, 150, 25)), ("elbow", "q1", np.linspace(-40, 80, 25)),
                              ("repeatability", "phi", np.linspace(60, 120, 25)),
                              ("nullspace", "phi", np.linspace(-50, 50, 25))):
        for value in values:
            _timed_set(key, roots[key], name, float(value))
    # rotating the elbow's 3D view: pointer moves, each redrawing the floor, arm and ellipsoid
    UPDATE_TIMES["elbow 3D drag"] = roots["elbow"].evaluate(
        """root => {
             const svg = root.querySelector("svg.rc-view3d"), r = svg.getBoundingClientRect();
             const at = (type, dx) => new PointerEvent(type, { clientX: r.x + 100 + dx, clientY: r.y + 100,
                                                               pointerId: 1, bubbles: true });
             svg.dispatchEvent(at("pointerdown", 0));
             const times = [];
             for (let k = 1; k <= 25; k++) {
               const t0 = performance.now();
               svg.dispatchEvent(at("pointermove", 4 * k));
               root.getBoundingClientRect();
               times.push(performance.now() - t0);
             }
             svg.dispatchEvent(at("pointerup", 100));
             return times;
           }""")
    medians = {key: statistics.median(t) for key, t in UPDATE_TIMES.items()}
    print("median update ms:", {k: round(m, 2) for k, m in medians.items()})
    assert max(medians.values()) < 100, medians


def test_generated_javascript_kinematics_equal_course_lib(explorers):
    """_codegen's JavaScript target, run by chromium, against the Python chain (to 1e-12)."""
    from course_lib import _codegen

    roots, _ = explorers
    page = roots["rr"].page
    rng = np.random.default_rng(7)
    arms = [cl.robots.planar_rr(0.5, 0.4), cl.robots.planar_3r(0.5, 0.5, 0.1), cl.robots.elbow(0.5, 0.4, 0.2),
            cl.robots.rrp_spherical(), cl.robots.elbow_spherical_wrist(0.5, 0.4, 0.1),
            cl.robots.scara(0.4, 0.3, 0.2, 0.05),
            cl.robots.stanford(0.15, 0.1), cl.robots.puma560()]
    for arm in arms:
        qs = rng.uniform(-3.0, 3.0, size=(5, arm.n))
        qs[:, [i for i, t in enumerate(arm.joint_types) if t == "P"]] = rng.uniform(0.1, 0.9)
        qs[0] = 0.0
        for kind in ("jacobian", "transforms"):
            body = _codegen.javascript(arm, kind)
            got = np.array(page.evaluate(
                "([n, body, qs]) => { const f = new Function(...Array.from({length: n}, (_, j) => 'q' + j), body);"
                " return qs.map(q => f(...q)); }", [arm.n, body, qs.tolist()]))
            want = np.array([np.asarray(arm.jacobian(q)).ravel() if kind == "jacobian"
                             else np.asarray(arm.transforms(q)).ravel() for q in qs])
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-12, err_msg=f"{arm.name} {kind}")


def test_explorers_on_the_chapter_pages_respond(visit, site):
    """Every explorer saved in a chapter notebook is drawn live on its page and follows a slider."""
    total = 0
    for nb in NOTEBOOKS:
        data = json.loads(nb.read_text(encoding="utf-8"))
        state = data.get("metadata", {}).get("widgets", {}).get(
            "application/vnd.jupyter.widget-state+json", {}).get("state", {})
        views = {o["data"][WIDGET_VIEW]["model_id"] for c in data["cells"] if c["cell_type"] == "code"
                 for o in c.get("outputs", []) if WIDGET_VIEW in o.get("data", {})}
        fronts = [m for m in state.values()
                  if m["state"].get("_anywidget_id") == "course_lib.pictures.widgets.ExplorerFront"]
        shown = [m for m in fronts if any(f"IPY_MODEL_{mid}" in json.dumps(state.get(vid, {}))
                                          for vid in views for mid in [_model_id(state, m)])]
        if not shown:
            continue
        page = visit.open(page_of(nb))
        _settle(page)
        page.wait_for_function(f"() => document.querySelectorAll('.rc-explorer').length >= {len(shown)}",
                               timeout=30_000)
        roots = page.locator(".rc-explorer")
        for i in range(roots.count()):
            root = roots.nth(i)
            first = root.locator("input.rc-slider").first
            name = first.get_attribute("data-name")
            before, updates = _drawing(root), root.get_attribute("data-updates")
            lo, hi = float(first.get_attribute("min")), float(first.get_attribute("max"))
            _set(root, name, lo + 0.37 * (hi - lo))
            assert root.get_attribute("data-updates") != updates, f"{nb.name}: explorer {i} did not update"
            assert _drawing(root) != before, f"{nb.name}: explorer {i} did not redraw"
            total += 1
        assert visit.blocked == [] and visit.errors == [], (nb.name, visit.blocked, visit.errors)
    print(f"\n{total} explorers driven on the chapter pages")


def _model_id(state, model):
    for mid, m in state.items():
        if m is model:
            return mid
    return None
