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
# Section 3.6 of the chapter. Equation (3.24) tells us which joint velocities produce a
# desired tool velocity *at one instant*. A controller has to apply it again and again,
# every control period, while the arm moves. This notebook simulates that loop, compares
# it with the chapter's first alternative (integrate the tool velocity into poses, then
# solve the inverse kinematics), shows what a singularity does to both, and measures what
# one control cycle costs on the computer in front of you.
#
# ## Learning goals
#
# - Simulate **resolved-rate control**, $\dot q_k = J(q_k)^{-1}\,\dot{\mathbf x}_d$,
#   $q_{k+1} = q_k + \Delta t\,\dot q_k$, and explain why its tracking error grows
#   (drift) and how a feedback term removes it.
# - Implement **integrate-then-IK**: integrate the desired tool velocity into desired
#   poses, and solve the inverse kinematics at each one (closed form or numerically).
# - Compare the two methods' tracking errors.
# - Describe what happens near a singularity with and without damping, in joint speeds
#   and in tracking error.
# - Measure the cost of one control cycle and compare it with the "every few milliseconds"
#   budget of the chapter.

# %%
# %matplotlib inline
import timeit

import numpy as np
import sympy as sp
import matplotlib.pyplot as plt

import course_lib as cl
from course_lib import figures

np.set_printoptions(precision=5, suppress=True)
rng = np.random.default_rng(5)

def tidy(x, decimals=5):
    # round for printing, and turn -0.0 into 0.0
    return np.round(np.asarray(x, dtype=float), decimals) + 0.0


# %% [markdown]
# ## 1. Resolved-rate control
#
# The controller runs with a fixed period $\Delta t$. At tick $k$ it reads the joint
# values $q_k$, builds $J(q_k)$, solves $J(q_k)\,\dot q_k = \dot{\mathbf x}_d$ for the joint
# velocities and sends them to the joint servos, which hold them until the next tick:
# $q_{k+1} = q_k + \Delta t\,\dot q_k$. This is the explicit Euler method for the
# differential equation $\dot q = J(q)^{-1}\dot{\mathbf x}_d$; `cl.resolved_rate`
# simulates it.
#
# The test task: the planar 3R arm of Examples 3.1-3.3 ($a_1 = a_2 = 0.5$ m,
# $a_3 = 0.1$ m) starts in Example 3.2's pose and moves its tool in a straight line at
# $v_x = 0.3$ m/s for one second, keeping its orientation $\phi$ fixed
# ($\dot{\mathbf x}_d = [v_x, v_y, \omega_z] = [0.3, 0, 0]$).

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

print("start pose x, y (m), phi (deg):", x0[:2].round(4), round(float(np.degrees(x0[2])), 2))
print("end   pose x, y (m), phi (deg):", desired(T_end)[0, :2].round(4))


# %%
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
# The error is small but grows along the path, and it shrinks in proportion to
# $\Delta t$ (the final error divided by $\Delta t$ is nearly the same on all three
# lines): each Euler step moves along the tangent of a curved joint-space path, and
# nothing ever pulls the tool back onto the line. The remedy is feedback: command the desired velocity **plus** a
# correction proportional to the current pose error,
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
print(f"that is {err_ol.max() / err_fb.max():.0f} times smaller than without feedback, and it stays bounded")

# %% [markdown]
# ## 2. Integrate, then solve the inverse kinematics
#
# The chapter's first alternative never inverts $J$. Integrate the desired tool velocity
# to get the desired pose at each tick (here exactly: $\mathbf x_d(t) = \mathbf x_0 +
# \dot{\mathbf x}_d\,t$), then find the joint values that put the tool there with the
# inverse kinematics. For the planar 3R arm the inverse kinematics has a closed form,
# `cl.ik_planar_3r` (elbow down, $\theta_2 > 0$, the branch we start on); for a general
# arm use the numerical solver, here through `cl.integrate_then_ik`, which warm-starts
# each solve from the previous joint values.

