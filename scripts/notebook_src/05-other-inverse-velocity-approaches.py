# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
# ---

# %% [markdown]
# # 5. Other approaches to the inverse velocity problem
#
# *Chapter 3, section 3.6.* Equation (3.24) says which joint velocities give a desired tool
# velocity *at one instant*. A controller applies it again and again, once per control period,
# while the arm moves. This notebook simulates that loop, compares it with the chapter's two
# alternatives, measures what one cycle costs, and then goes beyond the chapter: what damping
# does near a singularity in discrete time, and what a redundant arm can do with its spare joint.
#
# Numbering: headings, equations and figures with the chapter's numbers follow the chapter;
# what these notes add is numbered N5.1, N5.2, ... (sections) and Figure N5.1, ... (figures).
#
# ## Learning goals
#
# - Simulate **resolved-rate control**, $\dot q_k = J(q_k)^{-1}\,\dot{\mathbf x}_d$,
#   $q_{k+1} = q_k + \Delta t\,\dot q_k$, explain why its tracking error grows (drift) and how a
#   feedback term bounds it.
# - Implement the chapter's first alternative, **integrate-then-IK**, and say why it does not
#   drift; explain why its second alternative gives $J^{-1}$ back.
# - Explain why integrating $\omega$ does not give Euler angles.
# - Describe what happens near a singularity without damping, with damped least squares, and
#   why a damping constant that is too small for the control period makes the arm **chatter**;
#   choose $\lambda$ from $\Delta t$, and switch it on only where $\sigma_{\min}$ is small.
# - Use the **null space** of a redundant arm's Jacobian to move its elbow while the tool
#   stays still, and to steer away from singularities.

# %%
# %matplotlib inline
import timeit

import numpy as np
import sympy as sp
import matplotlib.pyplot as plt

import course_lib as cl
from course_lib import plotting

np.set_printoptions(precision=5, suppress=True)
rng = np.random.default_rng(5)


def tidy(x, decimals=5):
    # round for printing, and turn -0.0 into 0.0
    return np.round(np.asarray(x, dtype=float), decimals) + 0.0


# %% [markdown]
# ## 3.6 Other approaches to the inverse velocity problem
#
# ### The baseline: resolved-rate control, (3.24) at every tick
#
# The controller runs with a fixed period $\Delta t$. At tick $k$ it reads the joint values
# $q_k$, builds $J(q_k)$, solves $J(q_k)\,\dot q_k = \dot{\mathbf x}_d$ and sends the joint
# velocities to the servos, which hold them until the next tick: $q_{k+1} = q_k + \Delta t\,
# \dot q_k$. That is the explicit Euler method for $\dot q = J(q)^{-1}\dot{\mathbf x}_d$;
# `cl.resolved_rate` simulates it.
#
# The task: the planar 3R arm of Examples 3.1-3.3 ($a_1 = a_2 = 0.5$ m, $a_3 = 0.1$ m) starts in
# Example 3.2's pose and moves its tool along a straight line at $v_x = 0.3$ m/s for one second,
# keeping its orientation $\phi$ fixed: $\dot{\mathbf x}_d = [v_x, v_y, \omega_z] = [0.3, 0, 0]$.

# %%
a1, a2, a3 = 0.5, 0.5, 0.1
arm = cl.robots.planar_3r(a1, a2, a3)
q0 = np.radians([0.0, 116.6, 0.0])
xd_dot = np.array([0.3, 0.0, 0.0])          # [vx, vy, wz] in m/s, m/s, rad/s
T_end = 1.0                                 # s


def task_pose(q):
    # [x, y, phi] of the tool
    T = arm.fkine(q)
    return np.array([T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])])


x0 = task_pose(q0)


def desired(t):
    # the desired tool pose: x0 + xd_dot * t (the integral of a constant velocity)
    return x0 + np.outer(np.atleast_1d(t), xd_dot)


def position_error(traj_x, t):
    return np.linalg.norm(traj_x[:, :2] - desired(t)[:, :2], axis=1)


runs = {}
for dt in (0.02, 0.005, 0.001):
    traj = cl.resolved_rate(arm, q0, xd_dot, dt=dt, steps=int(round(T_end / dt)), rows="planar")
    runs[f"resolved rate, dt = {dt * 1000:g} ms"] = traj
    err = position_error(traj.x, traj.t)
    print(f"dt = {dt * 1000:4g} ms: {len(traj.t) - 1:5d} steps, final position error "
          f"{err[-1] * 1000:.4f} mm, max {err.max() * 1000:.4f} mm")

