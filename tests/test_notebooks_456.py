"""Notebooks 04-06: the numbers they print agree with course_lib, computed here afresh.

These tests read the *stored* outputs of the notebooks (what a student sees before running
anything) and recompute the key results with course_lib, so a stale notebook, a changed
library or a typed-in number fails here. nbval (``pytest --nbval``) separately checks that
re-executing the notebooks reproduces the stored outputs.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import course_lib as cl

nbformat = pytest.importorskip("nbformat")

ROOT = Path(__file__).resolve().parent.parent
NB = {
    "04": ROOT / "notebooks" / "04-inverse-jacobian-singularities.ipynb",
    "05": ROOT / "notebooks" / "05-other-inverse-velocity-approaches.ipynb",
    "06": ROOT / "notebooks" / "06-two-three-dof-jacobians.ipynb",
}


@pytest.fixture(scope="module")
def nbs():
    return {k: nbformat.read(str(p), as_version=4) for k, p in NB.items()}


def cell_with(nb, marker):
    """The one code cell whose source contains ``marker``."""
    found = [c for c in nb.cells if c.cell_type == "code" and marker in c.source]
    assert len(found) == 1, f"expected one code cell containing {marker!r}, found {len(found)}"
    return found[0]


def stdout(cell):
    return "".join(o.get("text", "") for o in cell.outputs if o.output_type == "stream")


def latex_outputs(cell):
    return [o.data["text/latex"] for o in cell.outputs
            if o.output_type in ("display_data", "execute_result") and "text/latex" in o.data]


def lines_after(text, prefix):
    out = [ln for ln in text.splitlines() if ln.startswith(prefix)]
    assert out, f"no output line starts with {prefix!r}:\n{text}"
    return out


# --------------------------------------------------------------------------------------------
# structure shared by the three notebooks

@pytest.mark.parametrize("key", sorted(NB))
def test_imports_course_lib_by_name_and_no_path_tricks(nbs, key):
    code = "\n".join(c.source for c in nbs[key].cells if c.cell_type == "code")
    assert re.search(r"^import course_lib as cl$", code, re.M), "notebook must `import course_lib as cl`"
    assert "sys.path" not in code and "PYTHONPATH" not in code, "no sys.path tricks in notebooks"


@pytest.mark.parametrize("key", sorted(NB))
def test_stored_with_outputs_and_no_errors(nbs, key):
    nb = nbs[key]
    assert nb.metadata["kernelspec"]["name"] == "python3"
    for c in nb.cells:
        if c.cell_type != "code":
            continue
        assert c.execution_count is not None, f"unexecuted cell: {c.source[:60]!r}"
        assert not [o for o in c.outputs if o.output_type == "error"], f"error output in {c.source[:60]!r}"
    text = [c.source for c in nb.cells if c.cell_type == "markdown"]
    assert text[0].startswith("# ") and "## Learning goals" in text[0]
    assert text[-1].startswith("## Summary")


@pytest.mark.parametrize("key", sorted(NB))
def test_no_computed_number_typed_into_the_prose(nbs, key):
    """Every number with 3+ decimals that a cell prints must not also be typed in markdown."""
    nb = nbs[key]
    printed = set()
    for c in nb.cells:
        if c.cell_type == "code":
            printed |= set(re.findall(r"(?<![\d.])-?\d+\.\d{3,}", stdout(c)))
    prose = "\n".join(c.source for c in nb.cells if c.cell_type == "markdown")
    typed = {x for x in printed if re.search(rf"(?<![\d.]){re.escape(x)}(?!\d)", prose)}
    assert not typed, f"numbers computed by the notebook but typed into its prose: {sorted(typed)}"


@pytest.mark.parametrize("key", sorted(NB))
def test_equations_use_tags_not_myst_labels(nbs, key):
    prose = "\n".join(c.source for c in nbs[key].cells if c.cell_type == "markdown")
    assert not re.search(r"\$\$\s*\(3\.\d+\)", prose), "use \\tag{3.x} (docs/notes-conventions.md)"
    if key == "04":  # section 3.5 numbers (3.23)-(3.36); every one is shown with its number
        tags = set(re.findall(r"\\tag\{(3\.\d+)\}", prose))
        assert tags == {f"3.{i}" for i in range(23, 37)}, sorted(tags)


# --------------------------------------------------------------------------------------------
# notebook 04

def test_example_3_4_table_matches_joint_velocities(nbs):
    text = stdout(cell_with(nbs["04"], "theta1_table ="))
    rows = [ln for ln in text.splitlines() if re.match(r"^\s+-?\d+\.\d\s+-?\d+\.\d\s+\|", ln)]
    assert len(rows) == 6, text
    arm = cl.robots.planar_rr(0.5, 0.5)
    theta1_seen = []
    for ln in rows:
        nums = [float(x) for x in re.findall(r"-?\d+\.\d+", ln)]
        t1, t2, x, y, qd1, qd2, r1, r2 = nums
        theta1_seen.append(t1)
        q = np.radians([t1, t2])
        J = cl.reduce(arm.jacobian(q), "xy")
        expect = cl.joint_velocities(J, [1.0, 0.0])
        assert t2 == -2 * t1
        np.testing.assert_allclose([qd1, qd2], expect, atol=6e-6)
        np.testing.assert_allclose([r1, r2], np.round(expect, 1), atol=1e-9)
        np.testing.assert_allclose([x, y], arm.fkine(q)[:2, 3], atol=6e-5)
    assert theta1_seen == [45.0, 30.0, 15.0, 10.0, 5.0, 1.0]  # the chapter's poses


def test_example_3_4_determinant_and_classification(nbs):
    nb = nbs["04"]
    det, _ = cl.det_factors(cl.reduce(cl.robots.planar_rr().symbolic().jacobian(), "xy"))
    tex = latex_outputs(cell_with(nb, "det_rr, factors_rr = cl.det_factors(J_rr)"))
    assert tex and cl.tex(det) in tex[0]
    text = stdout(cell_with(nb, "rr_class = {}"))
    poses = {"stretched": [20.0, 0.0], "folded": [120.0, 180.0], "regular": [-70.0, 90.0]}
    lines = text.splitlines()
    assert len(lines) == 6, text
    for line in lines:
        name = "a1 = a2 = 0.5 m" if line.startswith("a1 = a2") else "a1 = 0.5 m, a2 = 0.3 m"
        arm = cl.robots.planar_rr(0.5, 0.5) if name.startswith("a1 = a2") else cl.robots.planar_rr(0.5, 0.3)
        q = np.radians(poses[line[25:].split()[0]])
        got = line.rsplit("-> ", 1)[1]
        expected = cl.classify_singularity(arm, q)
        assert got == (expected or "not singular")
        dist = float(re.search(r"tool (\d\.\d+) m from the base", line).group(1))
        assert dist == pytest.approx(np.linalg.norm(arm.fkine(q)[:2, 3]), abs=6e-4)
    # errata 6: the folded pose with equal links is interior
    assert "folded (theta2 = 180 deg)   tool 0.000 m from the base -> interior" in text
    assert "None" not in text, "a regular pose is 'not singular', not None (the legend of Figure 3.4)"
    # the three poses of the redrawn Figure 3.4 each have their own theta1: none hides another
    theta1s = re.findall(r"np\.radians\(\[(-?\d+\.\d+), ", cell_with(nb, "rr_class = {}").source)
    assert len(theta1s) == 3 and len(set(theta1s)) == 3, theta1s


def test_svd_table_reads_det_and_manipulability(nbs):
    text = stdout(cell_with(nbs["04"], "def svd_report(J):"))
    rows = [ln.split() for ln in text.splitlines()[1:]]
    assert len(rows) == 3
    rr = cl.robots.planar_rr(0.5, 0.5)
    kappas = []
    for r in rows:
        t2 = float(r[0])
        J = cl.reduce(rr.jacobian(np.radians([-t2 / 2, t2])), "xy")
        s = np.linalg.svd(J, compute_uv=False)
        s1, s2, prod, det, kappa = (float(v) for v in r[1:6])
        np.testing.assert_allclose([s1, s2], s, atol=6e-5)
        assert prod == pytest.approx(cl.manipulability(J), abs=6e-6)
        assert det == pytest.approx(abs(np.linalg.det(J)), abs=6e-6) and prod == pytest.approx(det, abs=1e-5)
        assert kappa == pytest.approx(s[0] / s[1], abs=6e-3)
        kappas.append(kappa)
    assert kappas == sorted(kappas), "the condition number grows toward the singularity"


def test_unit_warning_numbers_change_with_units(nbs):
    text = stdout(cell_with(nbs["04"], "J32_mm = np.diag("))
    kappas = [float(v) for v in re.findall(r"kappa = (\d+\.\d+)", text)]
    assert len(kappas) == 2 and kappas[1] > 50 * kappas[0]
    J = cl.reduce(cl.robots.planar_3r(0.5, 0.5, 0.1).jacobian(np.radians([0.0, 116.6, 0.0])), "planar")
    assert kappas[0] == pytest.approx(cl.condition_number(J), abs=6e-3)


def test_statics_stretched_arm_holds_a_load_along_itself(nbs):
    text = stdout(cell_with(nbs["04"], "for name, direction in ("))
    along = re.search(r"along the arm  at the stretched pose: tau = J\^T F = \[([^\]]+)\]", text).group(1)
    assert np.allclose([float(v) for v in along.split()], 0.0)
    rr = cl.robots.planar_rr(0.5, 0.5)
    q = np.radians([30.0, 0.0])
    J = cl.reduce(rr.jacobian(q), "xy")
    across = np.array([-np.sin(q[0]), np.cos(q[0])])
    printed = re.search(r"across the arm at the stretched pose: tau = J\^T F = \[([^\]]+)\]", text).group(1)
    np.testing.assert_allclose([float(v) for v in printed.split()], J.T @ (10 * across), atol=6e-5)


def test_dls_forms_are_equal_and_gain_is_bounded():
    """The identity the notes prove, on random Jacobians of both shapes."""
    rng = np.random.default_rng(12)
    for shape in ((2, 3), (3, 2), (6, 6)):
        J = rng.normal(size=shape)
        for lam in (1e-3, 0.05, 1.0):
            a = J.T @ np.linalg.inv(J @ J.T + lam**2 * np.eye(shape[0]))
            b = np.linalg.inv(J.T @ J + lam**2 * np.eye(shape[1])) @ J.T
            np.testing.assert_allclose(a, b, atol=1e-8)
            v = rng.normal(size=shape[0])
            np.testing.assert_allclose(cl.joint_velocities(J, v, damping=lam), b @ v, atol=1e-8)
            s = np.linalg.svd(J, compute_uv=False)
            assert np.all(s / (s**2 + lam**2) <= 1 / (2 * lam) + 1e-12)


def test_elbow_family_members_classify_as_the_notes_say():
    """Moved out of notebook 04: random members of each singular family of the elbow arm."""
    rng = np.random.default_rng(2026)
    a2, a3 = 0.4, 0.3
    arm = cl.robots.elbow(a2, a3)
    for _ in range(3):
        t1, t2 = rng.uniform(-np.pi, np.pi, size=2)
        assert cl.classify_singularity(arm, [t1, t2, 0.0]) == "boundary"        # stretched
        assert cl.classify_singularity(arm, [t1, t2, np.pi]) == "boundary"      # folded, a2 != a3
        t2 = rng.uniform(np.arccos(a3 / a2), np.pi - np.arccos(a3 / a2))
        t3 = np.arccos(-a2 * np.cos(t2) / a3) - t2                               # wrist centre on z0
        assert cl.classify_singularity(arm, [t1, t2, t3]) == "interior"
        assert cl.classify_singularity(arm, rng.uniform(-np.pi, np.pi, size=3)) is None


def test_elbow_det_j11_has_the_corrected_sign(nbs):
    s = cl.robots.elbow().symbolic()
    det, factors = cl.det_factors(cl.reduce(s.jacobian(), "position"))
    a2, a3 = sp.symbols("a2 a3")
    th = s.q
    corrected = -a2 * a3 * sp.sin(th[2]) * (a2 * sp.cos(th[1]) + a3 * sp.cos(th[1] + th[2]))
    assert sp.simplify(det - corrected) == 0
    tex = latex_outputs(cell_with(nbs["04"], "det_e, factors_e = cl.det_factors(J11)"))
    assert tex and cl.tex(det) in tex[0]


def test_wrist_decoupling_outputs(nbs):
    nb = nbs["04"]
    blocks = cl.wrist_decoupling(cl.robots.elbow_spherical_wrist().symbolic())
    tex = latex_outputs(cell_with(nb, "blocks = cl.wrist_decoupling(s6)"))
    assert any(cl.tex(blocks["det_J22"]) in t for t in tex)
    assert sp.simplify(blocks["det_J22"] + sp.sin(sp.Symbol("theta5"))) == 0
    # moved out of the notes: the angular blocks are the joint axes, J21 = [z0 z1 z2], J22 = [z3 z4 z5]
    s6 = cl.robots.elbow_spherical_wrist().symbolic()
    T = s6.transforms()
    z = [T[i][:3, 2] for i in range(6)]
    assert sp.simplify(blocks["J21"] - sp.Matrix.hstack(*z[:3])) == sp.zeros(3, 3)
    assert sp.simplify(blocks["J22"] - sp.Matrix.hstack(*z[3:])) == sp.zeros(3, 3)
    assert "J12 is the zero matrix: True" in stdout(cell_with(nb, "blocks = cl.wrist_decoupling(s6)"))
    table = stdout(cell_with(nb, "def refer_to(arm, q, k):"))
    rows = [ln.split() for ln in table.splitlines()[1:]]
    assert len(rows) == 5
    for k, ok12, det_tool, prod in rows:
        assert ok12 == "True"
        assert abs(float(det_tool) - float(prod)) <= 1e-6
    # moved out of the notes: the shifted Jacobian is arm.jacobian(q, point=wrist centre), whose
    # linear rows vanish in the wrist columns while its angular rows there are J22 = [z3 z4 z5]
    arm6 = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
    rng = np.random.default_rng(7)
    for q in rng.uniform(-np.pi, np.pi, size=(5, 6)):
        T = arm6.transforms(q)
        r = T[-1][:3, 3] - T[arm6.wrist_centre][:3, 3]
        S = np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
        J_c = np.block([[np.eye(3), S], [np.zeros((3, 3)), np.eye(3)]]) @ arm6.jacobian(q)
        np.testing.assert_allclose(J_c, arm6.jacobian(q, point=arm6.wrist_centre), atol=1e-12)
        np.testing.assert_allclose(J_c[:3, 3:], 0.0, atol=1e-12)
        np.testing.assert_allclose(J_c[3:, 3:], np.column_stack([T[i][:3, 2] for i in (3, 4, 5)]), atol=1e-12)
        assert np.abs(J_c[3:, 3:]).max() > 0.5
    # the offset wrist is the counter-example: the two numbers differ
    off = stdout(cell_with(nb, "offset_wrist = cl.SerialArm.from_dh"))
    d1 = float(lines_after(off, "det J (tool point)")[0].split("=")[1])
    d2 = float(lines_after(off, "det J11 * det J22")[0].split("=")[1])
    assert abs(d1 - d2) > 1e-4


def test_wrist_singularity_cell(nbs):
    text = stdout(cell_with(nbs["04"], "q_wrist = np.radians("))
    arm6 = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
    q = np.radians([30.0, 50.0, -80.0, 40.0, 0.0, 20.0])
    assert f"classified as: {cl.classify_singularity(arm6, q)}" in text
    assert f"rank of J: {np.linalg.matrix_rank(arm6.jacobian(q), tol=1e-9)}" in text


# --------------------------------------------------------------------------------------------
# notebook 05

def test_resolved_rate_drift_numbers(nbs):
    text = stdout(cell_with(nbs["05"], "for dt in (0.02, 0.005, 0.001):"))
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    q0 = np.radians([0.0, 116.6, 0.0])
    v = np.array([0.3, 0.0, 0.0])
    lines = lines_after(text, "dt =")
    assert len(lines) == 3
    ratios = []
    for line in lines:
        dt_ms = float(re.search(r"dt =\s+([\d.]+) ms", line).group(1))
        final_mm = float(re.search(r"final position error ([\d.]+) mm", line).group(1))
        dt = dt_ms / 1000
        traj = cl.resolved_rate(arm, q0, v, dt=dt, steps=int(round(1.0 / dt)), rows="planar")
        x0 = traj.x[0]
        err = np.linalg.norm(traj.x[-1, :2] - (x0[:2] + v[:2] * traj.t[-1]))
        assert abs(err * 1000 - final_mm) <= 6e-5
        ratios.append(final_mm / dt_ms)
    # the prose says: error proportional to dt, and feedback about two orders of magnitude lower
    assert max(ratios) / min(ratios) < 1.1, ratios
    fb = stdout(cell_with(nbs["05"], "def v_feedback(t, q):"))
    factor = float(re.search(r"that is (\d+) times smaller", fb).group(1))
    assert 30 <= factor <= 300, factor


RR = cl.robots.planar_rr(0.5, 0.5)
Q0_RR = np.radians([45.0, -90.0])


def _sign_changes(x):
    return int(np.sum(np.sign(x[1:]) != np.sign(x[:-1])))


def test_damping_table_and_chatter(nbs):
    text = stdout(cell_with(nbs["05"], "i25 = int(round(0.25 / dt_rr))"))
    x0 = RR.fkine(Q0_RR)[:2, 3]
    for lam in (0.01, 0.05):
        line = lines_after(text, f"damped, lambda = {lam:g} m")[0]
        max_speed, err25, flips = (float(v) for v in line.split()[5:8])
        traj = cl.resolved_rate(RR, Q0_RR, [1.0, 0.0], dt=0.001, steps=400, damping=lam, rows="xy")
        err = np.linalg.norm(traj.x - (x0 + np.outer(traj.t, [1.0, 0.0])), axis=1)
        assert abs(np.abs(traj.qdot).max() - max_speed) <= 0.006
        assert abs(err[250] * 1000 - err25) <= 6e-4
        assert flips == _sign_changes(traj.q[:, 1])
        if lam == 0.01:   # error 1 of the review: the small damping chatters on every tick at the end
            assert flips > 50 and np.all(np.sign(traj.q[-20:, 1][1:]) != np.sign(traj.q[-20:, 1][:-1]))
        else:
            assert flips == 0


def test_undamped_stop_is_the_det_sign_rule_at_an_invertible_J(nbs):
    text = stdout(cell_with(nbs["05"], 'print("cl.resolved_rate stopped:", stop)'))
    assert "det J changed sign" in text
    with pytest.raises(cl.SingularityError, match="changed sign") as info:
        cl.resolved_rate(RR, Q0_RR, [1.0, 0.0], dt=0.001, steps=400, rows="xy")
    q_stop = info.value.q
    deg = float(re.search(r"at the stop theta2 = (-?\d+\.\d+) deg", text).group(1))
    assert deg == pytest.approx(np.degrees(q_stop[1]), abs=6e-4)
    s = np.linalg.svd(cl.reduce(RR.jacobian(q_stop), "xy"), compute_uv=False)
    assert s.min() > 1e-3          # J is invertible where the run stops
    # the longest run that completes stops one step earlier (the check the notes used to bisect for)
    cl.resolved_rate(RR, Q0_RR, [1.0, 0.0], dt=0.001, steps=295, rows="xy")
    with pytest.raises(cl.SingularityError):
        cl.resolved_rate(RR, Q0_RR, [1.0, 0.0], dt=0.001, steps=296, rows="xy")


def test_tick_multipliers_and_damping_limit(nbs):
    text = stdout(cell_with(nbs["05"], "def tick_multipliers("))
    dt, v = 0.001, np.array([1.0, 0.0])

    def multipliers(lam, h=1e-7):
        def tick(q):
            return q + dt * cl.joint_velocities(cl.reduce(RR.jacobian(q), "xy"), v, damping=lam)
        F = np.column_stack([(tick(h * e) - tick(-h * e)) / (2 * h) for e in np.eye(2)])
        return np.sort(np.linalg.eigvals(F).real)

    assert multipliers(0.01)[0] == pytest.approx(-1.0, abs=1e-3)    # marginal: the limit cycle
    assert abs(multipliers(0.05)[0]) < 1 and abs(multipliers(0.009)[0]) > 1
    lam_min = float(re.search(r"lambda_min = (\d\.\d+) m", text).group(1))
    c = (1 - multipliers(0.05)[0]) * 0.05 ** 2 / dt
    assert lam_min == pytest.approx(np.sqrt(c * dt / 2), abs=6e-5)
    # the limit separates stable from unstable ticks
    assert abs(multipliers(1.05 * lam_min)[0]) < 1 < abs(multipliers(0.95 * lam_min)[0])


def test_marginal_damping_fades_slowly_and_smaller_damping_chatters_for_ever(nbs):
    """lambda = 0.01 m is on the limit: its flipping decays, slowly; 0.008 m holds a limit cycle."""
    text = stdout(cell_with(nbs["05"], "long_run = cl.resolved_rate("))
    printed = {}
    for lam in (0.01, 0.008):
        line = lines_after(text, f"lambda = {lam:g} m: |theta2|")[0]
        amp, speed = (np.array(m.split(), dtype=float) for m in re.findall(r"\[([^\]]+)\]", line))
        printed[lam] = amp
        traj = cl.resolved_rate(RR, Q0_RR, [1.0, 0.0], dt=0.001, steps=3000, damping=lam, rows="xy")
        for j, a, sp_ in zip((400, 1000, 3000), amp, speed):
            assert np.degrees(np.abs(traj.q[j - 9:j + 1, 1]).max()) == pytest.approx(a, abs=6e-4)
            assert np.abs(traj.qdot[j - 10:j]).max() == pytest.approx(sp_, abs=6e-3)
        tail = traj.q[-20:, 1]
        assert np.all(np.sign(tail[1:]) != np.sign(tail[:-1])), "still flipping on every tick at 3 s"
    assert printed[0.01][0] > 3 * printed[0.01][2] > 0          # fades, but is not gone at 3 s
    assert printed[0.008][0] == pytest.approx(printed[0.008][2], rel=1e-3)   # sustained ...
    assert printed[0.008][2] > 1.0                                             # ... and large


def test_scheduled_damping_beats_both_constants(nbs):
    text = stdout(cell_with(nbs["05"], "def scheduled_lambda("))
    rows = {ln.split()[0] + ln.split()[3]: ln.split() for ln in text.splitlines()
            if ln.startswith(("damped", "scheduled"))}
    sched = next(v for k, v in rows.items() if k.startswith("scheduled"))
    small = rows["damped,0.01"]
    large = rows["damped,0.05"]
    speed, err25, flips = float(sched[-3]), float(sched[-2]), int(sched[-1])
    assert flips == 0
    assert speed < float(small[-3])                 # lower peak than the chattering run
    assert err25 < float(large[-2]) / 10            # and far better tracking than constant 0.05
    undamped = cl.resolved_rate(RR, Q0_RR, [1.0, 0.0], dt=0.001, steps=250, rows="xy")
    x0 = RR.fkine(Q0_RR)[:2, 3]
    e_undamped = np.linalg.norm(undamped.x[-1] - (x0 + np.array([0.25, 0.0])))
    assert err25 == pytest.approx(e_undamped * 1000, abs=6e-4)   # no damping yet at 0.25 s


def test_nullspace_motion_keeps_the_tool_and_raises_manipulability(nbs):
    text = stdout(cell_with(nbs["05"], "def J_pos(q):"))
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    q_start = cl.ik_planar_3r(0.9, 0.2, np.radians(-125.0), 0.5, 0.5, 0.1, elbow="down")
    w0 = cl.manipulability(cl.reduce(arm.jacobian(q_start), "xy"))
    m = re.search(r"manipulability w: (\d\.\d+) -> (\d\.\d+)", text)
    assert float(m.group(1)) == pytest.approx(w0, abs=6e-5)
    assert float(m.group(2)) > 3 * w0
    drift = float(re.search(r"from its goal during the motion: (\d+\.\d+) mm", text).group(1))
    elbow = float(re.search(r"the elbow moved (\d+) mm", text).group(1))
    assert drift < 1.0 and elbow > 100 * drift
    # the projector really annihilates tool motion
    J = cl.reduce(arm.jacobian(q_start), "xy")
    P = np.eye(3) - np.linalg.pinv(J) @ J
    np.testing.assert_allclose(J @ P, 0.0, atol=1e-12)


def test_omega_is_not_the_rate_of_euler_angles(nbs):
    text = stdout(cell_with(nbs["05"], "def zyx_angles(R):"))
    arm6 = cl.robots.elbow_spherical_wrist(0.4, 0.3, 0.1)
    q = np.radians([20.0, 40.0, -60.0, 30.0, 50.0, 10.0])
    qd = np.array([0.3, -0.2, 0.5, 1.0, -0.4, 0.8])
    omega = (arm6.jacobian(q) @ qd)[3:]
    printed = [float(v) for v in re.search(r"omega = J qdot, angular rows\s*: \[([^\]]+)\]", text).group(1).split()]
    np.testing.assert_allclose(printed, omega, atol=6e-5)
    rates = [float(v) for v in re.search(r"d/dt \(yaw, pitch, roll\)\s*: \[([^\]]+)\]", text).group(1).split()]
    assert np.abs(np.array(rates) - omega[::-1]).max() > 0.1


def test_integrate_then_ik_matches_the_closed_form_path():
    """Moved out of notebook 05: numerical and closed-form IK give the same joint path."""
    arm = cl.robots.planar_3r(0.5, 0.5, 0.1)
    q0 = np.radians([0.0, 116.6, 0.0])
    T = arm.fkine(q0)
    x0 = np.array([T[0, 3], T[1, 3], np.arctan2(T[1, 0], T[0, 0])])
    dt, v = 0.005, np.array([0.3, 0.0, 0.0])
    traj = cl.integrate_then_ik(arm, q0, v, dt=dt, steps=200, rows="planar")
    xd = x0 + np.outer(traj.t, v)
    q_ik = cl.ik_planar_3r(xd[:, 0], xd[:, 1], xd[:, 2], 0.5, 0.5, 0.1, elbow="down")
    assert np.all(np.isfinite(q_ik))
    np.testing.assert_allclose(traj.q, q_ik, atol=1e-6)


def test_timing_cell_is_excluded_from_comparison(nbs):
    cell = cell_with(nbs["05"], "def per_call(f, number):")
    assert cell.source.startswith("# NBVAL_IGNORE_OUTPUT")
    verdict = stdout(cell_with(nbs["05"], "budget = 1e-3"))
    lines = [ln for ln in verdict.splitlines() if ln.strip()]
    assert lines and all(ln.endswith((": True", ": False")) for ln in lines), verdict
    assert not re.search(r"\d\.\d+\s*(ns|us|µs|ms|s)\b", verdict), "no measured timings in a compared cell"
    assert lines[0].endswith("True"), "one J + solve cycle should fit in 1 ms"
    assert len(lines) == 2, verdict


# --------------------------------------------------------------------------------------------
# notebook 06

def test_into_the_page_joint_gives_minus_one(nbs):
    text = stdout(cell_with(nbs["06"], "flipped = cl.SerialArm.from_dh"))
    flipped = cl.SerialArm.from_dh([
        {"joint": "R", "d": 0, "a": 0.5, "alpha": cl.pi},
        {"joint": "R", "d": 0, "a": 0.4, "alpha": cl.pi},
        {"joint": "R", "d": 0, "a": 0.2, "alpha": 0},
    ])
    wz = cl.reduce(flipped.jacobian([0.3, -0.7, 1.1]), "planar")[2]
    t = [int(v) for v in np.round(wz)]
    assert t == [1, -1, 1]
    assert f"t_i = z_{{i-1}} . z0: {t}" in text


def test_rrp_and_scara_determinants(nbs):
    nb = nbs["06"]
    s_rrp = cl.robots.rrp_spherical().symbolic()
    det_rrp = sp.factor(sp.simplify(cl.reduce(s_rrp.jacobian(), "position").det()))
    assert sp.simplify(det_rrp + s_rrp.q[2] ** 2 * sp.sin(s_rrp.q[1])) == 0
    assert cl.tex(det_rrp) in latex_outputs(cell_with(nb, "s_rrp = cl.robots.rrp_spherical()"))[0]

    s_sc = cl.robots.scara().symbolic()
    det_sc, _ = cl.det_factors(cl.reduce(s_sc.jacobian(), ["vx", "vy", "vz", "wz"]))
    a1, a2 = sp.symbols("a1 a2")
    assert sp.simplify(det_sc - a1 * a2 * sp.sin(s_sc.q[1])) == 0
    tex = latex_outputs(cell_with(nb, "scara = cl.robots.scara()"))
    assert any(cl.tex(det_sc) in t for t in tex)


def _task_coordinates(arm, q, rows):
    T = arm.fkine(q)
    return np.array([T[0, 3], T[1, 3], T[2, 3], np.arctan2(T[1, 0], T[0, 0])])[list(rows)]


@pytest.mark.parametrize("name", ["planar RR", "planar 3R", "flipped 3R", "elbow", "RRP", "SCARA"])
def test_reductions_used_in_06_match_finite_differences(name):
    """Moved out of notebook 06: every reduction it uses against central differences of the FK."""
    flipped = cl.SerialArm.from_dh([
        {"joint": "R", "d": 0.0, "a": 0.5, "alpha": cl.pi},
        {"joint": "R", "d": 0.0, "a": 0.4, "alpha": cl.pi},
        {"joint": "R", "d": 0.0, "a": 0.2, "alpha": 0.0},
    ])
    arm, rows, fd_rows = {
        "planar RR": (cl.robots.planar_rr(0.5, 0.5), "xy", (0, 1)),
        "planar 3R": (cl.robots.planar_3r(0.5, 0.5, 0.1), "planar", (0, 1, 3)),
        "flipped 3R": (flipped, "planar", (0, 1, 3)),
        "elbow": (cl.robots.elbow(0.4, 0.3), "position", (0, 1, 2)),
        "RRP": (cl.robots.rrp_spherical(), "position", (0, 1, 2)),
        "SCARA": (cl.robots.scara(0.4, 0.3, d1=0.3, d4=0.05), ["vx", "vy", "vz", "wz"], (0, 1, 2, 3)),
    }[name]
    rng = np.random.default_rng(6)
    h = 1e-6
    for _ in range(3):
        q = rng.uniform(-np.pi, np.pi, size=arm.n)
        q[[i for i, jt in enumerate(arm.joint_types) if jt == "P"]] = rng.uniform(0.1, 0.5)
        fd = np.column_stack([(_task_coordinates(arm, q + h * e, fd_rows)
                               - _task_coordinates(arm, q - h * e, fd_rows)) / (2 * h) for e in np.eye(arm.n)])
        np.testing.assert_allclose(cl.reduce(arm.jacobian(q), rows), fd, atol=1e-6)


# --------------------------------------------------------------------------------------------
# course_lib.pictures.plotting: the pictures of notebooks 04-06

def _units(label):
    return re.search(r"\((m|rad/s|s|deg)\)", label) is not None


def test_figures_label_axes_with_units_and_keep_equal_aspect():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from course_lib import plotting

    elbow = cl.robots.elbow(0.4, 0.3)
    rr = cl.robots.planar_rr(0.5, 0.5)
    q = np.radians([30.0, 40.0, -70.0])
    try:
        fig, ax = plotting.arm_3d(elbow, q, mark_point=3, axis_lines=(1,))
        lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
        spans = np.diff(lims, axis=1).ravel()
        np.testing.assert_allclose(spans, spans[0])  # a cube: equal scale on x, y, z
        assert all(_units(lab) for lab in (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()))

        on_z0 = [[0, 1.2, np.arccos(-0.4 * np.cos(1.2) / 0.3) - 1.2]]
        fig, axes = plotting.singular_families_3d(elbow, [[0, 0.5, 0]], on_z0,
                                                 spheres=[((0, 0, 0), 0.7)])
        assert len(axes) == 2

        for make in (lambda: plotting.elbow_projection(elbow, q),
                     lambda: plotting.planar_poses(rr, [[0.3, 0.0], [0.3, np.pi]], rings=[1.0]),
                     lambda: plotting.planar_axis_directions(rr, [0.3, 0.5]),
                     lambda: plotting.tracked_paths(rr, np.array([[0.7, 0.0], [1.0, 0.0]]),
                                                   [np.array([[0.7, 0.0], [0.99, 0.0]])], ["run"])):
            fig, ax = make()
            assert ax.get_aspect() == 1.0
            assert _units(ax.get_xlabel()) and _units(ax.get_ylabel())

        t = np.linspace(0, 1, 5)
        fig, axes = plotting.tracking_runs([t], [np.ones((5, 2))], [np.full(5, 1e-3)], ["run"])
        assert all(_units(a.get_ylabel()) for a in axes) and _units(axes[1].get_xlabel())
    finally:
        plt.close("all")


def test_figures_reject_bad_configurations():
    from course_lib import plotting

    with pytest.raises(ValueError):
        plotting.arm_3d(cl.robots.elbow(0.4, 0.3), [0.0, np.nan, 0.0])
    with pytest.raises(ValueError):
        plotting.planar_poses(cl.robots.planar_rr(0.5, 0.5), [[0.1, 0.2, 0.3]])
