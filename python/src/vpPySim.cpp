// SPDX-License-Identifier: GPL-2.0-or-later
// The simulator (include/visp_proximity/sim/): the Panda model, vpRobotPandaSim as a robot, the ideal
// end effector, the paper's scene, the ray-cast sensors and the renderer to a NumPy image.
#include <cmath>
#include <cstring>

#include <pybind11/stl.h>

#include <visp3/core/vpPoseVector.h>
#include <visp3/core/vpTranslationVector.h>
#include <visp3/robot/vpRobot.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSceneRenderer.h>
#include <visp_proximity/sim/vpSimBoard.h>
#include <visp_proximity/sim/vpSimKinematicEndEffector.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include "vpPyConvert.h"

namespace vpPy
{
using namespace pybind11::literals;

namespace
{
std::array<double, 3> toArray3(const py::handle &obj, const char *name)
{
  const vpColVector v = toColVector(obj, name, 3);
  return {v[0], v[1], v[2]};
}

py::array_t<double> rowsToNumpy(const std::vector<std::array<double, 3>> &rows)
{
  py::array_t<double> a({static_cast<py::ssize_t>(rows.size()), py::ssize_t(3)});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int j = 0; j < 3; ++j) r(static_cast<py::ssize_t>(i), j) = rows[i][static_cast<std::size_t>(j)];
  return a;
}

py::object optionalVector(const std::optional<vpColVector> &v)
{
  return v ? py::object(toNumpy(*v)) : py::object(py::none());
}

// The frame's size of a position / velocity: 7 joints or 6 (t, theta u) / twist.
long frameSize(vpRobot::vpControlFrameType f) { return f == vpRobot::JOINT_STATE ? 7 : 6; }

void bindScan(py::module_ &m)
{
  py::enum_<vpSimMountFrame>(m, "SimMountFrame", "The frame of the robot an array is fixed on.")
      .value("EndEffector", vpSimMountFrame::EndEffector, "F_E (the case study's mount)")
      .value("Tool", vpSimMountFrame::Tool, "the tool frame F_C = fMe eMc (set_eMc)")
      .value("Flange", vpSimMountFrame::Flange, "the flange");
  py::enum_<vpSimRangeStatus>(m, "SimRangeStatus", "Result of one sensor's ray.")
      .value("Hit", vpSimRangeStatus::Hit, "the target is seen within the maximum range")
      .value("OutOfRange", vpSimRangeStatus::OutOfRange, "the target is on the ray, beyond the maximum range")
      .value("NoHit", vpSimRangeStatus::NoHit, "the ray does not meet the target");
  py::class_<vpSimProximityScan>(m, "SimProximityScan",
                                 "Readings of all sensors sampled at one instant, with the rays in F_0.")
      .def_readonly("sampleTime", &vpSimProximityScan::sampleTime, "simulated time of the sample (s)")
      .def_property_readonly(
          "status",
          [](const vpSimProximityScan &s) {
            std::vector<vpSimRangeStatus> v;
            for (const auto &r : s.readings) v.push_back(r.status);
            return v;
          },
          "per sensor: Hit, OutOfRange or NoHit")
      .def_property_readonly(
          "measured",
          [](const vpSimProximityScan &s) {
            py::array_t<double> a(static_cast<py::ssize_t>(s.readings.size()));
            for (std::size_t i = 0; i < s.readings.size(); ++i)
              a.mutable_data()[i] = s.readings[i].measured ? *s.readings[i].measured : std::nan("");
            return a;
          },
          "noisy readings (m), NaN where the sensor did not hit")
      .def_property_readonly(
          "trueDistance",
          [](const vpSimProximityScan &s) {
            py::array_t<double> a(static_cast<py::ssize_t>(s.readings.size()));
            for (std::size_t i = 0; i < s.readings.size(); ++i)
              a.mutable_data()[i] = s.readings[i].trueDistance ? *s.readings[i].trueDistance : std::nan("");
            return a;
          },
          "noise-free distances (m) for Hit and OutOfRange, NaN for NoHit")
      .def_property_readonly("origins", [](const vpSimProximityScan &s) { return rowsToNumpy(s.fOrigins); },
                             "sensor origins in F_0 (N x 3, m)")
      .def_property_readonly("directions", [](const vpSimProximityScan &s) { return rowsToNumpy(s.fDirections); },
                             "unit sensor axes in F_0 (N x 3)")
      .def("allHit", &vpSimProximityScan::allHit)
      .def(
          "measuredVector", [](const vpSimProximityScan &s) { return optionalVector(s.measuredVector()); },
          "the measured readings (N,), or None unless allHit()")
      .def(
          "trueVector", [](const vpSimProximityScan &s) { return optionalVector(s.trueVector()); },
          "the noise-free readings (N,), or None unless allHit()");
}

void bindRenderer(py::module_ &m)
{
  py::class_<vpSceneSnapshot>(m, "SceneSnapshot",
                              "The scene at one instant (F_0, m): what SceneRenderer draws. Fill it with "
                              "robot.fillSnapshot(snap) and sensors.fillSnapshot(snap).")
      .def(py::init<>())
      .def_readonly("time", &vpSceneSnapshot::time, "simulated time (s)")
      .def_property_readonly("fMe", [](const vpSceneSnapshot &s) { return toNumpy(s.fMe); }, "pose of F_E in F_0")
      .def_property_readonly(
          "targetCorners",
          [](const vpSceneSnapshot &s) {
            return rowsToNumpy(std::vector<std::array<double, 3>>(s.targetCorners.begin(), s.targetCorners.end()));
          },
          "the board's corners (4 x 3, F_0)")
      .def_property_readonly(
          "capsules",
          [](const vpSceneSnapshot &s) {
            py::array_t<double> a({static_cast<py::ssize_t>(s.capsules.size()), py::ssize_t(8)});
            auto r = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.capsules.size(); ++i) {
              const auto &c = s.capsules[i];
              const auto k = static_cast<py::ssize_t>(i);
              for (int j = 0; j < 3; ++j) {
                r(k, j) = c.p0[static_cast<std::size_t>(j)];
                r(k, 3 + j) = c.p1[static_cast<std::size_t>(j)];
              }
              r(k, 6) = c.radius;
              r(k, 7) = c.link;
            }
            return a;
          },
          "the arm's capsules, one row (p0 x y z, p1 x y z, radius, link) each")
      .def_property_readonly("rayCount", [](const vpSceneSnapshot &s) { return s.rays.size(); });

