// SPDX-License-Identifier: GPL-2.0-or-later
// Inputs and equality checks of the control-step benchmarks (issue 7, part 1).
#include "vpBenchControl.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include <visp3/core/vpMath.h>
#include <visp3/core/vpPlane.h>


namespace vpprox_bench
{
std::vector<vpControlInput> makeInputs(const vpProximityArray &array, int count, unsigned int seed, double maxTiltDeg)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<vpControlInput> out;
  out.reserve(static_cast<std::size_t>(count));
  while (static_cast<int>(out.size()) < count) {
    // n = (0,1,0) rotated by tilt about a = (cos phi, 0, sin phi) (Rodrigues), toward the sensors.
    const double tilt = vpMath::rad(maxTiltDeg) * U(rng), phi = 2.0 * M_PI * U(rng);
    const double dist = 0.12 + 0.18 * U(rng);
    vpColVector n(3);
    n[0] = -std::sin(tilt) * std::sin(phi);
    n[1] = std::cos(tilt);
    n[2] = std::sin(tilt) * std::cos(phi);
    const vpPlane ePlane(n[0], n[1], n[2], dist);  // n.x + D = 0, D = distance of F_E's origin
    vpControlInput in;
    in.delta = array.measure(ePlane);
    in.eN_T = n;
    out.push_back(in);
  }
  return out;
}

vpServoProximity makeOurTask(const vpProximityArray &array, vpServoProximity::vpControlLaw law)
{
  vpServoProximity task(array);
  task.setLambda(kLambda);
  task.setControlLaw(law);
  task.setInteractionMatrixType(vpServoProximity::CURRENT);
  task.setDesiredDistance(kDesiredDistance);
  return task;
}

vpVispTaskWithFeature::vpVispTaskWithFeature(const vpProximityArray &array) : s(array), s_star(array)
{
  vpColVector n(3, 0.0);
  n[1] = 1.0;
  s_star.buildFrom(array.desiredReadings(kDesiredDistance), n);
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  task.setLambda(kLambda);
  task.addFeature(s, s_star);
}

void vpVispTaskWithFeature::step(const vpControlInput &in, vpColVector &v)
{
  s.buildFrom(in.delta, in.eN_T);
  v = task.computeControlLaw();
}

vpVispTaskGeneric::vpVispTaskGeneric(const vpProximityArray &a) : array(a)
{
  // s* = C delta*
  const vpColVector sd = array.getC() * array.desiredReadings(kDesiredDistance);
  s_star.set_s(sd[0], sd[1], sd[2]);
  s.set_s(0.0, 0.0, 0.0);
  s.setInteractionMatrix(L);
  task.setServo(vpServo::EYEINHAND_CAMERA);
  task.setInteractionMatrixType(vpServo::CURRENT, vpServo::PSEUDO_INVERSE);
  task.setLambda(kLambda);
  task.addFeature(s, s_star);
}

void vpVispTaskGeneric::step(const vpControlInput &in, vpColVector &v)
{
  // What a ViSP user writes with the public API: L_e (eq. (7)/(10)) and s = C delta (eq. (6)/(9))
  // from the array, then vpServo's pseudo-inverse law.
  L = array.interactionMatrix(in.delta, in.eN_T);
  const vpColVector sk = array.getC() * in.delta;
  s.set_s(sk[0], sk[1], sk[2]);
  s.setInteractionMatrix(L);
  v = task.computeControlLaw();
}

std::string vpCheckResult::describe(const std::string &name) const
{
  std::ostringstream os;
  os << name << ": " << count << " inputs, max |v| = " << maxAbsV
     << ", max |v_ours - v_vpServo(vpFeatureProximityArray)| = " << maxDiffFeature
     << ", max |v_ours - v_vpServo(vpGenericFeature)| = " << maxDiffGeneric << " (tolerance "
     << kControlStepTolerance << ") " << (ok() ? "OK" : "MISMATCH");
  return os.str();
}

vpCheckResult checkControlStep(const vpProximityArray &array, const std::vector<vpControlInput> &inputs)
{
  vpServoProximity ours = makeOurTask(array);
  vpVispTaskWithFeature withFeature(array);
  vpVispTaskGeneric generic(array);
  vpCheckResult res;
  vpColVector v(6), vf(6), vg(6);
  for (const vpControlInput &in : inputs) {
    ours.computeControlLaw(in.delta, in.eN_T, v);
    withFeature.step(in, vf);
    generic.step(in, vg);
    if (vf.size() != 6 || vg.size() != 6) {
      res.maxDiffFeature = res.maxDiffGeneric = HUGE_VAL;
      return res;
    }
    for (unsigned int k = 0; k < 6; ++k) {
      // std::max ignores NaN in its second argument: test explicitly so a NaN is a mismatch.
      const double df = std::fabs(v[k] - vf[k]), dg = std::fabs(v[k] - vg[k]);
      res.maxDiffFeature = std::isfinite(df) ? std::max(res.maxDiffFeature, df) : HUGE_VAL;
      res.maxDiffGeneric = std::isfinite(dg) ? std::max(res.maxDiffGeneric, dg) : HUGE_VAL;
      res.maxAbsV = std::max(res.maxAbsV, std::fabs(v[k]));
    }
    ++res.count;
  }
  return res;
}
}  // namespace vpprox_bench
