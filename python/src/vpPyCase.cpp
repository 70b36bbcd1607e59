// SPDX-License-Identifier: GPL-2.0-or-later
// The case-study runner and the sweeps, bound through their highest-level calls only: a case is
// loadCaseConfig + applyOverrides + runCase (the calls of vpprox_case), a sweep loadSweep +
// vpSweepPlan + runSweep (those of vpprox_sweep). The rows are read back from the CSV the runner
// wrote: the numbers are the CSV's (shortest round-trip text, parsed by std::from_chars: the same
// doubles), and the bytes are the CLI's.
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <pybind11/stl.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpPackagePaths.h>
#include <casestudy/vpSweep.h>

#include "vpPyConvert.h"

namespace fs = std::filesystem;

namespace vpPy
{
using namespace pybind11::literals;

namespace
{
//! A finished run: the runner's summary and the rows of its CSV.
struct PyCaseRun {
  vpRunResult result;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  //!< one vector per column
  std::string csvPath;                    //!< the CSV kept (empty: it was a temporary)
};

// Reads the run CSV the runner wrote (header, then rows of numbers).
void readRunCsv(const std::string &path, PyCaseRun &run)
{
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the run's CSV '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error("the run's CSV '" + path + "' is empty");
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) run.columns.push_back(c);
  run.data.assign(run.columns.size(), {});
  std::size_t lineNo = 1;
  while (std::getline(in, line)) {
    ++lineNo;
    const char *p = line.data(), *end = line.data() + line.size();
    for (std::size_t k = 0; k < run.columns.size(); ++k) {
      double x = 0.0;
      const auto r = std::from_chars(p, end, x);
      if (r.ec != std::errc())
        throw std::runtime_error("the run's CSV '" + path + "' line " + std::to_string(lineNo) + ": column " +
                                 run.columns[k] + " is not a number");
      run.data[k].push_back(x);
      p = r.ptr;
      if (k + 1 < run.columns.size()) {
        if (p == end || *p != ',')
          throw std::runtime_error("the run's CSV '" + path + "' line " + std::to_string(lineNo) + ": too few columns");
        ++p;
      }
    }
    if (p != end) throw std::runtime_error("the run's CSV '" + path + "' line " + std::to_string(lineNo) + ": too many columns");
  }
}

// The configuration from the file \p config (empty: the package's paper.yaml), or from the YAML (or
// JSON) text \p text when given (a dict on the Python side), then the --set values.
vpCaseConfig loadConfig(const std::string &config, const std::vector<std::string> &sets,
                        const std::optional<std::string> &text = std::nullopt)
{
  vpCaseConfig cfg = text ? loadCaseConfigFromString(*text, "<configuration dict>")
                          : loadCaseConfig(config.empty() ? vpDefaultConfigFile() : config);
  applyOverrides(cfg, sets);  // all applied, then validated once (as vpprox_case --set)
  return cfg;
}

vpCaseLaw parseLaw(const std::string &law)
{
  if (law == "classical") return vpCaseLaw::classical;
  if (law == "new") return vpCaseLaw::newLaw;
  throw py::value_error("argument 'law': '" + law + "' refused; allowed: 'classical', 'new'");
}

PyCaseRun runOne(const std::string &config, int caseId, const std::string &array, const std::string &law,
                 const std::string &plant, const std::vector<std::string> &sets, const std::optional<std::string> &csv,
                 const std::optional<std::string> &configText)
{
  vpRunSpec spec;
  spec.caseId = caseId;
  spec.array = array;
  spec.law = parseLaw(law);
  const auto kind = parsePlantKind(plant);
  if (!kind) throw py::value_error("argument 'plant': '" + plant + "' refused; allowed: 'bullet', 'kinematic'");
  spec.plant = *kind;

  PyCaseRun run;
  std::string tmpDir;
  {
    py::gil_scoped_release release;
    const vpCaseConfig cfg = loadConfig(config, sets, configText);
    cfg.caseById(caseId);  // vpConfigError naming the ids and arrays the configuration has
    cfg.array(array);
    if (csv) {
      spec.csvPath = *csv;
      run.csvPath = *csv;
    } else {
      std::string tmpl = (fs::temp_directory_path() / "vpprox_py.XXXXXX").string();
      if (!mkdtemp(tmpl.data())) throw std::runtime_error("cannot create a temporary folder for the run's CSV");
      tmpDir = tmpl;
      spec.csvPath = tmpDir + "/run.csv";
    }
    try {
      run.result = runCase(cfg, spec);
      readRunCsv(spec.csvPath, run);
    } catch (...) {
      if (!tmpDir.empty()) fs::remove_all(tmpDir);
      throw;
    }
    if (!tmpDir.empty()) fs::remove_all(tmpDir);
  }
  return run;
}

py::dict rowsDict(const PyCaseRun &r)
{
  py::dict d;
  for (std::size_t k = 0; k < r.columns.size(); ++k) {
    py::array_t<double> a(static_cast<py::ssize_t>(r.data[k].size()));
    std::copy(r.data[k].begin(), r.data[k].end(), a.mutable_data());
    d[py::str(r.columns[k])] = a;
  }
  return d;
}
}  // namespace