  py::class_<vpSceneViewpoint>(m, "SceneViewpoint", "Where the virtual camera is (F_0) and the image size.")
      .def(py::init<>())
      .def_property(
          "lookAt", [](const vpSceneViewpoint &v) { return v.lookAt; },
          [](vpSceneViewpoint &v, const py::object &p) { v.lookAt = toArray3(p, "lookAt"); })
      .def_readwrite("azimuth", &vpSceneViewpoint::azimuth, "rad, around z_0 from +x_0")
      .def_readwrite("elevation", &vpSceneViewpoint::elevation, "rad above the x_0-y_0 plane")
      .def_readwrite("distance", &vpSceneViewpoint::distance, "m, eye to lookAt")
      .def_readwrite("fovY", &vpSceneViewpoint::fovY, "vertical field of view (rad)")
      .def_readwrite("width", &vpSceneViewpoint::width, "px, in [16, 8192]")
      .def_readwrite("height", &vpSceneViewpoint::height, "px, in [16, 8192]");
  py::class_<vpSceneRenderOptions>(m, "SceneRenderOptions", "What is drawn.")
      .def(py::init<>())
      .def_readwrite("drawFloor", &vpSceneRenderOptions::drawFloor)
      .def_readwrite("drawShadows", &vpSceneRenderOptions::drawShadows)
      .def_readwrite("drawFrames", &vpSceneRenderOptions::drawFrames)
      .def_readwrite("drawLegend", &vpSceneRenderOptions::drawLegend)
      .def_readwrite("drawText", &vpSceneRenderOptions::drawText);
  py::class_<vpSceneRenderer>(m, "SceneRenderer", "Draws a SceneSnapshot into a BGR 8-bit image.")
      .def(py::init<const vpSceneViewpoint &, const vpSceneRenderOptions &>(), "viewpoint"_a = vpSceneViewpoint(),
           "options"_a = vpSceneRenderOptions(),
           "Raises ProximityError badParameter when the viewpoint or options are out of range.")
      .def(
          "render",
          [](const vpSceneRenderer &r, const vpSceneSnapshot &s) {
            cv::Mat img;
            {
              py::gil_scoped_release release;
              img = r.render(s);
            }
            py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(img.rows), static_cast<py::ssize_t>(img.cols),
                                         py::ssize_t(3)});
            for (int y = 0; y < img.rows; ++y)
              std::memcpy(a.mutable_data(y), img.ptr(y), static_cast<std::size_t>(img.cols) * 3);
            return a;
          },
          "snapshot"_a, "The image (height x width x 3, uint8, BGR order as OpenCV). Releases the GIL.")
      .def("writePng", &vpSceneRenderer::writePng, "snapshot"_a, "path"_a,
           "Render and write a PNG atomically; False (and lastError()) if writing fails.")
      .def("lastError", &vpSceneRenderer::lastError)
      .def(
          "project",
          [](const vpSceneRenderer &r, const py::object &p) -> py::object {
            const auto q = r.project(toArray3(p, "point"));
            if (!q) return py::none();
            return py::make_tuple(q->x, q->y);
          },
          "point"_a, "A point of F_0 in the image (px), or None behind the near plane.")
      .def("cMf", [](const vpSceneRenderer &r) { return toNumpy(r.cMf()); });
}
}  // namespace