# %% [markdown]
# The error grows along the path and shrinks in proportion to $\Delta t$ (final error divided
# by $\Delta t$ is nearly the same on all three lines): each Euler step follows the tangent of a
# curved joint-space path, and nothing pulls the tool back onto the line. The remedy is
# feedback: command the desired velocity **plus** a correction proportional to the pose error,
# $\dot{\mathbf x}_{cmd} = \dot{\mathbf x}_d + K\,(\mathbf x_d(t) - \mathbf x(q))$.
# `cl.resolved_rate` accepts a velocity function $v(t, q)$ for this:

# %%
dt = 0.005
K = 1.0 / (2 * dt)        # gain in 1/s: removes about half the error per tick


def v_feedback(t, q):
    e = desired(t)[0] - task_pose(q)
    e[2] = np.arctan2(np.sin(e[2]), np.cos(e[2]))     # wrap the angle error
    return xd_dot + K * e


traj_fb = cl.resolved_rate(arm, q0, v_feedback, dt=dt, steps=int(round(T_end / dt)), rows="planar")
runs[f"resolved rate + feedback, dt = {dt * 1000:g} ms"] = traj_fb
err_fb = position_error(traj_fb.x, traj_fb.t)
err_ol = position_error(runs["resolved rate, dt = 5 ms"].x, runs["resolved rate, dt = 5 ms"].t)
print(f"with feedback, dt = {dt * 1000:g} ms: max position error {err_fb.max() * 1000:.2e} mm")
print(f"that is {err_ol.max() / err_fb.max():.0f} times smaller than without feedback")

# %% [markdown]
# Feedback does not make the error zero: each tick still makes a small Euler error, and the
# feedback removes about half of what has built up by the next tick. The error stays at the
# level of one tick's mistake instead of adding up: it is **bounded**, not removed.
#
# ### The first alternative: integrate, then solve the inverse kinematics
#
# The chapter's first alternative never inverts $J$. Integrate the desired tool velocity to
# get the desired pose at each tick (here exactly: $\mathbf x_d(t) = \mathbf x_0 +
# \dot{\mathbf x}_d\,t$), then find the joint values that put the tool there with the inverse
# kinematics. For the planar 3R arm the inverse kinematics has a closed form,
# `cl.ik_planar_3r` (elbow down, $\theta_2 > 0$, the branch we start on); for a general arm
# use a numerical solver, here through `cl.integrate_then_ik`, which warm-starts each solve
# from the previous joint values.

# %%
dt = 0.005
t = np.arange(int(round(T_end / dt)) + 1) * dt
xd = desired(t)
q_ik = cl.ik_planar_3r(xd[:, 0], xd[:, 1], xd[:, 2], a1, a2, a3, elbow="down")   # shape (N, 3)
x_ik = np.array([task_pose(q) for q in q_ik])
err_ik = position_error(x_ik, t)
print(f"closed-form IK, dt = {dt * 1000:g} ms: max position error {err_ik.max() * 1000:.2e} mm")

traj_nik = cl.integrate_then_ik(arm, q0, xd_dot, dt=dt, steps=len(t) - 1, rows="planar")
err_nik = position_error(traj_nik.x, traj_nik.t)
print(f"numerical IK,   dt = {dt * 1000:g} ms: max position error {err_nik.max() * 1000:.2e} mm")

# %%
labels, t_runs, qd_runs, e_runs, paths = [], [], [], [], []
for name, traj in runs.items():
    labels.append(name)
    t_runs.append(traj.t[1:])
    qd_runs.append(traj.qdot)
    e_runs.append(position_error(traj.x, traj.t)[1:])
    paths.append(traj.x[:, :2])
labels.append(f"integrate then IK (closed form), dt = {dt * 1000:g} ms")
t_runs.append(t[1:])
qd_runs.append(np.diff(q_ik, axis=0) / dt)
e_runs.append(err_ik[1:])
paths.append(x_ik[:, :2])

fig, axes = plotting.tracking_runs(t_runs, qd_runs, e_runs, labels)
axes[0].set_title("planar 3R arm, tool on a straight line at 0.3 m/s")
plt.show()

# %% [markdown]
# **Figure N5.1.** Tracking the line. Top: the largest joint speed of each method (they all ask
# for the same motion, so the curves lie on top of each other). Bottom: the tool's distance
# from where it should be, in metres on a log scale. Open-loop resolved rate drifts, more with
# a longer period; with feedback the error stops growing and stays about two orders of
# magnitude lower; integrate-then-IK sits at the round-off level, because every pose is solved
# afresh and errors cannot accumulate.
#
# Integrating the *position* part of a desired velocity is simple: $\mathbf p_d(t) = \mathbf
# p_0 + \int v\,dt$. For the orientation of a spatial tool it is not, as the note below shows.

