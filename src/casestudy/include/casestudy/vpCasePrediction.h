// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCasePrediction.h
  \brief The stability criterion predicted without simulation (Thomas & Chaumette, RA-L 2023,
  Section III): min(O_i - rho_i) of eq. (18), lambda_m of eq. (16) and the minimal real part of
  the eigenvalues of the closed-loop matrix M = L_e(true) times the inverse the law uses
  (eq. (28) classical, eq. (29) new), at the initial and at the desired pose of a configuration. Shared by vpprox_stability_map and vpprox_sweep.

  \code
  const vpCasePrediction p = vpPredictCase(cfg, 4, "minimal", vpCaseLaw::classical);
  if (p.stable()) { ... }   // criterion > 0 at both poses: M > 0 by Gershgorin (eq. 16-18)
  \endcode
*/
#pragma once

#include <optional>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityStability.h>

#include <casestudy/vpCaseConfig.h>

/*! The two poses of a case where the criterion is predicted. */
enum class vpCasePose { initial, desired };

/*! The target plane in F_E at \p pose of \p cfg, from the configuration's keys (the same frames
    as vpCaseScene): desired: y_E = -desired.distance_m, n_T = (0, 1, 0); initial: the desired
    pose moved back to initial.distance_m and turned by R = Rxyz(rx_deg, 0, rz_deg), so
    n_T = R^T (0, 1, 0) and the plane's distance is initial.distance_m. */
vpPlane vpCasePosePlane(const vpCaseConfig &cfg, vpCasePose pose);

/*! Analysis (eq. (16)-(18)) of M = L_e(trueArray, delta, n_T) times the inverse of \p law built on
    (estArray, deltaEst, nHat): M_p = L P^ L^-^ (eq. (28)) for the classical law, M_n = L L^-^
    (eq. (29)) for the new one. delta = trueArray.measure(ePlane) are the noise-free readings,
    n_T the unit normal of \p ePlane (F_E, toward the sensors); \p deltaEst the readings the
    estimated model uses (nullptr: delta); \p nHat the estimated unit normal in F_E.
    \return nullopt when a model is degenerate (a sensor not facing the plane, l of eq. (21) ~ 0:
    vpProximityException); \p why then says why. */
std::optional<vpStabilityResult> vpPredictStability(const vpProximityArray &trueArray, const vpProximityArray &estArray,
                                                    const vpPlane &ePlane, const vpColVector &nHat, vpCaseLaw law,
                                                    const vpColVector *deltaEst = nullptr, std::string *why = nullptr);

/*! The prediction of one case, array and law at the initial and at the desired pose. */
struct vpCasePrediction {
  std::optional<double> criterionInitial, criterionDesired;  //!< min(O_i - rho_i), eq. (18)
  std::optional<double> lambdaMinInitial, lambdaMinDesired;  //!< lambda_m, eq. (16)
  /*! min Re(eigenvalue of M): at the desired pose, > 0 iff the loop is locally exponentially
      stable there, with the rate lambda * minReEigDesired. */
  std::optional<double> minReEigInitial, minReEigDesired;
  std::string message;  //!< why a value is missing (empty when both are there)
  /*! Predicted stable: the criterion is > 0 at both poses. */
  bool stable() const { return criterionInitial && criterionDesired && *criterionInitial > 0 && *criterionDesired > 0; }
};

/*! The criterion at the initial and desired poses (vpCasePosePlane) of case \p caseId, array
    \p arrayName, law \p law of \p cfg: true extrinsics and noise-free readings for L_e(true); the
    case's estimated extrinsics (Tables II, III) and its estimated normal for the inverse, n^_T
    from vpCaseNormalEstimate under the case's normal_estimate (at a pose: the true normal there,
    that pose as fMe, the noise-free readings there as the measured ones), and the readings the
    law uses for L_e: the noise-free ones (control.interaction current) or delta* (desired).
    \throw vpConfigError for an unknown case or array. */
vpCasePrediction vpPredictCase(const vpCaseConfig &cfg, int caseId, const std::string &arrayName, vpCaseLaw law);

class vpCaseSetup;
/*! The same prediction on the arrays and frames of \p setup (its case, array and law): what a run
    of that set-up is built on, not rebuilt. */
vpCasePrediction vpPredictCase(const vpCaseSetup &setup);
