/*!
  \file vpProximityStability.h
  \brief Stability analysis of the closed loop (Thomas & Chaumette, RA-L 2023, section III,
  eq. (14)-(18), (28)-(39)).
*/
#pragma once

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <visp_proximity/vpProximityArray.h>

/*! One model of the task: an array (extrinsics, C), the readings and the unit normal in F_E.
    The true model uses the true extrinsics, noise-free readings and the true normal; the
    estimated model the estimated extrinsics, the measured readings and the estimated normal. */
struct vpProximityModel {
  const vpProximityArray &array;
  vpColVector delta;
  vpColVector eN_T;
};

/*! Result of the analysis of one closed-loop matrix M. */
struct vpStabilityResult {
  vpMatrix M;          //!< closed-loop matrix (3x3)
  vpMatrix Msym;       //!< (M + M^T)/2
  double lambdaMin{};  //!< minimal eigenvalue of Msym, eq. (16)
  vpColVector O;       //!< Gershgorin centres, eq. (17)
  vpColVector rho;     //!< Gershgorin radii, eq. (17)
  double criterion{};  //!< min(O_i - rho_i), eq. (18); > 0 is sufficient for M > 0
};

/*!
  \class vpProximityStability
  \brief Closed-loop matrices and their Gershgorin analysis. All functions throw
  vpProximityException on degenerate models (as vpServoProximity).
*/
class vpProximityStability
{
public:
  /*! M_p = L P^ L^-^ (eq. (28)): classical law, L^+^ = P^ L^-^. */
  static vpMatrix closedLoopClassical(const vpProximityModel &trueModel, const vpProximityModel &estimated);
  /*! M_n = L L^-^ (eq. (29)): new law. */
  static vpMatrix closedLoopNew(const vpProximityModel &trueModel, const vpProximityModel &estimated);
  /*! Symmetric part, lambda_m (eq. (16)), O_i, rho_i (eq. (17)), min(O_i - rho_i) (eq. (18)). */
  static vpStabilityResult analyse(const vpMatrix &M);

  /*! Closed-form decomposition M_p = A_p + B_p, eq. (30)-(32) (entries as derived in eq. (40)). */
  static void decomposeClassical(const vpProximityModel &trueModel, const vpProximityModel &estimated,
                                 vpMatrix &A_p, vpMatrix &B_p);
  /*! Closed-form M_n = A_n, eq. (35)-(36). */
  static vpMatrix decomposeNew(const vpProximityModel &trueModel, const vpProximityModel &estimated);
  /*! Closed-form Gershgorin intervals of eq. (33)-(34) (classical) from A_p, B_p terms. */
  static vpStabilityResult gershgorinClassical(const vpProximityModel &trueModel, const vpProximityModel &estimated);
  /*! Closed-form criterion of eq. (37)-(38) (new law). */
  static vpStabilityResult gershgorinNew(const vpProximityModel &trueModel, const vpProximityModel &estimated);
};
