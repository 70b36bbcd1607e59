// SPDX-License-Identifier: GPL-2.0-or-later
// The rows of a sweep and the files that carry them between processes: the plan (points in
// order), the points.csv line of a point-run, the journal (points.journal.csv) and a shard's
// points.csv and shard.txt, each read back strictly: every row carries a checksum of its bytes and
// of the sweep's fingerprint, so that an edited, duplicated, reordered, torn or corrupted row is
// refused with the file, the line and what is wrong. Kept apart from the runs (vpSweep.cpp, with
// ViSP and Bullet) so that the fuzzer links these readers with the configuration loader only.
#include <casestudy/vpSweep.h>

#include "vpSweepDetail.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include <openssl/evp.h>

using namespace vpSweepDetail;

namespace
{
std::uint64_t splitmix64(std::uint64_t x)
{
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// The law's name as points.csv writes it (toString of vpCaseRunner.h, which the fuzzer does not link).
const char *lawName(vpCaseLaw l) { return l == vpCaseLaw::classical ? "classical" : "new"; }

const char *const kStatuses[] = {"converged", "not-converged", "diverged", "target-lost", "joint-limit", "singular",
                                 "non-finite", "collision", "refused", "error"};

// A measured value: empty, or a finite number written in full (as num() writes it).
bool measuredField(const std::string &s)
{
  if (s.empty()) return true;
  double x = 0;
  const std::from_chars_result r = std::from_chars(s.data(), s.data() + s.size(), x);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(x);
}

std::vector<std::string> splitFields(const std::string &line)
{
  std::vector<std::string> f;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= line.size(); ++i)
    if (i == line.size() || line[i] == ',') {
      f.push_back(line.substr(start, i - start));
      start = i + 1;
    }
  return f;
}

// The fields of a row besides the axes' values: point, array, law, status, 12 values, message.
constexpr std::size_t kRowFields = 17;

// What is wrong with a line that does not parse as a row of the plan (for the messages).
std::string rowProblem(const vpSweepPlan &plan, const std::string &line)
{
  const vpSweepSpec &s = plan.spec();
  const std::vector<std::string> f = splitFields(line);
  const std::size_t nAxes = s.axes.size();
  if (f.size() != kRowFields + nAxes)
    return std::to_string(f.size()) + " fields, a row of this sweep has " + std::to_string(kRowFields + nAxes);
  if (f[0].empty() || f[0].size() > 9 || f[0].find_first_not_of("0123456789") != std::string::npos)
    return "point '" + f[0] + "' is not a point number";
  const std::size_t p = std::stoul(f[0]);
  if (p >= plan.points()) return "point " + f[0] + " is beyond the sweep's " + std::to_string(plan.points()) + " points";
  if (std::find(s.arrays.begin(), s.arrays.end(), f[1]) == s.arrays.end()) return "array '" + f[1] + "' is not run by this sweep";
  bool law = false;
  for (const vpCaseLaw l : s.laws) law = law || f[2] == lawName(l);
  if (!law) return "law '" + f[2] + "' is not run by this sweep";
  for (std::size_t k = 0; k < nAxes; ++k)
    if (f[3 + k] != plan.values(p)[k])
      return "value '" + f[3 + k] + "' of " + s.axes[k].key + " is not point " + f[0] + "'s (" + plan.values(p)[k] + ")";
  const std::string &st = f[3 + nAxes];
  if (std::find(std::begin(kStatuses), std::end(kStatuses), st) == std::end(kStatuses))
    return "status '" + st + "' is not a status of a finished point-run";
  const char *names[] = {"time_to_converge_s", "final_error_true_m", "min_criterion", "min_lambda_min",
                         "predicted_criterion_initial", "predicted_criterion_desired", "t_end_s"};
  for (std::size_t k = 0; k < 7; ++k)
    if (!measuredField(f[4 + nAxes + k])) return std::string(names[k]) + " '" + f[4 + nAxes + k] + "' is not a finite number";
  if (!f[4 + nAxes].empty() && st != "converged") return "time_to_converge_s is set, the status is " + st;
  const char *more[] = {"min_min_re_eig", "predicted_min_re_eig_initial", "predicted_min_re_eig_desired"};
  for (std::size_t k = 0; k < 3; ++k)
    if (!measuredField(f[11 + nAxes + k])) return std::string(more[k]) + " '" + f[11 + nAxes + k] + "' is not a finite number";
  const std::string &ps = f[14 + nAxes];
  if (!ps.empty() && std::find(std::begin(kStatuses), std::end(kStatuses), ps) == std::end(kStatuses))
    return "predicted_status '" + ps + "' is not a status";
  if (!measuredField(f[15 + nAxes])) return "predicted_time_to_converge_s '" + f[15 + nAxes] + "' is not a finite number";
  if (!f[15 + nAxes].empty() && ps != "converged") return "predicted_time_to_converge_s is set, predicted_status is " + ps;
  return "";
}

std::string lineRef(const std::string &name, std::size_t lineNo) { return name + ":" + std::to_string(lineNo); }

const char *const kJournalAllowed = "allowed: the lines vpprox_sweep wrote (remove the file, or only this line and those after it, "
                            "to run their point-runs again)";
}  // namespace

