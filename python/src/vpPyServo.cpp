// SPDX-License-Identifier: GPL-2.0-or-later
// The servo library (include/visp_proximity/): thin-field sensor, arrays, the task and its laws, the
// plane estimator, the stability analysis and the convergence certificates. Docstrings are the
// headers' documentation (units, frames, equations of Thomas & Chaumette, RA-L 2023).
#include <sstream>

#include <pybind11/complex.h>
#include <pybind11/stl.h>

#include <visp3/core/vpVelocityTwistMatrix.h>
#include <visp3/vs/vpAdaptiveGain.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityCalibration.h>
#include <visp_proximity/vpProximityCertificate.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>
#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/vpThinFieldSensor.h>

#include "vpPyConvert.h"

namespace vpPy
{
using namespace pybind11::literals;

namespace
{
py::array_t<std::complex<double>> eigenvaluesToNumpy(const std::array<std::complex<double>, 3> &ev)
{
  py::array_t<std::complex<double>> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_data()[i] = ev[static_cast<std::size_t>(i)];
  return a;
}

// The readings of an array: N entries.
vpColVector readings(const vpProximityArray &a, const py::handle &obj, const char *name)
{
  return toColVector(obj, name, static_cast<long>(a.size()));
}

vpMatrix combinationOr(const py::object &C, unsigned int n)
{
  return toMatrix(C, "C", 3, static_cast<long>(n));
}

// The workspace of vpProximityStability::evaluate as Python sees it: a value (a copy per call).
void bindWorkspace(py::module_ &m)
{
  py::class_<vpProximityStabilityWorkspace>(m, "StabilityWorkspace",
                                            "Every quantity of one vpProximityStability::evaluate (F_E).")
      .def_readonly("status", &vpProximityStabilityWorkspace::status, "outcome of the evaluation")
      .def_property_readonly("Ltrue", [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.Ltrue); },
                             "true L_e (3x6, eq. (7)/(10))")
      .def_readonly("lTrue", &vpProximityStabilityWorkspace::lTrue, "l of the true model (eq. (20))")
      .def_readonly("lTrueScale", &vpProximityStabilityWorkspace::lTrueScale, "its scale l_scale (kMinRelativeL)")
      .def_property_readonly("Lminus", [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.Lminus); },
                             "L^-^ (6x3, eq. (20)); full evaluate only")
      .def_property_readonly("Lplus", [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.Lplus); },
                             "L^+^ = P^ L^-^ (6x3, eq. (19)); full evaluate only")
      .def_readonly("lEst", &vpProximityStabilityWorkspace::lEst, "l^ (eq. (20)); full evaluate only")
      .def_property_readonly("M", [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.M); },
                             "closed-loop matrix (3x3, eq. (14), (28)/(29))")
      .def_property_readonly("Msym",
                             [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.analysis.Msym); },
                             "(M + M^T)/2")
      .def_property_readonly("O", [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.analysis.O); },
                             "Gershgorin centres, eq. (17)")
      .def_property_readonly("rho",
                             [](const vpProximityStabilityWorkspace &w) { return eigenToNumpy(w.analysis.rho); },
                             "Gershgorin radii, eq. (17)")
      .def_property_readonly("criterion", &vpProximityStabilityWorkspace::criterion, "min(O_i - rho_i), eq. (18)")
      .def_property_readonly("lambdaMin", &vpProximityStabilityWorkspace::lambdaMin,
                             "minimal eigenvalue of Msym, eq. (16)")
      .def_property_readonly("minReEig", &vpProximityStabilityWorkspace::minReEig,
                             "min Re(eigenvalue of M): > 0 at the goal iff locally stable")
      .def_property_readonly(
          "eigenvalues", [](const vpProximityStabilityWorkspace &w) { return eigenvaluesToNumpy(w.eigenvalues()); },
          "the eigenvalues of M (complex128), by increasing real part (a pair: negative imaginary part first)")
      .def_readonly("badSensor", &vpProximityStabilityWorkspace::badSensor,
                    "sensor at fault (0-based), -1 if none");
}

