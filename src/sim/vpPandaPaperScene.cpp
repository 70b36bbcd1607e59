// SPDX-License-Identifier: GPL-2.0-or-later
// The paper's scene (Section IV): see vpPandaPaperScene.h.
#include <visp_proximity/sim/vpPandaPaperScene.h>

#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimException.h>

namespace
{
vpColVector col(const vpHomogeneousMatrix &M, int c)
{
  vpColVector v(3);
  for (int r = 0; r < 3; ++r) v[r] = M[r][c];
  return v;
}
}  // namespace

vpHomogeneousMatrix vpPandaPaperScene::mountPose(const vpTranslationVector &t, const vpRxyzVector &rxyz)
{
  vpHomogeneousMatrix flMe;
  flMe.buildFrom(t, vpRotationMatrix(rxyz));
  return flMe;
}

vpHomogeneousMatrix vpPandaPaperScene::desiredPose(const vpHomogeneousMatrix &fMt, double distance)
{
  const vpColVector n = col(fMt, 2);
  vpColVector y0(3, 0.0);
  y0[1] = 1.0;
  vpColVector xE = y0 - vpColVector::dotProd(y0, n) * n;
  xE.normalize();
  const vpColVector zE = vpColVector::crossProd(xE, n);
  const vpColVector t = col(fMt, 3) + distance * n;
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r) {
    M[r][0] = xE[r];
    M[r][1] = n[r];
    M[r][2] = zE[r];
    M[r][3] = t[r];
  }
  return M;
}

vpHomogeneousMatrix vpPandaPaperScene::initialPose(const vpHomogeneousMatrix &fMe_desired, double desiredDistance,
                                                   double initialDistance, double rx, double rz)
{
  const vpHomogeneousMatrix offset(vpTranslationVector(0.0, initialDistance - desiredDistance, 0.0),
                                   vpRotationMatrix(vpRxyzVector(rx, 0.0, rz)));
  return fMe_desired * offset;
}

vpPandaPaperScene::vpPandaPaperScene(const vpPandaPaperSceneParams &p) : m_params(p)
{
  const auto &mt = p.mountTranslation, &mr = p.mountRxyz, &tp = p.targetPosition;
  m_flMe = mountPose(vpTranslationVector(mt[0], mt[1], mt[2]), vpRxyzVector(mr[0], mr[1], mr[2]));
  m_board = vpSimBoard(vpSimBoard::tiltedPose(vpTranslationVector(tp[0], tp[1], tp[2]), p.targetTilt), p.targetWidth,
                       p.targetHeight);
  m_fMe_desired = desiredPose(m_board.get_fMt(), p.desiredDistance);
  m_fMe_initial = initialPose(m_fMe_desired, p.desiredDistance, p.initialDistance, p.initialRx, p.initialRz);
}

vpColVector vpPandaPaperScene::getQ0() const
{
  vpColVector q(7);
  for (unsigned j = 0; j < 7; ++j) q[j] = m_params.q0[j];
  return q;
}

bool vpPandaPaperScene::initialJoints(const vpPandaModel &model, vpColVector &q) const
{
  return model.inverseKinematics(m_flMe, m_fMe_initial, getQ0(), q);
}

void vpPandaPaperScene::setUp(vpRobotPandaSim &robot, Mount mount) const
{
  vpColVector q;
  if (!initialJoints(robot.getModel(), q))
    throw vpSimException(vpSimException::badState, "vpPandaPaperScene::setUp: the initial pose is not reachable within the "
                                                   "joint limits from q0 (inverse kinematics did not converge)");
  if (mount == Mount::Tool) {
    robot.set_flMe(vpHomogeneousMatrix());
    robot.set_eMc(m_flMe);
  } else {
    robot.set_flMe(m_flMe);  // eMc is left as it is
  }
  robot.setTarget(m_board);
  robot.setPosition(q);
}