# %%
dt = 0.005
t = np.arange(int(round(T_end / dt)) + 1) * dt
xd = desired(t)
q_ik = cl.ik_planar_3r(xd[:, 0], xd[:, 1], xd[:, 2], a1, a2, a3, elbow="down")   # shape (N, 3)
print("closed-form IK reached every pose:", bool(np.all(np.isfinite(q_ik))))
x_ik = np.array([task_pose(q) for q in q_ik])
err_ik = position_error(x_ik, t)
print(f"closed-form IK, dt = {dt * 1000:g} ms: max position error {err_ik.max() * 1000:.2e} mm")

traj_nik = cl.integrate_then_ik(arm, q0, xd_dot, dt=dt, steps=len(t) - 1, rows="planar")
err_nik = position_error(traj_nik.x, traj_nik.t)
print(f"numerical IK,   dt = {dt * 1000:g} ms: max position error {err_nik.max() * 1000:.2e} mm")
print("numerical and closed-form joint paths agree:", np.allclose(traj_nik.q, q_ik, atol=1e-6))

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

fig, axes = figures.tracking_runs(t_runs, qd_runs, e_runs, labels)
axes[0].set_title("planar 3R arm, tool on a straight line at 0.3 m/s")
plt.show()

# %% [markdown]
# **Tracking the line.** Top: the largest joint speed of each method (they all ask for the
# same motion, so the curves lie on top of each other). Bottom: the tool's distance from
# where it should be, in metres on a log scale. Open-loop resolved rate drifts, more with
# a longer period. With feedback the error stops growing and stays about two orders of
# magnitude lower. Integrate-then-IK sits at the round-off level (around $10^{-16}$ m),
# because every pose is solved from scratch and errors cannot accumulate.

# %%
fig, ax = figures.tracked_paths(arm, xd[:, :2], [paths[0]], [labels[0]],
                                snapshot_qs=q_ik[::50])
ax.set_title("the desired line, the coarsest resolved-rate path, and arm poses")
plt.show()

# %% [markdown]
# **The task in the plane** ($x_0$, $y_0$ in m, equal scale): desired line (grey), the
# 20 ms open-loop resolved-rate path, and the arm every 0.25 s. At this scale the drift
# is invisible, which is why the error plot above is logarithmic.
#
# ## 3. Near a singularity, with and without damping
#
# Now drive the RR arm of Example 3.4 ($a_1 = a_2 = 0.5$ m) from
# $\theta = (45^\circ, -90^\circ)$ along the $x_0$ axis at $v_x = 1$ m/s. After
# $(a_1 + a_2 - \sqrt2/2)/v_x$ seconds (printed below) the desired point is at full
# stretch, and after that it is out of reach. Plain resolved rate follows (3.24)
# wherever it leads. Damped least squares,
# $\dot q = J^T(JJ^T + \lambda^2 I)^{-1}\dot{\mathbf x}_d$, keeps the joint speeds bounded
# by giving up some tracking.

# %%
rr = cl.robots.planar_rr(0.5, 0.5)
q0_rr = np.radians([45.0, -90.0])
v_rr = np.array([1.0, 0.0])
dt_rr, T_rr = 0.001, 0.4
steps_rr = int(round(T_rr / dt_rr))
x0_rr = rr.fkine(q0_rr)[:2, 3]
t_reach = (1.0 - x0_rr[0]) / v_rr[0]
print(f"desired point reaches full stretch at t = {t_reach:.4f} s")

try:
    cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=steps_rr, rows="xy")
    print("undamped run completed without SingularityError")
except cl.SingularityError as err:
    print(f"undamped run stopped with SingularityError at theta2 = {np.degrees(err.q[1]):.3f} deg")

# the longest undamped run that does complete (bisection on the number of steps)
ok, bad = 0, steps_rr
while bad - ok > 1:
    mid = (ok + bad) // 2
    try:
        cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=mid, rows="xy")
        ok = mid
    except cl.SingularityError:
        bad = mid