void bindCertificate(py::module_ &m)
{
  using C = vpProximityCertificate;
  py::class_<C> cert(m, "ProximityCertificate",
                     "Lyapunov certificates of convergence over a region of initial planes x = (D, rx, rz), for a "
                     "nominal model or every model error in a box (robust). Angles in degrees, distances in metres. "
                     "The plane n . p + D = 0 with n = R^T (0, 1, 0), R = Rxyz(rx, 0, rz); (D*, 0, 0) is the goal.");
  py::class_<C::Range>(cert, "Range", "A closed interval [lo, hi] (lo == hi: one value).")
      .def(py::init([](double lo, double hi) {
             C::Range r;
             r.lo = toFinite(lo, "lo");
             r.hi = toFinite(hi, "hi");
             return r;
           }),
           "lo"_a, "hi"_a)
      .def_readwrite("lo", &C::Range::lo)
      .def_readwrite("hi", &C::Range::hi)
      .def("mid", &C::Range::mid)
      .def("width", &C::Range::width)
      .def("__repr__", [](const C::Range &r) {
        std::ostringstream os;
        os.precision(17);
        os << "Range(" << r.lo << ", " << r.hi << ")";
        return os.str();
      });
  py::enum_<C::NormalReading>(cert, "NormalReading", "The estimated normal the law uses.")
      .value("ROTATED_TRUE", C::ROTATED_TRUE, "n^_T = R_z(theta) n_T (the paper's reading, Section IV-B)")
      .value("FIXED_DESIRED", C::FIXED_DESIRED, "n^_T = R_z(theta) n*_T, constant");
  py::class_<C::ErrorBox>(cert, "ErrorBox", "Model errors, each a Range.")
      .def(py::init<>())
      .def_readwrite("theta_deg", &C::ErrorBox::theta_deg, "theta (deg), the normal error about z of F_E")
      .def_readwrite("alpha_offset_deg", &C::ErrorBox::alpha_offset_deg, "ring angle offset a (deg)")
      .def_readwrite("r_scale", &C::ErrorBox::r_scale, "r^_i / r_i")
      .def_readwrite("d_scale", &C::ErrorBox::d_scale, "d^_i / d_i");
  py::class_<C::Region>(cert, "Region", "A box of plane coordinates x = (D, rx, rz).")
      .def(py::init([](const C::Range &d, const C::Range &rx, const C::Range &rz) {
             C::Region r;
             r.distance_m = d;
             r.rx_deg = rx;
             r.rz_deg = rz;
             return r;
           }),
           "distance_m"_a, "rx_deg"_a, "rz_deg"_a)
      .def_readwrite("distance_m", &C::Region::distance_m)
      .def_readwrite("rx_deg", &C::Region::rx_deg)
      .def_readwrite("rz_deg", &C::Region::rz_deg);
  py::class_<C::Problem>(cert, "Problem",
                         "What is certified: the true array, the law and where it takes L_e, delta* (from the "
                         "desired distance), the normal reading, the range, the model errors.")
      .def(py::init<>())
      .def_readwrite("trueArray", &C::Problem::trueArray)
      .def_readwrite("alphaOffsetSign", &C::Problem::alphaOffsetSign)
      .def_readwrite("law", &C::Problem::law)
      .def_readwrite("interaction", &C::Problem::interaction)
      .def_readwrite("reading", &C::Problem::reading)
      .def_readwrite("lambda_", &C::Problem::lambda, "the gain (only scales the rate)")
      .def_readwrite("desiredDistance", &C::Problem::desiredDistance, "D* (m)")
      .def_readwrite("maxRange", &C::Problem::maxRange, "every reading must be in (0, maxRange]")
      .def_readwrite("errors", &C::Problem::errors)
      .def_readwrite("elongation", &C::Problem::elongation, "k >= 1 of the shape of V");
  py::class_<C::Options>(cert, "Options", "Limits of the branch and bound.")
      .def(py::init<>())
      .def_readwrite("initialSplits", &C::Options::initialSplits)
      .def_readwrite("maxDepth", &C::Options::maxDepth)
      .def_readwrite("maxBoxes", &C::Options::maxBoxes);
  py::enum_<C::Outcome>(cert, "Outcome")
      .value("CERTIFIED", C::CERTIFIED)
      .value("NOT_LOCALLY_STABLE", C::NOT_LOCALLY_STABLE)
      .value("GOAL_NOT_PROVEN", C::GOAL_NOT_PROVEN)
      .value("INVALID_PROBLEM", C::INVALID_PROBLEM);
  py::class_<C::Result>(cert, "Result", "A certificate (or why there is none).")
      .def_readonly("outcome", &C::Result::outcome)
      .def_readonly("message", &C::Result::message)
      .def_property_readonly("P", [](const C::Result &r) { return eigenToNumpy(r.P); }, "V = e^T P e")
      .def_readonly("c", &C::Result::c, "the certified level: S = {V < c}")
      .def_readonly("rate", &C::Result::rate, "V(t) <= V(0) exp(-rate t) on S (1/s)")
      .def_readonly("qMin", &C::Result::qMin)
      .def_readonly("minReEigDesired", &C::Result::minReEigDesired, "min Re(eig M*)")
      .def_readonly("boxesEvaluated", &C::Result::boxesEvaluated)
      .def_readonly("boxesProven", &C::Result::boxesProven)
      .def_readonly("budgetExhausted", &C::Result::budgetExhausted)
      .def("value", &C::Result::value, "pb"_a, "distance_m"_a, "rx_deg"_a, "rz_deg"_a,
           "V at the plane (D, rx, rz) (noise-free readings of the true array).")
      .def("contains", &C::Result::contains, "pb"_a, "distance_m"_a, "rx_deg"_a, "rz_deg"_a,
           "V < c at the plane (floating point, relative margin 1e-9 on c).")
      .def("timeBound", &C::Result::timeBound, "v0"_a, "threshold"_a,
           "The time after which |e|_inf < threshold is guaranteed from V(0) = v0 (continuous loop).");
  cert.def_static(
          "certify",
          [](const C::Problem &pb, const C::Region &region, std::optional<C::Options> opt) {
            py::gil_scoped_release release;
            return opt ? C::certify(pb, region, *opt) : C::certify(pb, region);
          },
          "pb"_a, "region"_a, "options"_a = py::none(),
          "Certifies pb over region (which must contain (D*, 0, 0)); releases the GIL. Raises ProximityError "
          "(badParameter) for an empty or non-finite range.")
      .def_static("toString", &C::toString)
      .def_static(
          "planeNormal", [](double rx, double rz) { return eigenToNumpy(C::planeNormal(rx, rz)); }, "rx_deg"_a,
          "rz_deg"_a, "The unit normal n = R^T (0, 1, 0), R = Rxyz(rx, 0, rz), of the plane (D, rx, rz) in F_E.")
      .def_static(
          "lyapunov",
          [](const py::object &M) -> py::object {
            Eigen::Matrix3d P;
            if (!C::lyapunov(toEigen<Eigen::Matrix3d>(M, "M"), P)) return py::none();
            return eigenToNumpy(P);
          },
          "M"_a, "The symmetric P with M^T P + P M = 2 I, or None when M has an eigenvalue with Re <= 0.");
}
}  // namespace

