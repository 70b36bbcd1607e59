// SPDX-License-Identifier: GPL-2.0-or-later
// Stability analysis, Thomas & Chaumette RA-L 2023 section III, eq. (14)-(18), (28)-(40).
//
// Notation: true model (beta_i, m_i = m_beta_i, n = n_T), estimated model (b_i = beta^_i,
// h_i = m^_beta_i, nh = n^_T), lh = l^ of eq. (20) computed with the estimated model. Indices are
// circular on {0,1,2}: i+ = i+1, i- = i-1; for i != j, k is the third index and
// gamma = 1 iff j = i+ (i.e. (i,j,k) = (1,2,3), (2,3,1), (3,1,2)), 0 otherwise.
//
// Every closed form below was derived from the direct product (row i of L) * (column j of
// P^ L^-^) [or of L^-^]; it is tested against that product in testProximityStability.cpp.
// Differences with the printed paper (all checked numerically there):
//  - eq. (40), last lines: the first term shows beta^_{j+}; the derivation gives the TRUE beta_i
//    ((n.nh) nh.(beta_i h_{j+} x h_{j-})), as in p_l_i of eq. (31).
//  - eq. (32): p_b_ij is printed with eps*_i; the product gives eps*_j (the column index), which is
//    also what eq. (34) uses (eps*_j m_i + eps*_i m_j).
//  - eq. (36): n_l_i is printed with beta^_i in its first term; the product gives the TRUE beta_i:
//    n_l_i = n.(beta_i h_{i+} x h_{i-} + b_{i+} h_{i-} x m_i + b_{i-} m_i x h_{i+}).
//  - eq. (36): n_l is printed as sum_i nh.(b_i h_i x h_{i+}); the product (and eq. (20), (31), (39))
//    gives l^ = sum_i nh.(b_{i-} h_i x h_{i+}).
//  - eq. (38): the printed bracket multiplies both terms by beta^_k; the product gives
//    n_a_ij + n_a_ji = (-1)^gamma / l^ (b_k n.(epsx_i - epsx_j) + n.(h_k x (eps-_i - eps-_j))).
//  - the off-diagonal (-1)^gamma forms of eq. (31), (34) and (36) agree with the product with the
//    gamma convention above (gamma = 1 for j = i+).
#include <visp_proximity/vpProximityStability.h>

#include <cmath>
#include <sstream>

#include <visp_proximity/vpProximityException.h>
#include "vpProximityKernel.h"

#include "vpProximityErrors.h"

namespace K = vpProximityKernel;

