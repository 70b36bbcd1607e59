// SPDX-License-Identifier: GPL-2.0-or-later
// Internal to the sweep (not installed): what the sweep file's loader (vpSweepFile.cpp) and the
// sweep's runs (vpSweep.cpp) share.
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <casestudy/vpSweep.h>

namespace vpSweepDetail
{
constexpr std::size_t kMaxPoints = 1000000;  // a sweep of a million points is days of Bullet
constexpr std::size_t kMaxValues = 100000;   // per axis
constexpr std::size_t kMaxAxes = 8;
constexpr std::size_t kMaxShards = 100000;   // --shard k/N: N at most this
constexpr std::size_t kCheckDigits = 16;     // a row's checksum: the first 64 bits of a SHA-256, in hex
constexpr std::size_t kMaxJournalBytes = std::size_t(1) << 34;  // journals and shards' points.csv
constexpr std::size_t kMaxShardInfoBytes = 1 << 20;            // shard.txt
/*! The most bytes a journal or a shard's points.csv of \p runs point-runs may hold (8 KiB a line). */
inline std::size_t maxRowsBytes(std::size_t runs) { return std::min(kMaxJournalBytes, (runs + 2) * 8192); }
inline const char *const kJournalMagic = "# vpprox_sweep journal ";

/*! Shortest text that reads back to the same double (as vpCsvLog). */
std::string num(double x);
/*! A value of an axis: a scalar that fits in a CSV field. */
bool csvSafe(const std::string &s);
/*! The axis keys (its own and the linked ones) set to the value \p v, appended to \p ov. */
void axisOverrides(const vpSweepAxis &axis, const std::string &v, std::vector<std::pair<std::string, std::string>> &ov);
/*! \p cfg with the overrides \p ov added and the whole re-validated at once. */
vpCaseConfig withOverrides(const vpCaseConfig &cfg, const std::vector<std::pair<std::string, std::string>> &ov);
std::vector<std::string> caseIds(const vpCaseConfig &cfg);

/*! SHA-256 of \p bytes (OpenSSL libcrypto), 64 lower-case hex digits. */
std::string sha256Hex(const std::string &bytes);
/*! The checksum of a row (its bytes without '\n'): the first kCheckDigits hex digits of
    SHA-256(fingerprint '\n' row), so that a row of another sweep fails it too. */
std::string rowCheck(const std::string &fingerprint, const std::string &row);
/*! \p rowLine (a points.csv line with its '\n') with ",<checksum>" before the '\n'. */
std::string checkedLine(const std::string &fingerprint, const std::string &rowLine);
/*! A line of points.csv (without '\n') back into a row: every field checked (point, array, law,
    the point's axis values, a known status, finite numbers, no time to converge unless
    converged); nullopt if it is not a row of \p plan. */
std::optional<vpSweepRow> parseRow(const vpSweepPlan &plan, const std::string &line, std::size_t &run);
/*! A checked line (row ',' checksum) of file \p where ("name:line"): the row without its checksum.
    \throw vpConfigError naming \p where and what is wrong (CR LF, no checksum, a checksum that does
    not match the bytes, a field that is not this sweep's), ending with \p allowed. */
std::string checkedRow(const vpSweepPlan &plan, const std::string &fingerprint, const std::string &line,
                       const std::string &where, std::size_t &run, const char *allowed);
/*! Printable form of a text of a file (control bytes as \xNN, at most 200 characters). */
std::string printableText(const std::string &s);
/*! "changed since it was written: config (a -> b), ..." from two parts lines (key=value words). */
std::string describeChange(const std::string &theirs, const std::string &ours);

/*! What a journal holds: the complete lines of finished point-runs, by run index. */
struct vpSweepJournalRead {
  bool headerComplete{false};
  std::size_t size{0}, complete{0};  // bytes in the file, bytes of its complete lines
  std::vector<std::string> lines;    // by run index, rows without checksum, with '\n'; empty: not done
  std::size_t done{0};
};
/*! Reads the text of a journal (file \p name): line 1 must be \p magicLine, line 2 the header,
    then checked rows of point-runs in [begin, end), each at most once. A torn last line (no '\n')
    is not read (the caller drops it). \throw vpConfigError naming the file, the line and what is
    wrong. */
vpSweepJournalRead readJournalText(const vpSweepPlan &plan, const std::string &text, const std::string &name,
                                   const std::string &magicLine, const std::string &fingerprint, std::size_t begin,
                                   std::size_t end);

/*! The rows of the points.csv text of shard \p k of \p n (file \p name): the checked header,
    then exactly the shard's point-runs in order, each checked against \p fingerprint. Appends the
    rows to \p rows. \return the rows' lines without their checksums. \throw vpConfigError. */
std::string shardRowsText(const vpSweepPlan &plan, const std::string &text, const std::string &name,
                          const std::string &fingerprint, std::size_t k, std::size_t n, std::vector<vpSweepRow> &rows);

/*! shard.txt of a shard folder. */
struct vpSweepShardInfo {
  std::size_t k{0}, n{0};
  std::string fingerprint, parts, cwd, configPath, sweepPath;
  std::vector<std::string> sets;
};
/*! Parses shard.txt (file \p name): k/N checked as 64-bit numbers, 1 <= k <= N <= kMaxShards,
    before anything is allocated from them. \throw vpConfigError. */
vpSweepShardInfo parseShardInfo(const std::string &text, const std::string &name);
}  // namespace vpSweepDetail
