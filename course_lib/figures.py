"""Figures for the notebooks on inverse velocity, singularities and the addendum (04-06).

One function per picture; each draws from the arm model (``arm.transforms(q)``) or from numbers
the notebook computed, and returns ``(fig, ax)`` (``ax`` may be an array of axes).  Nothing here
changes global matplotlib state.  Arm drawings use equal aspect; colours come from the Okabe-Ito
palette, which stays distinguishable for the common forms of colour blindness.

Every function takes an optional ``ax`` so a notebook can place a picture inside its own layout.
"""
from __future__ import annotations

import numpy as np

from .plotting import OKABE_ITO, _new_axes

__all__ = [
    "OKABE_ITO",
    "arm_3d",
    "arm_poses_3d",
    "elbow_projection",
    "singular_families_3d",
    "planar_poses",
    "tracking_runs",
    "tracked_paths",
    "planar_axis_directions",
]

_CYCLE = [OKABE_ITO[k] for k in ("blue", "vermillion", "bluish_green", "orange", "reddish_purple", "sky_blue", "black")]


def _plt():
    import matplotlib.pyplot as plt

    return plt


def _origins(arm, q):
    """Frame origins 0..n in base coordinates, shape (n+1, 3), and the transforms."""
    T = np.asarray(arm.transforms(np.asarray(q, dtype=float)), dtype=float)
    if T.ndim != 3:
        raise ValueError("figures: give one configuration q of shape (n,), not a batch")
    if not np.all(np.isfinite(T)):
        raise ValueError(f"figures: the configuration q = {np.asarray(q).tolist()} is not finite")
    return T[:, :3, 3], T


def _axes3d(ax, figsize=(6.0, 5.5)):
    return _new_axes(ax, three_d=True, figsize=figsize)


def _equal_3d(ax, pts, pad=0.1):
    """Equal scale on x, y, z (a cube around ``pts``) so lengths and angles look right."""
    pts = np.asarray(pts, dtype=float).reshape(-1, 3)
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    centre = 0.5 * (lo + hi)
    half = 0.5 * float(np.max(hi - lo)) + pad
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("$x_0$ (m)")
    ax.set_ylabel("$y_0$ (m)")
    ax.set_zlabel("$z_0$ (m)")


def _draw_chain_3d(ax, pts, colour, label=None, alpha=1.0, lw=3.0):
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color=colour, lw=lw, alpha=alpha, label=label)
    ax.plot(pts[:-1, 0], pts[:-1, 1], pts[:-1, 2], "o", color=colour, ms=5, alpha=alpha)
    ax.plot(pts[-1:, 0], pts[-1:, 1], pts[-1:, 2], "s", color=colour, ms=6, alpha=alpha)


def arm_3d(arm, q, ax=None, z_axes=True, axis_length=None, axis_lines=(), mark_point=None,
           title=None, colour=None, z0_line=True):
    """Draw a spatial arm at ``q``: links through the frame origins, joint axes z_0..z_{n-1}.

    Parameters
    ----------
    arm : SerialArm (anything with ``transforms(q)`` and ``n``)
    q : array (n,), joint variables (rad, m)
    z_axes : bool, draw each joint axis z_{i-1} as an arrow at origin i-1
    axis_length : float, arrow length in m (default: 15 % of the arm's reach in this pose)
    axis_lines : frame indices k whose z_k is drawn as a long dashed line through origin k
        (to show that two joint axes are collinear, e.g. ``(3, 5)`` at a wrist singularity)
    mark_point : frame index whose origin is marked with a star (e.g. the wrist centre)
    z0_line : draw the z_0 axis as a dotted line (where the interior singularities of the
        elbow arm put the wrist centre)
    """
    fig, ax = _axes3d(ax)
    pts, T = _origins(arm, q)
    colour = colour or OKABE_ITO["blue"]
    reach = max(float(np.max(np.linalg.norm(pts - pts[0], axis=1))), 1e-3)
    L = axis_length if axis_length is not None else 0.15 * reach
    _draw_chain_3d(ax, pts, colour, label="links")
    extent = [pts]
    if z_axes:
        for i in range(arm.n):
            o, z = T[i][:3, 3], T[i][:3, 2]
            ax.quiver(*o, *(L * z), color=OKABE_ITO["vermillion"], arrow_length_ratio=0.25, lw=1.5)
            ax.text(*(o + 1.15 * L * z), f"$z_{i}$", color=OKABE_ITO["vermillion"], fontsize=9)
            extent.append((o + L * z)[None])
    for k in axis_lines:
        o, z = T[k][:3, 3], T[k][:3, 2]
        seg = np.array([o - 1.2 * reach * z, o + 1.2 * reach * z])
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], "--", color=OKABE_ITO["bluish_green"], lw=1.5,
                label=f"line of $z_{k}$")
    if mark_point is not None:
        c = pts[mark_point]
        ax.plot([c[0]], [c[1]], [c[2]], "*", color=OKABE_ITO["orange"], ms=14,
                label=f"origin of frame {mark_point}")
    if z0_line:
        zr = np.array([min(pts[:, 2].min(), 0.0) - 0.1 * reach, pts[:, 2].max() + 0.2 * reach])
        ax.plot([0, 0], [0, 0], zr, ":", color=OKABE_ITO["black"], lw=1.2, label="$z_0$ axis")
    _equal_3d(ax, np.vstack(extent), pad=0.05 * reach)
    if title:
        ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    return fig, ax


