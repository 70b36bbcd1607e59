# SPDX-License-Identifier: GPL-2.0-or-later
"""Every exposed call of the servo library and the simulator against the C++ result: the same
calls made by vpprox_python_reference (tests/vpPyReference.cpp) on the same input bits must give
the same bits (assert_equal, not a tolerance)."""
import math

import numpy as np
import pytest

import visp_proximity as vp


def same(ref, key, value):
    want = np.array(ref[key])
    got = np.asarray(value, dtype=np.float64).ravel()
    assert got.shape == want.shape, key
    np.testing.assert_array_equal(got, want, err_msg=key)


def arr(ref, key, shape=None):
    a = np.array(ref[key])
    return a.reshape(shape) if shape else a


@pytest.fixture(scope="module")
def panda():
    return vp.PandaModel.loadDefault()


def test_model_and_scene(reference, panda):
    scene = vp.PandaPaperScene()
    same(reference, "qNeutral", vp.PandaModel.getQNeutral())
    same(reference, "flMe", scene.get_flMe())
    same(reference, "eJe", panda.get_eJe(vp.PandaModel.getQNeutral(), scene.get_flMe()))


@pytest.mark.parametrize("array_name", ["minimal", "redundant"])
def test_array_sensor_estimator(reference, array_name):
    a = vp.ProximityArray.paperMinimal() if array_name == "minimal" else vp.ProximityArray.paperRedundant()
    p = array_name + "."
    n, nhat = arr(reference, "n"), arr(reference, "nHat")
    plane = np.r_[n, 0.3]
    delta = a.measure(plane)
    same(reference, p + "delta", delta)
    noisy = arr(reference, p + "noisy")
    ext = a.getExtrinsics()
    for e in ext:
        e.alpha += math.radians(3.0 if e.d > 0 else -3.0)
    est = a.withExtrinsics(ext)
    same(reference, p + "estAlpha", est.getExtrinsics()[0].alpha)
    same(reference, p + "deltaStar", a.desiredReadings(0.2))
    same(reference, p + "error", a.error(noisy, a.desiredReadings(0.2)))
    same(reference, p + "L", a.interactionMatrix(noisy, nhat))
    same(reference, p + "sensor0.interaction", a.getSensor(0).interaction(delta[0], n))
    fit = vp.ProximityPlaneEstimator(est).estimate(noisy)
    same(reference, p + "fit.normal", fit.normal)
    same(reference, p + "fit.distance", fit.distance)
    same(reference, p + "fit.residual", fit.residual)
    status, fit2 = vp.ProximityPlaneEstimator(est).tryEstimate(noisy)
    assert status == vp.ProximityPlaneEstimator.Status.OK
    np.testing.assert_array_equal(fit2.normal, fit.normal)


@pytest.mark.parametrize("array_name", ["minimal", "redundant"])
@pytest.mark.parametrize("law_name", ["classical", "new"])
def test_task_laws_and_stability(reference, panda, array_name, law_name):
    a = vp.ProximityArray.paperMinimal() if array_name == "minimal" else vp.ProximityArray.paperRedundant()
    law = (vp.ServoProximity.CLASSICAL_PSEUDO_INVERSE if law_name == "classical"
           else vp.ServoProximity.NEW_GENERALIZED_INVERSE)
    q = f"{array_name}.{law_name}."
    n, nhat = arr(reference, "n"), arr(reference, "nHat")
    delta = arr(reference, array_name + ".delta")
    noisy = arr(reference, array_name + ".noisy")
    ext = a.getExtrinsics()
    for e in ext:
        e.alpha += math.radians(3.0 if e.d > 0 else -3.0)
    est = a.withExtrinsics(ext)
    task = vp.ServoProximity(est)
    task.setLambda(0.8)
    task.setControlLaw(law)
    task.setDesiredDistance(0.2)
    same(reference, q + "v", task.computeControlLaw(noisy, nhat))
    same(reference, q + "e", task.getError())
    same(reference, q + "inverse", task.getInverse())
    ws = vp.ProximityStability.evaluate(a, delta, n, task)
    assert ws.status == vp.ProximityStability.Status.OK
    same(reference, q + "ws.criterion", ws.criterion)
    same(reference, q + "ws.lambdaMin", ws.lambdaMin)
    same(reference, q + "ws.minReEig", ws.minReEig)
    same(reference, q + "ws.M", ws.M)
    # the same closed loop from the inverse passed as an array
    ws2 = vp.ProximityStability.evaluate(a, delta, n, task.getInverse())
    np.testing.assert_array_equal(ws2.M, ws.M)
    full = vp.ProximityStability.evaluate(a, est, delta, n, noisy, nhat, law)
    same(reference, q + "wsFull.criterion", full.criterion)
    same(reference, q + "wsFull.M", full.M)
    tm, em = vp.ProximityModel(a, delta, n), vp.ProximityModel(est, noisy, nhat)
    M = (vp.ProximityStability.closedLoopClassical(tm, em) if law_name == "classical"
         else vp.ProximityStability.closedLoopNew(tm, em))
    same(reference, q + "closedLoop", M)
    r = vp.ProximityStability.analyse(M)
    same(reference, q + "analyse.criterion", r.criterion)
    same(reference, q + "analyse.lambdaMin", r.lambdaMin)
    same(reference, q + "analyse.minReEig", r.minReEig)
    g = (vp.ProximityStability.gershgorinClassical(tm, em) if law_name == "classical"
         else vp.ProximityStability.gershgorinNew(tm, em))
    same(reference, q + "gershgorin.criterion", g.criterion)
    # the spectrum: NumPy's eigenvalues of M agree (independent computation, to rounding)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(M).real).min(), r.minReEig, rtol=1e-12, atol=1e-12)
    # joint space
    eJe = arr(reference, "eJe", (6, 7))
    task.set_eJe(eJe)
    qdot = task.computeJointControlLaw(noisy, nhat)
    same(reference, q + "qdot", qdot)
    same(reference, q + "P", task.getI_WpW())
    same(reference, q + "secondary", task.secondaryTask(0.01 * np.arange(1.0, 8.0)))
    same(reference, q + "jla", task.secondaryTaskJointLimitAvoidance(vp.PandaModel.getQNeutral(), qdot,
                                                                    panda.getQMin(), panda.getQMax()))