void bindCalibration(py::module_ &m)
{
  using C = vpProximityCalibration;
  py::class_<vpProximityCalibrationSample>(m, "ProximityCalibrationSample",
                                            "One sample: the pose fMe of F_E in F_F (4x4) and the N readings (m).")
      .def(py::init([](const py::object &fMe, const py::object &delta, unsigned int plane) {
             vpProximityCalibrationSample smp;
             smp.fMe = toHomogeneous(fMe, "fMe");
             smp.delta = toColVector(delta, "delta");
             smp.plane = plane;
             return smp;
           }),
           "fMe"_a, "delta"_a, "plane"_a = 0u)
      .def_property_readonly("fMe", [](const vpProximityCalibrationSample &s) { return toNumpy(s.fMe); })
      .def_property_readonly("delta", [](const vpProximityCalibrationSample &s) { return toNumpy(s.delta); })
      .def_readonly("plane", &vpProximityCalibrationSample::plane, "index of the plane the sample sees");
  py::class_<vpProximityCalibrationPlane>(m, "ProximityCalibrationPlane", "A plane n . x + D = 0 of F_F.")
      .def(py::init([](const py::object &normal, double offset) {
             vpProximityCalibrationPlane p;
             p.normal = toColVector(normal, "normal", 3);
             p.offset = toFinite(offset, "offset");
             return p;
           }),
           "normal"_a, "offset"_a)
      .def_property_readonly("normal", [](const vpProximityCalibrationPlane &p) { return toNumpy(p.normal); })
      .def_readonly("offset", &vpProximityCalibrationPlane::offset, "D (m)");
  py::class_<C> calib(m, "ProximityCalibration",
                      "The array's extrinsics (rings or any layout), the planes and optional range offsets from "
                      "robot poses and readings, by Levenberg-Marquardt on point-on-plane residuals, with the "
                      "covariance and the identifiability of the plan (vpProximityCalibration).");
  py::enum_<C::Model>(calib, "Model", "The extrinsics' parameterisation.")
      .value("RING", C::RING, "(alpha_i, r_i, d_i) on rings, eq. (8)")
      .value("GENERAL", C::GENERAL, "origin and unit axis in F_E");
  py::enum_<C::Residual>(calib, "Residual", "The residual minimised.")
      .value("RANGE", C::RANGE, "along the ray: predicted minus measured reading (m)")
      .value("POINT_TO_PLANE", C::POINT_TO_PLANE, "normal to the plane (m)");
  py::class_<C::Options>(calib, "Options", "Choices of a calibration.")
      .def(py::init<>())
      .def_readwrite("model", &C::Options::model)
      .def_readwrite("rangeOffsets", &C::Options::rangeOffsets, "estimate a range offset b_i per sensor")
      .def_readwrite("residual", &C::Options::residual)
      .def_readwrite("fixed", &C::Options::fixed, "parameters held at their initial value")
      .def_readwrite("rankTolerance", &C::Options::rankTolerance)
      .def_readwrite("maxEvaluations", &C::Options::maxEvaluations)
      .def_readwrite("tolerance", &C::Options::tolerance);
  py::class_<C::Result>(calib, "Result", "The outcome of solve().")
      .def_readonly("rings", &C::Result::rings)
      .def_readonly("sensors", &C::Result::sensors)
      .def_readonly("planes", &C::Result::planes)
      .def_readonly("rangeOffsets", &C::Result::rangeOffsets)
      .def_readonly("names", &C::Result::names)
      .def_property_readonly("parameters", [](const C::Result &r) { return toNumpy(r.parameters); })
      .def_property_readonly("stdDev", [](const C::Result &r) { return toNumpy(r.stdDev); })
      .def_property_readonly("covariance", [](const C::Result &r) { return toNumpy(r.covariance); })
      .def_readonly("sigma", &C::Result::sigma)
      .def_readonly("residualRms", &C::Result::residualRms)
      .def_property_readonly("residuals", [](const C::Result &r) { return toNumpy(r.residuals); })
      .def_property_readonly("singularValues", [](const C::Result &r) { return toNumpy(r.singularValues); })
      .def_property_readonly("singularValuesInitial", [](const C::Result &r) { return toNumpy(r.singularValuesInitial); })
      .def_readonly("weakest", &C::Result::weakest)
      .def_readonly("iterations", &C::Result::iterations)
      .def_readonly("status", &C::Result::status);
  calib
      .def(py::init<const vpProximityArray &, const std::vector<vpProximityCalibrationPlane> &, const C::Options &>(),
           "initial"_a, "initialPlanes"_a, "options"_a = C::Options())
      .def(
          "solve",
          [](const C &c, const std::vector<vpProximityCalibrationSample> &samples) {
            py::gil_scoped_release release;
            return c.solve(samples);
          },
          "samples"_a, "Estimates the parameters from the samples (refusals: ProximityError with its code).")
      .def("calibratedArray", &C::calibratedArray, "result"_a, "The calibrated array (the initial array's C).")
      .def("parameterNames", &C::parameterNames)
      .def("parameterCount", &C::parameterCount)
      .def("initialParameters", [](const C &c) { return toNumpy(c.initialParameters()); })
      .def(
          "residuals",
          [](const C &c, const py::object &x, const std::vector<vpProximityCalibrationSample> &samples) {
            return toNumpy(c.residuals(toColVector(x, "x", c.parameterCount()), samples));
          },
          "x"_a, "samples"_a)
      .def(
          "jacobian",
          [](const C &c, const py::object &x, const std::vector<vpProximityCalibrationSample> &samples) {
            return toNumpy(c.jacobian(toColVector(x, "x", c.parameterCount()), samples));
          },
          "x"_a, "samples"_a, "The analytic Jacobian (K N x p) of residuals() at x.")
      .def("selectDOptimal", &C::selectDOptimal, "candidates"_a, "K"_a,
           "D-optimal plan: the indices of K of the candidates, in the order chosen.");
}