void bindCase(py::module_ &m)
{
  py::class_<PyCaseRun>(m, "CaseRun",
                        "One closed-loop run of the case study (a row of summary.csv and the rows of its CSV).")
      .def_property_readonly("caseId", [](const PyCaseRun &r) { return r.result.spec.caseId; })
      .def_property_readonly("array", [](const PyCaseRun &r) { return r.result.spec.array; })
      .def_property_readonly("law", [](const PyCaseRun &r) { return std::string(toString(r.result.spec.law)); })
      .def_property_readonly("plant", [](const PyCaseRun &r) { return std::string(toString(r.result.spec.plant)); })
      .def_property_readonly("status", [](const PyCaseRun &r) { return std::string(toString(r.result.status)); },
                             "the run status of summary.csv: converged, not-converged, diverged, target-lost, ...")
      .def_property_readonly("message", [](const PyCaseRun &r) { return r.result.message; }, "why it stopped")
      .def_property_readonly("tEnd", [](const PyCaseRun &r) { return r.result.tEnd; }, "time of the last row (s)")
      .def_property_readonly("steps", [](const PyCaseRun &r) { return r.result.steps; }, "logged control steps")
      .def_property_readonly("initialErrorTrue", [](const PyCaseRun &r) { return r.result.initialErrorTrue; })
      .def_property_readonly("finalErrorTrue", [](const PyCaseRun &r) { return r.result.finalErrorTrue; })
      .def_property_readonly("timeToConverge", [](const PyCaseRun &r) { return r.result.timeToConverge; },
                             "first t after which max_i |e_true_i| < threshold, or None")
      .def_property_readonly("minCriterion", [](const PyCaseRun &r) { return r.result.minCriterion; },
                             "min over the run of min(O_i - rho_i), eq. (18)")
      .def_property_readonly("minLambdaMin", [](const PyCaseRun &r) { return r.result.minLambdaMin; },
                             "min over the run of lambda_m, eq. (16)")
      .def_property_readonly("minMinReEig", [](const PyCaseRun &r) { return r.result.minMinReEig; },
                             "min over the run of min Re(eig M), eq. (14)")
      .def_property_readonly("initialReadings", [](const PyCaseRun &r) { return r.result.initialReadings; },
                             "noise-free readings at t = 0 (m)")
      .def_property_readonly("columns", [](const PyCaseRun &r) { return r.columns; }, "the CSV's column names")
      .def_property_readonly("rows", &rowsDict,
                             "dict column name -> float64 array (one entry per control step), the CSV's numbers")
      .def_property_readonly(
          "csvPath", [](const PyCaseRun &r) -> py::object { if (r.csvPath.empty()) return py::none();
            return py::str(r.csvPath); },
          "the CSV written (None when it was a temporary)")
      .def("__repr__", [](const PyCaseRun &r) {
        return "<CaseRun case " + std::to_string(r.result.spec.caseId) + " " + r.result.spec.array + " " +
               toString(r.result.spec.law) + ": " + toString(r.result.status) + ", " + std::to_string(r.result.steps) +
               " steps>";
      });

  m.def("_runCase", &runOne, "config"_a, "case"_a, "array"_a, "law"_a, "plant"_a, "overrides"_a, "csv"_a,
        "configText"_a,
        "Runs one case (vpprox_case --case --array --law); releases the GIL.");
  m.def(
      "writeSummary",
      [](const std::string &path, const std::vector<const PyCaseRun *> &runs) {
        std::vector<vpRunResult> results;
        for (const PyCaseRun *r : runs) results.push_back(r->result);
        py::gil_scoped_release release;
        writeSummary(path, results);
      },
      "path"_a, "runs"_a, "Writes summary.csv (one row per run, the columns of vpprox_case's), atomically.");
  m.def("defaultConfigFile", &vpDefaultConfigFile, "The package's config/paper.yaml.");
  m.def("packageRoot", &vpPackageRoot, "The folder holding config/ and data/ (installed, or the source tree).");
  m.def(
      "_runSweep",
      [](const std::string &config, const std::string &sweep, const std::string &outDir, int jobs,
         const std::vector<std::string> &sets, bool quiet) {
        if (jobs < 1) throw py::value_error("argument 'jobs': " + std::to_string(jobs) + " refused; allowed: >= 1");
        py::gil_scoped_release release;
        const vpCaseConfig cfg = loadConfig(config, sets);
        const vpSweepSpec spec = loadSweep(sweep, cfg);
        const vpSweepPlan plan(cfg, spec);
        vpSweepOptions opt;
        opt.outDir = outDir;
        opt.jobs = jobs;
        opt.quiet = quiet;
        opt.provenance = vpSweepProvenanceOf(spec, cfg);
        return runSweep(plan, opt);
      },
      "config"_a, "sweep"_a, "outDir"_a, "jobs"_a, "overrides"_a, "quiet"_a,
      "Runs a sweep (vpprox_sweep -c config sweep -o outDir -j jobs): points.csv and summary.md; releases the GIL.");
}
}  // namespace vpPy
