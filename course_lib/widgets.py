"""Interactive explorers for the notes (ipywidgets), with a headless path.

Each explorer draws into a matplotlib Agg :class:`~matplotlib.figure.Figure` (no pyplot, no
front end needed) and shows it as PNG bytes in an :class:`ipywidgets.Image`. Moving a slider
calls :meth:`update`, which changes the existing artists (``set_data``, ``set_offsets``,
``set_bounds``) and re-renders that one image: nothing is rebuilt. So the explorers run under
``MPLBACKEND=Agg`` in a notebook executed by nbclient, in tests (call ``update`` directly) and in
JupyterLab, where the sliders are live.

* :class:`ArmExplorer` - joint sliders; the arm, J in the chapter's notation and as numbers,
  det J, manipulability, the velocity ellipse, a near-singularity warning.
  :func:`arm_explorer` builds one for a catalogue robot ("planar_rr", "planar_3r", "elbow", ...).
* :class:`RepeatabilityExplorer` - joint errors and a tool position in; the 2^n predicted tool
  errors and the worst-case bounds out (Example 3.2).
* :class:`SingularityApproach` - the RR arm moving along Example 3.4's path toward theta2 = 0,
  with the demanded joint velocities.

Stable hooks for browser tests: the det J readout is an HTML widget with CSS class
``robocourse-detj``; the warning has ``robocourse-singular``; the static-HTML note has
``robocourse-static-note``. Sliders are labelled in degrees; every method takes radians.
"""
from __future__ import annotations

import html
import math

import numpy as np

__all__ = [
    "STATIC_NOTE",
    "ArmExplorer",
    "arm_explorer",
    "RepeatabilityExplorer",
    "SingularityApproach",
]

STATIC_NOTE = (
    "<div class='robocourse-static-note' style='font-size:90%;color:#555;'>"
    "The sliders recompute only while a Python kernel runs this notebook (JupyterLab, "
    "<code>robocourse lab</code>); a static copy of the page shows the state saved when the "
    "notebook was executed."
    "</div>"
)


def _widgets():
    import ipywidgets

    return ipywidgets


def _figure(figsize, ncols=1, three_d=(False,), dpi=90):
    """An Agg figure (no pyplot) with ``ncols`` axes; 3D where ``three_d[i]``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    axes = []
    for i in range(ncols):
        proj = "3d" if (three_d[i] if i < len(three_d) else False) else None
        axes.append(fig.add_subplot(1, ncols, i + 1, projection=proj))
    return fig, axes


def _signed(v, digits=3):
    """'+1.234' / '-1.234', with values that round to zero shown as '0.000' (no '-0.000')."""
    if abs(v) < 0.5 * 10 ** -digits:
        return f"{0.0:.{digits}f}"
    return f"{v:+.{digits}f}"


def _image_widget(fig):
    """An ipywidgets.Image shown at the figure's own pixel size (not stretched, so it stays sharp)."""
    W = _widgets()
    w_px = int(round(fig.get_figwidth() * fig.dpi))
    return W.Image(format="png", layout=W.Layout(width=f"{w_px}px", max_width="100%", height="auto",
                                                 object_fit="contain"))


def _axes_key(ax):
    key = (tuple(ax.get_position().bounds), ax.get_xlim(), ax.get_ylim())
    if hasattr(ax, "get_zlim"):
        key += (ax.get_zlim(), ax.elev, ax.azim)
    return key


def _moving_artists(fig):
    """What an update may move: the axes' lines, collections, patches, texts and images."""
    out = []
    for ax in fig.axes:
        out.extend(ax.lines)
        out.extend(ax.collections)
        out.extend(ax.patches)
        out.extend(ax.texts)
        out.extend(ax.images)
    return out


def _matrix_tex(M, fmt="{:.4f}"):
    M = np.atleast_2d(np.asarray(M, dtype=float))
    rows = []
    for r in M:
        rows.append(" & ".join(fmt.format(0.0 if abs(v) < 5e-13 else v) for v in r))
    return r"\begin{bmatrix}" + r" \\ ".join(rows) + r"\end{bmatrix}"


