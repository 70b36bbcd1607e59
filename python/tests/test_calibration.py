# SPDX-License-Identifier: GPL-2.0-or-later
"""The array calibration from Python: noise-free samples computed here from the ray/plane geometry
(eq. (8): the point a sensor sees is S_i + delta_i n_Si) recover the true rings to 1e-9 from case
III-like errors; a plan with one orientation only is refused as unidentifiable, with its code; bad
inputs are refused."""
import math

import numpy as np
import pytest

import visp_proximity as vp


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def samples_of(array, poses, normal, offset):
    """The readings of every sensor of `array` at each pose fMe against the plane normal . x + offset = 0."""
    out = []
    n = np.asarray(normal, dtype=float)
    for fMe in poses:
        R, t = fMe[:3, :3], fMe[:3, 3]
        delta = []
        for i in range(array.size()):
            s = array.getSensor(i)
            O, U = R @ s.getOrigin() + t, R @ s.getAxis()
            delta.append(-(n @ O + offset) / (n @ U))
        out.append(vp.ProximityCalibrationSample(fMe, np.array(delta)))
    return out


def poses(rng, K, tilt_deg=25.0, same_orientation=False):
    base = rot("x", math.pi / 2)  # -y_E (the paper's sensors' direction) onto -z_F: looking down at z = 0
    out = []
    for k in range(K):
        a = np.radians(rng.uniform(-tilt_deg, tilt_deg, 3)) if not same_orientation else np.zeros(3)
        T = np.eye(4)
        T[:3, :3] = base @ rot("x", a[0]) @ rot("y", a[1]) @ rot("z", a[2])
        T[:3, 3] = [rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0.25, 0.45)]
        out.append(T)
    return out


def case3_like(array):
    e = array.getExtrinsics()
    sign = [1, 1, -1] if array.size() == 3 else [1, 1, -1, -1]
    return array.withExtrinsics([vp.RingExtrinsics(x.r * 1.2, x.d * 1.2, x.alpha + s * math.radians(18))
                                 for x, s in zip(e, sign)])


@pytest.mark.parametrize("name", ["paperMinimal", "paperRedundant"])
def test_noise_free_samples_recover_the_true_rings(name):
    truth = getattr(vp.ProximityArray, name)()
    rng = np.random.default_rng(7)
    samples = samples_of(truth, poses(rng, 30), [0.0, 0.0, 1.0], 0.0)
    initial_plane = vp.ProximityCalibrationPlane(np.array([0.05, 0.0, 1.0]) / math.hypot(0.05, 1.0), 0.01)
    calib = vp.ProximityCalibration(case3_like(truth), [initial_plane])
    res = calib.solve(samples)
    for est, tru in zip(res.rings, truth.getExtrinsics()):
        assert abs(est.r - tru.r) < 1e-9 and abs(est.d - tru.d) < 1e-9 and abs(est.alpha - tru.alpha) < 1e-9
    np.testing.assert_allclose(res.planes[0].normal, [0.0, 0.0, 1.0], atol=1e-9)
    assert abs(res.planes[0].offset) < 1e-9
    assert res.residualRms < 1e-10
    assert len(res.names) == calib.parameterCount() == res.stdDev.shape[0]
    assert res.covariance.shape == (calib.parameterCount(), calib.parameterCount())
    # the calibrated array reads as the true one
    cal = calib.calibratedArray(res)
    for s_est, s_tru in zip(cal.getSensors(), truth.getSensors()):
        np.testing.assert_allclose(s_est.getOrigin(), s_tru.getOrigin(), atol=1e-9)
    # the analytic Jacobian against central differences at the initial guess
    x0 = calib.initialParameters()
    J = calib.jacobian(x0, samples[:5])
    h = 1e-6
    for j in range(0, len(x0), 3):
        e = np.zeros_like(x0)
        e[j] = h
        fd = (calib.residuals(x0 + e, samples[:5]) - calib.residuals(x0 - e, samples[:5])) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, rtol=1e-5, atol=1e-7)


def test_one_orientation_is_unidentifiable_with_its_code():
    truth = vp.ProximityArray.paperMinimal()
    rng = np.random.default_rng(3)
    samples = samples_of(truth, poses(rng, 20, same_orientation=True), [0.0, 0.0, 1.0], 0.0)
    calib = vp.ProximityCalibration(truth, [vp.ProximityCalibrationPlane([0.0, 0.0, 1.0], 0.0)])
    with pytest.raises(vp.ProximityError) as ex:
        calib.solve(samples)
    assert ex.value.code_name == "unidentifiable"


def test_bad_inputs_are_refused():
    truth = vp.ProximityArray.paperMinimal()
    with pytest.raises(ValueError, match="fMe"):
        vp.ProximityCalibrationSample(np.full((4, 4), np.nan), np.zeros(3))
    with pytest.raises(ValueError, match="normal"):
        vp.ProximityCalibrationPlane([0.0, 1.0], 0.0)
    calib = vp.ProximityCalibration(truth, [vp.ProximityCalibrationPlane([0.0, 0.0, 1.0], 0.0)])
    rng = np.random.default_rng(5)
    good = samples_of(truth, poses(rng, 10), [0.0, 0.0, 1.0], 0.0)
    short = vp.ProximityCalibrationSample(good[0].fMe, np.array([0.3, 0.3]))
    with pytest.raises(vp.ProximityError) as ex:
        calib.solve(good + [short])
    assert ex.value.code_name == "badDimension"