# %% [markdown] box="note" heading="ω is not the derivative of the Euler angles"
# For a planar arm the tool angle $\phi$ obeys $\dot\phi = \omega_z$, so integrating
# $\omega_z$ gives $\phi$. In space, the angular velocity $\omega$ of (3.6) is **not** the time
# derivative of any three orientation angles (Euler, roll-pitch-yaw): the angles are
# coordinates of a curved space of rotations and $\dot\alpha = E(\alpha)^{-1}\omega$ with a
# matrix $E$ that depends on the angles (and is singular at gimbal lock). Integrate-then-IK
# for a spatial tool must integrate the *rotation*, $R_{k+1} = \exp([\omega]_\times\Delta t)\,
# R_k$, not add $\omega\Delta t$ to three angles. The cell below compares, for the six-joint
# elbow arm, the tool's $\omega$ from $J\dot q$ with the rates of its Z-Y-X angles.

# %%
arm6 = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
q6 = np.radians([20.0, 40.0, -60.0, 30.0, 50.0, 10.0])
qdot6 = np.array([0.3, -0.2, 0.5, 1.0, -0.4, 0.8])     # rad/s


def zyx_angles(R):
    # yaw (about z), pitch (about y), roll (about x) with R = Rz(yaw) Ry(pitch) Rx(roll)
    return np.array([np.arctan2(R[1, 0], R[0, 0]), -np.arcsin(R[2, 0]), np.arctan2(R[2, 1], R[2, 2])])


h = 1e-6
angle_rates = (zyx_angles(arm6.fkine(q6 + h * qdot6)[:3, :3])
               - zyx_angles(arm6.fkine(q6 - h * qdot6)[:3, :3])) / (2 * h)
omega = (arm6.jacobian(q6) @ qdot6)[3:]
print("omega = J qdot, angular rows   :", tidy(omega, 4), "rad/s")
print("d/dt (yaw, pitch, roll)         :", tidy(angle_rates, 4), "rad/s")
print("(wz, wy, wx), same axes in order:", tidy(omega[::-1], 4), "rad/s")

# %% [markdown]
# The two are different vectors, even after matching the axes up: only for rotation about a
# single fixed axis (the planar case) do they coincide.
#
# ### The second alternative: differentiate the inverse kinematics
#
# The chapter also mentions, without detail, a second approach: take the closed-form inverse
# kinematics $q = g(\mathbf x)$ and differentiate it, $\dot q = \frac{\partial g}{\partial
# \mathbf x}\,\dot{\mathbf x}$. But $\partial g/\partial\mathbf x$ is nothing new: where $g$ is
# differentiable it is exactly $J^{-1}$, because $g$ undoes the forward kinematics (the chain
# rule applied to $g(f(q)) = q$). It needs a closed-form $g$, which most arms lack, and it is
# singular at the same configurations as $J$. On the RR arm, symbolically:

# %%
x, y = sp.symbols("x y", real=True)
A1, A2 = sp.Rational(1, 2), sp.Rational(1, 2)
D = (x**2 + y**2 - A1**2 - A2**2) / (2 * A1 * A2)
th2_ik = sp.atan2(sp.sqrt(1 - D**2), D)                       # elbow with theta2 > 0
th1_ik = sp.atan2(y, x) - sp.atan2(A2 * sp.sin(th2_ik), A1 + A2 * sp.cos(th2_ik))
dg_dx = sp.Matrix([th1_ik, th2_ik]).jacobian([x, y])

rr = cl.robots.planar_rr(0.5, 0.5)
q_test = np.radians([20.0, 70.0])
px, py = rr.fkine(q_test)[:2, 3]
dg_num = np.array(dg_dx.subs({x: px, y: py}).evalf(), dtype=float)
J_inv_num = np.linalg.inv(cl.reduce(rr.jacobian(q_test), "xy"))
print("d g / d x at the tool position of q = (20, 70) deg =\n", tidy(dg_num))
print("J^-1 (3.27) at that q =\n", tidy(J_inv_num))

# %% [markdown]
# ### What does one control cycle cost?
#
# The chapter warns that $J^{-1}$ "must be calculated every few milliseconds" and that this may
# be too slow. We time one resolved-rate cycle for a six-joint arm (the elbow manipulator with
# spherical wrist): build $J(q)$, then solve $J\dot q = \dot{\mathbf x}$. For comparison also
# `cl.joint_velocities` (which also checks the conditioning), the closed-form inverse (3.27) of
# the RR arm as a numpy function, and one numerical inverse-kinematics solve, the unit of work
# of integrate-then-IK. Timings depend on the machine, so the cell is excluded from the
# notebook's output comparison; only the coarse verdict after it is checked.

# %%
# NBVAL_IGNORE_OUTPUT
q6r = rng.uniform(-np.pi, np.pi, size=6)
v6 = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.2])