_ROW_NAMES = ["v_x", "v_y", "v_z", r"\omega_x", r"\omega_y", r"\omega_z"]
_ROWSETS = {"full": [0, 1, 2, 3, 4, 5], "planar": [0, 1, 5], "position": [0, 1, 2], "xy": [0, 1]}


class _Explorer:
    """Shared display plumbing: ``.widget`` is the ipywidgets box; showing the explorer shows it.

    The text/plain form is a stable one-line description (no widget reprs, no model ids), so
    stored outputs compare cleanly under nbval.
    """

    widget = None
    #: re-render the picture on every update (False for headless probes and tests: faster)
    render = True

    def _repr_mimebundle_(self, include=None, exclude=None):
        bundle = self.widget._repr_mimebundle_(include=include, exclude=exclude)
        if isinstance(bundle, tuple):  # (data, metadata)
            bundle = bundle[0]
        bundle = dict(bundle or {})
        bundle["text/plain"] = self._plain()
        return bundle

    def _plain(self):
        return f"{type(self).__name__}"

    def _refresh(self, force=False):
        if self.render or force:
            self.image.value = self._frame()

    _blit = None  # (key, background, artists) once the static part has been drawn

    def _frame(self):
        """The picture as PNG bytes, by blitting: axes, ticks, labels and titles are drawn once
        (layout frozen after the first frame) and only the moving artists are redrawn on top.
        The background is drawn again whenever an axis' limits or a 3D view change."""
        from . import _render

        fig = self.fig
        key = tuple(_axes_key(ax) for ax in fig.axes)
        if self._blit is None or self._blit[0] != key:
            _render.freeze_layout(fig)
            moving = _moving_artists(fig)
            for a in moving:
                a.set_animated(True)
            fig.canvas.draw()
            self._blit = (tuple(_axes_key(ax) for ax in fig.axes), fig.canvas.copy_from_bbox(fig.bbox))
        canvas = fig.canvas
        canvas.restore_region(self._blit[1])
        for a in _moving_artists(fig):
            a.set_animated(True)
            if a.get_visible():
                fig.draw_artist(a)
        return _render.png_from_canvas(canvas)

    @property
    def png(self):
        """The current picture as PNG bytes (rendered now if ``render`` is off)."""
        if not self.render:
            self._refresh(force=True)
        return self.image.value


# ---------------------------------------------------------------------------------------------
# (a) arm explorer
# ---------------------------------------------------------------------------------------------

