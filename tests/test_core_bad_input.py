"""Bad input raises ValueError (or SingularityError) with a message that names the problem."""
from __future__ import annotations

import numpy as np
import pytest
import sympy as sp

import course_lib as cl


@pytest.fixture
def arm3():
    return cl.robots.planar_3r(0.5, 0.5, 0.1)


# --------------------------------------------------------------------------- configurations
@pytest.mark.parametrize("method", ["fkine", "jacobian", "transforms"])
@pytest.mark.parametrize("q", [[0.1, 0.2], [0.1, 0.2, 0.3, 0.4], [[0.1, 0.2]]], ids=["2", "4", "batch-2"])
def test_wrong_joint_count(arm3, method, q):
    with pytest.raises(ValueError, match="(?i)joint") as info:
        getattr(arm3, method)(q)
    assert "3" in str(info.value)  # says how many it wanted


@pytest.mark.parametrize("method", ["fkine", "jacobian"])
def test_nan_in_q(arm3, method):
    with pytest.raises(ValueError, match="NaN"):
        getattr(arm3, method)([0.1, np.nan, 0.3])
    with pytest.raises(ValueError, match="NaN"):
        getattr(arm3, method)([[0.1, 0.2, 0.3], [0.1, 0.2, np.nan]])


@pytest.mark.parametrize("bad", [np.inf, -np.inf])
def test_inf_in_q(arm3, bad):
    with pytest.raises(ValueError, match="(?i)inf|finite"):
        arm3.fkine([0.1, bad, 0.3])


def test_degrees_for_radians(arm3):
    with pytest.raises(ValueError, match="(?i)degree"):
        arm3.jacobian([0, 116.6, 0])
    with pytest.raises(ValueError, match="(?i)degree"):
        arm3.fkine(np.array([[0, 0, 0], [90, 0, 0]]))


def test_prismatic_values_are_not_mistaken_for_degrees():
    arm = cl.robots.rrp_spherical()
    T = arm.fkine([0.1, 0.2, 10.0])  # 10 m of travel is odd but not an angle
    assert T[:3, 3] @ T[:3, 3] == pytest.approx(100.0)


def test_sympy_symbols_to_a_numeric_function(arm3):
    with pytest.raises(ValueError, match="(?i)symbol"):
        arm3.fkine([sp.Symbol("theta1"), 0, 0])


def test_symbolic_arm_has_no_numeric_fkine_without_lengths():
    arm = cl.robots.planar_rr()  # lengths are sympy symbols
    with pytest.raises(ValueError, match="(?i)symbol|numeric|length"):
        arm.fkine([0.1, 0.2])


# --------------------------------------------------------------------------- DH rows
def test_unknown_joint_type():
    with pytest.raises(ValueError, match="(?i)joint type") as info:
        cl.SerialArm.from_dh([{"joint": "X", "d": 0, "a": 1, "alpha": 0}])
    assert "X" in str(info.value)


def test_row_without_joint_type():
    with pytest.raises(ValueError, match="(?i)joint"):
        cl.SerialArm.from_dh(
            [{"joint": "R", "d": 0, "a": 1, "alpha": 0}, {"d": 0, "a": 1, "alpha": 0}]
        )


def test_row_with_nan_parameter():
    with pytest.raises(ValueError, match="NaN"):
        cl.SerialArm.from_dh([{"joint": "R", "d": 0, "a": float("nan"), "alpha": 0}])


def test_row_giving_its_own_joint_variable():
    with pytest.raises(ValueError, match="(?i)variable|offset"):
        cl.SerialArm.from_dh([{"joint": "R", "theta": 0.3, "d": 0, "a": 1, "alpha": 0}])


def test_row_with_unknown_key():
    with pytest.raises(ValueError, match="(?i)key|alfa"):
        cl.SerialArm.from_dh([{"joint": "R", "d": 0, "a": 1, "alfa": 0}])