def cycle_solve():
    return np.linalg.solve(arm6.jacobian(q6r), v6)


def cycle_checked():
    return cl.joint_velocities(arm6.jacobian(q6r), v6)


s_rr = cl.robots.planar_rr().symbolic()
inv_rr = sp.lambdify([*s_rr.q, sp.Symbol("a1"), sp.Symbol("a2")], cl.reduce(s_rr.jacobian(), "xy").inv(), "numpy")


def cycle_closed_form():
    return inv_rr(0.3, -1.2, 0.5, 0.5) @ np.array([1.0, 0.0])


T_goal = arm6.fkine(q6r + 0.01)


def ik_solve():
    return arm6.ikine(T_goal, q0=q6r)


def per_call(f, number):
    return min(timeit.repeat(f, number=number, repeat=3)) / number


cost = {"6-DOF: J(q) + np.linalg.solve": per_call(cycle_solve, 100),
        "6-DOF: J(q) + cl.joint_velocities": per_call(cycle_checked, 100),
        "RR: closed-form inverse (3.27)": per_call(cycle_closed_form, 500),
        "6-DOF: one numerical IK solve": per_call(ik_solve, 5)}
for name, sec in cost.items():
    print(f"{name:36s} {sec * 1e6:10.1f} us")

# %%
budget = 1e-3      # s: one millisecond, the short end of "every few milliseconds"
cycle = cost["6-DOF: J(q) + np.linalg.solve"]
print("one resolved-rate cycle (J + solve) fits in a 1 ms control period:", cycle < budget)
print("the numerical IK solve costs more than the resolved-rate cycle:",
      cost["6-DOF: one numerical IK solve"] > cycle)

# %% [markdown]
# A resolved-rate cycle for six joints fits well within a millisecond in plain Python and
# numpy (your numbers, printed above, will differ). The chapter's worry dates from the
# processors of its time. The expensive part of integrate-then-IK is the numerical inverse
# kinematics, and near a singularity the real limit is not computing time but the joint
# speeds the inverse demands, which is where the rest of this notebook goes.
#
# ## N5.1 Near a singularity: undamped, damped, and chattering
#
# Drive the RR arm of Example 3.4 ($a_1 = a_2 = 0.5$ m) from $\theta = (45^\circ, -90^\circ)$
# along the $x_0$ axis at $v_x = 1$ m/s with a 1 ms control period. After $(a_1 + a_2 -
# \sqrt2/2)/v_x$ seconds (printed below) the desired point is at full stretch, and after that
# it is out of reach. Plain resolved rate follows (3.24) wherever it leads:

# %%
q0_rr = np.radians([45.0, -90.0])
v_rr = np.array([1.0, 0.0])
dt_rr, T_rr = 0.001, 0.4
steps_rr = int(round(T_rr / dt_rr))
x0_rr = rr.fkine(q0_rr)[:2, 3]
t_reach = (1.0 - x0_rr[0]) / v_rr[0]
print(f"desired point reaches full stretch at t = {t_reach:.4f} s")

try:
    cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=steps_rr, rows="xy")
except cl.SingularityError as err:
    stop = err
print("cl.resolved_rate stopped:", stop)
J_stop = cl.reduce(rr.jacobian(stop.q), "xy")
print(f"at the stop theta2 = {np.degrees(stop.q[1]):.3f} deg, det J = {np.linalg.det(J_stop):.5f}, "
      f"singular values {tidy(np.linalg.svd(J_stop, compute_uv=False), 5)}")

# %% [markdown]
# Read the message: at the stop $J$ is **invertible** (both singular values are non-zero). The
# stop is the library's own rule: $\det J$ changed sign between two ticks. Over one 1 ms step
# the joint speeds were so large that $\theta_2$ jumped across the singularity, from
# $\theta_2 < 0$ to $\theta_2 > 0$, i.e. from one elbow branch to the other: the arm would have
# flipped its elbow between two samples, something no real arm can do and no controller should
# command. Without
# the rule (`damping=0.0` turns it off) the simulated arm does exactly that, and on the next
# tick the inverse of a nearly singular $J$ throws it back by even more:

# %%
no_rule = cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=steps_rr, damping=0.0, rows="xy")
k = int(np.argmax(no_rule.q[1:, 1] > 0))          # the first tick that ends with theta2 > 0
for i in (k - 1, k, k + 1):
    print(f"tick at t = {no_rule.t[i]:.3f} s: joint speeds {tidy(no_rule.qdot[i], 1)} rad/s, "
          f"theta2 {np.degrees(no_rule.q[i, 1]):7.2f} -> {np.degrees(no_rule.q[i + 1, 1]):7.2f} deg")