void bindServo(py::module_ &m)
{
  m.attr("kMaxSensors") = vpProximity::kMaxSensors;
  m.attr("kMaxJoints") = vpProximity::kMaxJoints;

  // ---- vpThinFieldSensor ----
  py::class_<vpThinFieldSensor>(
      m, "ThinFieldSensor",
      "A proximity sensor that measures the distance delta along its axis (section II, eq. (1)-(5)).\n\n"
      "Origin S and unit axis n_S in the end-effector frame F_E. A plane in F_E is 4 numbers (A, B, C, D): "
      "(A, B, C) = n_T unit, toward the sensor, {x : n_T . x + D = 0}. Velocities are (v, omega) of F_E in F_E.")
      .def(py::init([](const py::object &S, const py::object &n) {
             return vpThinFieldSensor(toColVector(S, "origin", 3), toColVector(n, "axis", 3));
           }),
           "origin"_a, "axis"_a,
           "origin S in F_E (3, m), unit axis (3). Raises ProximityError axisNotUnit when | |n_S| - 1 | > 1e-9.")
      .def_static("fromRing", &vpThinFieldSensor::fromRing, "r"_a, "d"_a, "alpha"_a,
                  "Sensor on a ring (Fig. 2, eq. (8)): S = (r cos a, r sin a, d), n_S = (cos a, sin a, 0); r, d in "
                  "m, alpha in rad.")
      .def("getOrigin", [](const vpThinFieldSensor &s) { return toNumpy(s.getOrigin()); }, "S in F_E (m)")
      .def("getAxis", [](const vpThinFieldSensor &s) { return toNumpy(s.getAxis()); }, "n_S in F_E (unit)")
      .def(
          "measure", [](const vpThinFieldSensor &s, const py::object &plane) { return s.measure(toPlane(plane, "plane")); },
          "plane"_a,
          "Noise-free reading: the ray / plane intersection (m), or None (hit behind the sensor, ray parallel).")
      .def(
          "interaction",
          [](const vpThinFieldSensor &s, double delta, const py::object &n) {
            return toNumpy(s.interaction(toFinite(delta, "delta"), toColVector(n, "n_T", 3)));
          },
          "delta"_a, "n_T"_a,
          "Interaction matrix L_S = [u^T H(S)^T] (6,) of the reading at S, eq. (3)-(4), u = -n_T/(n_T.n_S). "
          "Raises ProximityError sensorNotFacing, invalidNormal.")
      .def(
          "interactionAt",
          [](const vpThinFieldSensor &s, double delta, const py::object &n, const py::object &P) {
            return toNumpy(s.interactionAt(toFinite(delta, "delta"), toColVector(n, "n_T", 3), toColVector(P, "P", 3)));
          },
          "delta"_a, "n_T"_a, "P"_a, "The same screw at point P (F_E), eq. (5): H(P) = H(S) + PS x u.");

  // ---- vpRingExtrinsics, vpProximityArray ----
  py::class_<vpRingExtrinsics>(m, "RingExtrinsics",
                               "One sensor on a ring (Fig. 2): radius r (m), height d along z of F_E (m), angle "
                               "alpha about z of F_E (rad).")
      .def(py::init([](double r, double d, double alpha) { return vpRingExtrinsics{r, d, alpha}; }), "r"_a, "d"_a,
           "alpha"_a)
      .def_readwrite("r", &vpRingExtrinsics::r)
      .def_readwrite("d", &vpRingExtrinsics::d)
      .def_readwrite("alpha", &vpRingExtrinsics::alpha)
      .def("__repr__", [](const vpRingExtrinsics &e) {
        std::ostringstream os;
        os.precision(17);
        os << "RingExtrinsics(r=" << e.r << ", d=" << e.d << ", alpha=" << e.alpha << ")";
        return os.str();
      });

  py::class_<vpProximityArray>(
      m, "ProximityArray",
      "Immutable array of 3 <= N <= 16 thin-field sensors with a 3xN combination matrix C (eq. (6)-(11)).\n\n"
      "Task e = C (delta - delta*); L_e = [beta_i n_T^T, (m_beta_i x n_T)^T] (3x6) for the velocity of F_E in F_E. "
      "Construction validates N, C (rank 3), the axes (unit), that all sensors can face one plane and that L_e "
      "has rank 3, raising ProximityError naming the sensor, value and rule.")
      .def(py::init([](const std::vector<vpRingExtrinsics> &e, const py::object &C) {
             return C.is_none() ? vpProximityArray(e) : vpProximityArray(e, combinationOr(C, e.size()));
           }),
           "extrinsics"_a, "C"_a = py::none(), "Sensors on rings; C (3xN) or None for the minimal array (C = I3).")
      .def(py::init([](const std::vector<vpThinFieldSensor> &s, const py::object &C) {
             return C.is_none() ? vpProximityArray(s) : vpProximityArray(s, combinationOr(C, s.size()));
           }),
           "sensors"_a, "C"_a = py::none(), "Any layout: N ThinFieldSensor; C (3xN) or None (C = I3, N = 3).")
      .def_static("redundantC", []() { return toNumpy(vpProximityArray::redundantC()); }, "C of eq. (9) (3x4).")
      .def_static("paperMinimal", &vpProximityArray::paperMinimal, "Table I, minimal array (N = 3, C = I3).")
      .def_static("paperRedundant", &vpProximityArray::paperRedundant, "Table I, redundant array (C of eq. (9)).")
      .def("size", &vpProximityArray::size, "N")
      .def("__len__", &vpProximityArray::size)
      .def("isRingArray", &vpProximityArray::isRingArray)
      .def("getExtrinsics", &vpProximityArray::getExtrinsics, "The ring extrinsics (ProximityError for a non-ring array).")
      .def("getSensors", &vpProximityArray::getSensors)
      .def("getSensor", &vpProximityArray::getSensor, "i"_a)
      .def("getC", [](const vpProximityArray &a) { return toNumpy(a.getC()); }, "C (3xN)")
      .def("getFacingMargin", &vpProximityArray::getFacingMargin,
           "max over unit n of min_i (-n . n_Si): how squarely all sensors can face one plane")
      .def("getFacingNormal", [](const vpProximityArray &a) { return toNumpy(a.getFacingNormal()); })
      .def("withExtrinsics", &vpProximityArray::withExtrinsics, "extrinsics"_a,
           "The same array with other ring extrinsics (an estimated model), same C.")
      .def("withSensors", &vpProximityArray::withSensors, "sensors"_a)
      .def(
          "measure", [](const vpProximityArray &a, const py::object &p) { return toNumpy(a.measure(toPlane(p, "plane"))); },
          "plane"_a, "Noise-free readings (N,) on the plane (A, B, C, D) in F_E. ProximityError noIntersection.")
      .def(
          "desiredReadings", [](const vpProximityArray &a, double d) { return toNumpy(a.desiredReadings(d)); },
          "distance"_a, "delta* at the paper's desired pose: the plane y = -distance in F_E, n_T = (0, 1, 0).")
      .def(
          "error",
          [](const vpProximityArray &a, const py::object &d, const py::object &ds) {
            return toNumpy(a.error(readings(a, d, "delta"), readings(a, ds, "delta_star")));
          },
          "delta"_a, "delta_star"_a, "Task e = C (delta - delta*), eq. (6)/(9).")
      .def(
          "interactionMatrix",
          [](const vpProximityArray &a, const py::object &d, const py::object &n) {
            return toNumpy(a.interactionMatrix(readings(a, d, "delta"), toColVector(n, "n_T", 3)));
          },
          "delta"_a, "n_T"_a, "L_e (3x6) at the readings for the unit normal n_T (F_E), eq. (7)/(10)-(11).");

  // ---- vpServoProximity ----
  py::class_<vpServoProximity> task(
      m, "ServoProximity",
      "Task modelled on vpServo: v = -lambda L^+ e (classical, eq. (12)) or v = -lambda L^- e (new, eq. (19)-(20)), "
      "and their joint-space counterparts with a secondary task in the null space of J = L_e EVe eJe.");
  py::enum_<vpServoProximity::vpControlLaw>(task, "ControlLaw")
      .value("CLASSICAL_PSEUDO_INVERSE", vpServoProximity::CLASSICAL_PSEUDO_INVERSE,
             "v = -lambda L^+ e, eq. (12), L^+ = P L^- (19)")
      .value("NEW_GENERALIZED_INVERSE", vpServoProximity::NEW_GENERALIZED_INVERSE, "v = -lambda L^- e, eq. (20)")
      .export_values();
  py::enum_<vpServoProximity::vpInteractionAt>(task, "InteractionAt")
      .value("CURRENT", vpServoProximity::CURRENT, "L_e at the current readings and normal estimate")
      .value("DESIRED", vpServoProximity::DESIRED, "L_e at delta* and n*_T")
      .export_values();
  task.def(py::init<const vpProximityArray &>(), "array"_a,
           "A task on array (the model the law uses), classical law, L_e at the current readings, gain 0.5.")
      .def(
          "setLambda", [](vpServoProximity &t, double l) { t.setLambda(l); }, "lambda_"_a,
          "Constant gain (1/s). ProximityError badParameter if <= 0 or not finite.")
      .def(
          "setAdaptiveLambda",
          [](vpServoProximity &t, double g0, double ginf, double slope0) {
            t.setLambda(vpAdaptiveGain(g0, ginf, slope0));
          },
          "gain_at_zero"_a, "gain_at_infinity"_a, "slope_at_zero"_a,
          "Adaptive gain of ||e||_inf, as vpServo (vpAdaptiveGain(gain0, gainInf, slope0)).")
      .def("setControlLaw", &vpServoProximity::setControlLaw, "law"_a)
      .def("setInteractionMatrixType", &vpServoProximity::setInteractionMatrixType, "at"_a)
      .def(
          "setDesiredReadings",
          [](vpServoProximity &t, const py::object &ds, const py::object &n) {
            const vpColVector d = readings(t.getArray(), ds, "delta_star");
            if (n.is_none())
              t.setDesiredReadings(d);
            else
              t.setDesiredReadings(d, toColVector(n, "n_T_star", 3));
          },
          "delta_star"_a, "n_T_star"_a = py::none(),
          "delta* (N, m) and optionally n*_T (F_E): DESIRED evaluates L_e at (delta*, n*_T), or at delta* and the "
          "current normal when n*_T is None.")
      .def("setDesiredDistance", &vpServoProximity::setDesiredDistance, "distance"_a,
           "delta* = array.desiredReadings(distance), n*_T = (0, 1, 0).")
      .def(
          "computeControlLaw",
          [](vpServoProximity &t, const py::object &d, const py::object &n) {
            return toNumpy(t.computeControlLaw(readings(t.getArray(), d, "delta"), toColVector(n, "n_T", 3)));
          },
          "delta"_a, "n_T"_a,
          "One control step: the twist (6,) of F_E in F_E from the readings (N, m) and the estimated unit normal "
          "(F_E). Raises ProximityError (badDimension, invalidNormal, sensorNotFacing, degenerateGeometry, "
          "noIntersection, badParameter when no desired readings were set).")
      .def(
          "set_eJe", [](vpServoProximity &t, const py::object &J) { t.set_eJe(toMatrix(J, "eJe", 6, -1)); }, "eJe"_a,
          "Robot Jacobian (6xn): twist of F_e in F_e = eJe q_dot.")
      .def(
          "set_EVe",
          [](vpServoProximity &t, const py::object &M) {
            const py::array a = py::module_::import("numpy").attr("asarray")(M);
            if (a.ndim() == 2 && a.shape(0) == 6 && a.shape(1) == 6) {
              const vpMatrix V = toMatrix(M, "EVe", 6, 6);
              vpVelocityTwistMatrix EVe;
              for (unsigned int i = 0; i < 6; ++i)
                for (unsigned int j = 0; j < 6; ++j) EVe[i][j] = V[i][j];
              t.set_EVe(EVe);
            } else {
              t.set_EVe(toHomogeneous(M, "EMe"));
            }
          },
          "EVe"_a, "Mount of the array: a 6x6 twist transformation EVe, or the 4x4 pose EMe of F_e in F_E.")
      .def(
          "computeJointControlLaw",
          [](vpServoProximity &t, const py::object &d, const py::object &n) {
            return toNumpy(t.computeJointControlLaw(readings(t.getArray(), d, "delta"), toColVector(n, "n_T", 3)));
          },
          "delta"_a, "n_T"_a,
          "One joint-space step: q_dot = -lambda J^+ e (classical) or -lambda W^+ L^- e (new), W = EVe eJe.")
      .def(
          "secondaryTask",
          [](const vpServoProximity &t, const py::object &de2dt, const py::object &e2) {
            const long n = t.getTaskJacobian().getCols();
            if (e2.is_none()) return toNumpy(t.secondaryTask(toColVector(de2dt, "de2dt", n)));
            return toNumpy(t.secondaryTask(toColVector(e2, "e2", n), toColVector(de2dt, "de2dt", n)));
          },
          "de2dt"_a, "e2"_a = py::none(),
          "P de2dt, or -lambda P e2 + P de2dt when e2 is given (P = I - J^+ J). After computeJointControlLaw().")
      .def(
          "secondaryTaskJointLimitAvoidance",
          [](const vpServoProximity &t, const py::object &q, const py::object &dq, const py::object &qmin,
             const py::object &qmax, double rho, double rho1, double lt) {
            const long n = t.getTaskJacobian().getCols();
            return toNumpy(t.secondaryTaskJointLimitAvoidance(toColVector(q, "q", n), toColVector(dq, "dq", n),
                                                              toColVector(qmin, "qmin", n), toColVector(qmax, "qmax", n),
                                                              rho, rho1, lt));
          },
          "q"_a, "dq"_a, "qmin"_a, "qmax"_a, "rho"_a = 0.1, "rho1"_a = 0.3, "lambda_tune"_a = 0.7,
          "Joint-limit avoidance of vpServo::secondaryTaskJointLimitAvoidance (Marey & Chaumette, IROS 2010), "
          "projected by P = I - J^+ J.")
      .def("getError", [](const vpServoProximity &t) { return toNumpy(t.getError()); }, "e (3) of the last step")
      .def("getInteractionMatrix", [](const vpServoProximity &t) { return toNumpy(t.getInteractionMatrix()); },
           "L_e (3x6) of the last step")
      .def("getInverse", [](const vpServoProximity &t) { return toNumpy(t.getInverse()); },
           "the inverse used (6x3): L^+ or L^-")
      .def("getGeneralizedInverse", [](const vpServoProximity &t) { return toNumpy(t.getGeneralizedInverse()); },
           "L^- (6x3) of the last step")
      .def("getTaskJacobian", [](const vpServoProximity &t) { return toNumpy(t.getTaskJacobian()); },
           "J = L_e EVe eJe (3xn) of the last joint step")
      .def("getTaskJacobianInverse", [](const vpServoProximity &t) { return toNumpy(t.getTaskJacobianInverse()); },
           "J^+ (classical) or W^+ L^- (new), nx3")
      .def("getI_WpW", [](const vpServoProximity &t) { return toNumpy(t.getI_WpW()); }, "P = I - J^+ J (nxn)")
      .def("getCartesianInverse", [](const vpServoProximity &t) { return eigenToNumpy(t.getCartesianInverse()); },
           "W J^+ (classical) or L^- (new), 6x3, of the last joint step")
      .def("getLambda", &vpServoProximity::getLambda, "gain used at the last step")
      .def("getControlLaw", &vpServoProximity::getControlLaw)
      .def("getInteractionMatrixType", &vpServoProximity::getInteractionMatrixType)
      .def("getArray", &vpServoProximity::getArray)
      .def("getDesiredReadings", [](const vpServoProximity &t) { return toNumpy(t.getDesiredReadings()); })
      .def("hasDesiredNormal", &vpServoProximity::hasDesiredNormal)
      .def("getDesiredNormal", [](const vpServoProximity &t) { return eigenToNumpy(t.getDesiredNormal()); })
      .def("__str__", [](const vpServoProximity &t) {
        std::ostringstream os;
        t.print(os);
        return os.str();
      });

  // ---- vpProximityPlaneEstimator ----
  py::class_<vpProximityPlaneFit>(m, "ProximityPlaneFit",
                                  "A plane {x : normal . x + distance = 0} fitted in F_E, normal toward the sensors.")
      .def_property_readonly("normal", [](const vpProximityPlaneFit &f) { return toNumpy(f.normal); })
      .def_readonly("distance", &vpProximityPlaneFit::distance, "D (m)")
      .def_readonly("residual", &vpProximityPlaneFit::residual, "RMS distance of the hits to the plane (m)")
      .def_readonly("nPoints", &vpProximityPlaneFit::nPoints);
  py::class_<vpProximityPlaneEstimator> est(
      m, "ProximityPlaneEstimator",
      "Plane through the hit points m_Si = S_i + delta_i n_Si (eq. (8)): exact for N = 3, total least squares for "
      "N >= 4, oriented toward the sensors.");
  py::enum_<vpProximityPlaneEstimator::Status>(est, "Status")
      .value("OK", vpProximityPlaneEstimator::OK)
      .value("NOT_A_HIT", vpProximityPlaneEstimator::NOT_A_HIT)
      .value("COLLINEAR_HITS", vpProximityPlaneEstimator::COLLINEAR_HITS)
      .value("BAD_DIMENSION", vpProximityPlaneEstimator::BAD_DIMENSION);
  est.def(py::init<const vpProximityArray &>(), "array"_a)
      .def(py::init<const std::vector<vpThinFieldSensor> &>(), "sensors"_a)
      .def(
          "estimate",
          [](const vpProximityPlaneEstimator &e, const py::object &d) {
            return e.estimate(toColVector(d, "delta", e.size()));
          },
          "delta"_a,
          "The fitted plane. Raises ProximityError noIntersection (a reading not finite or negative), "
          "degenerateGeometry (collinear hits).")
      .def(
          "tryEstimate",
          [](const vpProximityPlaneEstimator &e, const py::object &d) {
            vpProximityPlaneFit fit;
            const auto s = e.estimate(toColVector(d, "delta", e.size()), fit);
            return py::make_tuple(s, s == vpProximityPlaneEstimator::OK ? py::cast(fit) : py::none());
          },
          "delta"_a, "(status, fit or None), without raising (the non-throwing C++ estimate).")
      .def("size", &vpProximityPlaneEstimator::size)
      .def_static("toString", &vpProximityPlaneEstimator::toString);

  // ---- vpProximityStability ----
  py::class_<vpProximityModel>(m, "ProximityModel",
                               "One model of the task: an array, the N readings (m) and the unit normal in F_E.")
      .def(py::init([](const vpProximityArray &a, const py::object &d, const py::object &n) {
             return vpProximityModel{a, readings(a, d, "delta"), toColVector(n, "n_T", 3)};
           }),
           "array"_a, "delta"_a, "n_T"_a)
      .def_readonly("array", &vpProximityModel::array)
      .def_property_readonly("delta", [](const vpProximityModel &p) { return toNumpy(p.delta); })
      .def_property_readonly("n_T", [](const vpProximityModel &p) { return toNumpy(p.eN_T); });
  py::class_<vpStabilityResult>(m, "StabilityResult", "Analysis of one closed-loop matrix M.")
      .def_property_readonly("M", [](const vpStabilityResult &r) { return toNumpy(r.M); })
      .def_property_readonly("Msym", [](const vpStabilityResult &r) { return toNumpy(r.Msym); })
      .def_readonly("lambdaMin", &vpStabilityResult::lambdaMin, "minimal eigenvalue of Msym, eq. (16)")
      .def_property_readonly("O", [](const vpStabilityResult &r) { return toNumpy(r.O); }, "centres, eq. (17)")
      .def_property_readonly("rho", [](const vpStabilityResult &r) { return toNumpy(r.rho); }, "radii, eq. (17)")
      .def_readonly("criterion", &vpStabilityResult::criterion, "min(O_i - rho_i), eq. (18)")
      .def_property_readonly("eigenvalues", [](const vpStabilityResult &r) { return eigenvaluesToNumpy(r.eigenvalues); })
      .def_readonly("minReEig", &vpStabilityResult::minReEig, "min_i Re(eigenvalue_i of M)");
  py::class_<vpProximityStability> st(m, "ProximityStability",
                                      "Closed-loop matrices and their Gershgorin analysis (section III, eq. (14)-(18), "
                                      "(28)-(39)).");
  py::enum_<vpProximityStability::Status>(st, "Status")
      .value("OK", vpProximityStability::OK)
      .value("TRUE_SINGULAR", vpProximityStability::TRUE_SINGULAR)
      .value("ESTIMATED_SINGULAR", vpProximityStability::ESTIMATED_SINGULAR)
      .value("TRUE_NOT_FACING", vpProximityStability::TRUE_NOT_FACING)
      .value("ESTIMATED_NOT_FACING", vpProximityStability::ESTIMATED_NOT_FACING)
      .value("TRUE_INVALID_NORMAL", vpProximityStability::TRUE_INVALID_NORMAL)
      .value("ESTIMATED_INVALID_NORMAL", vpProximityStability::ESTIMATED_INVALID_NORMAL)
      .value("NON_FINITE", vpProximityStability::NON_FINITE)
      .value("BAD_DIMENSION", vpProximityStability::BAD_DIMENSION);
  bindWorkspace(m);  // after Status: its signatures name the Python type
  st.def_static("toString", &vpProximityStability::toString)
      .def_static(
          "evaluate",
          [](const vpProximityArray &ta, const vpProximityArray &ea, const py::object &dt, const py::object &nt,
             const py::object &de, const py::object &ne, vpServoProximity::vpControlLaw law) {
            vpProximityStabilityWorkspace ws;
            vpProximityStability::evaluate(ta, ea, readings(ta, dt, "deltaTrue"), toColVector(nt, "nTrue", 3),
                                           readings(ea, de, "deltaEst"), toColVector(ne, "nHatEst", 3), law, ws);
            return ws;
          },
          "trueArray"_a, "estArray"_a, "deltaTrue"_a, "nTrue"_a, "deltaEst"_a, "nHatEst"_a, "law"_a,
          "The closed loop of the law at one instant, M = L_e(true) L^^ (eq. (14), (28)/(29)), computing the "
          "estimated inverse with the control step's operations, and its Gershgorin analysis and spectrum. Does "
          "not raise: see the returned workspace's status.")
      .def_static(
          "evaluate",
          [](const vpProximityArray &ta, const py::object &dt, const py::object &nt, const vpServoProximity &t) {
            vpProximityStabilityWorkspace ws;
            vpProximityStability::evaluate(ta, readings(ta, dt, "deltaTrue"), toColVector(nt, "nTrue", 3), t, ws);
            return ws;
          },
          "trueArray"_a, "deltaTrue"_a, "nTrue"_a, "task"_a,
          "Same with the inverse of the task's last Cartesian step (task.getInverse()).")
      .def_static(
          "evaluate",
          [](const vpProximityArray &ta, const py::object &dt, const py::object &nt, const py::object &inv) {
            vpProximityStabilityWorkspace ws;
            vpProximityStability::evaluate(ta, readings(ta, dt, "deltaTrue"), toColVector(nt, "nTrue", 3),
                                           toEigen<vpProximity::Mat63>(inv, "inverseUsed"), ws);
            return ws;
          },
          "trueArray"_a, "deltaTrue"_a, "nTrue"_a, "inverseUsed"_a,
          "Same with a given 6x3 inverse (e.g. task.getCartesianInverse() after a joint-space step).")
      .def_static("closedLoopClassical",
                  [](const vpProximityModel &t, const vpProximityModel &e) {
                    return toNumpy(vpProximityStability::closedLoopClassical(t, e));
                  },
                  "trueModel"_a, "estimated"_a, "M_p = L P^ L^-^ (eq. (28)).")
      .def_static("closedLoopNew",
                  [](const vpProximityModel &t, const vpProximityModel &e) {
                    return toNumpy(vpProximityStability::closedLoopNew(t, e));
                  },
                  "trueModel"_a, "estimated"_a, "M_n = L L^-^ (eq. (29)).")
      .def_static(
          "analyse", [](const py::object &M) { return vpProximityStability::analyse(toMatrix(M, "M", 3, 3)); }, "M"_a,
          "Symmetric part, lambda_m (eq. (16)), O_i, rho_i (eq. (17)), min(O_i - rho_i) (eq. (18)), the "
          "eigenvalues of M and their minimal real part.")
      .def_static(
          "decomposeClassical",
          [](const vpProximityModel &t, const vpProximityModel &e) {
            vpMatrix A, B;
            vpProximityStability::decomposeClassical(t, e, A, B);
            return py::make_tuple(toNumpy(A), toNumpy(B));
          },
          "trueModel"_a, "estimated"_a, "Closed-form (A_p, B_p) with M_p = A_p + B_p, eq. (30)-(32).")
      .def_static("decomposeNew",
                  [](const vpProximityModel &t, const vpProximityModel &e) {
                    return toNumpy(vpProximityStability::decomposeNew(t, e));
                  },
                  "trueModel"_a, "estimated"_a, "Closed-form M_n = A_n, eq. (35)-(36).")
      .def_static("gershgorinClassical", &vpProximityStability::gershgorinClassical, "trueModel"_a, "estimated"_a,
                  "Closed-form Gershgorin intervals of eq. (33)-(34) (classical law).")
      .def_static("gershgorinNew", &vpProximityStability::gershgorinNew, "trueModel"_a, "estimated"_a,
                  "Closed-form criterion of eq. (37)-(38) (new law).");

  bindCertificate(m);
  bindCalibration(m);
}
}  // namespace vpPy
