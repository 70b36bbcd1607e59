// SPDX-License-Identifier: GPL-2.0-or-later
// The benchmark's "both results equal" precondition as a test: our control step and ViSP's
// vpServo (SVD pseudo-inverse) give the same velocity on the inputs the benchmark times.
#include <gtest/gtest.h>

#include <visp_proximity/vpProximityArray.h>

#include "vpBenchControl.h"

using namespace vpprox_bench;

TEST(BenchEqual, ControlStepOursEqualsVpServoMinimal)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const vpCheckResult r = checkControlStep(a, makeInputs(a, 64, 7));
  EXPECT_EQ(r.count, 64);
  EXPECT_GT(r.maxAbsV, 1e-3) << "inputs too close to the desired pose to compare anything";
  EXPECT_TRUE(r.ok()) << r.describe("minimal");
}

TEST(BenchEqual, ControlStepOursEqualsVpServoRedundant)
{
  const vpProximityArray a = vpProximityArray::paperRedundant();
  const vpCheckResult r = checkControlStep(a, makeInputs(a, 64, 7));
  EXPECT_EQ(r.count, 64);
  EXPECT_GT(r.maxAbsV, 1e-3) << "inputs too close to the desired pose to compare anything";
  EXPECT_TRUE(r.ok()) << r.describe("redundant");
}

// The check must be able to fail: a different gain on one side is a mismatch.
TEST(BenchEqual, CheckDetectsADifferentVelocity)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const std::vector<vpControlInput> in = makeInputs(a, 8, 7);
  vpServoProximity ours = makeOurTask(a);
  ours.setLambda(2.0 * kLambda);
  vpVispTaskWithFeature visp(a);
  double maxDiff = 0.0;
  vpColVector v(6), vv(6);
  for (const vpControlInput &x : in) {
    ours.computeControlLaw(x.delta, x.eN_T, v);
    visp.step(x, vv);
    for (unsigned int k = 0; k < 6; ++k) maxDiff = std::max(maxDiff, std::fabs(v[k] - vv[k]));
  }
  EXPECT_GT(maxDiff, kControlStepTolerance);
}