# %% [markdown]
# Damped least squares, $\dot q = J^T(JJ^T + \lambda^2 I)^{-1}\dot{\mathbf x}_d$ (notebook 4,
# N4.2), keeps the joint speeds finite by giving up some tracking. Two damping constants:

# %%
rr_runs = {}
for lam in (0.01, 0.05):
    rr_runs[f"damped, lambda = {lam:g} m"] = cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=steps_rr,
                                                             damping=lam, rows="xy")


def rr_error(traj):
    return np.linalg.norm(traj.x - (x0_rr + np.outer(traj.t, v_rr)), axis=1)


def sign_changes(x):
    return int(np.sum(np.sign(x[1:]) != np.sign(x[:-1])))


i25 = int(round(0.25 / dt_rr))
print(f"{'run':22s} {'max joint speed (rad/s)':>24s} {'error at 0.25 s (mm)':>21s} {'sign changes of theta2':>23s}")
for name, traj in rr_runs.items():
    print(f"{name:22s} {np.abs(traj.qdot).max():24.2f} {rr_error(traj)[i25] * 1000:21.3f} "
          f"{sign_changes(traj.q[:, 1]):23d}")

# %% [markdown]
# The larger $\lambda$ gives the lower speed peak but lags the target long before the
# singularity (the error at 0.25 s). The last column is the surprise: with $\lambda = 0.01$ m
# the elbow angle $\theta_2$ changes sign again and again. A log-scale plot of the joint speeds
# hides this; plotted on linear axes, in the last tenth of a second:

# %%
chatter = rr_runs["damped, lambda = 0.01 m"]
calm = rr_runs["damped, lambda = 0.05 m"]
first = int(np.argmax(np.sign(chatter.q[1:, 1]) != np.sign(chatter.q[:-1, 1]))) + 1
print(f"lambda = 0.01 m: theta2 first changes sign at t = {chatter.t[first]:.3f} s; from then on, "
      f"|theta2| <= {np.degrees(np.abs(chatter.q[first:, 1]).max()):.2f} deg")
print("joint speeds over the last four ticks (rad/s):\n", tidy(chatter.qdot[-4:], 2))

fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.6), sharex=True)
window = chatter.t >= 0.28
for traj, name, colour, style in ((chatter, "lambda = 0.01 m", plotting.OKABE_ITO["vermillion"], ".-"),
                                  (calm, "lambda = 0.05 m", plotting.OKABE_ITO["blue"], "-")):
    axes[0].plot(traj.t[window], np.degrees(traj.q[window, 1]), style, color=colour, lw=1.0, ms=3, label=name)
    axes[1].plot(traj.t[1:][window[1:]], traj.qdot[window[1:], 1], style, color=colour, lw=1.0, ms=3, label=name)
for ax in axes:
    ax.axvline(t_reach, color="0.4", ls=":", lw=1)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
axes[0].set_ylim(-1.0, 1.0)
axes[0].set_ylabel(r"$\theta_2$ (deg), zoomed")
axes[1].set_ylabel(r"$\dot\theta_2$ (rad/s)")
axes[1].set_xlabel("time (s)")
axes[0].set_title("RR arm at the stretched singularity, dt = 1 ms")
fig.tight_layout()
plt.show()

# %% [markdown]
# **Figure N5.2.** The last 0.12 s of the two damped runs, one dot per tick (dotted line: the
# desired point reaches full stretch; top panel zoomed to $\pm1^\circ$). With $\lambda = 0.05$ m
# the arm creeps onto the stretched pose and stays. With
# $\lambda = 0.01$ m it does not settle in this window: $\theta_2$ flips sign on every 1 ms tick
# and the joint speeds alternate between positive and negative values, an oscillation with a
# period of two ticks made by the discrete controller (N5.2 shows that for this $\lambda$ it
# fades only very slowly, and that a little less damping makes it permanent). The motors
# would buzz; the tool shakes about the stretched pose. The continuous-time equation
# $\dot q = J^T(JJ^T+\lambda^2I)^{-1}\dot{\mathbf x}_d$ has no such
# behaviour: the chatter is made by the sampling.
#
# ## N5.2 Damping in discrete time: choose $\lambda$ with $\Delta t$, schedule it on $\sigma_{\min}$
#
# Why does a *smaller* damping chatter? Near the stretched pose the smallest singular value is
# $\sigma_{\min} \approx c_1|\theta_2|$, and the damped controller multiplies the demand along
# the lost direction by $\sigma/(\sigma^2+\lambda^2) \approx \sigma/\lambda^2$ (notebook 4,
# N4.2). Once the target is out of reach, the motion along that direction is therefore like
# $\dot\theta_2 \approx -k\,\theta_2$ with a rate $k = c/\lambda^2$: the smaller $\lambda$, the
# faster (stiffer) the pull onto the stretched pose. The Euler step turns $\dot x = -kx$ into
# $x_{j+1} = (1 - k\Delta t)\,x_j$, which settles only while $|1 - k\Delta t| < 1$, i.e.
# $k\Delta t < 2$. Past that, each tick overshoots by more than it corrects, the sign flips
# every tick, and only the nonlinearity (once $\sigma$ is comparable to $\lambda$) stops the
# growth, at a fixed amplitude: a **limit cycle** with a period of two ticks. The condition on
# the damping is
#
# $$
# \lambda^2 > \frac{c\,\Delta t}{2}.
# $$
#
# The multiplier $1 - k\Delta t$ is an eigenvalue of the one-tick map $q \mapsto q + \Delta t\,
# \dot q(q)$ at the stretched pose; we compute it by finite differences, and $c$ from it:

