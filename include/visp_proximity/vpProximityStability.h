// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpProximityStability.h
  \brief Stability analysis of the closed loop (Thomas & Chaumette, RA-L 2023, section III,
  eq. (14)-(18), (28)-(39)).
*/
#pragma once

#include <array>
#include <complex>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityTypes.h>
#include <visp_proximity/vpServoProximity.h>

/*! One model of the task: an array (extrinsics, C), the readings and the unit normal in F_E.
    The true model uses the true extrinsics, noise-free readings and the true normal; the
    estimated model the estimated extrinsics, the measured readings and the estimated normal.
    The model holds the array by value: copies of a vpProximityArray share its immutable
    description, so the model never refers to an array that no longer exists. */
struct vpProximityModel {
  vpProximityArray array;  //!< the sensors (extrinsics) and C
  vpColVector delta;       //!< the N readings (m)
  vpColVector eN_T;        //!< the unit normal of the plane in F_E, toward the sensors
};

struct vpProximityStabilityWorkspace;

/*! Result of the analysis of one closed-loop matrix M. */
struct vpStabilityResult {
  vpMatrix M;          //!< closed-loop matrix (3x3)
  vpMatrix Msym;       //!< (M + M^T)/2
  double lambdaMin{};  //!< minimal eigenvalue of Msym, eq. (16)
  vpColVector O;       //!< Gershgorin centres, eq. (17)
  vpColVector rho;     //!< Gershgorin radii, eq. (17)
  double criterion{};  //!< min(O_i - rho_i), eq. (18); > 0 is sufficient for M > 0
  /*! The eigenvalues of M, by increasing real part (a complex pair: negative imaginary part
      first). At the desired pose, e' = -lambda M e is locally exponentially stable iff all have
      Re > 0; the error then decays at the rate lambda * minReEig. */
  std::array<std::complex<double>, 3> eigenvalues{};
  double minReEig{};  //!< min_i Re(eigenvalue_i of M)
};

/*!
  \class vpProximityStability
  \brief Closed-loop matrices and their Gershgorin analysis. All functions throw
  vpProximityException on degenerate models (as vpServoProximity).

  The closed loop is \f$\dot{\mathbf{e}} = -\lambda \mathbf{M} \mathbf{e}\f$ with
  \f[ \mathbf{M}_p = \mathbf{L}_e \widehat{\mathbf{P}} \widehat{\mathbf{L}}_e^{-} \ \text{(classical, eq. (28))},
      \qquad \mathbf{M}_n = \mathbf{L}_e \widehat{\mathbf{L}}_e^{-} \ \text{(new, eq. (29))}, \f]
  \f$\mathbf{L}_e\f$ the true interaction matrix and the hats the estimated model. It is stable
  when the symmetric part \f$\mathbf{M}_s = (\mathbf{M} + \mathbf{M}^\top)/2\f$ is positive
  definite (eq. (16)), which Gershgorin's theorem guarantees when
  \f[ \min_i \left( O_i - \rho_i \right) > 0, \qquad O_i = (\mathbf{M}_s)_{ii}, \quad
      \rho_i = \sum_{j \neq i} |(\mathbf{M}_s)_{ij}| \qquad \text{(eq. (17)-(18))}. \f]
*/
class vpProximityStability
{
public:
  /*! Outcome of evaluate(). */
  enum Status {
    OK,                        //!< M, the Gershgorin analysis, lambda_m and the spectrum of M written
    TRUE_SINGULAR,             //!< true L_e singular: |l| of eq. (21) below kMinRelativeL * l_scale (lTrue, lTrueScale)
    ESTIMATED_SINGULAR,        //!< estimated L^_e singular (eq. (21), lEst)
    TRUE_NOT_FACING,           //!< a true sensor axis does not face the true plane (badSensor)
    ESTIMATED_NOT_FACING,      //!< an estimated sensor axis does not face the estimated plane (badSensor)
    TRUE_INVALID_NORMAL,       //!< n_T not finite or not unit (kNormalUnitTolerance)
    ESTIMATED_INVALID_NORMAL,  //!< n^_T not finite or not unit
    NON_FINITE,                //!< a reading (badSensor) or an entry of M is not finite (or, never seen, the
                               //!< eigenvalue iteration did not converge: spectrum NaN)
    BAD_DIMENSION              //!< readings not of size N, normals not of size 3
  };
  /*! A description of \p s for messages and logs: "ok" for OK, otherwise a lower-case sentence
      naming what failed (e.g. TRUE_SINGULAR: "true interaction matrix singular (|l| of eq. (21)
      below kMinRelativeL * l_scale)"); "unknown status" for a value outside the enum. */
  static const char *toString(Status s);

