# SPDX-License-Identifier: GPL-2.0-or-later
"""NumPy inputs of the wrong shape, dtype or with a NaN are refused with a ValueError naming the
argument; the library's errors arrive as VispError subclasses with its code and message."""
import numpy as np
import pytest

import visp_proximity as vp


@pytest.fixture()
def task():
    a = vp.ProximityArray.paperMinimal()
    t = vp.ServoProximity(a)
    t.setDesiredDistance(0.2)
    return t


GOOD_DELTA = np.array([0.25, 0.25, 0.23])
GOOD_N = np.array([0.0, 1.0, 0.0])


def test_good_inputs_in_every_accepted_form(task):
    v = task.computeControlLaw(GOOD_DELTA, GOOD_N)
    assert v.shape == (6,) and v.dtype == np.float64
    # lists, float32 and integers are converted exactly
    np.testing.assert_array_equal(task.computeControlLaw(list(GOOD_DELTA), [0, 1, 0]), v)
    np.testing.assert_array_equal(task.computeControlLaw(GOOD_DELTA, np.array([0, 1, 0], dtype=np.int64)), v)
    # a non-contiguous view is read correctly
    wide = np.zeros(6)
    wide[::2] = GOOD_DELTA
    np.testing.assert_array_equal(task.computeControlLaw(wide[::2], GOOD_N), v)


@pytest.mark.parametrize("bad, what", [
    (np.array([0.25, 0.25]), "shape (2,)"),
    (np.array([[0.25, 0.25, 0.23]]), "shape (1, 3)"),
    (np.array(0.25), "shape ()"),
    (np.array([0.25, 0.25, 0.23, 0.2]), "shape (4,)"),
])
def test_wrong_shape(task, bad, what):
    with pytest.raises(ValueError) as ex:
        task.computeControlLaw(bad, GOOD_N)
    assert "'delta'" in str(ex.value) and what in str(ex.value) and "expected (3,)" in str(ex.value)


@pytest.mark.parametrize("bad", [
    GOOD_DELTA.astype(np.complex128),
    np.array(["0.25", "0.25", "0.23"]),
    np.array([0.25, 0.25, None], dtype=object),
    np.array([True, False, True]),
])
def test_wrong_dtype(task, bad):
    with pytest.raises(ValueError) as ex:
        task.computeControlLaw(bad, GOOD_N)
    assert "'delta'" in str(ex.value) and "dtype" in str(ex.value)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite(task, value):
    n = GOOD_N.copy()
    n[2] = value
    with pytest.raises(ValueError) as ex:
        task.computeControlLaw(GOOD_DELTA, n)
    assert "'n_T'" in str(ex.value) and "entry [2]" in str(ex.value) and "finite" in str(ex.value)


def test_none_and_garbage(task):
    with pytest.raises(ValueError, match="'delta'"):
        task.computeControlLaw(None, GOOD_N)
    with pytest.raises(ValueError, match="'delta'"):
        task.computeControlLaw([[1, 2], [3]], GOOD_N)  # ragged


def test_matrices_and_poses():
    a = vp.ProximityArray.paperRedundant()
    t = vp.ServoProximity(a)
    with pytest.raises(ValueError, match=r"'eJe'.*shape \(7, 6\).*expected \(6, any\)"):
        t.set_eJe(np.zeros((7, 6)))
    bad = np.eye(4)
    bad[0, 0] = 2.0
    robot = vp.RobotPandaSim(vp.PandaModel.loadDefault())
    with pytest.raises(ValueError, match="'flMe'.*rigid transform"):
        robot.set_flMe(bad)
    M = np.eye(4)
    M[1, 3] = np.nan
    with pytest.raises(ValueError, match=r"'flMe': entry \[1, 3\] is nan"):
        robot.set_flMe(M)
    with pytest.raises(ValueError, match="'C'"):
        vp.ProximityArray(a.getExtrinsics(), np.ones((3, 3)))
    with pytest.raises(ValueError, match="'velocity'.*expected \\(7,\\)"):
        robot.setVelocity(vp.JOINT_STATE, np.zeros(6))


def test_library_errors_carry_code_and_message(task):
    with pytest.raises(vp.ProximityError) as ex:
        task.computeControlLaw(GOOD_DELTA, [0.0, 0.0, 1.0])
    e = ex.value
    assert isinstance(e, vp.VispError) and isinstance(e, RuntimeError)
    assert e.code == 1002 and e.code_name == "sensorNotFacing"
    assert "n_T . n_S" in e.message and str(e) == e.message
    with pytest.raises(vp.ProximityError) as ex:
        task.setLambda(-1.0)
    assert ex.value.code_name == "badParameter"
    with pytest.raises(vp.ProximityError) as ex:
        vp.ThinFieldSensor([0, 0, 0], [1.0, 0.1, 0])
    assert ex.value.code_name == "axisNotUnit"
    with pytest.raises(vp.SimError) as ex:
        vp.PandaModel.load("/nonexistent/panda.yaml")
    assert ex.value.code_name == "badModelFile" and "/nonexistent/panda.yaml" in ex.value.message


def test_runner_errors():
    with pytest.raises(vp.ConfigError, match="case"):
        vp.runCase(99, "minimal", "classical", plant="kinematic")
    with pytest.raises(vp.ConfigError, match="control.lambda"):
        vp.runCase(1, "minimal", "classical", plant="kinematic", overrides=["control.lambda=-3"])
    with pytest.raises(ValueError, match="'law'"):
        vp.runCase(1, "minimal", "fast")
    with pytest.raises(ValueError, match="'plant'"):
        vp.runCase(1, "minimal", "new", plant="mujoco-ish")
    with pytest.raises(vp.ConfigError):
        vp.runCase(1, "minimal", "new", config="/nonexistent.yaml")
