"""Pictures for the course: one function per picture.

Every function draws into a matplotlib Axes (made for you when ``ax`` is None) and returns what
it drew, so a notebook can restyle it and a widget can move it in place. Nothing here touches
the global ``rcParams``; figures are made with :class:`matplotlib.figure.Figure` via ``plt``
only when no Axes is given.

Colours are colour-blind safe: lines use the Okabe-Ito palette (:data:`OKABE_ITO`), maps use
``viridis`` or ``cividis``.

Conventions: lengths in metres on arm drawings, errors in millimetres on error plots, angles in
radians in every argument (``theta2`` axes are labelled in degrees where that reads better, and
say so).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np

__all__ = [
    "OKABE_ITO",
    "ArmDrawing",
    "draw_arm",
    "arm_points",
    "ellipse_points",
    "draw_velocity_ellipse",
    "draw_repeatability",
    "draw_repeatability_map",
    "draw_repeatability_maps",
    "draw_singularity_blowup",
    "rr_singularity_path",
]

#: Okabe & Ito (2008) colour-blind-safe palette, by name.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
#: The palette as an ordered cycle for line plots (black left out; it is used for arms).
LINE_CYCLE = [OKABE_ITO[k] for k in ("blue", "orange", "bluish_green", "vermillion",
                                     "reddish_purple", "sky_blue", "yellow")]
#: Colours of the x, y, z axes of drawn frames (vermillion, bluish green, blue).
FRAME_COLOURS = (OKABE_ITO["vermillion"], OKABE_ITO["bluish_green"], OKABE_ITO["blue"])


def _new_axes(ax, three_d=False, figsize=(5, 4.5)):
    """Return (fig, ax): the given Axes and its figure, or a new figure with one Axes."""
    if ax is not None:
        if three_d and getattr(ax, "name", "") != "3d":
            raise ValueError("this picture needs a 3D Axes (projection='3d'); got a 2D Axes")
        return ax.figure, ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize)
    ax = fig.add_subplot(111, projection="3d" if three_d else None)
    return fig, ax


# ---------------------------------------------------------------------------------------------
# the arm
# ---------------------------------------------------------------------------------------------

def _transforms(arm_or_data, q):
    """All 0T_i (i = 0..n) as an (m, 4, 4) array, from an arm and q, or given directly."""
    if hasattr(arm_or_data, "transforms"):
        if q is None:
            raise ValueError("draw_arm: give the joint values q with an arm")
        q = np.asarray(q, dtype=float)
        if q.ndim != 1:
            raise ValueError(f"draw_arm: q must be one configuration (shape (n,)), got shape {q.shape}")
        T = np.asarray(arm_or_data.transforms(q), dtype=float)
        return T
    T = np.asarray(arm_or_data, dtype=float)
    if T.ndim == 3 and T.shape[1:] == (4, 4):
        return T
    if T.ndim == 2 and T.shape[1] in (2, 3):
        out = np.tile(np.eye(4), (T.shape[0], 1, 1))
        out[:, : T.shape[1], 3] = T
        return out
    raise ValueError(
        "draw_arm: expected an arm with .transforms(q), an (n+1, 4, 4) array of transforms or an "
        f"(m, 2|3) array of points; got shape {T.shape}")


def arm_points(arm_or_data, q=None):
    """Origins of frames 0..n, shape (n+1, 3): the polyline drawn as the arm's links."""
    return _transforms(arm_or_data, q)[:, :3, 3].copy()


def _looks_planar(T, tol=1e-9):
    z_axes = T[:-1, :3, 2]
    return bool(np.all(np.abs(T[:, 2, 3]) < tol) and np.all(np.abs(np.abs(z_axes[:, 2]) - 1) < tol))