undamped = cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=ok, rows="xy")
print(f"last completed step: t = {undamped.t[-2]:.3f} -> {undamped.t[-1]:.3f} s, theta2 = "
      f"{np.degrees(undamped.q[-2, 1]):.3f} -> {np.degrees(undamped.q[-1, 1]):.3f} deg, "
      f"with joint speeds {tidy(undamped.qdot[-1], 2)} rad/s")

# %% [markdown]
# The undamped controller approaches the stretched pose commanding ever larger joint
# speeds, until one Euler step carries $\theta_2$ across zero (the last step printed
# above). The arm has jumped from one elbow branch to the other, $\det J$ has changed sign
# between two ticks, and `cl.resolved_rate` stops with `cl.SingularityError`: no joint
# velocity can do what is asked. A controller has to do something else here, and damping
# is the usual choice:

# %%
rr_runs = {"no damping (until it stops)": undamped}
for lam in (0.01, 0.05):
    rr_runs[f"damped, lambda = {lam:g} m"] = cl.resolved_rate(rr, q0_rr, v_rr, dt=dt_rr, steps=steps_rr,
                                                             damping=lam, rows="xy")
def rr_error(traj):
    return np.linalg.norm(traj.x - (x0_rr + np.outer(traj.t, v_rr)), axis=1)

print(f"{'run':28s} {'max joint speed (rad/s)':>24s} {'error at 0.25 s (mm)':>21s} {'error at end (mm)':>18s}")
for name, traj in rr_runs.items():
    e = rr_error(traj)
    i25 = int(round(0.25 / dt_rr))
    print(f"{name:28s} {np.abs(traj.qdot).max():24.2f} {e[i25] * 1000:21.3f} {e[-1] * 1000:18.2f}")

# %%
fig, axes = figures.tracking_runs([tr.t[1:] for tr in rr_runs.values()],
                                  [tr.qdot for tr in rr_runs.values()],
                                  [rr_error(tr)[1:] for tr in rr_runs.values()],
                                  list(rr_runs), speed_limit=None)
for ax in axes:
    ax.axvline(t_reach, color="0.4", ls=":", lw=1)
axes[0].set_yscale("log")
axes[0].set_title("RR arm driven into the stretched singularity at 1 m/s")
plt.show()

# %% [markdown]
# **Joint speeds and tracking error near the singularity** (dotted line: the moment the
# desired point reaches full stretch). Without damping the joint speeds grow like
# $1/\sin\theta_2$ as the arm stretches, until the controller has to give up at the
# singularity. With damping the speeds peak at a finite value and fall back: the larger
# $\lambda$, the lower the peak and the earlier the tool starts to lag the target. Once the
# target is out of reach every method must fail to track; the damped arm simply stays
# stretched toward it.
#
# The choice of $\lambda$ is a trade: small damping tracks well until very close to the
# singularity but allows large joint speeds there; large damping is gentle on the motors
# but lags everywhere the Jacobian is poorly conditioned. Practical controllers switch
# damping on only when the manipulability $\sqrt{\det JJ^T}$ drops below a threshold.
#
# ## 4. What does one control cycle cost?
#
# The chapter warns that $J^{-1}$ "must be calculated every few milliseconds" and that this
# may be too slow. We time one resolved-rate cycle for a six-joint arm (the elbow
# manipulator with spherical wrist): build $J(q)$, then solve $J\dot q = \dot{\mathbf x}$.
# For comparison we also time `cl.joint_velocities` (which also checks the
# conditioning), the closed-form inverse (3.27) of the RR arm turned into a numpy function,
# and one numerical inverse-kinematics solve, the unit of work of integrate-then-IK.
#
# Timings depend on the machine and on what else it is doing, so the cell below is
# excluded from the notebook's output comparison; only the coarse verdict after it is
# checked.

# %%
# NBVAL_IGNORE_OUTPUT
arm6 = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
q6 = rng.uniform(-np.pi, np.pi, size=6)
v6 = np.array([0.1, 0.0, 0.0, 0.0, 0.0, 0.2])