  /*! The closed loop of the law in use at one instant, without heap allocation and without
      throwing: M = L_e(true) L^^, L^^ the inverse the law used (eq. (14); eq. (28) for L^+^ =
      P^ L^-^, eq. (29) for L^-^), then the Gershgorin analysis of its symmetric part (eq. (16)-(18)).
      \param trueArray, deltaTrue, nTrue  the true model: true extrinsics, noise-free readings (N),
      true unit normal in F_E (toward the sensors);
      \param inverseUsed the 6x3 inverse the law used at this step (vpServoProximity::inverse(), or
      getCartesianInverse() after a joint-space step), so that the law's work is not redone;
      \param ws the workspace written (no allocation once it exists).
      Fills \p ws (trueReduced, Ltrue, lTrue, lTrueScale, M, analysis, spectrum; badSensor on a
      sensor fault) and returns its status (also ws.status). The operations are those of the
      runner's criterion: reduce (eq. (8)/(11)), the eq. (21) test, L_e (eq. (7)/(10)),
      M = L_e inverseUsed, gershgorin, and the eigenvalues of M (Eigen's fixed-size EigenSolver,
      eigenvalues only). */
  static Status evaluate(const vpProximityArray &trueArray, const vpColVector &deltaTrue, const vpColVector &nTrue,
                         const vpProximity::Mat63 &inverseUsed, vpProximityStabilityWorkspace &ws);
  /*! Same with the inverse of the task \p task's last Cartesian step (task.inverse()). */
  static Status evaluate(const vpProximityArray &trueArray, const vpColVector &deltaTrue, const vpColVector &nTrue,
                         const vpServoProximity &task, vpProximityStabilityWorkspace &ws);
  /*! Same, computing the estimated inverse: the estimated model (\p estArray, readings \p deltaEst,
      normal \p nHatEst) gives L^-^ and L^+^ (eq. (19)-(21)) with the operations of
      vpServoProximity's control step (the same bits as its inverse() at CURRENT), and \p law
      selects the one in M. Also fills ws.estReduced, ws.Lminus, ws.Lplus, ws.lEst. */
  static Status evaluate(const vpProximityArray &trueArray, const vpProximityArray &estArray,
                         const vpColVector &deltaTrue, const vpColVector &nTrue, const vpColVector &deltaEst,
                         const vpColVector &nHatEst, vpServoProximity::vpControlLaw law,
                         vpProximityStabilityWorkspace &ws);

  /*! M_p = L P^ L^-^ (eq. (28)): classical law, L^+^ = P^ L^-^. */
  static vpMatrix closedLoopClassical(const vpProximityModel &trueModel, const vpProximityModel &estimated);
  /*! M_n = L L^-^ (eq. (29)): new law. */
  static vpMatrix closedLoopNew(const vpProximityModel &trueModel, const vpProximityModel &estimated);
  /*! Symmetric part, lambda_m (eq. (16)), O_i, rho_i (eq. (17)), min(O_i - rho_i) (eq. (18)), and
      the eigenvalues of M with their minimal real part. */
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

/*!
  \brief The data of vpProximityStability::evaluate (the arrays are the model): every quantity of
  one evaluation, fixed size, reused from step to step without heap allocation.

  \code
  vpProximityStabilityWorkspace ws;                       // once
  task.computeControlLaw(delta, nhat_T, v);                // the law on the estimated model
  if (vpProximityStability::evaluate(trueArray, deltaTrue, n_T, task, ws) == vpProximityStability::OK)
    log(ws.criterion(), ws.lambdaMin(), ws.minReEig());    // eq. (18), eq. (16), spectrum of M
  \endcode
*/
struct vpProximityStabilityWorkspace {
  vpProximityStability::Status status{vpProximityStability::BAD_DIMENSION};  //!< of the last evaluate()
  vpProximity::Reduced trueReduced;                               //!< true beta_i, m_beta_i, n_T (eq. (8)/(11))
  vpProximity::Mat36 Ltrue{vpProximity::Mat36::Zero()};           //!< true L_e (eq. (7)/(10))
  double lTrue{0.0};                                              //!< l of the true model (eq. (20))
  double lTrueScale{0.0};                                         //!< its scale l_scale (see kMinRelativeL)
  vpProximity::Reduced estReduced;                                //!< estimated model (full evaluate only)
  vpProximity::Mat63 Lminus{vpProximity::Mat63::Zero()};          //!< L^-^ (eq. (20), full evaluate only)
  vpProximity::Mat63 Lplus{vpProximity::Mat63::Zero()};           //!< L^+^ = P^ L^-^ (eq. (19), full evaluate only)
  double lEst{0.0};                                               //!< l^ (eq. (20), full evaluate only)
  vpProximity::Mat3 M{vpProximity::Mat3::Zero()};                 //!< closed-loop matrix (eq. (14), (28)/(29))
  vpProximity::Gershgorin analysis;                               //!< Msym, O_i, rho_i, criterion, lambda_m (eq. (16)-(18))
  vpProximity::Spectrum spectrum;                                 //!< eigenvalues of M (sorted) and min Re
  int badSensor{-1};                                              //!< sensor at fault (0-based), -1 if none

  double criterion() const { return analysis.criterion; }  //!< min(O_i - rho_i), eq. (18)
  double lambdaMin() const { return analysis.lambdaMin; }  //!< minimal eigenvalue of Msym, eq. (16)
  double minReEig() const { return spectrum.minRe; }       //!< min Re(eigenvalue of M): > 0 at the goal iff locally stable
  /*! The eigenvalues of M, by increasing real part (a complex pair: negative imaginary part first). */
  const std::array<std::complex<double>, 3> &eigenvalues() const { return spectrum.eigenvalues; }
};