@dataclass
class ArmDrawing:
    """What :func:`draw_arm` drew; call :meth:`update` to move it to a new configuration.

    Attributes: ``fig``, ``ax``, ``dims`` (2 or 3), ``links`` (one Line through the frame origins),
    ``joints`` (markers at the joint axes, origins of frames 0..n-1), ``tool`` (marker at the
    tool point, origin of frame n), ``frames`` (list of (x, y, z) axis Lines per frame; empty when
    frames were not asked for), ``frame_scale`` (length of the drawn frame axes, m).
    """

    fig: Any
    ax: Any
    dims: int
    links: Any
    joints: Any
    tool: Any
    frames: list = field(default_factory=list)
    frame_scale: float = 0.1
    arm: Any = None
    frame_index: list = field(default_factory=list)

    def __iter__(self):  # so that ``fig, ax = draw_arm(...)`` works
        yield self.fig
        yield self.ax

    @property
    def artists(self):
        """Every artist drawn, flat."""
        out = [self.links, self.joints, self.tool]
        for axes in self.frames:
            out.extend(axes)
        return out

    def update(self, q_or_transforms):
        """Move the drawing to joint values q (needs the arm) or to given transforms, in place."""
        if self.arm is not None and np.ndim(q_or_transforms) == 1:
            T = _transforms(self.arm, q_or_transforms)
        else:
            T = _transforms(q_or_transforms, None)
        P = T[:, :3, 3]
        if self.dims == 2:
            self.links.set_data(P[:, 0], P[:, 1])
            self.joints.set_data(P[:-1, 0], P[:-1, 1])
            self.tool.set_data(P[-1:, 0], P[-1:, 1])
        else:
            self.links.set_data_3d(P[:, 0], P[:, 1], P[:, 2])
            self.joints.set_data_3d(P[:-1, 0], P[:-1, 1], P[:-1, 2])
            self.tool.set_data_3d(P[-1:, 0], P[-1:, 1], P[-1:, 2])
        for Ti, axes in zip(T[self.frame_index], self.frames):
            o = Ti[:3, 3]
            for k, line in enumerate(axes):
                e = o + self.frame_scale * Ti[:3, k]
                if self.dims == 2:
                    line.set_data([o[0], e[0]], [o[1], e[1]])
                else:
                    line.set_data_3d([o[0], e[0]], [o[1], e[1]], [o[2], e[2]])
        return self


