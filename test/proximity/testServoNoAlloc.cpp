// SPDX-License-Identifier: GPL-2.0-or-later
// computeControlLaw(delta, n, v) and the kernel gershgorin() must not allocate on the heap once v
// has size 6, nor a step of the reduced plane dynamics once its workspace exists: global operator
// new is replaced by a counting one in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <memory>
#include <new>

#include "vpProximityKernel.h"
#include <visp_proximity/vpProximityPlaneDynamics.h>
#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpServoProximity.h>

#include "vpProxTestUtils.h"

#include "vpTestMallocCounter.h"  // g_allocs, VPPROX_REQUIRE_MALLOC_HOOK

using namespace vpprox_test;

TEST(ServoNoAlloc, CountingAllocatorWorks)
{
  VPPROX_REQUIRE_MALLOC_HOOK();
  const long before = g_allocs;
  vpColVector v(6);
  EXPECT_GT(g_allocs - before, 0);  // the counter sees vpColVector's allocation (malloc)
  const long before2 = g_allocs;
  std::unique_ptr<int> p(new int(1));
  EXPECT_GT(g_allocs - before2, 0);  // and operator new
}

TEST(ServoNoAlloc, ControlStepDoesNotAllocate)
{
  VPPROX_REQUIRE_MALLOC_HOOK();
  for (const auto &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()})
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE})
      for (auto at : {vpServoProximity::CURRENT, vpServoProximity::DESIRED})
        for (int adaptive = 0; adaptive < 2; ++adaptive) {
          vpServoProximity task(a);
          task.setDesiredDistance(0.2);
          task.setControlLaw(law);
          task.setInteractionMatrixType(at);
          if (adaptive) {
            vpAdaptiveGain g;
            g.initStandard(4.0, 0.4, 30.0);
            task.setLambda(g);
          }
          const vpColVector n = vec3(0.2, 0.97, 0.1).normalize();
          const vpColVector delta = a.measure(vpPlane(n[0], n[1], n[2], 0.4));
          vpColVector v(6);
          vpProximityKernel::Gershgorin gs;
          const long before = g_allocs;
          for (int k = 0; k < 100; ++k) {
            task.computeControlLaw(delta, n, v);
            vpProximityKernel::Mat3 M = task.L() * task.inverse();
            vpProximityKernel::gershgorin(M, gs);
          }
          EXPECT_EQ(g_allocs - before, 0) << "allocations in the control step";
        }
}

TEST(ServoNoAlloc, JointStepSecondaryTasksAndStabilityDoNotAllocate)
{
  VPPROX_REQUIRE_MALLOC_HOOK();
  std::mt19937 rng(70);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  vpMatrix eJe(6, 7);
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 7; ++j)
      eJe[i][j] = U(rng);
  for (const auto &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()})
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE}) {
      vpServoProximity task(a);
      task.setDesiredDistance(0.2);
      task.setControlLaw(law);
      task.set_EVe(vpHomogeneousMatrix(0.01, 0.02, 0.03, 0.1, 0.2, 0.3));
      const vpColVector n = vec3(0.2, 0.97, 0.1).normalize();
      const vpColVector delta = a.measure(vpPlane(n[0], n[1], n[2], 0.4));
      vpColVector qdot(7), q2(7), z(7, 0.1), q(7, 0.0), qmin(7, -1.0), qmax(7, 1.0), v(6);
      q[2] = 0.95;
      vpProximityStabilityWorkspace ws;
      task.set_eJe(eJe);
      task.computeJointControlLaw(delta, n, qdot);  // warm-up
      const long before = g_allocs;
      for (int k = 0; k < 100; ++k) {
        task.set_eJe(eJe);
        task.computeJointControlLaw(delta, n, qdot);
        task.computeSecondaryTask(z, q2);
        task.computeSecondaryTask(z, z, q2);
        task.computeJointLimitAvoidance(q, qdot, qmin, qmax, q2);
        vpProximityStability::evaluate(a, delta, n, task.getCartesianInverse(), ws);
        task.computeControlLaw(delta, n, v);
        vpProximityStability::evaluate(a, delta, n, task, ws);
        vpProximityStability::evaluate(a, a, delta, n, delta, n, law, ws);
      }
      EXPECT_EQ(g_allocs - before, 0) << "allocations in the joint step, the secondary tasks or evaluate()";
      EXPECT_EQ(ws.status, vpProximityStability::OK);
    }
}

TEST(ServoNoAlloc, PlaneDynamicsStepDoesNotAllocate)
{
  VPPROX_REQUIRE_MALLOC_HOOK();
  using S = vpProximityPlaneDynamicsSettings;
  for (const auto &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()})
    for (auto reading : {S::ROTATED_TRUE, S::FIXED_DESIRED, S::FIXED_IN_BASE, S::FITTED})
      for (bool track : {true, false}) {
        S s(a, a);
        s.deltaStar = a.desiredReadings(0.2);
        s.normalReading = reading;
        s.theta = 0.2;
        s.trackStability = track;
        s.board = vpProximityPlaneBoard{1.0, 1.0};
        const vpProximityPlaneDynamics dyn(s);
        vpProximityPlaneDynamics::Workspace ws = dyn.makeWorkspace();
        vpProximityPlaneStep rec;
        // F_E 0.4 m in front of the board, turned a little: n = tRe^T z
        const vpProximityPlaneState x0 = vpProximityPlaneDynamics::stateOf(vpHomogeneousMatrix(0.01, 0.02, 0.4, 1.6, 0.1, 0.1));
        vpProximityPlaneState x = x0, next;
        ASSERT_EQ(dyn.step(x, x0.tRe, ws, rec, next), vpProximityPlaneDynamics::RUNNING);  // warm-up
        const long before = g_allocs;
        for (int k = 0; k < 100; ++k) {
          ASSERT_EQ(dyn.step(x, x0.tRe, ws, rec, next), vpProximityPlaneDynamics::RUNNING);
          x = next;
        }
        EXPECT_EQ(g_allocs - before, 0) << "allocations in vpProximityPlaneDynamics::step (reading " << reading
                                        << ", trackStability " << track << ")";
      }
}