namespace vpSweepDetail
{
std::string sha256Hex(const std::string &bytes)
{
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &n, EVP_sha256(), nullptr) != 1 || n != 32)
    throw std::runtime_error("SHA-256 (OpenSSL libcrypto) failed");
  static const char *const hex = "0123456789abcdef";
  std::string s(64, '0');
  for (unsigned int i = 0; i < 32; ++i) {
    s[2 * i] = hex[md[i] >> 4];
    s[2 * i + 1] = hex[md[i] & 15];
  }
  return s;
}

std::string rowCheck(const std::string &fingerprint, const std::string &row)
{
  return sha256Hex(fingerprint + '\n' + row).substr(0, kCheckDigits);
}

std::string checkedLine(const std::string &fingerprint, const std::string &rowLine)
{
  const std::string row = rowLine.substr(0, rowLine.size() - 1);
  return row + "," + rowCheck(fingerprint, row) + "\n";
}

std::optional<vpSweepRow> parseRow(const vpSweepPlan &plan, const std::string &line, std::size_t &run)
{
  if (!rowProblem(plan, line).empty()) return std::nullopt;
  const std::vector<std::string> f = splitFields(line);
  const vpSweepSpec &s = plan.spec();
  const std::size_t nAxes = s.axes.size();
  vpSweepRow r;
  r.point = std::stoul(f[0]);
  const auto a = std::find(s.arrays.begin(), s.arrays.end(), f[1]);
  std::size_t l = 0;
  for (std::size_t k = 0; k < s.laws.size(); ++k)
    if (f[2] == lawName(s.laws[k])) l = k;
  r.array = f[1];
  r.law = f[2];
  r.values.assign(f.begin() + 3, f.begin() + 3 + static_cast<long>(nAxes));
  std::size_t k = 3 + nAxes;
  for (std::string *x : {&r.status, &r.timeToConverge, &r.finalErrorTrue, &r.minCriterion, &r.minLambdaMin,
                         &r.predictedInitial, &r.predictedDesired, &r.tEnd, &r.minMinReEig, &r.predictedMinReEigInitial,
                         &r.predictedMinReEigDesired, &r.predictedStatus, &r.predictedTimeToConverge, &r.message})
    *x = f[k++];
  run = (r.point * s.arrays.size() + static_cast<std::size_t>(a - s.arrays.begin())) * s.laws.size() + l;
  return r;
}