def draw_arm(arm, q=None, ax=None, *, dims=None, frames=False, frame_scale=None,
             color=None, label=None, reach=None, title=None, linewidth=3.0,
             joint_size=8.0, alpha=1.0) -> ArmDrawing:
    """Draw a serial arm as links through its frame origins, with joint and tool markers.

    Parameters
    ----------
    arm
        A :class:`course_lib.SerialArm` (then give ``q``), or an ``(n+1, 4, 4)`` array of the
        transforms 0T_0..0T_n, or an ``(m, 2|3)`` array of points.
    q : array (n,), radians (metres for prismatic joints)
    ax : matplotlib Axes, optional; a 3D Axes when ``dims=3``.
    dims : 2, 3 or None
        None draws in 2D when the arm lies in the x0-y0 plane with every joint axis along z0
        (the planar arms), else in 3D.
    frames : bool or sequence of int
        Draw the x (vermillion), y (bluish green), z (blue) axes of every frame (True) or of the
        listed frames.
    frame_scale : float, length of drawn frame axes (m); default a tenth of the reach.
    reach : float, half-width of the view (m); default the sum of |a| and |d| of the arm, or the
        extent of the drawing.

    Returns
    -------
    ArmDrawing
        ``.fig``, ``.ax``, ``.links``, ``.joints``, ``.tool``, ``.frames``; ``.update(q)`` moves
        the artists in place (set_data), for widgets and animations.

    Examples
    --------
    >>> import numpy as np
    >>> d = draw_arm(np.array([[0, 0], [0.5, 0], [0.5, 0.5]]))
    >>> d.dims, d.links.get_xdata().tolist()
    (2, [0.0, 0.5, 0.5])
    """
    T = _transforms(arm, q)
    arm_obj = arm if hasattr(arm, "transforms") else None
    if dims is None:
        dims = 2 if _looks_planar(T) else 3
    if dims not in (2, 3):
        raise ValueError(f"draw_arm: dims must be 2 or 3, got {dims!r}")
    fig, ax = _new_axes(ax, three_d=(dims == 3))
    P = T[:, :3, 3]
    color = OKABE_ITO["black"] if color is None else color

    if reach is None:
        reach = _reach(arm_obj, P)
    if frame_scale is None:
        frame_scale = 0.12 * reach

    if dims == 2:
        (links,) = ax.plot(P[:, 0], P[:, 1], "-", color=color, lw=linewidth, alpha=alpha,
                           label=label, solid_capstyle="round", zorder=3)
        (joints,) = ax.plot(P[:-1, 0], P[:-1, 1], "o", ms=joint_size, mfc="white", mec=color,
                            mew=2, alpha=alpha, zorder=4)
        (tool,) = ax.plot(P[-1:, 0], P[-1:, 1], "s", ms=joint_size * 0.8, color=OKABE_ITO["orange"],
                          mec=color, alpha=alpha, zorder=5)
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set_xlabel("$x_0$ (m)")
        ax.set_ylabel("$y_0$ (m)")
        ax.grid(True, lw=0.5, alpha=0.4)
    else:
        (links,) = ax.plot(P[:, 0], P[:, 1], P[:, 2], "-", color=color, lw=linewidth,
                           alpha=alpha, label=label)
        (joints,) = ax.plot(P[:-1, 0], P[:-1, 1], P[:-1, 2], "o", ms=joint_size, mfc="white",
                            mec=color, mew=2, alpha=alpha)
        (tool,) = ax.plot(P[-1:, 0], P[-1:, 1], P[-1:, 2], "s", ms=joint_size * 0.8,
                          color=OKABE_ITO["orange"], mec=color, alpha=alpha)
        ax.set_xlim(-reach, reach)
        ax.set_ylim(-reach, reach)
        ax.set_zlim(-reach, reach)
        ax.set_box_aspect((1, 1, 1), zoom=0.88)   # a margin so the axis labels are not cut off
        from matplotlib.ticker import MaxNLocator

        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(MaxNLocator(4))
        ax.tick_params(labelsize=7)
        ax.set_xlabel("$x_0$ (m)")
        ax.set_ylabel("$y_0$ (m)")
        ax.set_zlabel("$z_0$ (m)")

    which = []
    if frames is True:
        which = list(range(len(T)))
    elif frames not in (False, None):
        which = [int(i) for i in frames]
    for i in which:
        if not 0 <= i < len(T):
            raise ValueError(f"draw_arm: frame {i} does not exist (frames 0..{len(T) - 1})")
    drawing = ArmDrawing(fig=fig, ax=ax, dims=dims, links=links, joints=joints, tool=tool,
                         frame_scale=frame_scale, arm=arm_obj, frame_index=which)
    for _ in which:
        axes = []
        for k in range(3):
            if dims == 2:
                (line,) = ax.plot([0, 0], [0, 0], "-", color=FRAME_COLOURS[k], lw=1.5, zorder=6)
            else:
                (line,) = ax.plot([0, 0], [0, 0], [0, 0], "-", color=FRAME_COLOURS[k], lw=1.5)
            axes.append(line)
        drawing.frames.append(axes)
    drawing.update(T)
    if title:
        ax.set_title(title)
    return drawing


def _reach(arm, P):
    """Half-width of the view: 1.1 x (sum of |a_i| + |d_i| of the arm), or of the drawing."""
    total = 0.0
    for r in getattr(arm, "rows", None) or ():
        for key in ("a", "d"):
            v = getattr(r, key, None) if not isinstance(r, dict) else r.get(key)
            try:
                total += abs(float(v or 0.0))
            except (TypeError, ValueError):  # a symbol or a joint variable
                pass
    if total <= 0.0:
        total = float(np.max(np.linalg.norm(P - P[0], axis=1))) if len(P) > 1 else 1.0
        total = max(total, 1e-3)
    return 1.1 * total


# ---------------------------------------------------------------------------------------------
# velocity / manipulability ellipse
# ---------------------------------------------------------------------------------------------

def ellipse_points(J, center=(0.0, 0.0), scale=1.0, rows=(0, 1), n=121):
    """Points (n, 2) on the ellipse {J_r qdot : |qdot| = 1} of the rows ``rows`` of J.

    The ellipse's semi-axes are the singular values of J_r along its left singular vectors; it
    degenerates to a segment at a singularity of J_r.
    """
    J = np.asarray(J, dtype=float)
    Jr = J[list(rows), :]
    U, s, _ = np.linalg.svd(Jr, full_matrices=False)
    t = np.linspace(0.0, 2 * np.pi, n)
    circle = np.vstack([np.cos(t), np.sin(t)])[: len(s)]
    pts = (U[:, : len(s)] * s) @ circle
    return (np.asarray(center, dtype=float)[:, None] + scale * pts).T