# %%
def one_tick(q, lam):
    return q + dt_rr * cl.joint_velocities(cl.reduce(rr.jacobian(q), "xy"), v_rr, damping=lam)


def tick_multipliers(lam, q_star=np.zeros(2), h=1e-7):
    F = np.column_stack([(one_tick(q_star + h * e, lam) - one_tick(q_star - h * e, lam)) / (2 * h)
                         for e in np.eye(2)])
    return np.sort(np.linalg.eigvals(F).real)


for lam in (0.008, 0.01, 0.05):
    print(f"lambda = {lam:g} m: multipliers of one tick {tidy(tick_multipliers(lam), 4)}")
mu = tick_multipliers(0.05)[0]
c = (1 - mu) * 0.05**2 / dt_rr
lam_min = np.sqrt(c * dt_rr / 2)
print(f"c = {c:.4f} m^2/s, so for dt = {dt_rr * 1000:g} ms the damping must exceed lambda_min = {lam_min:.4f} m")

# %% [markdown]
# $\lambda = 0.01$ m is, to the digits printed, exactly $\lambda_{\min}$ for $\Delta t = 1$ ms:
# its multiplier is $-1$, the marginal case. That is why the flipping of Figure N5.2 neither
# grows nor dies out quickly. Run for longer, it does fade, but slowly; with a fifth less
# damping (the first line above, multiplier well below $-1$), it grows until the nonlinearity
# holds it at a fixed amplitude and never dies: the limit cycle. Both runs over 3 s, the
# largest $|\theta_2|$ and joint speed over the ten ticks before each time:

# %%
ends = [int(round(T / dt_rr)) for T in (0.4, 1.0, 3.0)]
print("over the ten ticks before t = 0.4 s, 1 s and 3 s:")
for lam in (0.01, 0.008):
    long_run = cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=3000, damping=lam, rows="xy")
    amp = [np.degrees(np.abs(long_run.q[j - 9:j + 1, 1]).max()) for j in ends]
    speed = [np.abs(long_run.qdot[j - 10:j]).max() for j in ends]
    print(f"lambda = {lam:g} m: |theta2| <= {tidy(amp, 3)} deg, joint speeds <= {tidy(speed, 2)} rad/s")

# %% [markdown]
# Either way a damping constant at or below $\lambda_{\min}$ is unusable: the marginal one
# shakes the arm for seconds, the smaller one for ever. $\lambda_{\min}$ grows like
# $\sqrt{\Delta t}$: halve the control period and smaller damping becomes safe.
#
# A constant $\lambda$ large enough to be safe at the singularity lags the target everywhere
# else. The usual cure is to **schedule** the damping on the smallest singular value: none
# while $\sigma_{\min} \ge \varepsilon$, rising smoothly to $\lambda_{\max}$ at $\sigma_{\min} =
# 0$,
#
# $$
# \lambda^2(\sigma_{\min}) = \begin{cases} 0 & \sigma_{\min} \ge \varepsilon \\
# \lambda_{\max}^2\big(1 - (\sigma_{\min}/\varepsilon)^2\big) & \sigma_{\min} < \varepsilon \end{cases}
# $$
#
# with $\lambda_{\max}$ chosen well above $\lambda_{\min}$ for the control period. Here is
# that controller, written out (`cl.resolved_rate` takes a constant damping only):

# %%
def scheduled_lambda(J, lam_max, eps):
    s_min = np.linalg.svd(J, compute_uv=False)[-1]
    return 0.0 if s_min >= eps else lam_max * np.sqrt(1.0 - (s_min / eps) ** 2)


