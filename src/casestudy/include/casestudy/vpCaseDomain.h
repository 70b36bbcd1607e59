// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseDomain.h
  \brief Convergence domains of a case of the configuration (the engine of vpprox_domain): the
  sampled domain (the reduced plane dynamics, vpCaseDynamics, from every point of a grid of
  initial planes), the certified domain and the robust one (vpProximityCertificate), and error
  budgets (for each model error alone, the largest one the certificate and the sampled domain
  still accept). Answers the open question of Thomas & Chaumette (RA-L 2023, Section V).

  \code
  const vpDomainSpec spec = loadDomain("config/domains/case4.yaml", cfg);
  for (const std::string &a : spec.arrays)
    for (vpCaseLaw law : spec.laws) {
      const vpDomainResult r = vpRunDomain(cfg, spec, a, law, 2);
      ...   // r.points (sampled), r.cert (certified), r.initialCertified
    }
  \endcode
*/
#pragma once

#include <atomic>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <visp_proximity/vpProximityCertificate.h>
#include <visp_proximity/vpProximityPlaneDynamics.h>

#include <casestudy/vpCaseConfig.h>

/*! A domain file (config/domains/<name>.yaml), as read by loadDomain(). */
struct vpDomainSpec {
  std::string source_name, source_text;
  int caseId{0};
  std::vector<std::string> arrays;
  std::vector<vpCaseLaw> laws;
  vpProximityCertificate::Region region;  //!< initial planes: distance (m), rx, rz (deg)
  int samples[3]{16, 16, 16};             //!< grid of the sampled domain per coordinate
  std::vector<double> elongations{1.0};   //!< shapes of V tried (vpProximityCertificate::Problem::elongation)
  long maxBoxes{200000};                  //!< per certificate
  bool robust{false};                     //!< errors given: the certificate holds for every model in the box
  vpProximityCertificate::ErrorBox errors;
  bool budget{false};
  std::vector<std::string> budgetParameters;  //!< among theta_deg, alpha_offset_deg, r_scale, d_scale
  double budgetMax[4]{60.0, 30.0, 0.5, 0.5};   //!< largest deviation searched per parameter
  int budgetSteps{6};                          //!< bisection steps of the certified search
  int budgetSamples{12};                       //!< values of the sampled search (0 .. max)
};

/*! Reads a domain file against \p cfg. \throw vpConfigError naming the file, the key, the line and
    what is allowed. */
vpDomainSpec loadDomain(const std::string &path, const vpCaseConfig &cfg);
vpDomainSpec loadDomainFromString(const std::string &text, const std::string &name, const vpCaseConfig &cfg);
/*! The domain file's key table (README / docs). */
std::string vpDomainSchemaMarkdown();

/*! The certificate problem of case \p caseId, array \p arrayName, law \p law of \p cfg: the true
    array, the law, control.interaction, lambda, desired.distance_m, sensors.max_range_m, the
    case's normal_estimate (rotated_true or fixed_desired) and its errors as a one-point error box
    (theta; the alpha offsets as a multiple of their pattern, r and d scales).
    \throw vpConfigError naming the key for what the certificate does not cover (normal_estimate
    fitted or fixed_in_base, control.command joint_velocities, unequal r or d scales per sensor). */
vpProximityCertificate::Problem vpCaseCertificateProblem(const vpCaseConfig &cfg, int caseId,
                                                         const std::string &arrayName, vpCaseLaw law);

/*! One initial plane of the sampled domain. */
struct vpDomainPoint {
  double distance_m{0.0}, rx_deg{0.0}, rz_deg{0.0};
  vpProximityPlaneDynamics::Status status{vpProximityPlaneDynamics::NOT_CONVERGED};
  std::optional<double> timeToConverge;
  double V{0.0};           //!< the certificate's V at the point (inf: undefined)
  bool certified{false};   //!< V < c
};

struct vpDomainResult {
  std::string array;
  vpCaseLaw law{vpCaseLaw::classical};
  vpProximityCertificate::Problem problem;
  vpProximityCertificate::Result cert;      //!< the best of the shapes tried
  double elongation{1.0};                   //!< its shape
  std::vector<vpDomainPoint> points;        //!< the sampled domain (grid order: distance, rx, rz fastest)
  // the configuration's initial pose (initial.*)
  vpDomainPoint initial;
  double initialReach{0.0};  //!< largest s in [0, 1] with x* + s (x0 - x*) certified (1: the pose itself)
  std::optional<double> timeBound;  //!< certified time to |e|_inf < threshold from the initial pose
  long sampledConverged{0};
  long certifiedPoints{0}, certifiedNotConverged{0};  //!< the latter must be 0
};

/*! Runs the sampled domain and the certificates (each shape of spec.elongations; the one that
    certifies the initial pose, else the largest reach) for one array and law, on \p jobs threads.
    \p progress receives (done, total) of the sampled grid. */
vpDomainResult vpRunDomain(const vpCaseConfig &cfg, const vpDomainSpec &spec, const std::string &array, vpCaseLaw law,
                           unsigned int jobs, const std::function<void(long, long)> &progress = {},
                           const std::atomic<bool> *interrupt = nullptr);

/*! One row of the error budget: for one parameter alone (the others exact), the largest error for
    which the certificate still contains the initial set (sufficient) and the largest for which
    the reduced dynamics from the initial pose converges at every sampled value up to it (necessary). */
struct vpBudgetRow {
  std::string array, parameter;
  vpCaseLaw law{vpCaseLaw::classical};
  double initialFraction{1.0};           //!< the initial set: x* + s (x0 - x*), s = this (1: the pose)
  std::optional<double> certified;       //!< none: no certificate reaches it even without error
  double sampled{0.0};
  double searchedMax{0.0};
};

/*! The error budgets of spec.budgetParameters for one array and law. */
std::vector<vpBudgetRow> vpRunBudget(const vpCaseConfig &cfg, const vpDomainSpec &spec, const std::string &array,
                                     vpCaseLaw law, const vpDomainResult &domain);

/*! domain.csv (every point of every result), certificate.yaml, summary.md and budget.md, written
    atomically into \p dir (vpAtomicFile). */
void vpWriteDomainOutputs(const std::string &dir, const vpCaseConfig &cfg, const vpDomainSpec &spec,
                          const std::vector<vpDomainResult> &results, const std::vector<vpBudgetRow> &budget);
