// SPDX-License-Identifier: GPL-2.0-or-later
// vpprox_stability_map: the stability criterion of section III (eq. 16-18, 28-29) as a function
// of the model errors, without simulation: at the desired pose and at the configured initial
// pose, for both arrays and both laws. Explains where a case sits relative to the stability
// boundary. Thin: configuration + the servo library only.
//
//   vpprox_stability_map -o results            # results/stability_map.csv
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include <CLI/CLI.hpp>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityStability.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpOutputFile.h>
#include <casestudy/vpPackagePaths.h>

namespace
{
constexpr double kDeg = M_PI / 180.0;

struct Pose {
  const char *name;
  vpPlane ePlane;  // target plane in F_E
};

// Criterion of the law in use (true L times the inverse used), and lambda_m.
char gAxis = 'z';  // axis of F_E about which the estimated normal is turned (the paper: z)

bool evaluate(const vpProximityArray &trueArray, const vpProximityArray &estArray, const vpPlane &ePlane, double theta,
              bool classical, double &criterion, double &lambdaMin)
{
  vpColVector n(3);
  n[0] = ePlane.getA();
  n[1] = ePlane.getB();
  n[2] = ePlane.getC();
  // n^_T = R_z(theta) n_T (Section IV-B); R_x for the --normal-axis x what-if.
  const vpColVector nHat = vpRotationMatrix(gAxis == 'z' ? vpRxyzVector(0.0, 0.0, theta) : vpRxyzVector(theta, 0.0, 0.0)) * n;
  // The shared prediction (as vpprox_sweep's): noise-free readings, true L_e times the law's inverse.
  const std::optional<vpStabilityResult> r =
      vpPredictStability(trueArray, estArray, ePlane, nHat, classical ? vpCaseLaw::classical : vpCaseLaw::newLaw);
  if (!r) return false;
  criterion = r->criterion;
  lambdaMin = r->lambdaMin;
  return true;
}
}  // namespace