def test_point_and_frame_out_of_range(arm3):
    with pytest.raises(ValueError, match="(?i)point"):
        arm3.jacobian([0.1, 0.2, 0.3], point=4)
    with pytest.raises(ValueError, match="(?i)frame"):
        arm3.jacobian([0.1, 0.2, 0.3], frame="elbow")


# --------------------------------------------------------------------------- matrices
def test_det_factors_non_square():
    with pytest.raises(ValueError, match="(?i)square"):
        cl.det_factors(cl.robots.planar_3r().symbolic().jacobian())


def test_joint_velocities_wrong_length_v():
    J = cl.reduce(cl.robots.planar_rr(0.5, 0.5).jacobian([0.3, 1.0]), "xy")
    with pytest.raises(ValueError, match="(?i)entries|length|rows|shape") as info:
        cl.joint_velocities(J, [1.0, 0.0, 0.0])
    assert "v" in str(info.value)


def test_joint_velocities_nan_in_J_or_v():
    J = np.eye(2)
    with pytest.raises(ValueError, match="NaN"):
        cl.joint_velocities(J, [np.nan, 0.0])
    with pytest.raises(ValueError, match="NaN"):
        cl.joint_velocities(np.array([[1.0, np.nan], [0.0, 1.0]]), [1.0, 0.0])


def test_joint_velocities_negative_damping():
    with pytest.raises(ValueError, match="(?i)damping"):
        cl.joint_velocities(np.eye(2), [1.0, 0.0], damping=-1.0)


def test_arm_joint_velocities_singular_is_singularity_error():
    arm = cl.robots.puma560()
    with pytest.raises(cl.SingularityError):
        arm.joint_velocities(np.zeros(6), np.ones(6))


def test_reduce_wrong_shape():
    with pytest.raises(ValueError, match="(?i)6 rows|shape"):
        cl.reduce(np.zeros((3, 3)), "planar")


def test_repeatability_wrong_error_count():
    J = np.ones((3, 3))
    with pytest.raises(ValueError, match="(?i)error|joint"):
        cl.repeatability(J, [0.1, 0.1])


def test_manipulability_nan():
    with pytest.raises(ValueError, match="NaN"):
        cl.manipulability(np.array([[np.nan, 0.0], [0.0, 1.0]]))


# --------------------------------------------------------------------------- IK, maps, motion
def test_ik_planar_3r_bad_branch_and_nan():
    with pytest.raises(ValueError, match="(?i)elbow"):
        cl.ik_planar_3r(0.5, 0.5, 0.0, 0.5, 0.5, 0.1, elbow="left")
    with pytest.raises(ValueError, match="NaN"):
        cl.ik_planar_3r(np.nan, 0.5, 0.0, 0.5, 0.5, 0.1)


def test_repeatability_map_needs_a_planar_3r_arm():
    with pytest.raises(ValueError, match="(?i)planar"):
        cl.repeatability_map(cl.robots.elbow(1.0, 1.0), 0.5, 0.5, 0.0, 0.001)


def test_resolved_rate_bad_step():
    arm = cl.robots.planar_rr(0.5, 0.5)
    with pytest.raises(ValueError, match="(?i)dt"):
        cl.resolved_rate(arm, [0.3, 1.0], [0.1, 0.0], dt=0.0, steps=10)
    with pytest.raises(ValueError, match="(?i)joint"):
        cl.resolved_rate(arm, [0.3], [0.1, 0.0], dt=0.01, steps=10)


def test_ikine_bad_target():
    with pytest.raises(ValueError, match="(?i)target"):
        cl.robots.puma560().ikine(np.eye(3))
    with pytest.raises(ValueError, match="NaN"):
        cl.robots.puma560().ikine(np.full(3, np.nan))


def test_classify_singularity_bad_q():
    with pytest.raises(ValueError, match="(?i)joint"):
        cl.classify_singularity(cl.robots.planar_rr(1, 1), [0.1])
    with pytest.raises(ValueError, match="(?i)degree"):
        cl.classify_singularity(cl.robots.planar_rr(1, 1), [0.1, 180])