def arm_poses_3d(arm, qs, ax=None, labels=None, colours=None, mark_point=None, title=None,
                 spheres=()):
    """Several poses of one spatial arm on one 3D axes (one colour per pose).

    ``spheres``: (centre (3,), radius) pairs drawn as faint wire spheres, e.g. the outer and
    inner workspace boundary of the wrist centre.
    """
    fig, ax = _axes3d(ax)
    u, v = np.meshgrid(np.linspace(0, 2 * np.pi, 25), np.linspace(0, np.pi, 13))
    for centre, rad in spheres:
        c = np.asarray(centre, dtype=float)
        ax.plot_wireframe(c[0] + rad * np.cos(u) * np.sin(v), c[1] + rad * np.sin(u) * np.sin(v),
                          c[2] + rad * np.cos(v), color=OKABE_ITO["sky_blue"], lw=0.4, alpha=0.35)
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    colours = colours or [_CYCLE[i % len(_CYCLE)] for i in range(len(qs))]
    allpts = []
    for i, q in enumerate(qs):
        pts, _ = _origins(arm, q)
        _draw_chain_3d(ax, pts, colours[i], label=None if labels is None else labels[i], lw=2.5)
        if mark_point is not None:
            c = pts[mark_point]
            ax.plot([c[0]], [c[1]], [c[2]], "*", color=colours[i], ms=11)
        allpts.append(pts)
    for centre, rad in spheres:
        c = np.asarray(centre, dtype=float)
        allpts.append(np.array([c - rad, c + rad]))
    allpts = np.vstack(allpts)
    reach = max(float(np.max(np.abs(allpts))), 1e-3)
    ax.plot([0, 0], [0, 0], [-0.2 * reach, 1.1 * reach], ":", color=OKABE_ITO["black"], lw=1.2,
            label="$z_0$ axis")
    _equal_3d(ax, np.vstack([allpts, [[0, 0, -0.2 * reach], [0, 0, 1.1 * reach]]]), pad=0.05 * reach)
    if title:
        ax.set_title(title)
    if labels is not None:
        ax.legend(loc="upper left", fontsize=8)
    return fig, ax


def singular_families_3d(arm, boundary_qs, interior_qs, boundary_labels=None, interior_labels=None,
                         mark_point=3, spheres=()):
    """Figure with two 3D panels: the boundary family (3.35) and the interior family (3.36).

    ``spheres`` are drawn in the boundary panel (see :func:`arm_poses_3d`).
    """
    plt = _plt()
    fig = plt.figure(figsize=(11.0, 5.2))
    ax1 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2, projection="3d")
    arm_poses_3d(arm, boundary_qs, ax=ax1, labels=boundary_labels, mark_point=mark_point,
                 spheres=spheres, title=r"(3.35) $S_3 = 0$: stretched or folded")
    arm_poses_3d(arm, interior_qs, ax=ax2, labels=interior_labels, mark_point=mark_point,
                 title=r"(3.36) $a_2C_2 + a_3C_{23} = 0$: wrist centre on $z_0$")
    fig.tight_layout()
    return fig, np.array([ax1, ax2])