class ArmExplorer(_Explorer):
    """Joint sliders -> arm drawing, J (symbolic and numeric), det J, manipulability, ellipse.

    Parameters
    ----------
    arm : numeric :class:`course_lib.SerialArm`
    q0 : initial joint values (radians / metres); default a bent pose.
    rows : "xy", "planar", "position", "full" or a list of row indices of J (default: "xy" for
        a planar 2-joint arm, "planar" for a planar 3-joint arm, "position" for a spatial 3-joint
        arm, "full" otherwise). det J is shown when the chosen block is square.
    symbolic : a sympy Matrix of the same block in the chapter's notation (default: derived from
        ``sym_arm`` or from ``arm.symbolic()``); False shows no symbolic J (faster).
    sym_arm : a symbolic arm (e.g. ``cl.robots.planar_3r()`` with symbol lengths) for the J shown.
    singular_ratio : the arm is "near a singularity" when sigma_min / sigma_max of the block is
        below this (default 0.05).
    ellipse_scale : the velocity ellipse (tool velocities for |qdot| = 1 rad/s) is drawn at this
        scale, in metres per (m/s).
    """

    def __init__(self, arm, q0=None, *, rows=None, symbolic=None, sym_arm=None,
                 singular_ratio=0.05, ellipse_scale=0.3, title=None, dims=None, render=True):
        from . import plotting

        self.render = bool(render)
        W = _widgets()
        self.arm = arm
        n = arm.n
        if q0 is None:
            q0 = [0.0 if t == "P" else (math.radians(30.0) if i % 2 == 0 else math.radians(60.0))
                  for i, t in enumerate(arm.joint_types)]
            q0 = [0.5 if t == "P" else v for v, t in zip(q0, arm.joint_types)]
        q0 = np.asarray(q0, dtype=float)
        if q0.shape != (n,):
            raise ValueError(f"ArmExplorer: q0 must have {n} joint values, got shape {q0.shape}")
        T = arm.transforms(q0)
        planar = plotting._looks_planar(np.asarray(T))
        if rows is None:
            rows = ("xy" if n == 2 else "planar" if n == 3 else "full") if planar else (
                "position" if n == 3 else "full")
        self.rows_name = rows if isinstance(rows, str) else "custom"
        self.rows = list(_ROWSETS[rows]) if isinstance(rows, str) else [int(r) for r in rows]
        self.square = len(self.rows) == n
        self.singular_ratio = float(singular_ratio)
        self.ellipse_scale = float(ellipse_scale)
        self.title = title or arm.name

        # symbolic J block in the chapter's notation
        self.symbolic = None if symbolic is False else symbolic
        if symbolic is None:
            try:
                sa = (sym_arm if sym_arm is not None else arm).symbolic()
                Js = sa.jacobian()
                self.symbolic = Js.extract(self.rows, list(range(n)))
            except Exception:  # symbolic derivation is a bonus; the explorer works without it
                self.symbolic = None
        tex_sym = ""
        if self.symbolic is not None:
            import course_lib as cl

            tex_sym = cl.tex(self.symbolic)
        lhs = r"\begin{bmatrix}" + r" \\ ".join(_ROW_NAMES[r] for r in self.rows) + r"\end{bmatrix}"

        # figure
        self.dims = dims or (2 if planar else 3)
        self.fig, (self.ax,) = _figure((4.6, 4.4), 1, three_d=(self.dims == 3,))
        self.drawing = plotting.draw_arm(arm, q0, ax=self.ax, dims=self.dims, frames=[0])
        self.ax.set_title(self.title, fontsize=10)
        if self.dims == 2:
            (self.ellipse,) = self.ax.plot([], [], "-", color=plotting.OKABE_ITO["blue"], lw=1.6,
                                           label=f"velocity ellipse (x{self.ellipse_scale:g})")
            self.ellipse3 = []
            self.ax.legend(loc="lower left", fontsize=7)
        else:
            self.ellipse = None
            self.ellipse3 = [self.ax.plot([], [], [], "-", color=plotting.OKABE_ITO["blue"],
                                          lw=1.2)[0] for _ in range(3)]
        self.warn_text = self.ax.text2D(0.02, 0.97, "", transform=self.ax.transAxes,
                                        color=plotting.OKABE_ITO["vermillion"], fontsize=9,
                                        va="top") if self.dims == 3 else self.ax.text(
            0.02, 0.97, "", transform=self.ax.transAxes, color=plotting.OKABE_ITO["vermillion"],
            fontsize=9, va="top")

        # widgets
        self.sliders = []
        for i, t in enumerate(arm.joint_types):
            if t == "R":
                s = W.FloatSlider(value=math.degrees(q0[i]), min=-180.0, max=180.0, step=0.1,
                                  description=f"θ{i + 1} (deg)", continuous_update=True,
                                  readout_format=".1f", style={"description_width": "70px"})
            else:
                s = W.FloatSlider(value=q0[i], min=0.0, max=1.0, step=0.01,
                                  description=f"d{i + 1} (m)", continuous_update=True,
                                  readout_format=".2f", style={"description_width": "70px"})
            s.observe(self._on_slider, names="value")
            self.sliders.append(s)
        self.image = _image_widget(self.fig)
        self.sym_html = W.HTMLMath(
            value=(f"$${lhs} = J(q)\\,\\dot q,\\qquad J(q) = {tex_sym}$$" if tex_sym else ""))
        self.num_html = W.HTMLMath(value="")
        self.det_html = W.HTML(value="")
        self.det_html.add_class("robocourse-detj")
        self.manip_html = W.HTML(value="")
        self.manip_html.add_class("robocourse-manipulability")
        self.status_html = W.HTML(value="")
        self.status_html.add_class("robocourse-singular")
        note = W.HTML(value=STATIC_NOTE)
        readouts = W.VBox([self.num_html, self.det_html, self.manip_html, self.status_html],
                          layout=W.Layout(min_width="300px"))
        self.widget = W.VBox([
            W.HTML(value=f"<b>Arm explorer: {html.escape(self.title)}</b> "
                         "(sliders in degrees; computations in radians)"),
            W.HBox([W.VBox(self.sliders), readouts]),
            self.sym_html,
            self.image,
            note,
        ])
        self._quiet = False
        self.q = q0
        self.update(q0)

    def _plain(self):
        return f"ArmExplorer({self.title}, rows={self.rows_name})"

    def _on_slider(self, _change):
        if self._quiet:
            return
        q = np.array([math.radians(s.value) if t == "R" else s.value
                      for s, t in zip(self.sliders, self.arm.joint_types)])
        self._redraw(q)

    # -- public -----------------------------------------------------------------------------
    def update(self, q):
        """Move to joint values ``q`` (radians / metres): sliders, readouts and drawing."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.arm.n,) or not np.all(np.isfinite(q)):
            raise ValueError(f"update: q must be {self.arm.n} finite joint values, got {q!r}")
        self._quiet = True
        try:
            for s, t, v in zip(self.sliders, self.arm.joint_types, q):
                val = math.degrees(v) if t == "R" else v
                s.value = min(max(val, s.min), s.max)
        finally:
            self._quiet = False
        self._redraw(q)
        return self

    @property
    def det_text(self):
        """The det J readout as plain text (what a browser test reads from ``.robocourse-detj``)."""
        import re

        return html.unescape(re.sub(r"<[^>]+>", "", self.det_html.value)).strip()

    # -- internals ---------------------------------------------------------------------------
    def _redraw(self, q):
        from . import plotting

        self.q = q
        J = np.asarray(self.arm.jacobian(q), dtype=float)
        Jb = J[self.rows, :]
        self.J = Jb
        sv = np.linalg.svd(Jb, compute_uv=False)
        ratio = float(sv[-1] / sv[0]) if sv[0] > 0 else 0.0
        if len(self.rows) < self.arm.n:
            ratio = float(sv[-1] / sv[0]) if len(sv) else 0.0
        self.manipulability = float(np.sqrt(max(np.linalg.det(Jb @ Jb.T), 0.0)))
        self.det = float(np.linalg.det(Jb)) if self.square else None
        self.near_singular = ratio < self.singular_ratio
        self.sigma_ratio = ratio

        self.num_html.value = f"$$J(q) = {_matrix_tex(Jb)}$$"
        if self.square:
            self.det_html.value = (f"<span class='robocourse-detj-value'>det J = {self.det:.4f}</span>")
        else:
            self.det_html.value = ("det J: not defined (J is "
                                   f"{Jb.shape[0]}&times;{Jb.shape[1]}, not square)")
        self.manip_html.value = (f"manipulability &radic;det(J J<sup>T</sup>) = "
                                 f"{self.manipulability:.4f}; &sigma;<sub>min</sub>/&sigma;<sub>max</sub>"
                                 f" = {ratio:.3f}")
        if self.near_singular:
            self.status_html.value = ("<b style='color:#D55E00'>&#9888; near a singularity</b> "
                                      "(J loses rank: some tool velocities need huge joint rates)")
        else:
            self.status_html.value = "<span style='color:#009E73'>away from singularities</span>"

        self.drawing.update(q)
        colour = plotting.OKABE_ITO["vermillion"] if self.near_singular else plotting.OKABE_ITO["black"]
        self.drawing.links.set_color(colour)
        self.warn_text.set_text("near a singularity" if self.near_singular else "")
        p = np.asarray(self.arm.fkine(q), dtype=float)[:3, 3]
        if self.dims == 2:
            pts = plotting.ellipse_points(J, p[:2], self.ellipse_scale, rows=(0, 1))
            self.ellipse.set_data(pts[:, 0], pts[:, 1])
        else:
            for line, pts in zip(self.ellipse3, plotting.ellipsoid_sections(J, p, self.ellipse_scale)):
                line.set_data_3d(pts[:, 0], pts[:, 1], pts[:, 2])
        self._refresh()


def arm_explorer(robot="planar_3r", lengths=None, q0=None, **kw):
    """An :class:`ArmExplorer` for a catalogue robot, with J shown in symbols.

    ``robot`` is a name in :mod:`course_lib.robots` ("planar_rr", "planar_3r", "elbow", ...);
    ``lengths`` the numbers passed to it (default: the chapter's 0.5, 0.5, 0.1 m style lengths).
    """
    from . import robots

    defaults = {"planar_rr": (0.5, 0.5), "planar_3r": (0.5, 0.5, 0.1), "elbow": (0.5, 0.5),
                "rrp_spherical": ()}
    if not hasattr(robots, robot):
        raise ValueError(f"arm_explorer: unknown robot {robot!r}; try one of {sorted(defaults)}")
    maker = getattr(robots, robot)
    lengths = defaults.get(robot, ()) if lengths is None else tuple(lengths)
    arm = maker(*lengths)
    try:
        sym_arm = maker()
    except TypeError:
        sym_arm = None
    return ArmExplorer(arm, q0, sym_arm=sym_arm, **kw)


# ---------------------------------------------------------------------------------------------
# (b) repeatability explorer (planar 3R, Example 3.2)
# ---------------------------------------------------------------------------------------------

class RepeatabilityExplorer(_Explorer):
    """Joint errors and a tool pose in; the 2^n predicted tool errors and the bounds out.

    The planar 3R arm of Example 3.2 (lengths ``a``), tool pose (x, y, phi) solved by
    :func:`course_lib.ik_planar_3r` on the chosen elbow branch, J reduced to rows
    [vx, vy, wz] (3.15), errors by :func:`course_lib.repeatability` (3.16)-(3.18).
    """

    def __init__(self, a=(0.5, 0.5, 0.1), x=0.5, y=0.7, phi=math.pi / 2, joint_errors_deg=0.1,
                 elbow="down", render=True):
        from . import plotting, robots

        self.render = bool(render)
        W = _widgets()
        self.a = tuple(float(v) for v in a)
        self.arm = robots.planar_3r(*self.a)
        e = np.broadcast_to(np.asarray(joint_errors_deg, dtype=float), (3,))
        self.fig, (self.ax_arm, self.ax_err) = _figure((8.4, 4.0), 2)
        self.drawing = plotting.draw_arm(self.arm, [0.0, 1.0, 0.5], ax=self.ax_arm, dims=2)
        self.ax_arm.set_title("arm at the tool pose", fontsize=10)
        J0 = np.eye(3)
        self.rep_art = plotting.draw_repeatability(J0, np.radians(e), ax=self.ax_err)
        self.ax_err.set_title("predicted tool errors", fontsize=10)
        self.warn = self.ax_arm.text(0.02, 0.97, "", transform=self.ax_arm.transAxes, va="top",
                                     color=plotting.OKABE_ITO["vermillion"], fontsize=9)

        style = {"description_width": "80px"}
        self.e_sliders = [W.FloatSlider(value=float(e[i]), min=0.0, max=0.5, step=0.01,
                                        description=f"e{i + 1} (deg)", readout_format=".2f",
                                        style=style) for i in range(3)]
        reach = sum(self.a)
        self.x_slider = W.FloatSlider(value=x, min=-reach, max=reach, step=0.01,
                                      description="x (m)", readout_format=".2f", style=style)
        self.y_slider = W.FloatSlider(value=y, min=-reach, max=reach, step=0.01,
                                      description="y (m)", readout_format=".2f", style=style)
        self.phi_slider = W.FloatSlider(value=math.degrees(phi), min=-180, max=180, step=1,
                                        description="φ (deg)", readout_format=".0f", style=style)
        self.elbow_buttons = W.ToggleButtons(options=["down", "up"], value=elbow,
                                             description="elbow", style=style)
        for w in (*self.e_sliders, self.x_slider, self.y_slider, self.phi_slider, self.elbow_buttons):
            w.observe(self._on_change, names="value")
        self.image = _image_widget(self.fig)
        self.out_html = W.HTML(value="")
        self.out_html.add_class("robocourse-repeatability")
        self.widget = W.VBox([
            W.HTML(value="<b>Repeatability explorer</b> (planar 3R, a = "
                         + ", ".join(f"{v:g}" for v in self.a) + " m)"),
            W.HBox([W.VBox(self.e_sliders), W.VBox([self.x_slider, self.y_slider,
                                                    self.phi_slider, self.elbow_buttons])]),
            self.image,
            self.out_html,
            W.HTML(value=STATIC_NOTE),
        ])
        self._quiet = False
        self.update(x=x, y=y, phi=phi, joint_errors=np.radians(e), elbow=elbow)

    def _plain(self):
        return "RepeatabilityExplorer(planar 3R, a=" + ", ".join(f"{v:g}" for v in self.a) + " m)"

    def _on_change(self, _change):
        if self._quiet:
            return
        self._compute(self.x_slider.value, self.y_slider.value, math.radians(self.phi_slider.value),
                      np.radians([s.value for s in self.e_sliders]), self.elbow_buttons.value)

    def update(self, x=None, y=None, phi=None, joint_errors=None, elbow=None):
        """Set any of: tool position x, y (m), phi (rad), joint_errors (rad, scalar or 3), elbow."""
        x = self.x_slider.value if x is None else float(x)
        y = self.y_slider.value if y is None else float(y)
        phi = math.radians(self.phi_slider.value) if phi is None else float(phi)
        if joint_errors is None:
            e = np.radians([s.value for s in self.e_sliders])
        else:
            e = np.broadcast_to(np.asarray(joint_errors, dtype=float), (3,)).copy()
        if not np.all(np.isfinite(e)) or np.any(e < 0):
            raise ValueError(f"joint_errors must be finite and >= 0 (radians), got {e!r}")
        elbow = self.elbow_buttons.value if elbow is None else elbow
        if elbow not in ("down", "up"):
            raise ValueError(f"elbow must be 'down' or 'up', got {elbow!r}")
        self._quiet = True
        try:
            self.x_slider.value, self.y_slider.value = x, y
            self.phi_slider.value = math.degrees(phi)
            for s, v in zip(self.e_sliders, e):
                s.value = math.degrees(v)
            self.elbow_buttons.value = elbow
        finally:
            self._quiet = False
        return self._compute(x, y, phi, e, elbow)

    def _compute(self, x, y, phi, e, elbow):
        import course_lib as cl
        from . import plotting

        q = np.asarray(cl.ik_planar_3r(x, y, phi, *self.a, elbow=elbow), dtype=float).reshape(-1)
        self.q = q
        if not np.all(np.isfinite(q)):
            self.result = None
            self.warn.set_text("unreachable with this orientation")
            self.rep_art["points"].set_offsets(np.empty((0, 2)))
            self.rep_art["box"].set_bounds(0, 0, 0, 0)
            self.out_html.value = ("<b style='color:#D55E00'>This tool pose is out of reach</b>: "
                                   "the wrist point (x - a3 cos&phi;, y - a3 sin&phi;) is farther "
                                   "than a1 + a2 from the base (or closer than |a1 - a2|).")
            self._refresh()
            return None
        self.warn.set_text("")
        J = cl.reduce(np.asarray(self.arm.jacobian(q), dtype=float), "planar")
        res = cl.repeatability(J, e)
        self.J, self.result = J, res
        table = np.asarray(res.table, dtype=float)
        bound = np.asarray(res.bound, dtype=float)
        self.drawing.update(q)
        pts = 1000.0 * table[:, :2]
        b = 1000.0 * bound[:2]
        self.rep_art["points"].set_offsets(pts)
        self.rep_art["box"].set_bounds(-b[0], -b[1], 2 * b[0], 2 * b[1])
        lim = 1.25 * max(float(b.max()), 1e-6)
        self.ax_err.set_xlim(-lim, lim)
        self.ax_err.set_ylim(-lim, lim)
        signs = np.asarray(res.signs)
        rows = "".join(
            "<tr><td style='white-space:nowrap;padding-right:1em'>" + " ".join(("+" if s > 0 else "&minus;") + f"e<sub>{j + 1}</sub>"
                                  for j, s in enumerate(sg))
            + "</td>" + "".join(f"<td>{_signed(v)}</td>" for v in (1000 * t[0], 1000 * t[1]))
            + f"<td>{_signed(math.degrees(t[2]))}</td></tr>"
            for sg, t in zip(signs, table))
        self.out_html.value = (
            f"<div>q = ({', '.join(f'{math.degrees(v):.1f}' for v in q)}) deg</div>"
            "<div class='robocourse-bounds'>bounds: "
            f"e<sub>x</sub> = &plusmn;{1000 * bound[0]:.3f} mm, "
            f"e<sub>y</sub> = &plusmn;{1000 * bound[1]:.3f} mm, "
            f"e<sub>rz</sub> = &plusmn;{math.degrees(bound[2]):.3f} deg</div>"
            "<table style='font-size:85%'><tr><th>signs</th><th>e<sub>x</sub> (mm)</th>"
            "<th>e<sub>y</sub> (mm)</th><th>e<sub>rz</sub> (deg)</th></tr>" + rows + "</table>")
        self._refresh()
        return res


# ---------------------------------------------------------------------------------------------
# (c) singularity approach (RR arm, Example 3.4)
# ---------------------------------------------------------------------------------------------

class SingularityApproach(_Explorer):
    """The RR arm on Example 3.4's path (theta1 = -theta2/2, tool on the x0 axis) moving at
    tool velocity v; a slider (and a play button) moves theta2 toward 0 and the plot shows the
    demanded joint velocities growing like 1/sin(theta2).
    """

    def __init__(self, a1=0.5, a2=0.5, v=(1.0, 0.0), theta2_deg=-90.0, closest_deg=-0.5,
                 render=True):
        from . import plotting, robots

        self.render = bool(render)
        W = _widgets()
        self.a1, self.a2 = float(a1), float(a2)
        self.v = np.asarray(v, dtype=float)
        self.arm = robots.planar_rr(self.a1, self.a2)
        self.fig, (self.ax_arm, self.ax_qd) = _figure((8.8, 3.8), 2)
        th2_curve = np.radians(np.linspace(-90.0, closest_deg, 400))
        _, qd_curve = plotting.rr_singularity_path(th2_curve, self.a1, self.a2, self.v)
        plotting.draw_singularity_blowup(th2_curve, qd_curve, ax=self.ax_qd, logy=True,
                                         title="demanded joint speeds")
        self.markers = [self.ax_qd.plot([], [], "o", color=plotting.LINE_CYCLE[k], mec="black",
                                        ms=8, zorder=5)[0] for k in range(2)]
        self.drawing = plotting.draw_arm(self.arm, [0.0, 0.0], ax=self.ax_arm, dims=2)
        self.ax_arm.set_title(f"RR arm, v = ({self.v[0]:g}, {self.v[1]:g}) m/s", fontsize=10)
        (self.ellipse,) = self.ax_arm.plot([], [], "-", color=plotting.OKABE_ITO["blue"], lw=1.4,
                                           label="velocity ellipse (x0.3)")
        self.ax_arm.legend(loc="lower left", fontsize=7)

        self.slider = W.FloatSlider(value=theta2_deg, min=-90.0, max=closest_deg, step=0.5,
                                    description="θ2 (deg)", readout_format=".1f",
                                    style={"description_width": "70px"})
        self.slider.observe(self._on_slider, names="value")
        n_steps = int(round((closest_deg + 90.0) / 0.5))
        self.play = W.Play(value=0, min=0, max=n_steps, step=1, interval=80, description="play")
        self.play.observe(self._on_play, names="value")
        self.image = _image_widget(self.fig)
        self.out_html = W.HTML(value="")
        self.out_html.add_class("robocourse-qdot")
        self.det_html = W.HTML(value="")
        self.det_html.add_class("robocourse-detj")
        self.widget = W.VBox([
            W.HTML(value="<b>Approaching the singularity &theta;<sub>2</sub> = 0</b> "
                         "(RR arm, &theta;<sub>1</sub> = &minus;&theta;<sub>2</sub>/2)"),
            W.HBox([self.play, self.slider]),
            W.HBox([self.det_html, self.out_html]),
            self.image,
            W.HTML(value=STATIC_NOTE),
        ])
        self._quiet = False
        self.update(math.radians(theta2_deg))

    def _plain(self):
        return f"SingularityApproach(RR arm, a1={self.a1:g} m, a2={self.a2:g} m)"

    def _on_slider(self, _change):
        if not self._quiet:
            self._compute(math.radians(self.slider.value))

    def _on_play(self, change):
        self.slider.value = min(self.slider.min + 0.5 * change["new"], self.slider.max)

    @property
    def det_text(self):
        import re

        return html.unescape(re.sub(r"<[^>]+>", "", self.det_html.value)).strip()

    def update(self, theta2):
        """Move to theta2 (radians); theta1 = -theta2/2."""
        theta2 = float(theta2)
        if not math.isfinite(theta2):
            raise ValueError(f"theta2 must be finite, got {theta2!r}")
        self._quiet = True
        try:
            self.slider.value = min(max(math.degrees(theta2), self.slider.min), self.slider.max)
        finally:
            self._quiet = False
        return self._compute(theta2)

    def _compute(self, theta2):
        import course_lib as cl
        from . import plotting

        q = np.array([-theta2 / 2.0, theta2])
        J = np.asarray(self.arm.jacobian(q), dtype=float)[:2, :]
        self.q, self.J = q, J
        self.det = float(np.linalg.det(J))
        self.det_html.value = f"<span class='robocourse-detj-value'>det J = {self.det:.5f}</span>&nbsp;&nbsp;"
        try:
            qd = np.asarray(cl.joint_velocities(J, self.v), dtype=float)
            self.qdot = qd
            self.out_html.value = (f"&theta;<sub>1</sub> = {math.degrees(q[0]):.1f}&deg;, "
                                   f"&theta;<sub>2</sub> = {math.degrees(q[1]):.1f}&deg;: "
                                   f"&theta;&#775;<sub>1</sub> = {qd[0]:.2f} rad/s, "
                                   f"&theta;&#775;<sub>2</sub> = {qd[1]:.2f} rad/s")
            for k, m in enumerate(self.markers):
                m.set_data([math.degrees(theta2)], [abs(qd[k])])
        except cl.SingularityError as exc:
            self.qdot = None
            self.out_html.value = (f"<b style='color:#D55E00'>singular: J cannot be inverted</b> "
                                   f"({html.escape(str(exc))[:160]})")
            for m in self.markers:
                m.set_data([], [])
        self.drawing.update(q)
        p = np.asarray(self.arm.fkine(q), dtype=float)[:3, 3]
        pts = plotting.ellipse_points(J, p[:2], 0.3)
        self.ellipse.set_data(pts[:, 0], pts[:, 1])
        self._refresh()
        return self.qdot