def draw_velocity_ellipse(J, center=(0.0, 0.0), ax=None, *, scale=1.0, rows=(0, 1),
                          color=None, label="velocity ellipse", **kw):
    """Draw the tool-velocity ellipse {J_r qdot : |qdot| <= 1} centred at ``center``.

    ``J`` is a Jacobian (any rows); ``rows`` picks the two planar rows (default vx, vy). ``scale``
    converts m/s to drawing metres (the ellipse is drawn for |qdot| = ``scale`` rad/s... it is
    a length factor only). Returns the Line2D; move it with ``line.set_data(*ellipse_points(...).T)``.
    """
    fig, ax = _new_axes(ax)
    pts = ellipse_points(J, center, scale, rows)
    (line,) = ax.plot(pts[:, 0], pts[:, 1], "-", color=color or OKABE_ITO["blue"], lw=1.8,
                      label=label, **kw)
    if ax.get_xlabel() == "":
        ax.set_xlabel("$x_0$ (m)")
        ax.set_ylabel("$y_0$ (m)")
        ax.set_aspect("equal")
    return line


def ellipsoid_sections(J, center=(0.0, 0.0, 0.0), scale=1.0, rows=(0, 1, 2), n=121):
    """Three principal sections of the velocity ellipsoid of 3 rows of J: list of (n, 3) arrays."""
    J = np.asarray(J, dtype=float)
    Jr = J[list(rows), :]
    U, s, _ = np.linalg.svd(Jr, full_matrices=False)
    s = np.concatenate([s, np.zeros(3 - len(s))])
    if U.shape[1] < 3:
        U = np.hstack([U, np.zeros((3, 3 - U.shape[1]))])
    t = np.linspace(0, 2 * np.pi, n)
    c = np.asarray(center, dtype=float)
    out = []
    for i, j in ((0, 1), (1, 2), (0, 2)):
        pts = np.outer(np.cos(t), U[:, i] * s[i]) + np.outer(np.sin(t), U[:, j] * s[j])
        out.append(c + scale * pts)
    return out


# ---------------------------------------------------------------------------------------------
# repeatability
# ---------------------------------------------------------------------------------------------

def _error_table(J, joint_errors):
    """(signs, table, bound): the 2^n predicted errors J (s * e) and the per-row worst case."""
    J = np.asarray(J, dtype=float)
    e = np.broadcast_to(np.asarray(joint_errors, dtype=float), (J.shape[1],))
    try:
        import course_lib as cl  # the core's definition (eqs. 3.16-3.18) when it is importable

        res = cl.repeatability(J, e)
        return np.asarray(res.signs), np.asarray(res.table), np.asarray(res.bound)
    except (ImportError, AttributeError):
        n = J.shape[1]
        signs = np.array([[1 - 2 * ((k >> (n - 1 - j)) & 1) for j in range(n)]
                          for k in range(2 ** n)], dtype=float)
        table = (signs * e) @ J.T
        bound = np.abs(J) @ np.abs(e)
        return signs, table, bound