def test_velocity_against_numpy():
    """The classical law against NumPy's pseudo-inverse (an independent computation, eq. (12))."""
    a = vp.ProximityArray.paperRedundant()
    n = np.array([0.1, 0.98, -0.05])
    n /= np.linalg.norm(n)
    delta = a.measure(np.r_[n, 0.3])
    task = vp.ServoProximity(a)
    task.setLambda(0.8)
    task.setDesiredDistance(0.2)
    v = task.computeControlLaw(delta, n)
    L = a.interactionMatrix(delta, n)
    e = a.error(delta, a.desiredReadings(0.2))
    np.testing.assert_allclose(v, -0.8 * np.linalg.pinv(L) @ e, rtol=1e-10, atol=1e-13)


def test_robot_sensors_renderer(reference, panda):
    robot = vp.RobotPandaSim(panda)
    vp.PandaPaperScene().setUp(robot)
    robot.setSamplingTime(0.01)
    robot.setRobotState(vp.RobotState.STATE_VELOCITY_CONTROL)
    v = np.array([0.01, -0.02, 0.015, 0.05, -0.03, 0.02])
    sensors = vp.SimProximitySensors(vp.ProximityArray.paperMinimal())
    for k in range(5):
        robot.setVelocity(vp.END_EFFECTOR_FRAME, v)
        scan = sensors.read(robot)
        assert scan.allHit()
        same(reference, f"robot.measured.{k}", scan.measuredVector())
    same(reference, "robot.q", robot.getPosition(vp.JOINT_STATE))
    same(reference, "robot.pose", robot.getPosition(vp.END_EFFECTOR_FRAME))
    same(reference, "robot.time", robot.getTime())
    same(reference, "robot.eJe", robot.get_eJe())
    same(reference, "robot.fJe", robot.get_fJe())
    same(reference, "robot.fMe", robot.get_fMe())
    same(reference, "robot.planeInE", robot.getTargetPlaneInE())
    snap = robot.snapshot()
    sensors.fillSnapshot(snap)
    assert snap.rayCount == 3
    view = vp.SceneViewpoint()
    view.width, view.height = 320, 240
    img = vp.SceneRenderer(view).render(snap)
    assert img.shape == (240, 320, 3) and img.dtype == np.uint8
    h = 1469598103934665603
    for b in img.tobytes():
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    assert h == reference["render.fnv1a"]
    assert img.std() > 10  # not blank


def test_robot_states_and_errors(panda):
    robot = vp.RobotPandaSim(panda)
    assert robot.getRobotState() == vp.RobotState.STATE_STOP
    with pytest.raises(vp.RobotError) as ex:
        robot.setVelocity(vp.JOINT_STATE, np.zeros(7))
    assert ex.value.code_name == "wrongStateError" and "STATE_VELOCITY_CONTROL" in str(ex.value)
    q = robot.getPosition(vp.JOINT_STATE)
    np.testing.assert_array_equal(q, vp.PandaModel.getQNeutral())
    # the Jacobian at q: the finite difference of the flange pose's translation (independent check)
    J = robot.get_fJe()
    dq = np.zeros(7)
    dq[1] = 1e-6
    t0 = robot.get_fMe(q)[:3, 3]
    t1 = robot.get_fMe(q + dq)[:3, 3]
    np.testing.assert_allclose((t1 - t0) / 1e-6, J[:3, 1], atol=1e-5)
    with pytest.raises(vp.SimError) as ex:
        robot.setPosition(panda.getQMax() + 0.1)
    assert ex.value.code == 2002 or ex.value.code_name in ("badParameter", "badDimension")
    with pytest.raises(vp.SimError) as ex:
        robot.getTargetPose()
    assert ex.value.code_name == "badState"


def test_certificate_case1():
    pb = vp.ProximityCertificate.Problem()
    R = vp.ProximityCertificate.Range
    region = vp.ProximityCertificate.Region(R(0.18, 0.26), R(-2.0, 2.0), R(-2.0, 2.0))
    opt = vp.ProximityCertificate.Options()
    opt.maxBoxes = 2000
    res = vp.ProximityCertificate.certify(pb, region, opt)
    assert res.outcome == vp.ProximityCertificate.Outcome.CERTIFIED, res.message
    assert res.c > 0 and res.contains(pb, 0.2, 0.0, 0.0)
    P = res.P
    np.testing.assert_allclose(P, P.T)
    assert np.all(np.linalg.eigvalsh(P) > 0)
