// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchControl.h
  \brief Inputs and equality checks shared by the benchmark binary (vpprox_bench) and its gtest
  (test_bench_equal): the control step of vpServoProximity against ViSP's own vpServo.

  Issue 7, part 1: a speed ratio only means something when both sides compute the same thing.
  checkControlStep() runs our closed-form control step (L^+ = P L^-, eq. (19)-(21), law eq. (12))
  and ViSP's vpServo (CURRENT, PSEUDO_INVERSE, i.e. an SVD pseudo-inverse) on the same inputs and
  returns the largest difference of the 6-vectors. The benchmark binary refuses to time anything
  when that difference exceeds kControlStepTolerance.
*/
#pragma once

#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/visual_features/vpGenericFeature.h>
#include <visp3/vs/vpServo.h>

#include <visp_proximity/vpFeatureProximityArray.h>
#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>

namespace vpprox_bench
{
/*! Largest |v_ours - v_vpServo| accepted (m/s, rad/s). The inputs are well conditioned
    (sigma_min(L_e) of order 1e-2..1, velocities of order 1e-2..1) so both sides agree to
    rounding, ~1e-15 relative; 1e-9 is the brief's tolerance. */
constexpr double kControlStepTolerance = 1e-9;
constexpr double kLambda = 0.8;          //!< gain (1/s) of both tasks (the case study's value)
constexpr double kDesiredDistance = 0.2; //!< m, the paper's desired distance (section IV)

/*! One input of a control step: readings delta (N, m) and the estimated unit normal eN_T (F_E). */
struct vpControlInput {
  vpColVector delta;
  vpColVector eN_T;
};

/*! \p count inputs from random planes around the desired pose: normal (0,1,0) tilted by up to
    \p maxTiltDeg about a random axis of the x-z plane, distance uniform in [0.12, 0.30] m;
    readings are the noise-free intersections (vpProximityArray::measure). Seeded (\p seed). */
std::vector<vpControlInput> makeInputs(const vpProximityArray &array, int count, unsigned int seed = 7,
                                       double maxTiltDeg = 25.0);

/*! Our task: classical law (eq. (12)), L_e at the current readings, lambda = kLambda. */
vpServoProximity makeOurTask(const vpProximityArray &array, vpServoProximity::vpControlLaw law =
                                                             vpServoProximity::CLASSICAL_PSEUDO_INVERSE);

/*! ViSP's vpServo fed by our vpFeatureProximityArray (s = C delta, L_e of eq. (7)/(10)). The
    task keeps pointers to \p s and \p s_star: they must outlive it and not move. */
struct vpVispTaskWithFeature {
  explicit vpVispTaskWithFeature(const vpProximityArray &array);
  vpVispTaskWithFeature(const vpVispTaskWithFeature &) = delete;
  vpVispTaskWithFeature &operator=(const vpVispTaskWithFeature &) = delete;
  /*! buildFrom + computeControlLaw (one control step). */
  void step(const vpControlInput &in, vpColVector &v);

  vpFeatureProximityArray s, s_star;
  vpServo task;
};

/*! ViSP's vpServo fed by a vpGenericFeature of dimension 3 whose s = C delta and L_e come from
    our allocation-free kernels (reduce + interaction): isolates vpServo's own cost. */
struct vpVispTaskGeneric {
  explicit vpVispTaskGeneric(const vpProximityArray &array);
  vpVispTaskGeneric(const vpVispTaskGeneric &) = delete;
  vpVispTaskGeneric &operator=(const vpVispTaskGeneric &) = delete;
  /*! feature update (s, L_e) + computeControlLaw (one control step). */
  void step(const vpControlInput &in, vpColVector &v);

  const vpProximityArray &array;
  vpGenericFeature s{3}, s_star{3};
  vpServo task;
  vpMatrix L = vpMatrix(3, 6);  // not {3, 6}: that would be an initializer list
};

/*! Result of one equality check. */
struct vpCheckResult {
  double maxDiffFeature{0.0};  //!< max |v_ours - v_vpServo(vpFeatureProximityArray)|
  double maxDiffGeneric{0.0};  //!< max |v_ours - v_vpServo(vpGenericFeature)|
  double maxAbsV{0.0};         //!< max |v| seen (scale of the velocities)
  int count{0};
  bool ok() const { return maxDiffFeature <= kControlStepTolerance && maxDiffGeneric <= kControlStepTolerance; }
  std::string describe(const std::string &name) const;
};

/*! Runs the three control steps on every input in order (the tasks keep no state that depends on
    previous inputs, so order does not matter) and returns the largest differences. */
vpCheckResult checkControlStep(const vpProximityArray &array, const std::vector<vpControlInput> &inputs);
}  // namespace vpprox_bench