// The whole program; main() turns a write error into exit code 3.
static int run(int argc, char **argv)
{
  CLI::App app{"Stability criterion min(O_i - rho_i) (eq. 18) and lambda_m (eq. 16) of both laws versus the "
               "surface-normal error theta (exact extrinsics) and versus the extrinsic alpha error (exact "
               "normal, r^ = d^ = 1.2), at the desired and initial poses of the configuration."};
  std::string configPath = vpDefaultConfigFile();  // installed or source tree (vpPackagePaths.h)
  std::string output = "results";
  double thetaMax = 60.0, alphaMax = 40.0;
  app.add_option("--config,-c", configPath, "configuration file (YAML)")->capture_default_str();
  app.add_option("--output,-o", output, "output folder")->capture_default_str();
  // CLI::Range lets NaN through (every comparison with NaN is false): finite numbers only, first.
  const CLI::Validator finite(
      [](std::string &s) {
        char *end = nullptr;
        const double x = std::strtod(s.c_str(), &end);
        const bool ok = end != s.c_str() && *end == '\0' && std::isfinite(x);
        return ok ? std::string() : "Value " + s + " is not a finite number";
      },
      "FINITE");
  app.add_option("--theta-max", thetaMax, "largest normal error (deg)")->check(finite)->check(CLI::Range(1.0, 89.0));
  app.add_option("--alpha-max", alphaMax, "largest alpha error (deg)")->check(finite)->check(CLI::Range(1.0, 80.0));
  std::string axis = "z";
  app.add_option("--normal-axis", axis, "axis of F_E of the normal error: z (the paper) or x (what-if)")
      ->check(CLI::IsMember({"x", "z"}));
  app.footer("Exit codes: 0 written; 2 bad option or configuration (nothing written); 3 the output folder or file "
             "could not be written (the message names it; the CSV appears whole or not at all).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError &e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  gAxis = axis[0];

  vpCaseConfig cfg;
  try {
    cfg = loadCaseConfig(configPath);
  } catch (const vpConfigError &ex) {
    std::cerr << "vpprox_stability_map: configuration error: " << ex.what() << "\n";
    return 2;
  }
  // Plane in F_E at the desired pose (y_E = -D) and at the initial pose (turned by rx, rz about
  // the origin of F_E, origin at distance_m): n_i = R^T (0, 1, 0), D_i = distance_m.
  const Pose poses[] = {{"desired", vpCasePosePlane(cfg, vpCasePose::desired)},
                        {"initial", vpCasePosePlane(cfg, vpCasePose::initial)}};

  std::error_code ec;
  std::filesystem::create_directories(output, ec);
  if (ec) throw vpWriteError("cannot create the output folder '" + output + "': " + ec.message(), ec.value());
  const std::string path =
      (std::filesystem::path(output) / (axis == "z" ? "stability_map.csv" : "stability_map_axis_" + axis + ".csv")).string();
  vpAtomicFile f(path);  // whole or not at all: renamed into place by commit() below
  f.write("sweep,error_deg,array,law,pose,criterion,lambda_min\n");
  char buf[256];
  for (const vpCaseArrayConfig &a : cfg.arrays) {
    const vpProximityArray trueArray = vpCaseScene::makeArray(a, a.sensors);
    for (const Pose &p : poses)
      for (bool classical : {true, false}) {
        double firstNegative = NAN, firstLambdaNegative = NAN;
        // Sweep 1: normal error theta, exact extrinsics (case IV family).
        for (double th = 0.0; th <= thetaMax + 1e-9; th += 0.5) {
          double c = 0, l = 0;
          if (!evaluate(trueArray, trueArray, p.ePlane, th * kDeg, classical, c, l)) continue;
          if (std::isnan(firstNegative) && c <= 0) firstNegative = th;
          if (std::isnan(firstLambdaNegative) && l <= 0) firstLambdaNegative = th;
          std::snprintf(buf, sizeof(buf), "theta,%.1f,%s,%s,%s,%.9g,%.9g\n", th, a.name.c_str(),
                        classical ? "classical" : "new", p.name, c, l);
          f.write(buf);
        }
        auto deg = [](double x) {
          char b[32];
          std::snprintf(b, sizeof(b), "%.1f deg", x);
          return std::isnan(x) ? std::string("never (in range)") : std::string(b);
        };
        std::printf("%-9s %-9s %-7s: theta sweep: criterion <= 0 from %s, lambda_m <= 0 from %s\n", a.name.c_str(),
                    classical ? "classical" : "new", p.name, deg(firstNegative).c_str(),
                    deg(firstLambdaNegative).c_str());
        // Sweep 2: alpha errors +a on ring 1, -a on ring 2, r^ = d^ = 1.2 (Tables II-III), exact normal.
        firstNegative = firstLambdaNegative = NAN;
        for (double al = 0.0; al <= alphaMax + 1e-9; al += 0.5) {
          std::vector<vpCaseSensorExtrinsics> est = a.sensors;
          for (auto &s : est) {
            s.alpha += (s.ring == 1 ? al : -al) * kDeg;
            s.r *= 1.2;
            s.d *= 1.2;
          }
          double c = 0, l = 0;
          bool ok = false;
          try {
            ok = evaluate(trueArray, vpCaseScene::makeArray(a, est), p.ePlane, 0.0, classical, c, l);
          } catch (const vpProximityException &) {
          }
          if (!ok) continue;
          if (std::isnan(firstNegative) && c <= 0) firstNegative = al;
          if (std::isnan(firstLambdaNegative) && l <= 0) firstLambdaNegative = al;
          std::snprintf(buf, sizeof(buf), "alpha,%.1f,%s,%s,%s,%.9g,%.9g\n", al, a.name.c_str(),
                        classical ? "classical" : "new", p.name, c, l);
          f.write(buf);
        }
        std::printf("%-9s %-9s %-7s: alpha sweep (r^, d^ = 1.2): criterion <= 0 from %s, lambda_m <= 0 from %s\n",
                    a.name.c_str(), classical ? "classical" : "new", p.name, deg(firstNegative).c_str(),
                    deg(firstLambdaNegative).c_str());
      }
  }
  f.commit();
  std::printf("vpprox_stability_map: wrote %s\n", path.c_str());
  return 0;
}

int main(int argc, char **argv)
{
  try {
    return run(argc, argv);
  } catch (const vpWriteError &ex) {  // the temporary is already removed: no partial CSV
    std::cerr << "vpprox_stability_map: " << ex.what() << "\n";
    return 3;
  }
}