// A checked line (row, checksum) of a journal or a shard: the row (without its checksum) or a
// vpConfigError naming the file, the line and what is wrong.
std::string checkedRow(const vpSweepPlan &plan, const std::string &fingerprint, const std::string &line,
                       const std::string &where, std::size_t &run, const char *allowed)
{
  const char *const kRemove = allowed;
  if (!line.empty() && line.back() == '\r')
    throw vpConfigError(where + ": the line ends in CR (CR LF line ends: the file was converted or edited); " + kRemove);
  const std::size_t comma = line.rfind(',');
  const std::string row = comma == std::string::npos ? line : line.substr(0, comma);
  const std::string check = comma == std::string::npos ? "" : line.substr(comma + 1);
  if (check.size() != kCheckDigits || check.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw vpConfigError(where + ": no checksum at the end of the line (" + std::to_string(kCheckDigits) +
                        " hex digits); " + kRemove);
  const std::string problem = rowProblem(plan, row);
  if (rowCheck(fingerprint, row) != check)
    throw vpConfigError(where + ": the checksum " + check + " does not match the line's bytes" +
                        (problem.empty() ? "" : " (" + problem + ")") +
                        ": the line was edited or corrupted, or belongs to another sweep; " + kRemove);
  if (!problem.empty()) throw vpConfigError(where + ": not a point-run of this sweep: " + problem + "; " + kRemove);
  parseRow(plan, row, run);
  return row;
}

vpSweepJournalRead readJournalText(const vpSweepPlan &plan, const std::string &text, const std::string &name,
                                   const std::string &magicLine, const std::string &fingerprint, std::size_t begin,
                                   std::size_t end)
{
  vpSweepJournalRead js;
  js.lines.assign(plan.runs(), std::string());
  js.size = text.size();
  std::size_t complete = text.rfind('\n');
  complete = complete == std::string::npos ? 0 : complete + 1;  // bytes of complete lines
  js.complete = complete;
  const std::size_t nm = std::min(text.size(), std::strlen(kJournalMagic));
  if (text.compare(0, nm, kJournalMagic, 0, nm) != 0)
    throw vpConfigError(lineRef(name, 1) + ": not a vpprox_sweep journal; allowed: remove the file, or another output folder (-o)");
  const std::string header = vpSweepHeader(plan.spec());
  std::size_t pos = 0, lineNo = 0;
  std::vector<std::size_t> lineOf(plan.runs(), 0);
  while (pos < complete) {
    const std::size_t eol = text.find('\n', pos);
    const std::string line = text.substr(pos, eol - pos);
    ++lineNo;
    const std::string where = lineRef(name, lineNo);
    if (lineNo == 1) {
      if (line != magicLine)
        throw vpConfigError(where + ": journal of another sweep (" + describeChange(line.substr(std::strlen(kJournalMagic)),
                                                                                    magicLine.substr(std::strlen(kJournalMagic))) +
                            "); allowed: the same inputs (sweep file, configuration, robot data file, --set values, tool "
                            "version), or another output folder (-o), or remove the journal to start again");
    } else if (lineNo == 2) {
      if (line + "\n" != header)
        throw vpConfigError(where + ": journal header differs from this sweep's" +
                            (!line.empty() && line.back() == '\r' ? std::string(" (CR LF line ends: the file was converted or edited)") : "") +
                            "; allowed: remove the file");
    } else {
      std::size_t run = 0;
      const std::string row = checkedRow(plan, fingerprint, line, where, run, kJournalAllowed);
      if (run < begin || run >= end)
        throw vpConfigError(where + ": point-run " + std::to_string(run) + " is outside this command's range [" +
                            std::to_string(begin) + ", " + std::to_string(end) + "); " + kJournalAllowed);
      if (lineOf[run])
        throw vpConfigError(where + ": point-run " + std::to_string(run) + " again (already at line " +
                            std::to_string(lineOf[run]) + "): a duplicated line; " + kJournalAllowed);
      lineOf[run] = lineNo;
      js.lines[run] = row + "\n";
      ++js.done;
    }
    pos = eol + 1;
  }
  js.headerComplete = lineNo >= 2;
  return js;
}

std::string describeChange(const std::string &theirs, const std::string &ours)
{
  // Both are "fingerprint=<hex> part=<hash> ...": name the parts that differ.
  auto parts = [](const std::string &s) {
    std::vector<std::pair<std::string, std::string>> kv;
    std::size_t i = 0;
    while (i < s.size()) {
      std::size_t j = s.find(' ', i);
      if (j == std::string::npos) j = s.size();
      const std::string w = s.substr(i, j - i);
      const std::size_t eq = w.find('=');
      if (eq != std::string::npos) kv.emplace_back(w.substr(0, eq), w.substr(eq + 1));
      i = j + 1;
    }
    return kv;
  };
  const auto a = parts(theirs), b = parts(ours);
  auto get = [](const std::vector<std::pair<std::string, std::string>> &kv, const std::string &k) {
    for (const auto &p : kv)
      if (p.first == k) return p.second;
    return std::string();
  };
  std::string changed;
  for (const auto &p : b) {
    if (p.first == "fingerprint") continue;
    const std::string old = get(a, p.first);
    if (old != p.second)
      changed += (changed.empty() ? "" : ", ") + p.first + " (" + (old.empty() ? "not recorded" : old) + " -> " + p.second + ")";
  }
  const std::string fa = printableText(get(a, "fingerprint").empty() ? theirs : get(a, "fingerprint"));
  const std::string crlf = theirs.find('\r') != std::string::npos ? " (CR LF line ends: the file was converted or edited)" : "";
  if (get(a, "tool").empty())
    return "fingerprint " + fa + ", written by another version of vpprox_sweep; this command's " + get(b, "fingerprint") + crlf;
  if (changed.empty()) return "fingerprint " + fa + ", this command's " + get(b, "fingerprint") + crlf;
  return "changed: " + changed + crlf;
}

std::string printableText(const std::string &s)
{
  std::string o;
  for (const char c : s.substr(0, 200)) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char b[8];
      std::snprintf(b, sizeof(b), "\\x%02x", u);
      o += b;
    } else {
      o += c;
    }
  }
  return o + (s.size() > 200 ? "..." : "");
}