namespace
{
using K::next;
using K::prev;
inline int third(int i, int j) { return 3 - i - j; }
inline double sgn(int i, int j) { return (j == next(i)) ? -1.0 : 1.0; }  // (-1)^gamma

K::Reduced reduceModel(const vpProximityModel &m, const char *where)
{
  const K::Geometry &g = m.array.geometry();
  if (m.delta.size() != static_cast<unsigned int>(g.n) || m.eN_T.size() != 3) {
    std::ostringstream os;
    os << where << ": delta has " << m.delta.size() << " entries (must be N = " << g.n << "), n_T has "
       << m.eN_T.size() << " (must be 3)";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  const K::Vec3 n(m.eN_T[0], m.eN_T[1], m.eN_T[2]);
  K::Reduced r;
  int bad = -1;
  const K::Status st = K::reduce(g, m.delta.data, n, r, &bad);
  vpproxdetail::throwIfError(st, where, g, n, bad, m.delta.data);
  return r;
}

double estimatedL(const K::Reduced &est, const char *where, const K::Geometry &g)
{
  double scale = 0.0;
  const double l = K::lValue(est, &scale);
  if (!K::lIsRegular(l, scale))
    vpproxdetail::throwIfError(K::Status::Singular, where, g, est.n_T, -1, nullptr, l, scale);
  return l;
}

vpMatrix toVp(const K::Mat3 &m)
{
  vpMatrix out(3, 3);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      out[i][j] = m(i, j);
  return out;
}

K::Mat3 toK(const vpMatrix &m)
{
  if (m.getRows() != 3 || m.getCols() != 3) {
    std::ostringstream os;
    os << "vpProximityStability::analyse: M must be 3x3, got " << m.getRows() << "x" << m.getCols();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  K::Mat3 out;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      out(i, j) = m[i][j];
  return out;
}

vpStabilityResult fromKernel(const K::Mat3 &M, const K::Gershgorin &g)
{
  vpStabilityResult r;
  r.M = toVp(M);
  r.Msym = toVp(g.Msym);
  r.lambdaMin = g.lambdaMin;
  r.O.resize(3);
  r.rho.resize(3);
  for (unsigned int i = 0; i < 3; ++i) {
    r.O[i] = g.O(i);
    r.rho[i] = g.rho(i);
  }
  r.criterion = g.criterion;
  K::Spectrum sp;
  K::spectrum(M, sp);  // M finite here (analyse() checks it; the closed forms of finite models)
  r.eigenvalues = sp.eigenvalues;
  r.minReEig = sp.minRe;
  return r;
}

// The error vectors of eq. (31), (32), (36) for i = 0..2.
struct ErrorTerms {
  K::Vec3 epsX[3];     //!< eps^x_i = m_i x h_i
  K::Vec3 epsP[3];     //!< eps'_i = (n.nh) nh x beta_i h_i - n x b_i m_i
  K::Vec3 epsM[3];     //!< eps^-_i = b_i m_i - beta_i h_i
  double epsStar[3];   //!< eps*_j = nh.(b_{j+} h_{j-} - b_{j-} h_{j+})
  K::Vec3 epsN;        //!< eps^x_nT = n x nh
};

ErrorTerms errorTerms(const K::Reduced &t, const K::Reduced &e)
{
  ErrorTerms E;
  const K::Vec3 &n = t.n_T, &nh = e.n_T;
  const double nn = n.dot(nh);
  for (int i = 0; i < 3; ++i) {
    const K::Vec3 m = t.m_beta.col(i), h = e.m_beta.col(i);
    E.epsX[i] = m.cross(h);
    E.epsP[i] = nn * nh.cross(t.beta(i) * h) - n.cross(e.beta(i) * m);
    E.epsM[i] = e.beta(i) * m - t.beta(i) * h;
    E.epsStar[i] = nh.dot(e.beta(next(i)) * e.m_beta.col(prev(i)) - e.beta(prev(i)) * e.m_beta.col(next(i)));
  }
  E.epsN = n.cross(nh);
  return E;
}

// eq. (30)-(32) with the corrections listed at the top of this file.
void decomposeClassicalK(const K::Reduced &t, const K::Reduced &e, double lh, K::Mat3 &A, K::Mat3 &B)
{
  const ErrorTerms E = errorTerms(t, e);
  const K::Vec3 &n = t.n_T, &nh = e.n_T;
  const double nn = n.dot(nh);
  for (int i = 0; i < 3; ++i) {
    const K::Vec3 m = t.m_beta.col(i);
    const int ip = next(i), im = prev(i);
    for (int j = 0; j < 3; ++j) {
      if (i == j) {
        // p_l_i of eq. (31)
        const double pli = nn * nh.dot(t.beta(i) * e.m_beta.col(ip).cross(e.m_beta.col(im))) +
                           n.dot(e.beta(ip) * e.m_beta.col(im).cross(m) + e.beta(im) * m.cross(e.m_beta.col(ip)));
        A(i, i) = pli / lh;
      } else {
        const int k = third(i, j);
        A(i, j) = sgn(i, j) * (e.m_beta.col(k).dot(E.epsP[i]) + e.beta(k) * n.dot(E.epsX[i])) / lh;
      }
      B(i, j) = -E.epsN.dot(m) * E.epsStar[j] / lh;  // eq. (32), eps*_j (printed eps*_i)
    }
  }
}

// eq. (35)-(36) with the corrections listed at the top of this file.
void decomposeNewK(const K::Reduced &t, const K::Reduced &e, double lh, K::Mat3 &A)
{
  const ErrorTerms E = errorTerms(t, e);
  const K::Vec3 &n = t.n_T;
  for (int i = 0; i < 3; ++i) {
    const K::Vec3 m = t.m_beta.col(i);
    const int ip = next(i), im = prev(i);
    for (int j = 0; j < 3; ++j) {
      if (i == j) {
        // n_l_i of eq. (36) with the TRUE beta_i in the first term
        const double nli = n.dot(t.beta(i) * e.m_beta.col(ip).cross(e.m_beta.col(im)) +
                                 e.beta(ip) * e.m_beta.col(im).cross(m) + e.beta(im) * m.cross(e.m_beta.col(ip)));
        A(i, i) = nli / lh;
      } else {
        const int k = third(i, j);
        A(i, j) = sgn(i, j) * n.dot(e.m_beta.col(k).cross(E.epsM[i]) + e.beta(k) * E.epsX[i]) / lh;
      }
    }
  }
}

vpStabilityResult withIntervals(const K::Mat3 &M, const K::Vec3 &O, const K::Vec3 &rho)
{
  K::Gershgorin g;
  K::gershgorin(M, g);  // Msym and lambda_m from the matrix itself
  g.O = O;
  g.rho = rho;
  g.criterion = (O - rho).minCoeff();
  return fromKernel(M, g);
}
}  // namespace

namespace
{
// M_p and M_n of eq. (28)-(29) for one pair of models; a degenerate estimated model throws with
// the caller's name.
void closedLoops(const vpProximityModel &trueModel, const vpProximityModel &estimated, const char *caller, K::Mat3 &Mp,
                 K::Mat3 &Mn)
{
  const K::Reduced t = reduceModel(trueModel, "vpProximityStability (true model)");
  const K::Reduced e = reduceModel(estimated, "vpProximityStability (estimated model)");
  if (K::closedLoop(t, e, Mp, Mn) != K::Status::Ok)
    estimatedL(e, (std::string(caller) + " (estimated model)").c_str(), estimated.array.geometry());
}
}  // namespace

vpMatrix vpProximityStability::closedLoopClassical(const vpProximityModel &trueModel,
                                                   const vpProximityModel &estimated)
{
  K::Mat3 Mp, Mn;
  closedLoops(trueModel, estimated, "vpProximityStability::closedLoopClassical", Mp, Mn);
  return toVp(Mp);
}

vpMatrix vpProximityStability::closedLoopNew(const vpProximityModel &trueModel, const vpProximityModel &estimated)
{
  K::Mat3 Mp, Mn;
  closedLoops(trueModel, estimated, "vpProximityStability::closedLoopNew", Mp, Mn);
  return toVp(Mn);
}

vpStabilityResult vpProximityStability::analyse(const vpMatrix &M)
{
  const K::Mat3 Mk = toK(M);
  if (!Mk.allFinite())
    throw vpProximityException(vpProximityException::badParameter,
                               "vpProximityStability::analyse: M has non-finite entries");
  K::Gershgorin g;
  K::gershgorin(Mk, g);
  return fromKernel(Mk, g);
}

void vpProximityStability::decomposeClassical(const vpProximityModel &trueModel, const vpProximityModel &estimated,
                                              vpMatrix &A_p, vpMatrix &B_p)
{
  const char *where = "vpProximityStability::decomposeClassical";
  const K::Reduced t = reduceModel(trueModel, where);
  const K::Reduced e = reduceModel(estimated, where);
  const double lh = estimatedL(e, where, estimated.array.geometry());
  K::Mat3 A, B;
  decomposeClassicalK(t, e, lh, A, B);
  A_p = toVp(A);
  B_p = toVp(B);
}

vpMatrix vpProximityStability::decomposeNew(const vpProximityModel &trueModel, const vpProximityModel &estimated)
{
  const char *where = "vpProximityStability::decomposeNew";
  const K::Reduced t = reduceModel(trueModel, where);
  const K::Reduced e = reduceModel(estimated, where);
  const double lh = estimatedL(e, where, estimated.array.geometry());
  K::Mat3 A;
  decomposeNewK(t, e, lh, A);
  return toVp(A);
}

vpStabilityResult vpProximityStability::gershgorinClassical(const vpProximityModel &trueModel,
                                                            const vpProximityModel &estimated)
{
  const char *where = "vpProximityStability::gershgorinClassical";
  const K::Reduced t = reduceModel(trueModel, where);
  const K::Reduced e = reduceModel(estimated, where);
  const double lh = estimatedL(e, where, estimated.array.geometry());
  K::Mat3 A, B;
  decomposeClassicalK(t, e, lh, A, B);
  const ErrorTerms E = errorTerms(t, e);
  K::Vec3 O, rho;
  for (int i = 0; i < 3; ++i) {
    O(i) = A(i, i) + B(i, i);  // eq. (33)
    rho(i) = 0.0;
    for (int j = 0; j < 3; ++j) {
      if (j == i)
        continue;
      const int k = third(i, j);
      // eq. (34)
      const double aij_aji = sgn(i, j) / lh *
                             (e.beta(k) * t.n_T.dot(E.epsX[i] - E.epsX[j]) + e.m_beta.col(k).dot(E.epsP[i] - E.epsP[j]));
      const double bij_bji =
          -E.epsN.dot(E.epsStar[j] * t.m_beta.col(i) + E.epsStar[i] * t.m_beta.col(j)) / lh;
      rho(i) += std::fabs(0.5 * aij_aji + 0.5 * bij_bji);
    }
  }
  return withIntervals(A + B, O, rho);
}

vpStabilityResult vpProximityStability::gershgorinNew(const vpProximityModel &trueModel,
                                                      const vpProximityModel &estimated)
{
  const char *where = "vpProximityStability::gershgorinNew";
  const K::Reduced t = reduceModel(trueModel, where);
  const K::Reduced e = reduceModel(estimated, where);
  const double lh = estimatedL(e, where, estimated.array.geometry());
  K::Mat3 A;
  decomposeNewK(t, e, lh, A);
  const ErrorTerms E = errorTerms(t, e);
  K::Vec3 O, rho;
  for (int i = 0; i < 3; ++i) {
    O(i) = A(i, i);  // eq. (37)
    rho(i) = 0.0;
    for (int j = 0; j < 3; ++j) {
      if (j == i)
        continue;
      const int k = third(i, j);
      // eq. (38), corrected bracket: beta^_k multiplies only the eps^x term
      const double aij_aji = sgn(i, j) / lh *
                             (e.beta(k) * t.n_T.dot(E.epsX[i] - E.epsX[j]) +
                              t.n_T.dot(e.m_beta.col(k).cross(E.epsM[i] - E.epsM[j])));
      rho(i) += 0.5 * std::fabs(aij_aji);
    }
  }
  return withIntervals(A, O, rho);
}

// ---------------------------------------------------------------- evaluate (no heap, no throw)
const char *vpProximityStability::toString(Status s)
{
  switch (s) {
  case OK:
    return "ok";
  case TRUE_SINGULAR:
    return "true interaction matrix singular (|l| of eq. (21) below kMinRelativeL * l_scale)";
  case ESTIMATED_SINGULAR:
    return "estimated interaction matrix singular (|l^| of eq. (21) below kMinRelativeL * l_scale)";
  case TRUE_NOT_FACING:
    return "a true sensor axis does not face the true plane (n_T . n_Si >= -kMinFacing)";
  case ESTIMATED_NOT_FACING:
    return "an estimated sensor axis does not face the estimated plane (n^_T . n^_Si >= -kMinFacing)";
  case TRUE_INVALID_NORMAL:
    return "true normal n_T not finite or not unit";
  case ESTIMATED_INVALID_NORMAL:
    return "estimated normal n^_T not finite or not unit";
  case NON_FINITE:
    return "a reading or an entry of the closed-loop matrix is not finite";
  case BAD_DIMENSION:
    return "readings must have N entries and normals 3";
  }
  return "unknown status";
}

namespace
{
using S = vpProximityStability::Status;

S statusOf(K::Status st, bool truth)
{
  switch (st) {
  case K::Status::Ok:
    return S::OK;
  case K::Status::BadSize:
    return S::BAD_DIMENSION;
  case K::Status::InvalidNormal:
    return truth ? S::TRUE_INVALID_NORMAL : S::ESTIMATED_INVALID_NORMAL;
  case K::Status::SensorNotFacing:
    return truth ? S::TRUE_NOT_FACING : S::ESTIMATED_NOT_FACING;
  case K::Status::Singular:
    return truth ? S::TRUE_SINGULAR : S::ESTIMATED_SINGULAR;
  case K::Status::NonFinite:
    return S::NON_FINITE;
  }
  return S::NON_FINITE;
}

inline S done(vpProximityStabilityWorkspace &ws, S st)
{
  ws.status = st;
  return st;
}

// The true half: reduce at the noise-free readings and the true normal (eq. (8)/(11)), the eq. (21)
// rank test, L_e (eq. (7)/(10)).
S trueModel(const vpProximityArray &trueArray, const vpColVector &deltaTrue, const vpColVector &nTrue,
            vpProximityStabilityWorkspace &ws)
{
  const K::Geometry &g = trueArray.geometry();
  if (deltaTrue.size() != static_cast<unsigned int>(g.n) || nTrue.size() != 3)
    return S::BAD_DIMENSION;
  const K::Vec3 n(nTrue[0], nTrue[1], nTrue[2]);
  const K::Status st = K::reduce(g, deltaTrue.data, n, ws.trueReduced, &ws.badSensor);
  if (st != K::Status::Ok)
    return statusOf(st, true);
  // reduce() does not test the rank: the true L is singular when |l| of eq. (21) is below the
  // library's relative threshold (the true hit points collinear), as the law tests for L^.
  ws.lTrue = K::lValue(ws.trueReduced, &ws.lTrueScale);
  if (!K::lIsRegular(ws.lTrue, ws.lTrueScale))
    return S::TRUE_SINGULAR;
  K::interaction(ws.trueReduced, ws.Ltrue);
  return S::OK;
}

// M = L_e(true) times the inverse used (eq. (14), (28)-(29)), its Gershgorin analysis (eq. (16)-(18))
// and its eigenvalues (local exponential stability at the goal iff all have Re > 0).
S closeLoop(const K::Mat63 &inverseUsed, vpProximityStabilityWorkspace &ws)
{
  const K::Mat3 M = ws.Ltrue * inverseUsed;
  ws.M = M;
  if (!M.allFinite())
    return S::NON_FINITE;
  K::gershgorin(M, ws.analysis);
  if (!K::spectrum(M, ws.spectrum))
    return S::NON_FINITE;
  return S::OK;
}
}  // namespace

vpProximityStability::Status vpProximityStability::evaluate(const vpProximityArray &trueArray,
                                                            const vpColVector &deltaTrue, const vpColVector &nTrue,
                                                            const vpProximity::Mat63 &inverseUsed,
                                                            vpProximityStabilityWorkspace &ws)
{
  ws.badSensor = -1;
  const S st = trueModel(trueArray, deltaTrue, nTrue, ws);
  if (st != S::OK)
    return done(ws, st);
  return done(ws, closeLoop(inverseUsed, ws));
}

vpProximityStability::Status vpProximityStability::evaluate(const vpProximityArray &trueArray,
                                                            const vpColVector &deltaTrue, const vpColVector &nTrue,
                                                            const vpServoProximity &task,
                                                            vpProximityStabilityWorkspace &ws)
{
  return evaluate(trueArray, deltaTrue, nTrue, task.inverse(), ws);
}

vpProximityStability::Status vpProximityStability::evaluate(const vpProximityArray &trueArray,
                                                            const vpProximityArray &estArray,
                                                            const vpColVector &deltaTrue, const vpColVector &nTrue,
                                                            const vpColVector &deltaEst, const vpColVector &nHatEst,
                                                            vpServoProximity::vpControlLaw law,
                                                            vpProximityStabilityWorkspace &ws)
{
  ws.badSensor = -1;
  // The estimated model first, as the control law meets it first: eq. (8)/(11), (19)-(21).
  const K::Geometry &ge = estArray.geometry();
  if (deltaEst.size() != static_cast<unsigned int>(ge.n) || nHatEst.size() != 3)
    return done(ws, S::BAD_DIMENSION);
  const K::Vec3 nh(nHatEst[0], nHatEst[1], nHatEst[2]);
  K::Status kst = K::reduce(ge, deltaEst.data, nh, ws.estReduced, &ws.badSensor);
  if (kst != K::Status::Ok)
    return done(ws, statusOf(kst, false));
  kst = K::inverses(ws.estReduced, ws.Lminus, ws.Lplus, &ws.lEst);
  if (kst != K::Status::Ok)
    return done(ws, statusOf(kst, false));
  const S st = trueModel(trueArray, deltaTrue, nTrue, ws);
  if (st != S::OK)
    return done(ws, st);
  return done(ws, closeLoop(law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE ? ws.Lplus : ws.Lminus, ws));
}
