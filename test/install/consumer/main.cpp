// A user's servo step with the installed library: the paper's redundant array, perfect model.
#include <cmath>
#include <iostream>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>

int main()
{
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpServoProximity task(array);
  task.setLambda(0.8);
  task.setDesiredDistance(0.20);
  // Plane 30 cm away, tilted 10 deg about z of F_E.
  const double t = 10.0 * M_PI / 180.0;
  vpPlane ePlane(-std::sin(t), std::cos(t), 0.0, 0.30);
  const vpColVector delta = array.measure(ePlane);
  vpColVector n_T(3);
  n_T[0] = ePlane.getA(); n_T[1] = ePlane.getB(); n_T[2] = ePlane.getC();
  vpColVector v(6);
  task.computeControlLaw(delta, n_T, v);
  // The task must decrease as e_dot = -lambda e: L_e v = -lambda e.
  const vpColVector edot = task.getInteractionMatrix() * v;
  const vpColVector e = task.getError();
  double err = 0.0;
  for (unsigned i = 0; i < 3; ++i) err = std::max(err, std::fabs(edot[i] + 0.8 * e[i]));
  // The simulator: the installed model file, a Bullet world, 100 physics steps at rest.
  const vpPandaModel panda = vpPandaModel::load(PANDA_MODEL);
  vpRobotPandaSim robot(panda);
  robot.setPosition(vpPandaModel::getQNeutral());
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(vpPandaModel::kDof, 0.0));
  robot.step(100);
  vpColVector q;
  robot.getPosition(vpRobot::JOINT_STATE, q);
  const double drift = (q - vpPandaModel::getQNeutral()).frobeniusNorm();
  std::cout << "v = " << v.t() << "\n|L v + lambda e| = " << err << "\n"
            << "simulated time " << robot.getTime() << " s, joint drift at rest " << drift << " rad\n";
  if (err > 1e-9 || q.size() != vpPandaModel::kDof || !(drift < 1e-3)) return 1;
  std::cout << "consumer: ok" << std::endl;
  return 0;
}