std::string shardRowsText(const vpSweepPlan &plan, const std::string &text, const std::string &name,
                          const std::string &fingerprint, std::size_t k, std::size_t n, std::vector<vpSweepRow> &rows)
{
  const std::string header = vpSweepHeader(plan.spec());
  const std::string checkedHeader = header.substr(0, header.size() - 1) + ",check\n";
  const auto [begin, end] = vpSweepShardRange(plan.runs(), k, n);
  if (text.compare(0, checkedHeader.size(), checkedHeader) != 0)
    throw vpConfigError(lineRef(name, 1) + ": not a shard's points.csv of this sweep (its header differs; allowed: the "
                        "header vpprox_sweep --shard writes, ending in ',check')");
  std::string csv;
  std::size_t pos = checkedHeader.size(), expect = begin, lineNo = 1;
  while (pos < text.size()) {
    const std::size_t eol = text.find('\n', pos);
    ++lineNo;
    const std::string where = lineRef(name, lineNo);
    if (eol == std::string::npos) throw vpConfigError(where + ": the last line is incomplete (no line end)");
    if (expect >= end)
      throw vpConfigError(where + ": more lines than the " + std::to_string(end - begin) + " point-runs of shard " +
                          std::to_string(k) + "/" + std::to_string(n) + " (a duplicated line?)");
    std::size_t run = 0;
    const std::string row = checkedRow(plan, fingerprint, text.substr(pos, eol - pos), where, run,
                                       "allowed: the points.csv vpprox_sweep --shard wrote (rerun the shard)");
    if (run != expect)
      throw vpConfigError(where + ": point-run " + std::to_string(run) + ", expected " + std::to_string(expect) +
                          " (shard " + std::to_string(k) + "/" + std::to_string(n) + " holds point-runs " +
                          std::to_string(begin) + " to " + std::to_string(end - 1) + " in order: a line moved or duplicated)");
    std::size_t r2 = 0;
    rows.push_back(*parseRow(plan, row, r2));
    csv += row + "\n";
    ++expect;
    pos = eol + 1;
  }
  if (expect != end)
    throw vpConfigError(name + ": " + std::to_string(expect - begin) + " point-runs, shard " + std::to_string(k) + "/" +
                        std::to_string(n) + " has " + std::to_string(end - begin) + " (lines missing)");
  return csv;
}

vpSweepShardInfo parseShardInfo(const std::string &text, const std::string &name)
{
  vpSweepShardInfo s;
  std::size_t pos = 0, lineNo = 0;
  while (pos < text.size()) {
    std::size_t eol = text.find('\n', pos);
    ++lineNo;
    const std::string where = lineRef(name, lineNo);
    if (eol == std::string::npos) throw vpConfigError(where + ": the last line is incomplete (no line end)");
    const std::string line = text.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r')
      throw vpConfigError(where + ": the line ends in CR (CR LF line ends: the file was converted or edited)");
    if (lineNo == 1) {
      const std::string magic = "vpprox_sweep shard ";
      const std::size_t slash = line.find('/');
      std::uint64_t k = 0, n = 0;
      bool ok = line.compare(0, magic.size(), magic) == 0 && slash != std::string::npos;
      if (ok) {
        const char *b = line.data() + magic.size(), *m = line.data() + slash, *e = line.data() + line.size();
        const auto rk = std::from_chars(b, m, k);
        const auto rn = std::from_chars(m + 1, e, n);
        ok = rk.ec == std::errc() && rk.ptr == m && b != m && rn.ec == std::errc() && rn.ptr == e && m + 1 != e;
      }
      if (!ok || k < 1 || k > n || n > kMaxShards)
        throw vpConfigError(where + ": '" + printableText(line) + "' is not a shard description; allowed: 'vpprox_sweep shard k/N' with 1 <= k <= N <= " +
                            std::to_string(kMaxShards));
      s.k = static_cast<std::size_t>(k);
      s.n = static_cast<std::size_t>(n);
      continue;
    }
    const std::size_t sp = line.find(' ');
    const std::string key = line.substr(0, sp), value = sp == std::string::npos ? "" : line.substr(sp + 1);
    if (key == "fingerprint") s.fingerprint = value;
    else if (key == "parts") s.parts = value;
    else if (key == "cwd") s.cwd = value;
    else if (key == "config") s.configPath = value;
    else if (key == "sweep") s.sweepPath = value;
    else if (key == "set") s.sets.push_back(value);
    else throw vpConfigError(where + ": unknown line '" + printableText(line) + "'; allowed: the lines vpprox_sweep --shard writes");
  }
  if (lineNo == 0) throw vpConfigError(lineRef(name, 1) + ": empty; allowed: the shard.txt vpprox_sweep --shard writes");
  if (s.fingerprint.size() != 64 || s.fingerprint.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw vpConfigError(name + ": no fingerprint line (64 hex digits); allowed: the shard.txt vpprox_sweep --shard writes");
  if (s.sweepPath.empty() || s.configPath.empty())
    throw vpConfigError(name + ": no config or sweep line; allowed: the shard.txt vpprox_sweep --shard writes");
  return s;
}
}  // namespace vpSweepDetail