def elbow_projection(arm, q, ax=None, wrist=3):
    """Figure 3.6: the elbow arm seen in the plane of links 2 and 3 (r horizontal, z up).

    r is the signed distance from the z_0 axis along the direction (cos theta1, sin theta1, 0),
    so the wrist centre's r equals a2 C2 + a3 C23, the factor of (3.36).
    """
    fig, ax = _new_axes(ax, figsize=(5.5, 4.5))
    pts, _ = _origins(arm, q)
    th1 = float(np.asarray(q, dtype=float)[0])
    u = np.array([np.cos(th1), np.sin(th1), 0.0])
    r = pts[: wrist + 1] @ u
    z = pts[: wrist + 1, 2]
    ax.plot(r, z, "-o", color=OKABE_ITO["blue"], lw=3, ms=6, label="links 2 and 3")
    ax.plot(r[-1], z[-1], "*", color=OKABE_ITO["orange"], ms=14, label="wrist centre")
    ax.axvline(0.0, color=OKABE_ITO["black"], ls=":", lw=1.2, label="$z_0$ axis")
    ax.annotate("", xy=(r[-1], z[-1]), xytext=(0.0, z[-1]),
                arrowprops=dict(arrowstyle="<->", color=OKABE_ITO["vermillion"]))
    span0 = max(float(np.max(np.abs(np.r_[r, z]))), 1e-3)
    ax.text(0.5 * r[-1], z[-1] - 0.04 * span0, f"r = {r[-1]:.3f} m", color=OKABE_ITO["vermillion"],
            ha="center", va="top")
    ax.set_aspect("equal")
    span = max(float(np.max(np.abs(np.r_[r, z]))), 1e-3)
    ax.set_xlim(-1.2 * span, 1.2 * span)
    ax.set_ylim(min(-0.3 * span, z.min() - 0.1 * span), 1.2 * span)
    ax.set_xlabel(r"r, along $(\cos\theta_1, \sin\theta_1, 0)$ (m)")
    ax.set_ylabel("$z_0$ (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    return fig, ax


def planar_poses(arm, qs, ax=None, labels=None, colours=None, rings=None, title=None):
    """Planar arm poses in the x0-y0 plane, with optional workspace rings (radii in m)."""
    fig, ax = _new_axes(ax, figsize=(5.5, 5.0))
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    colours = colours or [_CYCLE[i % len(_CYCLE)] for i in range(len(qs))]
    span = 0.0
    for i, q in enumerate(qs):
        pts, _ = _origins(arm, q)
        ax.plot(pts[:, 0], pts[:, 1], "-o", color=colours[i], lw=3, ms=5,
                label=None if labels is None else labels[i])
        ax.plot(pts[-1, 0], pts[-1, 1], "s", color=colours[i], ms=7)
        span = max(span, float(np.max(np.abs(pts[:, :2]))))
    t = np.linspace(0, 2 * np.pi, 361)
    for j, rad in enumerate(rings or ()):
        ax.plot(rad * np.cos(t), rad * np.sin(t), "--", color=OKABE_ITO["black"], lw=1,
                label="workspace boundary" if j == 0 else None)
        span = max(span, rad)
    ax.plot(0, 0, "k^", ms=9)
    ax.set_aspect("equal")
    ax.set_xlim(-1.15 * span, 1.15 * span)
    ax.set_ylim(-1.15 * span, 1.15 * span)
    ax.set_xlabel("$x_0$ (m)")
    ax.set_ylabel("$y_0$ (m)")
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title)
    if labels is not None or rings:
        ax.legend(loc="lower left", fontsize=8)
    return fig, ax


