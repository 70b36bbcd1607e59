// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpPandaModel.h
  \brief Immutable model of the Franka Emika Panda (kinematics, limits, dynamics, capsules),
  loaded from a data file (data/panda.yaml).
*/
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>

/*! The data directory the visp_proximity::sim target passes to its users' compilation (installed
    package: \<prefix\>/share/visp_proximity/data; build tree: the source data/). Empty when compiled
    without that target: vpPandaModel::defaultModelFile() then searches its built-in places. */
#ifdef VISP_PROXIMITY_PACKAGE_DATA_DIR
#define VPPROX_PACKAGE_DATA_DIR_HINT VISP_PROXIMITY_PACKAGE_DATA_DIR
#else
#define VPPROX_PACKAGE_DATA_DIR_HINT ""
#endif

/*! One row of the modified (Craig) DH table: link transform Rx(alpha) Tx(a) Rz(q) Tz(d). */
struct vpPandaDH {
  double a{0.0};      //!< m
  double d{0.0};      //!< m
  double alpha{0.0};  //!< rad
};

/*! Inertial parameters of one link, in its DH frame. */
struct vpPandaLinkInertia {
  double mass{0.0};                 //!< kg, > 0
  std::array<double, 3> com{};      //!< centre of mass in the DH link frame (m)
  std::array<double, 6> inertia{};  //!< tensor about the COM, link-frame axes: Ixx Iyy Izz Ixy Ixz Iyz (kg m^2)
};

/*! A collision capsule: segment of length \c length centred at \c center along unit \c axis
    (link frame), swept by a sphere of radius \c radius. */
struct vpPandaCapsule {
  int link{0};                          //!< 0 = base, 1..7 = links
  std::array<double, 3> center{};       //!< m, link frame
  std::array<double, 3> axis{0, 0, 1};  //!< unit, link frame
  double radius{0.0};                   //!< m
  double length{0.0};                   //!< m, distance between the sphere centres
};

/*! The raw content of the data file (model/data split: vpPandaModel validates and freezes it). */
struct vpPandaModelData {
  std::string name;                    //!< the model's name in the file
  std::array<vpPandaDH, 7> dh{};       //!< modified DH rows of joints 1..7
  vpPandaDH flange{};                  //!< fixed transform joint 7 -> flange (Rz(0))
  std::array<double, 7> qMin{};        //!< rad
  std::array<double, 7> qMax{};        //!< rad
  std::array<double, 7> qdotMax{};     //!< rad/s
  std::array<double, 7> qddotMax{};    //!< rad/s^2 (used to brake before the joint limits)
  std::array<double, 7> tauMax{};      //!< Nm
  double vMax{0.0};                    //!< Cartesian translation limit (m/s)
  double wMax{0.0};                    //!< Cartesian rotation limit (rad/s)
  std::array<vpPandaLinkInertia, 7> links{};  //!< inertial parameters of links 1..7
  std::vector<vpPandaCapsule> capsules;       //!< collision capsules of the base and the links
};

/*! Poses of all frames in the base frame F_0, allocation-free form used every physics step:
    index 0 = base (identity), 1..7 = DH frames of links 1..7, 8 = flange. */
struct vpPandaPoses {
  std::array<Eigen::Matrix3d, 9> R;  //!< rotation of each frame in F_0
  std::array<Eigen::Vector3d, 9> t;  //!< origin of each frame in F_0 (m)
};

/*!
  \class vpPandaModel
  \brief Immutable, validated Panda model with forward kinematics and geometric Jacobians.

  Frames: F_0 the base, F_i (i = 1..7) the modified-DH link frames ({}^{i-1}M_i = Rx(alpha_i)
  Tx(a_i) Rz(q_i) Tz(d_i)), F_fl the flange (F_7 then Tz(0.107)). Joint i turns about z of F_i.

  Jacobians use ViSP's convention for twists (v, omega): v is the velocity of the origin of the
  frame, and both vectors are expressed either in F_0 (fJ) or in the frame itself (eJe).

  \code
  const vpPandaModel panda = vpPandaModel::loadDefault();   // the package's data/panda.yaml
  vpColVector q = panda.getQNeutral();
  vpHomogeneousMatrix fMfl = panda.get_fMflange(q);
  vpMatrix fJfl = panda.get_fJflange(q);   // 6x7
  \endcode
*/
class vpPandaModel
{
public:
  static constexpr unsigned int kDof = 7;  //!< number of joints