def resolved_rate_scheduled(q, v, dt, steps, lam_max, eps):
    qs, qdots, lams = [q.copy()], [], []
    for _ in range(steps):
        J = cl.reduce(rr.jacobian(q), "xy")
        lam = scheduled_lambda(J, lam_max, eps)
        qdot = cl.joint_velocities(J, v, damping=lam) if lam > 0 else np.linalg.solve(J, v)
        q = q + dt * qdot
        qs.append(q.copy()), qdots.append(qdot), lams.append(lam)
    qs = np.array(qs)
    x = np.array([rr.fkine(qq)[:2, 3] for qq in qs])
    return cl.Trajectory(t=np.arange(steps + 1) * dt, q=qs, qdot=np.array(qdots), x=x), np.array(lams)


lam_max, eps = 5 * lam_min, 0.1
sched, lams = resolved_rate_scheduled(q0_rr.copy(), v_rr, dt_rr, steps_rr, lam_max, eps)
rr_runs[f"scheduled, lambda_max = {lam_max:.2f} m"] = sched
print(f"damping switched on at t = {sched.t[np.argmax(lams > 0)]:.3f} s (sigma_min < {eps} m/rad)")
print(f"{'run':28s} {'max joint speed (rad/s)':>24s} {'error at 0.25 s (mm)':>21s} {'sign changes of theta2':>23s}")
for name, traj in rr_runs.items():
    print(f"{name:28s} {np.abs(traj.qdot).max():24.2f} {rr_error(traj)[i25] * 1000:21.3f} "
          f"{sign_changes(traj.q[:, 1]):23d}")

# %%
fig, axes = plotting.tracking_runs([tr.t[1:] for tr in rr_runs.values()],
                                  [tr.qdot for tr in rr_runs.values()],
                                  [rr_error(tr)[1:] for tr in rr_runs.values()],
                                  list(rr_runs), speed_limit=None)
for ax in axes:
    ax.axvline(t_reach, color="0.4", ls=":", lw=1)
axes[0].set_title("RR arm driven into the stretched singularity at 1 m/s, dt = 1 ms")
plt.show()

# %% [markdown]
# **Figure N5.3.** Largest joint speed (top) and tracking error (bottom, log scale) of the three
# damped runs. The scheduled controller tracks like the undamped one until $\sigma_{\min}$
# drops below $\varepsilon$ (its error at 0.25 s is the Euler drift alone), then limits the
# speeds and settles on the stretched pose without chattering. Once the target is out of reach
# every method must fail to track.
#
# ## N5.3 Redundancy: moving in the null space
#
# Ask the planar 3R arm only for the tool *position* $[v_x, v_y]$: the Jacobian is $2\times 3$
# and one joint is spare. Every joint velocity of the form
#
# $$
# \dot q = J^{+}\,v + (I - J^{+}J)\,z
# $$
#
# gives the tool velocity $v$, for any vector $z$: $J(I - J^{+}J) = J - JJ^{+}J = 0$, so the
# second term is a **null-space** motion that the tool does not feel. With $v = 0$ the arm moves
# while the tool stays still (self-motion: the elbow swings, the last link turns about the
# tool). The freedom can serve a **secondary goal**. Taking $z = k\,\nabla w(q)$ with
# $w = \sqrt{\det(JJ^T)}$, the manipulability of the position task, climbs away from
# singular poses without disturbing the tool.
#
# Start with the tool at $(0.9, 0.2)$ m in a poor pose, the elbow almost straight and the last
# link folded back, and let the null-space term act for two seconds with $v = 0$, plus a
# position feedback through $J^{+}$ (it removes half of the tool's position error each tick)
# that keeps the Euler drift of the tool away:

# %%
def J_pos(q):
    return cl.reduce(arm.jacobian(q), "xy")                  # 2 x 3: rows vx, vy


def w_pos(q):
    return cl.manipulability(J_pos(q))


def grad(f, q, h=1e-6):
    return np.array([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(len(q))])


p_goal = np.array([0.9, 0.2])
q_start = cl.ik_planar_3r(*p_goal, np.radians(-125.0), a1, a2, a3, elbow="down")   # a poor pose for this tool position
dt_ns, k_ns, steps_ns = 0.01, 40.0, 200
q = q_start.copy()
qs_ns, w_ns, tool_ns = [q.copy()], [w_pos(q)], [arm.fkine(q)[:2, 3]]
for _ in range(steps_ns):
    J = J_pos(q)
    Jp = np.linalg.pinv(J)
    p_err = p_goal - arm.fkine(q)[:2, 3]                    # position feedback keeps Euler drift away
    qdot = Jp @ (p_err / dt_ns * 0.5) + (np.eye(3) - Jp @ J) @ (k_ns * grad(w_pos, q))
    q = q + dt_ns * qdot
    qs_ns.append(q.copy()), w_ns.append(w_pos(q)), tool_ns.append(arm.fkine(q)[:2, 3])