def draw_repeatability(J, joint_errors, ax=None, *, rows=(0, 1), unit="mm", labels=None,
                       color=None, annotate=False):
    """Scatter the 2^n predicted tool errors J (s . e) and the box of the worst-case bounds.

    ``rows`` picks the two error components plotted (default e_x, e_y); ``unit`` is "mm" or "m".
    Returns dict with ``points`` (PathCollection; move with set_offsets), ``box`` (Rectangle;
    move with set_bounds), ``fig``, ``ax``, ``table``, ``bound``.
    """
    factor = {"mm": 1000.0, "m": 1.0}.get(unit)
    if factor is None:
        raise ValueError(f"draw_repeatability: unit must be 'mm' or 'm', got {unit!r}")
    from matplotlib.patches import Rectangle

    fig, ax = _new_axes(ax, figsize=(4.5, 4.5))
    signs, table, bound = _error_table(J, joint_errors)
    r0, r1 = rows
    pts = factor * table[:, [r0, r1]]
    b = factor * bound[[r0, r1]]
    names = labels or ("$e_x$", "$e_y$")
    box = Rectangle((-b[0], -b[1]), 2 * b[0], 2 * b[1], fill=False, ls="--",
                    ec=OKABE_ITO["vermillion"], lw=1.5, label="worst-case bounds")
    ax.add_patch(box)
    points = ax.scatter(pts[:, 0], pts[:, 1], s=40, color=color or OKABE_ITO["blue"], zorder=3,
                        label=f"$2^{{{len(signs[0])}}}$ sign combinations")
    if annotate:
        for s, p in zip(signs, pts):
            ax.annotate("".join("+" if v > 0 else "-" for v in s), p, fontsize=7,
                        xytext=(3, 3), textcoords="offset points")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(0, color="0.6", lw=0.6)
    lim = 1.25 * max(float(np.max(np.abs(b))), 1e-12)
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{names[0]} ({unit})")
    ax.set_ylabel(f"{names[1]} ({unit})")
    ax.legend(loc="upper right", fontsize=8)
    return {"fig": fig, "ax": ax, "points": points, "box": box, "table": table, "bound": bound}