  /*! Validates \p data. \throw vpSimException::badParameter naming the key and value when a value
      is not finite, q_min >= q_max, a limit or mass is not positive, an inertia is not positive
      definite or violates the triangle inequality, a capsule axis is not unit. */
  explicit vpPandaModel(const vpPandaModelData &data);

  /*! Loads a YAML file (format of data/panda.yaml). \throw vpSimException::badModelFile naming
      the file and the key on a missing file, key or bad value. */
  static vpPandaModel load(const std::string &yamlFile);

  /*! The package's own model: load(defaultModelFile(packageDataDir)). \p packageDataDir defaults
      to the data directory that the visp_proximity::sim target gives its users (no macro to
      write): the installed \<prefix\>/share/visp_proximity/data for a find_package(visp_proximity)
      user, the source tree's data/ for a target of this project's build tree.
      \throw vpSimException::badModelFile when no panda.yaml is found (naming every place tried). */
  static vpPandaModel loadDefault(const std::string &packageDataDir = VPPROX_PACKAGE_DATA_DIR_HINT);
  /*! Where loadDefault() reads panda.yaml, the first existing of: $VISP_PROXIMITY_DATA_DIR/panda.yaml
      (environment, when set), \p packageDataDir/panda.yaml (when not empty), the data directory
      of the configured install prefix, the source tree's data/ this library was built from.
      \throw vpSimException::badModelFile when none exists. */
  static std::string defaultModelFile(const std::string &packageDataDir = VPPROX_PACKAGE_DATA_DIR_HINT);

  const vpPandaModelData &data() const { return m_data; }  //!< the validated parameters
  vpColVector getQMin() const;      //!< rad, 7
  vpColVector getQMax() const;      //!< rad, 7
  vpColVector getQdotMax() const;   //!< rad/s, 7
  vpColVector getTauMax() const;    //!< Nm, 7
  /*! A comfortable configuration inside the limits, (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4). */
  static vpColVector getQNeutral();

  /*! \throw vpSimException::badDimension / badParameter when \p q is not a finite 7-vector. */
  static void checkJoints(const vpColVector &q, const char *what = "q");
  /*! True when q_min <= q <= q_max for every joint. */
  bool withinLimits(const vpColVector &q) const;

  /*! Flange pose in F_0. \throw as checkJoints. */
  vpHomogeneousMatrix get_fMflange(const vpColVector &q) const;
  /*! Poses of F_0, F_1..F_7 and the flange in F_0 (9 matrices). */
  std::vector<vpHomogeneousMatrix> getLinkPoses(const vpColVector &q) const;
  /*! 6x7 geometric Jacobian of the flange, twist of the flange origin in F_0. */
  vpMatrix get_fJflange(const vpColVector &q) const;
  /*! 6x7 geometric Jacobian of F_E, rigidly attached to the flange by \p flMe: the twist
      (velocity of the origin of F_E, angular velocity), both in F_0. */
  vpMatrix get_fJe(const vpColVector &q, const vpHomogeneousMatrix &flMe) const;
  /*! Same twist expressed in F_E: eJe = [eR0 0; 0 eR0] fJe. */
  vpMatrix get_eJe(const vpColVector &q, const vpHomogeneousMatrix &flMe) const;

  /*! Inverse kinematics of F_E (rigidly attached to the flange by \p flMe) to the pose
      \p fMe_target (F_0), from \p seed (7, rad): at most 500 iterations of damped least squares
      dq = fJe^T (fJe fJe^T + 1e-6 I)^-1 err, err = (position error of the origin of F_E, theta u of
      fRe* fRe^T) in F_0, each iterate clamped to the joint limits. \return true when |err| < 1e-10
      (m, rad, as one 6-vector) is reached with \p q within the limits; \p q holds the last iterate
      either way. \throw vpSimException as checkJoints on a bad seed. */
  bool inverseKinematics(const vpHomogeneousMatrix &flMe, const vpHomogeneousMatrix &fMe_target, const vpColVector &seed,
                         vpColVector &q) const;

  /*! Allocation-free kernel: all poses for \p q (7 doubles). */
  void computePoses(const double *q, vpPandaPoses &poses) const;
  /*! Allocation-free kernel: 6x7 Jacobian (v of point \p fP, omega), in F_0, from \p poses. */
  static void computeJacobian(const vpPandaPoses &poses, const Eigen::Vector3d &fP,
                              Eigen::Matrix<double, 6, 7> &fJ);

private:
  vpPandaModelData m_data;
  std::array<double, 8> m_ca{};  // cos(alpha), 7 joints + flange
  std::array<double, 8> m_sa{};  // sin(alpha)
};