def tracking_runs(t_runs, qdot_runs, err_runs, labels, speed_limit=None, axes=None):
    """Two stacked panels against time: largest joint speed, and tool tracking error (log).

    Each of ``t_runs``, ``qdot_runs`` ((N, n) rad/s), ``err_runs`` ((N,) m) is a list with one
    entry per run.
    """
    plt = _plt()
    if axes is None:
        fig, axes = plt.subplots(2, 1, figsize=(7.0, 6.0), sharex=True)
    else:
        fig = axes[0].figure
    for i, (t, qd, e, lab) in enumerate(zip(t_runs, qdot_runs, err_runs, labels)):
        c = _CYCLE[i % len(_CYCLE)]
        ls = ("-", "--", "-.", ":")[i % 4]
        axes[0].plot(t, np.max(np.abs(qd), axis=1), ls, color=c, label=lab)
        axes[1].semilogy(t, np.maximum(np.asarray(e, dtype=float), 1e-16), ls, color=c, label=lab)
    if speed_limit is not None:
        axes[0].axhline(speed_limit, color=OKABE_ITO["black"], ls=":", lw=1,
                        label="motor limit (illustrative)")
    axes[0].set_ylabel(r"max$_i$ $|\dot q_i|$ (rad/s)")
    axes[1].set_ylabel("tool position error (m)")
    axes[1].set_xlabel("time (s)")
    for a in axes:
        a.grid(True, which="both", alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    return fig, axes


def tracked_paths(arm, desired_xy, runs, labels, snapshot_qs=None, ax=None):
    """Desired straight line and the tool paths actually produced, in the x0-y0 plane.

    ``runs`` is a list of (N, 2) arrays of tool positions; ``snapshot_qs`` optional arm poses
    drawn faintly for orientation.
    """
    fig, ax = _new_axes(ax, figsize=(6.0, 5.0))
    d = np.asarray(desired_xy, dtype=float)
    ax.plot(d[:, 0], d[:, 1], "-", color=OKABE_ITO["black"], lw=6, alpha=0.2, label="desired path")
    allpts = [d]
    for i, (xy, lab) in enumerate(zip(runs, labels)):
        xy = np.asarray(xy, dtype=float)
        ax.plot(xy[:, 0], xy[:, 1], ("-", "--", "-.", ":")[i % 4], color=_CYCLE[i % len(_CYCLE)],
                lw=1.8, label=lab)
        allpts.append(xy)
    for q in ([] if snapshot_qs is None else snapshot_qs):
        pts, _ = _origins(arm, q)
        ax.plot(pts[:, 0], pts[:, 1], "-o", color=OKABE_ITO["sky_blue"], lw=2, ms=3, alpha=0.6)
        allpts.append(pts[:, :2])
    ax.plot(0, 0, "k^", ms=8)
    allpts = np.vstack(allpts + [np.zeros((1, 2))])
    lo, hi = allpts.min(axis=0), allpts.max(axis=0)
    pad = 0.08 * float(np.max(hi - lo))
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("$x_0$ (m)")
    ax.set_ylabel("$y_0$ (m)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig, ax


def planar_axis_directions(arm, q, ax=None, title=None):
    """A planar arm seen from +z0 with each joint axis marked by where it points.

    Revolute joints whose axis z_{i-1} points out of the page (+z0) get a dot in a circle
    (t_i = +1), into the page a cross in a circle (t_i = -1); a prismatic joint gets an arrow
    along its (in-plane) axis (t_i = 0).  Returns (fig, ax).
    """
    fig, ax = _new_axes(ax, figsize=(5.5, 4.5))
    pts, T = _origins(arm, q)
    ax.plot(pts[:, 0], pts[:, 1], "-", color=OKABE_ITO["blue"], lw=3, zorder=1)
    ax.plot(pts[-1, 0], pts[-1, 1], "s", color=OKABE_ITO["blue"], ms=7)
    span = max(float(np.max(np.abs(pts[:, :2]))), 1e-3)
    r = 0.045 * span
    t = np.linspace(0, 2 * np.pi, 73)
    for i in range(arm.n):
        o, z = T[i][:3, 3], T[i][:3, 2]
        jt = arm.joint_types[i]
        if jt == "R":
            s = int(np.sign(np.round(z[2], 9)))
            ax.fill(o[0] + r * np.cos(t), o[1] + r * np.sin(t), color="white", zorder=2)
            ax.plot(o[0] + r * np.cos(t), o[1] + r * np.sin(t), color=OKABE_ITO["vermillion"],
                    lw=1.5, zorder=3)
            if s > 0:
                ax.plot(o[0], o[1], "o", color=OKABE_ITO["vermillion"], ms=3, zorder=4)
            else:
                ax.plot([o[0] - 0.7 * r, o[0] + 0.7 * r], [o[1] - 0.7 * r, o[1] + 0.7 * r],
                        color=OKABE_ITO["vermillion"], lw=1.5, zorder=4)
                ax.plot([o[0] - 0.7 * r, o[0] + 0.7 * r], [o[1] + 0.7 * r, o[1] - 0.7 * r],
                        color=OKABE_ITO["vermillion"], lw=1.5, zorder=4)
            up = 1 if i % 2 else -1        # alternate above / below the chain
            ax.text(o[0], o[1] + up * 2.2 * r, f"joint {i + 1}: $t_{i + 1} = {s:+d}$", ha="center",
                    va="bottom" if up > 0 else "top", fontsize=9, color=OKABE_ITO["vermillion"],
                    bbox=dict(fc="white", ec="none", alpha=0.8, pad=1))
        else:
            ax.annotate("", xy=(o[0] + 4 * r * z[0], o[1] + 4 * r * z[1]), xytext=(o[0], o[1]),
                        arrowprops=dict(arrowstyle="->", color=OKABE_ITO["bluish_green"], lw=2))
            tip = o[:2] + 4.6 * r * z[:2]
            ax.text(tip[0], tip[1], f"joint {i + 1} (prismatic): $t_{i + 1} = 0$", fontsize=9,
                    color=OKABE_ITO["bluish_green"], ha="left" if z[0] >= 0 else "right",
                    va="bottom" if z[1] >= 0 else "top",
                    bbox=dict(fc="white", ec="none", alpha=0.8, pad=1))
    ax.set_aspect("equal")
    lo, hi = pts[:, :2].min(axis=0), pts[:, :2].max(axis=0)
    pad = 0.3 * max(float(np.max(hi - lo)), 1e-3)
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.set_xlabel("$x_0$ (m)")
    ax.set_ylabel("$y_0$ (m)")
    ax.grid(True, alpha=0.3)
    if title:
        ax.set_title(title)
    return fig, ax