def cycle_solve():
    return np.linalg.solve(arm6.jacobian(q6), v6)

def cycle_checked():
    return cl.joint_velocities(arm6.jacobian(q6), v6)

s_rr = cl.robots.planar_rr().symbolic()
J_rr = cl.reduce(s_rr.jacobian(), "xy")
inv_rr = sp.lambdify([*s_rr.q, sp.Symbol("a1"), sp.Symbol("a2")], J_rr.inv(), "numpy")
def cycle_closed_form():
    return inv_rr(0.3, -1.2, 0.5, 0.5) @ np.array([1.0, 0.0])

T_goal = arm6.fkine(q6 + 0.01)
def ik_solve():
    return arm6.ikine(T_goal, q0=q6)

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
print("cl.joint_velocities (with its conditioning check) costs more than the plain solve:",
      cost["6-DOF: J(q) + cl.joint_velocities"] > cycle)

# %% [markdown]
# On the machine that built these notes, a full resolved-rate cycle for six joints fits
# well within a millisecond in plain Python and numpy (compiled code would be faster
# still); your numbers, printed above, will differ. The extra checks of
# `cl.joint_velocities` (an SVD for the condition number) cost more than the solve
# itself. The chapter's worry dates from the processors of its time; today the cost that
# matters is elsewhere. The numerical inverse kinematics is the expensive part of
# integrate-then-IK (compare the lines above), and near a singularity the real limit is
# not computing time but the joint speeds the inverse demands (Section 3).
#
# ## 5. The second alternative: differentiate the inverse kinematics
#
# The chapter also mentions, without detail, a second approach (Niku, section 3.10):
# take the closed-form inverse kinematics $q = g(\mathbf x)$ and differentiate it with
# respect to time, $\dot q = \frac{\partial g}{\partial \mathbf x}\,\dot{\mathbf x}$. But
# $\partial g/\partial\mathbf x$ is nothing new: where $g$ is differentiable it is
# exactly $J^{-1}$, because $g$ undoes the forward kinematics. It needs a closed-form
# $g$, which most arms lack, and it is singular at the same configurations as $J$. A
# quick check on the RR arm: differentiate its elbow-down inverse kinematics
# symbolically and compare with $J^{-1}$ at a point.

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
print("IK at that point gives back q:", np.allclose([float(th1_ik.subs({x: px, y: py})),
                                                  float(th2_ik.subs({x: px, y: py}))], q_test))
print("d g / d x  =\n", tidy(dg_num))
print("J^-1 (3.27) =\n", tidy(J_inv_num))
print("equal:", np.allclose(dg_num, J_inv_num))

# %% [markdown]
# ## Summary
#
# - **Resolved rate** applies (3.24) every tick. Open loop, the Euler integration makes
#   the tool drift off its path in proportion to the control period. Adding feedback on
#   the pose error, $\dot{\mathbf x}_d + K(\mathbf x_d - \mathbf x)$, removes the drift.
# - **Integrate-then-IK** turns the velocity command into poses and solves the inverse
#   kinematics each tick. It does not drift, but needs an IK solver that is fast and
#   stays on one branch (closed form for the 3R arm; warm-started numerical IK otherwise).
# - Near a **singularity** undamped resolved rate demands unbounded joint speeds and has
#   to stop where $\det J$ changes sign. **Damped least squares** bounds the speeds and
#   trades them for tracking error, more so the larger $\lambda$.
# - One resolved-rate cycle for six joints fits well within a millisecond on a
#   present-day computer (measured above; machine-dependent), so the chapter's concern
#   about computing $J^{-1}$ in time is a historical one; the numerical IK cycle costs
#   more.
# - Differentiating a closed-form inverse kinematics gives $J^{-1}$ again; it adds
#   nothing where (3.24) works and fails at the same singularities.
# - Next: [Part 6](06-two-three-dof-jacobians.ipynb), Jacobians of arms with two or three
#   joints.