qs_ns, w_ns, tool_ns = np.array(qs_ns), np.array(w_ns), np.array(tool_ns)
print(f"theta2: {np.degrees(qs_ns[0, 1]):.1f} -> {np.degrees(qs_ns[-1, 1]):.1f} deg;  "
      f"manipulability w: {w_ns[0]:.4f} -> {w_ns[-1]:.4f} m^2")
print(f"largest distance of the tool from its goal during the motion: "
      f"{1e3 * np.linalg.norm(tool_ns - p_goal, axis=1).max():.3f} mm")
elbow_path = np.array([arm.transforms(qq)[1][:2, 3] for qq in (qs_ns[0], qs_ns[-1])])
print(f"the elbow moved {1e3 * np.linalg.norm(elbow_path[1] - elbow_path[0]):.0f} mm")

# %%
fig, (ax, axw) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.3, 1]})
frames = np.linspace(0, steps_ns, 6).astype(int)
for j, k in enumerate(frames):
    plotting.draw_arm(arm, qs_ns[k], ax=ax, color=plotting.LINE_CYCLE[j], alpha=0.9, linewidth=2.2,
                      joint_size=5, label=f"t = {k * dt_ns:.1f} s")
ax.plot(*p_goal, "k*", ms=12, label="tool goal (fixed)")
ax.set_xlim(-0.15, 1.1)
ax.set_ylim(-0.45, 0.75)
ax.set_aspect("equal")
ax.set_xlabel("$x_0$ (m)")
ax.set_ylabel("$y_0$ (m)")
ax.legend(fontsize=7, loc="upper left")
ax.set_title("self-motion: the tool stays, the elbow moves")
axw.plot(np.arange(steps_ns + 1) * dt_ns, w_ns, color=plotting.OKABE_ITO["blue"])
axw.set_xlabel("time (s)")
axw.set_ylabel(r"manipulability $\sqrt{\det JJ^T}$ (m$^2$)")
axw.grid(True, alpha=0.3)
axw.set_title("secondary goal: away from the singularity")
fig.tight_layout()
plt.show()

# %% [markdown]
# **Figure N5.4.** Left: six frames of the null-space motion of the planar 3R arm (equal scale):
# the tool (square) stays on its goal (star) while the elbow swings from above the line
# base-tool to below it and the arm bends. Right: the
# manipulability of the position task rises and levels off at the best pose for this tool
# position: the arm has moved itself away from the stretched singularity with no tool motion.
#
# Try it yourself: the explorer below holds the tool point of the same arm at $(0.9, 0.2)$ m
# and lets you slide along the self-motion (its parameter is the last link's angle $\phi$);
# it shows the null-space direction, the elbow's velocity along it and the manipulability.
# Start at the poor pose above and find the best one.

# %%
# NBVAL_IGNORE_OUTPUT
null_explorer = cl.widgets.nullspace_explorer(a=(a1, a2, a3), x=p_goal[0], y=p_goal[1], phi=np.radians(-125.0))
null_explorer

# %% [markdown]
# ## Summary
#
# - **Resolved rate** applies (3.24) every tick. Open loop, the Euler integration makes the
#   tool drift off its path in proportion to the control period. Feedback on the pose error,
#   $\dot{\mathbf x}_d + K(\mathbf x_d - \mathbf x)$, **bounds** the drift at the level of one
#   tick's error (two orders of magnitude below open loop here); it does not remove it.
# - **Integrate-then-IK** (the chapter's first alternative) turns the velocity command into
#   poses and solves the inverse kinematics each tick. It does not drift, but needs a fast IK
#   that stays on one branch; for a spatial tool the orientation must be integrated as a
#   rotation, since $\omega$ is not the rate of any three angles.
# - Differentiating a closed-form inverse kinematics (the second alternative) gives $J^{-1}$
#   again and fails at the same singularities.
# - One resolved-rate cycle for six joints fits well within a millisecond today; the limit near
#   a singularity is the joint speeds, not computing time.
# - Undamped, `cl.resolved_rate` stops when $\det J$ changes sign between ticks: the arm would
#   flip its elbow in one step. **Damped least squares** bounds the speeds, but in discrete
#   time $\lambda$ must satisfy $\lambda^2 > c\,\Delta t/2$ or the arm chatters in a limit
#   cycle. Scheduling $\lambda$ on $\sigma_{\min}$ keeps the tracking of the undamped
#   controller away from singularities and the safety of damping near them.
# - A redundant arm's null-space term $(I - J^{+}J)z$ moves the joints without moving the tool;
#   with $z$ the gradient of the manipulability it steers the arm away from singular poses.
# - Next: [notebook 6](06-two-three-dof-jacobians.ipynb), Jacobians of arms with two or three
#   joints.
