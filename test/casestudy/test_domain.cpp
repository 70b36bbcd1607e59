// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_domain's engine (vpCaseDomain): the domain file's refusals, the certificate problem of a
// case against the library's closed loop, and certificates against trajectories started inside
// them: every certified grid point converges in the reduced dynamics (vpRunDomain counts it) and,
// for a sample of them, on the kinematic plant. A wrong certificate fails this suite.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseDomain.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <gtest/gtest.h>

#include <visp_proximity/vpProximityStability.h>

#include "vpTestCaseStudy.h"

#include <cmath>
#include <string>

using vpprox_test::paperConfig;
using vpprox_test::runSpec;

namespace
{
const char *const kSmall = "domain:\n  case: 2\n  arrays: [minimal]\n  laws: [classical]\n"
                           "  region: {distance_m: [0.12, 0.5], rx_deg: [-20, 20], rz_deg: [-20, 20]}\n"
                           "  samples: [9, 7, 7]\n  certificate: {max_boxes: 20000}\n";

std::string refusal(const std::string &text, const vpCaseConfig &cfg)
{
  try {
    loadDomainFromString(text, "d.yaml", cfg);
  } catch (const vpConfigError &e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CaseDomainFile, RefusesBadInputNamingTheKey)
{
  const vpCaseConfig cfg = paperConfig();
  EXPECT_NO_THROW(loadDomainFromString(kSmall, "d.yaml", cfg));
  const std::string base = "domain:\n  case: 2\n";
  const std::string region = "  region: {distance_m: [0.12, 0.5], rx_deg: [-20, 20], rz_deg: [-20, 20]}\n";
  struct Probe {
    std::string text, expected;
  };
  const Probe probes[] = {
      {base + region + "  bogus: 1\n", "bogus"},
      {"domain:\n  case: 9\n" + region, "is not a case"},
      {base + "  region: {distance_m: [0.3, 0.5], rx_deg: [-20, 20], rz_deg: [-20, 20]}\n", "does not contain the goal"},
      {base + "  region: {distance_m: [0.5, 0.12], rx_deg: [-20, 20], rz_deg: [-20, 20]}\n", "lo < hi"},
      {base + "  region: {distance_m: [0.12, 0.5], rx_deg: [-20, 20], rz_deg: [-20, .nan]}\n", "domain.region.rz_deg"},
      {base + region + "  samples: [9, 7.5, 7]\n", "not an integer"},
      {base + region + "  samples: [9, 7]\n", "domain.samples"},
      {base + region + "  laws: [new, new]\n", "repeated"},
      {base + region + "  budget: {parameters: [theta_deg, bogus]}\n", "domain.budget.parameters"},
      {base + region + "  errors: {theta_deg: [5, 1]}\n", "lo <= hi"},
      {base + region + "  certificate: {elongations: [0.5]}\n", "domain.certificate.elongations"},
  };
  for (const Probe &p : probes) {
    const std::string why = refusal(p.text, cfg);
    EXPECT_NE(why.find(p.expected), std::string::npos) << p.text << " -> '" << why << "'";
    EXPECT_NE(why.find("d.yaml"), std::string::npos) << why;
  }
}

TEST(CaseDomainProblem, CaseErrorsAreTheClosedLoopsModel)
{
  // The certificate's model of case II (its errors as a one-point box) is the closed loop's:
  // M at a plane equals vpProximityStability's with the case's estimated array.
  const vpCaseConfig cfg = paperConfig();
  for (const char *array : {"minimal", "redundant"})
    for (vpCaseLaw law : {vpCaseLaw::classical, vpCaseLaw::newLaw}) {
      const vpProximityCertificate::Problem pb = vpCaseCertificateProblem(cfg, 2, array, law);
      const vpProximityCertificate::ErrorBox &e = pb.errors;
      Eigen::Vector3d ee;
      Eigen::Matrix3d M;
      ASSERT_TRUE(vpProximityCertificate::evaluate(pb, 0.4, 7.0, -5.0, e.theta_deg.lo, e.alpha_offset_deg.lo,
                                                   e.r_scale.lo, e.d_scale.lo, ee, M));
      const Eigen::Vector3d n = vpProximityCertificate::planeNormal(7.0, -5.0);
      const vpColVector nT({n(0), n(1), n(2)});
      const vpProximityArray trueArray = vpCaseScene::makeArray(cfg, array);
      const vpProximityArray estArray = vpCaseScene::makeArray(cfg, array, 2);
      const vpColVector delta = trueArray.measure(vpPlane(n(0), n(1), n(2), 0.4));
      const double t = 10.0 * M_PI / 180.0;
      const vpColVector nh({std::cos(t) * n(0) - std::sin(t) * n(1), std::sin(t) * n(0) + std::cos(t) * n(1), n(2)});
      vpProximityStabilityWorkspace ws;
      ASSERT_EQ(vpProximityStability::evaluate(trueArray, estArray, delta, nT, delta, nh,
                                               law == vpCaseLaw::classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                                                           : vpServoProximity::NEW_GENERALIZED_INVERSE,
                                               ws),
                vpProximityStability::OK);
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) EXPECT_NEAR(M(i, j), ws.M(i, j), 1e-10) << array;
    }
  // What the certificate does not cover is refused, naming the key.
  const vpCaseConfig fitted = paperConfig({"cases[id=2].normal_estimate=fitted"});
  try {
    vpCaseCertificateProblem(fitted, 2, "minimal", vpCaseLaw::classical);
    ADD_FAILURE() << "fitted accepted";
  } catch (const vpConfigError &e) {
    EXPECT_NE(std::string(e.what()).find("normal_estimate"), std::string::npos) << e.what();
  }
}

// Every grid point inside the certificate converges in the reduced dynamics, and a sample of them
// on the kinematic plant (noise off, the paper's board).
TEST(CaseDomainRun, CertifiedPointsConverge)
{
  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0"});
  const vpDomainSpec spec = loadDomainFromString(kSmall, "d.yaml", cfg);
  const vpDomainResult r = vpRunDomain(cfg, spec, "minimal", vpCaseLaw::classical, 2);
  ASSERT_EQ(r.cert.outcome, vpProximityCertificate::CERTIFIED) << r.cert.message;
  ASSERT_EQ(r.points.size(), 9u * 7u * 7u);
  EXPECT_GT(r.certifiedPoints, 0);
  EXPECT_EQ(r.certifiedNotConverged, 0);
  int checked = 0;
  for (const vpDomainPoint &p : r.points) {
    if (!p.certified || checked >= 4) continue;
    ++checked;
    const vpCaseConfig c = paperConfig({"sensors.noise_amplitude_m=0", "initial.distance_m=" + std::to_string(p.distance_m),
                                        "initial.rx_deg=" + std::to_string(p.rx_deg),
                                        "initial.rz_deg=" + std::to_string(p.rz_deg)});
    const vpRunResult k = runCase(c, runSpec(2, "minimal", vpCaseLaw::classical, vpCasePlantKind::kinematic, ""));
    EXPECT_EQ(k.status, vpRunStatus::Converged) << p.distance_m << " " << p.rx_deg << " " << p.rz_deg << ": " << k.message;
  }
  EXPECT_GT(checked, 0);
  // The sampled domain is larger than the certificate: points outside it converge too.
  EXPECT_GT(r.sampledConverged, r.certifiedPoints);
}