void bindSim(py::module_ &m)
{
  py::enum_<vpRobot::vpControlFrameType>(m, "RobotFrame", "vpRobot's frames.")
      .value("REFERENCE_FRAME", vpRobot::REFERENCE_FRAME, "F_0, the robot base")
      .value("JOINT_STATE", vpRobot::JOINT_STATE, "the 7 joints")
      .value("END_EFFECTOR_FRAME", vpRobot::END_EFFECTOR_FRAME, "F_E, the array frame")
      .value("TOOL_FRAME", vpRobot::TOOL_FRAME, "F_C, fixed on F_E by eMc (= CAMERA_FRAME)")
      .value("MIXT_FRAME", vpRobot::MIXT_FRAME, "refused by the simulator")
      .export_values();
  py::enum_<vpRobot::vpRobotStateType>(m, "RobotState", "vpRobot's states.")
      .value("STATE_STOP", vpRobot::STATE_STOP)
      .value("STATE_VELOCITY_CONTROL", vpRobot::STATE_VELOCITY_CONTROL)
      .value("STATE_POSITION_CONTROL", vpRobot::STATE_POSITION_CONTROL)
      .value("STATE_ACCELERATION_CONTROL", vpRobot::STATE_ACCELERATION_CONTROL)
      .value("STATE_FORCE_TORQUE_CONTROL", vpRobot::STATE_FORCE_TORQUE_CONTROL)
      .export_values();

  // ---- vpPandaModel ----
  py::class_<vpPandaModel>(m, "PandaModel",
                           "Immutable model of the Franka Emika Panda (modified DH kinematics, limits, dynamics, "
                           "capsules) from a data file (data/panda.yaml). Twists (v, omega) as ViSP.")
      .def_static("load", &vpPandaModel::load, "yamlFile"_a, "Raises SimError badModelFile naming the file and key.")
      .def_static(
          "loadDefault", []() { return vpPandaModel::loadDefault(); },
          "The package's own data/panda.yaml ($VISP_PROXIMITY_DATA_DIR first when set).")
      .def_static(
          "defaultModelFile", []() { return vpPandaModel::defaultModelFile(); }, "Where loadDefault() reads.")
      .def("getQMin", [](const vpPandaModel &p) { return toNumpy(p.getQMin()); }, "rad, 7")
      .def("getQMax", [](const vpPandaModel &p) { return toNumpy(p.getQMax()); }, "rad, 7")
      .def("getQdotMax", [](const vpPandaModel &p) { return toNumpy(p.getQdotMax()); }, "rad/s, 7")
      .def("getTauMax", [](const vpPandaModel &p) { return toNumpy(p.getTauMax()); }, "Nm, 7")
      .def_static("getQNeutral", []() { return toNumpy(vpPandaModel::getQNeutral()); },
                  "(0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4)")
      .def(
          "withinLimits", [](const vpPandaModel &p, const py::object &q) { return p.withinLimits(toColVector(q, "q", 7)); },
          "q"_a)
      .def(
          "get_fMflange",
          [](const vpPandaModel &p, const py::object &q) { return toNumpy(p.get_fMflange(toColVector(q, "q", 7))); },
          "q"_a, "pose of the flange in F_0")
      .def(
          "get_fJflange",
          [](const vpPandaModel &p, const py::object &q) { return toNumpy(p.get_fJflange(toColVector(q, "q", 7))); },
          "q"_a, "6x7 Jacobian of the flange in F_0")
      .def(
          "get_fJe",
          [](const vpPandaModel &p, const py::object &q, const py::object &flMe) {
            return toNumpy(p.get_fJe(toColVector(q, "q", 7), toHomogeneous(flMe, "flMe")));
          },
          "q"_a, "flMe"_a, "6x7 Jacobian of F_E (mounted by flMe) in F_0")
      .def(
          "get_eJe",
          [](const vpPandaModel &p, const py::object &q, const py::object &flMe) {
            return toNumpy(p.get_eJe(toColVector(q, "q", 7), toHomogeneous(flMe, "flMe")));
          },
          "q"_a, "flMe"_a, "6x7 Jacobian of F_E in F_E")
      .def(
          "inverseKinematics",
          [](const vpPandaModel &p, const py::object &flMe, const py::object &target, const py::object &seed) -> py::object {
            vpColVector q;
            if (!p.inverseKinematics(toHomogeneous(flMe, "flMe"), toHomogeneous(target, "fMe_target"),
                                     toColVector(seed, "seed", 7), q))
              return py::none();
            return toNumpy(q);
          },
          "flMe"_a, "fMe_target"_a, "seed"_a,
          "Joints (7,) reaching the pose of F_E within the joint limits (damped least squares), or None.");

  // ---- vpSimSensorPlatform, vpRobotPandaSim ----
  py::class_<vpSimSensorPlatform>(m, "SimSensorPlatform",
                                  "What a simulated array is mounted on (RobotPandaSim or SimKinematicEndEffector).")
      .def("getTime", &vpSimSensorPlatform::getTime, "simulated time (s)")
      .def("hasTarget", &vpSimSensorPlatform::hasTarget)
      .def(
          "get_fMe",
          [](const vpSimSensorPlatform &p) {
            vpHomogeneousMatrix M;
            p.get_fMe(M);
            return toNumpy(M);
          },
          "pose of F_E in F_0 (4x4)");

  py::enum_<vpSimSolver>(m, "SimSolver", "Constraint solver of the physics step.")
      .value("MLCP_Dantzig", vpSimSolver::MLCP_Dantzig)
      .value("PGS", vpSimSolver::PGS);
  py::class_<vpRobotPandaSimParams>(m, "RobotPandaSimParams", "Settings of the simulated robot (the case study's).")
      .def(py::init<>())
      .def_readwrite("dt", &vpRobotPandaSimParams::dt, "physics step (s), in (0, 0.01]")
      .def_readwrite("solver", &vpRobotPandaSimParams::solver)
      .def_readwrite("solverIterations", &vpRobotPandaSimParams::solverIterations)
      .def_readwrite("gravity", &vpRobotPandaSimParams::gravity, "m/s^2 along -z of F_0")
      .def_readwrite("jointLimitConstraints", &vpRobotPandaSimParams::jointLimitConstraints)
      .def_readwrite("singularValueThreshold", &vpRobotPandaSimParams::singularValueThreshold)
      .def_readwrite("maxDamping", &vpRobotPandaSimParams::maxDamping)
      .def_readwrite("robotTargetContact", &vpRobotPandaSimParams::robotTargetContact);

  // vpRobotPandaSim's first C++ base is vpRobot (not bound): multiple_inheritance makes pybind11 apply
  // the pointer offset of the cast to vpSimSensorPlatform instead of reinterpreting the pointer.
  py::class_<vpRobotPandaSim, vpSimSensorPlatform>(
      m, "RobotPandaSim", py::multiple_inheritance(),
      "Simulated Panda (Bullet, double precision): a vpRobot with vpRobotFranka's frames, states and calls.\n\n"
      "Starts at PandaModel.getQNeutral() in STATE_STOP. setVelocity() needs STATE_VELOCITY_CONTROL (else "
      "RobotError wrongStateError). Simulated time advances only by step() or, with a sampling time T > 0, by T "
      "per setVelocity(). Not thread-safe: one robot per thread.")
      .def(py::init<const vpPandaModel &, const vpRobotPandaSimParams &>(), "model"_a,
           "params"_a = vpRobotPandaSimParams())
      .def("getModel", &vpRobotPandaSim::getModel, py::return_value_policy::copy)
      .def("init", &vpRobotPandaSim::init, "7 dof, STATE_STOP; pose, mount, tool, target and time kept")
      .def("setRobotState", &vpRobotPandaSim::setRobotState, "state"_a)
      .def("getRobotState", [](vpRobotPandaSim &r) { return r.getRobotState(); })
      .def("setSamplingTime", [](vpRobotPandaSim &r, double t) { r.setSamplingTime(t); }, "delta_t"_a,
           "Control period T (s) of setVelocity(), a multiple of dt; 0: setVelocity() does no step.")
      .def("getSamplingTime", &vpRobotPandaSim::getSamplingTime)
      .def(
          "setPosition",
          [](vpRobotPandaSim &r, const py::object &q) { r.setPosition(toColVector(q, "q", 7)); }, "q"_a,
          "Teleports the arm to q (7, rad, within the limits) at rest; the state is unchanged.")
      .def(
          "setPosition",
          [](vpRobotPandaSim &r, vpRobot::vpControlFrameType f, const py::object &p) {
            r.setPosition(f, toColVector(p, "position", frameSize(f)));
          },
          "frame"_a, "position"_a,
          "vpRobot's setPosition: JOINT_STATE q (7), or the pose (t, theta u) (6) of F_E / F_C in F_0 by inverse "
          "kinematics; enters STATE_POSITION_CONTROL.")
      .def(
          "set_flMe", [](vpRobotPandaSim &r, const py::object &M) { r.set_flMe(toHomogeneous(M, "flMe")); }, "flMe"_a)
      .def("get_flMe", [](const vpRobotPandaSim &r) { return toNumpy(r.get_flMe()); })
      .def(
          "set_eMc", [](vpRobotPandaSim &r, const py::object &M) { r.set_eMc(toHomogeneous(M, "eMc")); }, "eMc"_a)
      .def("get_eMc", [](const vpRobotPandaSim &r) { return toNumpy(r.get_eMc()); })
      .def("getJointMin", [](const vpRobotPandaSim &r) { return toNumpy(r.getJointMin()); })
      .def("getJointMax", [](const vpRobotPandaSim &r) { return toNumpy(r.getJointMax()); })
      .def(
          "setVelocity",
          [](vpRobotPandaSim &r, vpRobot::vpControlFrameType f, const py::object &v) {
            r.setVelocity(f, toColVector(v, "velocity", frameSize(f)));
          },
          "frame"_a, "velocity"_a,
          "Velocity command held until the next call: JOINT_STATE (7, rad/s), END_EFFECTOR_FRAME twist of F_E in "
          "F_E, TOOL_FRAME twist of F_C in F_C, REFERENCE_FRAME twist of F_E in F_0 (6, m/s, rad/s).")
      .def("getCommandScale", &vpRobotPandaSim::getCommandScale)
      .def("getJointVelocityCommand", [](const vpRobotPandaSim &r) { return toNumpy(r.getJointVelocityCommand()); })
      .def(
          "step", [](vpRobotPandaSim &r, unsigned int n) { r.step(n); }, "n"_a = 1, "n physics steps of dt")
      .def("getTime", &vpRobotPandaSim::getTime, "simulated time (s)")
      .def("getStepCount", &vpRobotPandaSim::getStepCount)
      .def(
          "getPosition",
          [](const vpRobotPandaSim &r, vpRobot::vpControlFrameType f) {
            vpColVector p;
            r.getPosition(f, p);
            return toNumpy(p);
          },
          "frame"_a, "JOINT_STATE: q (7); END_EFFECTOR / REFERENCE: pose of F_E in F_0 (t, theta u); TOOL: F_C.")
      .def(
          "getVelocity",
          [](const vpRobotPandaSim &r, vpRobot::vpControlFrameType f) {
            vpColVector v;
            r.getVelocity(f, v);
            return toNumpy(v);
          },
          "frame"_a, "JOINT_STATE: qdot (7); END_EFFECTOR: eJe qdot; TOOL: twist of F_C; REFERENCE: fJe qdot.")
      .def(
          "get_fMe",
          [](const vpRobotPandaSim &r, const py::object &q) {
            return toNumpy(q.is_none() ? r.get_fMe() : r.get_fMe(toColVector(q, "q", 7)));
          },
          "q"_a = py::none(), "pose of F_E in F_0 (at the current q, or at q)")
      .def(
          "get_fMc", [](const vpRobotPandaSim &r, const py::object &q) { return toNumpy(r.get_fMc(toColVector(q, "q", 7))); },
          "q"_a)
      .def("get_fMflange", [](const vpRobotPandaSim &r) { return toNumpy(r.get_fMflange()); })
      .def(
          "get_eJe",
          [](const vpRobotPandaSim &r, const py::object &q) {
            if (q.is_none()) return toNumpy(r.get_eJe());
            vpMatrix J;
            r.get_eJe(toColVector(q, "q", 7), J);
            return toNumpy(J);
          },
          "q"_a = py::none(), "6x7 Jacobian of F_E in F_E (twist of F_E in F_E = eJe qdot)")
      .def(
          "get_fJe",
          [](const vpRobotPandaSim &r, const py::object &q) {
            if (q.is_none()) return toNumpy(r.get_fJe());
            vpMatrix J;
            r.get_fJe(toColVector(q, "q", 7), J);
            return toNumpy(J);
          },
          "q"_a = py::none(), "6x7 Jacobian of F_E in F_0")
      .def("getMotorTorques", [](const vpRobotPandaSim &r) { return toNumpy(r.getMotorTorques()); })
      .def("getSolverFallbackCount", &vpRobotPandaSim::getSolverFallbackCount)
      .def("jointLimitReached", &vpRobotPandaSim::jointLimitReached,
           "index (0..6) of the first joint blocked by its limit at the last step, or None")
      .def("getSmallestSingularValue", &vpRobotPandaSim::getSmallestSingularValue)
      .def("isNearSingularity", &vpRobotPandaSim::isNearSingularity)
      .def(
          "setTarget",
          [](vpRobotPandaSim &r, const py::object &fMt, double w, double h) {
            r.setTarget(toHomogeneous(fMt, "fMt"), w, h);
          },
          "fMt"_a, "width"_a, "height"_a, "A board width x height centred at F_T, in its plane z = 0, +z_T seen.")
      .def("setTarget", py::overload_cast<const vpSimBoard &>(&vpRobotPandaSim::setTarget), "board"_a)
      .def("getTargetPose", [](const vpRobotPandaSim &r) { return toNumpy(r.getTargetPose()); })
      .def("getTarget", &vpRobotPandaSim::getTarget)
      .def("getTargetPlane", [](const vpRobotPandaSim &r) { return toNumpy(r.getTargetPlane()); },
           "(A, B, C, D) in F_0")
      .def("getTargetPlaneInE", [](const vpRobotPandaSim &r) { return toNumpy(r.getTargetPlaneInE()); },
           "(A, B, C, D) in F_E, normal toward the sensors")
      .def(
          "castRay",
          [](const vpRobotPandaSim &r, const py::object &o, const py::object &d, double len, bool seeRobot) {
            return r.castRay(toColVector(o, "origin", 3), toColVector(d, "direction", 3), len, seeRobot);
          },
          "origin"_a, "direction"_a, "length"_a, "seeRobot"_a = false,
          "Closest hit s (m) of origin + s direction (F_0, unit), s in [0, length], or None.")
      .def("fillSnapshot", &vpRobotPandaSim::fillSnapshot, "snapshot"_a)
      .def(
          "snapshot",
          [](const vpRobotPandaSim &r) {
            vpSceneSnapshot s;
            r.fillSnapshot(s);
            return s;
          },
          "A new SceneSnapshot of the arm and the board (no rays).");

  py::class_<vpSimKinematicEndEffector, vpSimSensorPlatform>(
      m, "SimKinematicEndEffector",
      "The ideal velocity-resolved end effector: fMe <- fMe exp(v dt) per step, no joints, no dynamics.")
      .def(py::init<double>(), "dt"_a)
      .def(
          "setPosition",
          [](vpSimKinematicEndEffector &k, const py::object &M) { k.setPosition(toHomogeneous(M, "fMe")); }, "fMe"_a)
      .def(
          "set_flMe", [](vpSimKinematicEndEffector &k, const py::object &M) { k.set_flMe(toHomogeneous(M, "flMe")); },
          "flMe"_a)
      .def(
          "setTarget",
          [](vpSimKinematicEndEffector &k, const py::object &fMt, double w, double h) {
            k.setTarget(toHomogeneous(fMt, "fMt"), w, h);
          },
          "fMt"_a, "width"_a, "height"_a)
      .def("setTarget", py::overload_cast<const vpSimBoard &>(&vpSimKinematicEndEffector::setTarget), "board"_a)
      .def(
          "setVelocity",
          [](vpSimKinematicEndEffector &k, const py::object &v) { k.setVelocity(toColVector(v, "v", 6)); }, "v"_a,
          "Twist (v, omega) of F_E in F_E, held until the next call.")
      .def(
          "step",
          [](vpSimKinematicEndEffector &k, unsigned int n) {
            for (unsigned int i = 0; i < n; ++i) k.step();
          },
          "n"_a = 1)
      .def("fillSnapshot", &vpSimKinematicEndEffector::fillSnapshot, "snapshot"_a);

  // ---- vpSimBoard, vpPandaPaperScene ----
  py::class_<vpSimBoard>(m, "SimBoard", "A rectangular board: F_T in F_0, width along x_T, height along y_T.")
      .def(py::init([](const py::object &fMt, double w, double h) { return vpSimBoard(toHomogeneous(fMt, "fMt"), w, h); }),
           "fMt"_a, "width"_a, "height"_a)
      .def_static(
          "tiltedPose",
          [](const py::object &c, double tilt) {
            const vpColVector v = toColVector(c, "center", 3);
            return toNumpy(vpSimBoard::tiltedPose(vpTranslationVector(v[0], v[1], v[2]), tilt));
          },
          "center"_a, "tilt"_a, "fMt = Trans(center) R_y(-tilt): normal (-sin tilt, 0, cos tilt) in F_0.")
      .def("isValid", &vpSimBoard::isValid)
      .def("get_fMt", [](const vpSimBoard &b) { return toNumpy(b.get_fMt()); })
      .def("getWidth", &vpSimBoard::getWidth)
      .def("getHeight", &vpSimBoard::getHeight)
      .def("getPlane", [](const vpSimBoard &b) { return toNumpy(b.getPlane()); }, "(A, B, C, D) in F_0")
      .def("firstCapsuleTouching",
           [](const vpSimBoard &b, const vpSceneSnapshot &s) { return b.firstCapsuleTouching(s); }, "snapshot"_a,
           "index of the first capsule touching the board, or -1");

  py::class_<vpPandaPaperSceneParams>(m, "PandaPaperSceneParams",
                                      "The scene's numbers (SI, angles in rad), config/paper.yaml's by default.")
      .def(py::init<>())
      .def_readwrite("mountTranslation", &vpPandaPaperSceneParams::mountTranslation)
      .def_readwrite("mountRxyz", &vpPandaPaperSceneParams::mountRxyz)
      .def_readwrite("targetPosition", &vpPandaPaperSceneParams::targetPosition)
      .def_readwrite("targetWidth", &vpPandaPaperSceneParams::targetWidth)
      .def_readwrite("targetHeight", &vpPandaPaperSceneParams::targetHeight)
      .def_readwrite("targetTilt", &vpPandaPaperSceneParams::targetTilt)
      .def_readwrite("desiredDistance", &vpPandaPaperSceneParams::desiredDistance)
      .def_readwrite("initialDistance", &vpPandaPaperSceneParams::initialDistance)
      .def_readwrite("initialRx", &vpPandaPaperSceneParams::initialRx)
      .def_readwrite("initialRz", &vpPandaPaperSceneParams::initialRz)
      .def_readwrite("q0", &vpPandaPaperSceneParams::q0);
  py::class_<vpPandaPaperScene> scene(m, "PandaPaperScene",
                                      "The set-up of Section IV on the simulated Panda: the array mount, the tilted "
                                      "board, the desired and initial poses.");
  py::enum_<vpPandaPaperScene::Mount>(scene, "Mount", "Where setUp() mounts the array.")
      .value("EndEffector", vpPandaPaperScene::Mount::EndEffector, "as F_E (set_flMe): the case study's mount")
      .value("Tool", vpPandaPaperScene::Mount::Tool, "as the tool frame (set_eMc), F_E the flange: vpRobotFranka's");
  scene
      .def(py::init<const vpPandaPaperSceneParams &>(), "params"_a = vpPandaPaperSceneParams())
      .def("getParams", &vpPandaPaperScene::getParams)
      .def("get_flMe", [](const vpPandaPaperScene &s) { return toNumpy(s.get_flMe()); })
      .def("getBoard", &vpPandaPaperScene::getBoard)
      .def("get_fMe_desired", [](const vpPandaPaperScene &s) { return toNumpy(s.get_fMe_desired()); })
      .def("get_fMe_initial", [](const vpPandaPaperScene &s) { return toNumpy(s.get_fMe_initial()); })
      .def("getQ0", [](const vpPandaPaperScene &s) { return toNumpy(s.getQ0()); })
      .def(
          "initialJoints",
          [](const vpPandaPaperScene &s, const vpPandaModel &model) -> py::object {
            vpColVector q;
            if (!s.initialJoints(model, q)) return py::none();
            return toNumpy(q);
          },
          "model"_a, "joints of the initial pose (inverse kinematics from q0), or None")
      .def("setUp", &vpPandaPaperScene::setUp, "robot"_a, "mount"_a = vpPandaPaperScene::Mount::EndEffector,
           "Mounts the array (as F_E, or as the tool frame), places the board and the arm at the initial joints.");

  // ---- vpSimProximitySensors ----
  bindScan(m);
  py::class_<vpSimProximitySensorsParams>(m, "SimProximitySensorsParams", "Sensor model settings.")
      .def(py::init<>())
      .def_readwrite("maxRange", &vpSimProximitySensorsParams::maxRange, "m")
      .def_readwrite("noiseAmplitude", &vpSimProximitySensorsParams::noiseAmplitude, "a (m): U[-a, a] noise")
      .def_readwrite("seed", &vpSimProximitySensorsParams::seed)
      .def_readwrite("samplingPeriod", &vpSimProximitySensorsParams::samplingPeriod, "s; 0 = every update()")
      .def_readwrite("latency", &vpSimProximitySensorsParams::latency, "s")
      .def_readwrite("searchLength", &vpSimProximitySensorsParams::searchLength, "m, > maxRange")
      .def_readwrite("mount", &vpSimProximitySensorsParams::mount, "the frame the array's sensors are given in");
  py::class_<vpSimProximitySensors>(m, "SimProximitySensors",
                                    "The true array simulated by one closest-hit ray per sensor from S_i along n_Si.")
      .def(py::init<const vpProximityArray &, const vpSimProximitySensorsParams &>(), "trueArray"_a,
           "params"_a = vpSimProximitySensorsParams())
      .def("size", &vpSimProximitySensors::size)
      .def("getParams", &vpSimProximitySensors::getParams)
      .def("update", &vpSimProximitySensors::update, "platform"_a, "Takes a sample if one is due.")
      .def("output", &vpSimProximitySensors::output, "t"_a, py::return_value_policy::copy,
           "The newest sample at least latency old at time t, or None.")
      .def("read", &vpSimProximitySensors::read, "platform"_a, py::return_value_policy::copy,
           "update(platform) then output(platform.getTime()).")
      .def("sampleNow", &vpSimProximitySensors::sampleNow, "platform"_a,
           "A noise-free immediate sample (queue and noise generator untouched).")
      .def("reset", &vpSimProximitySensors::reset)
      .def("fillSnapshot", &vpSimProximitySensors::fillSnapshot, "snapshot"_a);

  bindRenderer(m);
}
}  // namespace vpPy
