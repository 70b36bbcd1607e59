// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_domain: convergence domains of a case with a certificate (the open question of Thomas &
// Chaumette, RA-L 2023, Section V). For each array and law of a domain file: the sampled domain
// (the reduced plane dynamics from every point of a grid of initial planes), the certified domain
// (V = e^T P e < c with dV/dt < 0 proven by interval arithmetic), robust when the file gives a
// model-error box, and the error budgets. Thin: options, configuration, domain file, then
// casestudy/vpCaseDomain.h.
//
//   vpprox_domain -c config/paper.yaml -s config/domains/case4.yaml -o results/domains/case4
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>

#include <visp_proximity/vpProximityException.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCaseDomain.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpPackagePaths.h>

namespace fs = std::filesystem;

namespace
{
std::atomic<bool> gInterrupt{false};
extern "C" void onSignal(int) { gInterrupt.store(true); }
}  // namespace

int main(int argc, char **argv)
{
  CLI::App app{"vpprox_domain: convergence domains of a case with a certificate: the sampled domain (reduced plane "
               "dynamics on a grid of initial planes), the certified and robust domains (Lyapunov function, interval "
               "arithmetic) and the error budgets. Writes <dir>/domain.csv, certificate.yaml, summary.md."};
  std::string configPath = vpDefaultConfigFile(), domainPath, output, printSchema;
  std::vector<std::string> sets;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  bool quiet = false;
  app.add_option("--config,-c", configPath, "configuration file (YAML)")->capture_default_str();
  app.add_option("--domain,-s", domainPath, "domain file (YAML, e.g. config/domains/case4.yaml)");
  app.add_option("--output,-o", output, "output folder");
  app.add_option("--jobs,-j", jobs, "threads of the sampled domain (the results do not depend on it)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--set", sets, "override a configuration key: --set cases[id=4].normal_error_deg=20 (repeatable)");
  app.add_option("--print-schema", printSchema, "print the domain file's key table (markdown) and exit")
      ->check(CLI::IsMember({"domain"}));
  app.add_flag("--quiet,-q", quiet, "no progress on stderr");
  app.footer("Exit codes: 0 done; 2 bad option, configuration or domain file (nothing written); 3 a file could not "
             "be written (the message names it); 130 interrupted (nothing written).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!printSchema.empty()) {
    std::cout << vpDomainSchemaMarkdown();
    return 0;
  }
  if (domainPath.empty() || output.empty()) {
    std::cerr << "vpprox_domain: give --domain and a non-empty --output (see --help)\n";
    return 2;
  }
  vpCaseConfig cfg;
  vpDomainSpec spec;
  try {
    cfg = loadCaseConfig(configPath);
    applyOverrides(cfg, sets);
    spec = loadDomain(domainPath, cfg);
    for (const std::string &a : spec.arrays)
      for (vpCaseLaw law : spec.laws) vpCaseCertificateProblem(cfg, spec.caseId, a, law);  // refuse before any work
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_domain: " << ex.what() << "\n";
    return 2;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    std::error_code ec;
    fs::create_directories(output, ec);
    if (ec) throw vpWriteError("cannot create the output folder '" + output + "': " + ec.message(), ec.value());
    const vpOutputLock lock(output);
    std::vector<vpDomainResult> results;
    std::vector<vpBudgetRow> budget;
    for (const std::string &a : spec.arrays)
      for (vpCaseLaw law : spec.laws) {
        const std::string what = a + "/" + toString(law);
        if (!quiet) std::fprintf(stderr, "vpprox_domain: %s: certificate and sampled domain\n", what.c_str());
        results.push_back(vpRunDomain(cfg, spec, a, law, static_cast<unsigned int>(jobs),
                                      [&](long d, long n) {
                                        if (!quiet) std::fprintf(stderr, "\r  %s: %ld / %ld initial planes", what.c_str(), d, n);
                                        if (!quiet && d == n) std::fprintf(stderr, "\n");
                                      },
                                      &gInterrupt));
        const vpDomainResult &r = results.back();
        if (!quiet)
          std::fprintf(stderr, "  %s: %s, c = %.4g, %ld of %zu sampled planes converge, initial pose %s\n", what.c_str(),
                       vpProximityCertificate::toString(r.cert.outcome), r.cert.c, r.sampledConverged, r.points.size(),
                       r.initial.certified ? "certified" : "not certified");
        if (spec.budget) {
          if (!quiet) std::fprintf(stderr, "vpprox_domain: %s: error budgets\n", what.c_str());
          const std::vector<vpBudgetRow> rows = vpRunBudget(cfg, spec, a, law, r);
          budget.insert(budget.end(), rows.begin(), rows.end());
        }
        if (gInterrupt.load()) {
          std::cerr << "vpprox_domain: interrupted; nothing written\n";
          return 130;
        }
      }
    vpWriteDomainOutputs(output, cfg, spec, results, budget);
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_domain: " << ex.what() << "\n";
    return 2;
  } catch (const vpProximityException &ex) {
    std::cerr << "vpprox_domain: " << ex.getStringMessage() << "\n";
    return 2;
  } catch (const vpWriteError &ex) {
    std::cerr << "vpprox_domain: " << ex.what() << "\n";
    return 3;
  } catch (const std::runtime_error &ex) {
    if (gInterrupt.load()) {
      std::cerr << "vpprox_domain: interrupted; nothing written\n";
      return 130;
    }
    throw;
  }
  if (!quiet) std::fprintf(stderr, "vpprox_domain: wrote %s/domain.csv, certificate.yaml and summary.md\n", output.c_str());
  return 0;
}