std::uint32_t vpSweepPointSeed(std::uint64_t sweepSeed, std::size_t p)
{
  return static_cast<std::uint32_t>(splitmix64(splitmix64(sweepSeed) + static_cast<std::uint64_t>(p)) >> 32);
}

vpSweepPlan::vpSweepPlan(const vpCaseConfig &cfg, const vpSweepSpec &spec) : m_cfg(cfg), m_spec(spec)
{
  const std::size_t nAxes = spec.axes.size();
  if (spec.design == vpSweepSpec::Design::grid) {
    std::size_t P = 1;
    for (const auto &a : spec.axes) P *= a.values.size();
    m_values.assign(P, std::vector<std::string>(nAxes));
    for (std::size_t p = 0; p < P; ++p) {
      std::size_t rest = p;  // row-major: the last axis fastest
      for (std::size_t k = nAxes; k-- > 0;) {
        const std::size_t n = spec.axes[k].values.size();
        m_values[p][k] = spec.axes[k].values[rest % n];
        rest /= n;
      }
    }
  } else {
    std::mt19937_64 gen(spec.seed);
    m_values.assign(spec.randomPoints, std::vector<std::string>(nAxes));
    for (std::size_t p = 0; p < spec.randomPoints; ++p)
      for (std::size_t k = 0; k < nAxes; ++k) {
        const vpSweepAxis &a = spec.axes[k];
        const double u = static_cast<double>(gen() >> 11) * 0x1.0p-53;  // [0, 1)
        if (a.isRange) {
          m_values[p][k] = num(a.start + (a.stop - a.start) * u);
        } else {
          const std::size_t i = std::min(a.values.size() - 1, static_cast<std::size_t>(u * static_cast<double>(a.values.size())));
          m_values[p][k] = a.values[i];
        }
      }
  }
}

vpCaseConfig vpSweepPlan::pointConfig(std::size_t p) const
{
  std::vector<std::pair<std::string, std::string>> ov;
  ov.emplace_back("sensors.seed", std::to_string(vpSweepPointSeed(m_spec.seed, p)));
  for (std::size_t k = 0; k < m_spec.axes.size(); ++k) axisOverrides(m_spec.axes[k], m_values[p][k], ov);
  return withOverrides(m_cfg, ov);
}

std::string vpSweepHeader(const vpSweepSpec &spec)
{
  std::string h = "point,array,law";
  for (const auto &a : spec.axes) h += "," + a.key;
  h += ",status,time_to_converge_s,final_error_true_m,min_criterion,min_lambda_min,predicted_criterion_initial,"
       "predicted_criterion_desired,t_end_s,min_min_re_eig,predicted_min_re_eig_initial,predicted_min_re_eig_desired,"
       "predicted_status,predicted_time_to_converge_s,message\n";
  return h;
}

std::string vpSweepRowText(const vpSweepRow &r)
{
  std::string s = std::to_string(r.point) + "," + r.array + "," + r.law;
  for (const auto &v : r.values) s += "," + v;
  for (const std::string *f : {&r.status, &r.timeToConverge, &r.finalErrorTrue, &r.minCriterion, &r.minLambdaMin,
                               &r.predictedInitial, &r.predictedDesired, &r.tEnd, &r.minMinReEig,
                               &r.predictedMinReEigInitial, &r.predictedMinReEigDesired, &r.predictedStatus,
                               &r.predictedTimeToConverge, &r.message})
    s += "," + *f;
  s += '\n';
  return s;
}

std::pair<std::size_t, std::size_t> vpSweepShardRange(std::size_t runs, std::size_t k, std::size_t n)
{
  // runs <= kMaxPoints x arrays x laws and n <= kMaxShards: runs * k fits in 64 bits.
  return {runs * (k - 1) / n, runs * k / n};
}