def draw_repeatability_map(x, y, err, ax=None, *, title=None, cmap="viridis", unit="mm",
                           label="error", workspace=None, colorbar=True, vmax=None):
    """Filled contour map of one error component over the tool positions (x, y) (m).

    ``err`` in metres (NaN where unreachable) is shown in ``unit`` ("mm" default);
    ``workspace`` = (cx, cy, r) draws the reachable disk's boundary; ``vmax`` (in ``unit``) fixes
    the top of the colour scale. Returns (fig, ax, mappable).
    """
    factor = {"mm": 1000.0, "m": 1.0}[unit]
    fig, ax = _new_axes(ax)
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    E = factor * np.asarray(err, dtype=float)
    if x.ndim == 1 and y.ndim == 1:
        x, y = np.meshgrid(x, y)
    finite = E[np.isfinite(E)]
    top = vmax if vmax is not None else (float(finite.max()) if finite.size else 1.0)
    from matplotlib.ticker import MaxNLocator

    levels = MaxNLocator(nbins=16).tick_values(0.0, top)      # round contour levels
    m = ax.contourf(x, y, E, levels=levels, cmap=cmap)
    if workspace is not None:
        cx, cy, r = workspace
        t = np.linspace(0, 2 * np.pi, 241)
        ax.plot(cx + r * np.cos(t), cy + r * np.sin(t), "-", color=OKABE_ITO["black"], lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("tool $x$ (m)")
    ax.set_ylabel("tool $y$ (m)")
    if title:
        ax.set_title(title)
    if colorbar:
        cb = fig.colorbar(m, ax=ax, shrink=0.85)
        cb.set_label(f"{label} ({unit})")
    return fig, ax, m


def draw_repeatability_maps(x, y, maps, *, cmaps=("viridis", "cividis"), unit="mm",
                            workspace=None, figsize=(10, 8.5), titles=None):
    """Grid of error maps: ``maps`` is {(component, branch): err array}, e.g.
    {("e_x", "down"): ..., ("e_y", "down"): ..., ("e_x", "up"): ..., ("e_y", "up"): ...}.

    Rows are components, columns are elbow branches; each component row shares one colour scale
    (so the branches compare directly) and one colourbar. Returns (fig, axes).
    """
    import matplotlib.pyplot as plt

    comps = list(dict.fromkeys(k[0] for k in maps))
    branches = list(dict.fromkeys(k[1] for k in maps))
    fig, axes = plt.subplots(len(comps), len(branches), figsize=figsize, squeeze=False,
                             constrained_layout=True)
    factor = {"mm": 1000.0, "m": 1.0}[unit]
    for i, c in enumerate(comps):
        vals = np.concatenate([np.ravel(maps[(c, b)]) for b in branches if (c, b) in maps])
        vals = vals[np.isfinite(vals)]
        vmax = factor * float(vals.max()) if vals.size else 1.0   # in display units
        mappable = None
        for j, b in enumerate(branches):
            ax = axes[i, j]
            if (c, b) not in maps:
                ax.set_visible(False)
                continue
            t = (titles or {}).get((c, b)) or f"${c.replace('e_', 'e_{')}}}$, elbow {b}"
            _, _, mappable = draw_repeatability_map(
                x, y, maps[(c, b)], ax=ax, title=t, cmap=cmaps[i % len(cmaps)], unit=unit,
                workspace=workspace, colorbar=False, vmax=vmax)
        if mappable is not None:
            cb = fig.colorbar(mappable, ax=list(axes[i, :]), shrink=0.9)
            cb.set_label(f"${c.replace('e_', 'e_{')}}}$ bound ({unit})")
    return fig, axes


# ---------------------------------------------------------------------------------------------
# singularity blow-up (Example 3.4)
# ---------------------------------------------------------------------------------------------

def rr_singularity_path(theta2, a1=0.5, a2=0.5, v=(1.0, 0.0)):
    """Joint velocities of the RR arm along Example 3.4's path theta1 = -theta2/2.

    Along that path the tool stays on the x0 axis; ``v`` = (vx, vy) is the demanded tool velocity.
    Solves J qdot = v with the closed-form inverse (3.27); at theta2 = 0 the result is inf/nan.
    Returns (theta1, qdot) with qdot of shape (len(theta2), 2).
    """
    th2 = np.atleast_1d(np.asarray(theta2, dtype=float))
    th1 = -th2 / 2.0
    s1, c1 = np.sin(th1), np.cos(th1)
    s12, c12 = np.sin(th1 + th2), np.cos(th1 + th2)
    det = a1 * a2 * np.sin(th2)
    vx, vy = v
    with np.errstate(divide="ignore", invalid="ignore"):
        qd1 = (a2 * c12 * vx + a2 * s12 * vy) / det
        qd2 = ((-a1 * c1 - a2 * c12) * vx + (-a1 * s1 - a2 * s12) * vy) / det
    return th1, np.stack([qd1, qd2], axis=-1)


def draw_singularity_blowup(theta2, qdot, ax=None, *, points=None, labels=None, logy=False,
                            title=None):
    """Plot demanded joint velocities against theta2 (given in rad, plotted in degrees).

    ``qdot`` has shape (len(theta2), n); ``points`` = (theta2_pts, qdot_pts) adds markers (e.g.
    the chapter's table rows). ``logy`` plots |qdot| on a log axis. Returns dict with ``fig``,
    ``ax``, ``lines`` (one per joint), ``markers`` (or None).
    """
    fig, ax = _new_axes(ax, figsize=(6, 4))
    th = np.degrees(np.asarray(theta2, dtype=float))
    qd = np.asarray(qdot, dtype=float)
    if qd.ndim == 1:
        qd = qd[:, None]
    labels = labels or [rf"$\dot\theta_{{{k + 1}}}$" for k in range(qd.shape[1])]
    lines = []
    for k in range(qd.shape[1]):
        yk = np.abs(qd[:, k]) if logy else qd[:, k]
        (ln,) = ax.plot(th, yk, "-", color=LINE_CYCLE[k % len(LINE_CYCLE)], lw=2, label=labels[k])
        lines.append(ln)
    markers = None
    if points is not None:
        tp, qp = points
        qp = np.asarray(qp, dtype=float)
        markers = []
        for k in range(qp.shape[1]):
            yk = np.abs(qp[:, k]) if logy else qp[:, k]
            (mk,) = ax.plot(np.degrees(tp), yk, "o", color=LINE_CYCLE[k % len(LINE_CYCLE)],
                            mec="black", ms=6, zorder=4)
            markers.append(mk)
    if logy:
        ax.set_yscale("log")
        ax.set_ylabel("|joint velocity| (rad/s)")
    else:
        ax.set_ylabel("joint velocity (rad/s)")
        ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(0, color=OKABE_ITO["vermillion"], ls=":", lw=1.2)
    ax.set_xlabel(r"$\theta_2$ (deg)")
    ax.grid(True, lw=0.5, alpha=0.4)
    ax.legend(fontsize=9)
    if title:
        ax.set_title(title)
    return {"fig": fig, "ax": ax, "lines": lines, "markers": markers}
