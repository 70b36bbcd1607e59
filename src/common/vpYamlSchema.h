// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpYamlSchema.h
  \brief Internal, header-only (not installed, not in include/): the strict YAML reading and the
  schema machinery shared by every input file of the project: the case-study configuration
  (config/paper.yaml, src/casestudy/vpCaseConfig.cpp), the sweep files (config/sweeps/, src/casestudy/vpSweepFile.cpp)
  and the robot data file (data/panda.yaml, src/sim/vpPandaModel.cpp).

  Header-only on purpose: the simulation library (public) and the case-study library (internal)
  both use it without one depending on the other and without a new library target; every
  function is inline and identical in both, so the two copies are one under the ODR. Every
  reader throws vpYamlSchema::Error; each library turns it into its own error type
  (vpConfigError, vpSimException) at its entry points.

  A schema is a table of entries, one per key: its path (`control.lambda`,
  `arrays.<name>.sensors[].r`: `<name>` a map of named entries, `[]` a list), its type, range,
  default, unit and a one-line doc, and the setter that stores the value. vpYamlSchema::Schema
  walks a document with it (unknown keys with the closest allowed one, missing required keys,
  types and ranges, defaults), then checks its cross-key rules; the same table prints the
  documentation (the README's markdown tables and the key comments of a YAML file) and the fuzz
  dictionary.
*/
#pragma once

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

namespace vpYamlSchema
{
/*! An input error: the message names the file (with the line when known), the key, the value
    and what is allowed. */
class Error : public std::runtime_error
{
public:
  explicit Error(const std::string &msg) : std::runtime_error(msg) {}
};

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxTextBytes = 1u << 20;  // an input file is a few kB
constexpr int kMaxNesting = 64;                   // the schemas nest 5 levels

/*! A number as it appears in messages ("%.10g"). */
inline std::string fmtNum(double x)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", x);
  return buf;
}

/*! A value as it appears in messages: printable, at most 60 characters. */
inline std::string printable(const std::string &s)
{
  std::string out;
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      out += c;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", u);
      out += buf;
    }
    if (out.size() > 60) {
      out += "...";
      break;
    }
  }
  return out;
}

/*! "nothing", "an empty value", "'text'", "a list", "a map". */
inline std::string describe(const YAML::Node &n)
{
  if (!n.IsDefined())
    return "nothing";
  switch (n.Type()) {
  case YAML::NodeType::Null:
    return "an empty value";
  case YAML::NodeType::Scalar:
    return "'" + printable(n.Scalar()) + "'";
  case YAML::NodeType::Sequence:
    return "a list";
  case YAML::NodeType::Map:
    return "a map";
  default:
    return "nothing";
  }
}

inline std::string joinPath(const std::string &path, const std::string &key)
{
  return path.empty() ? key : path + "." + key;
}
inline std::string indexPath(const std::string &path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

/*! Levenshtein distance (for "did you mean" suggestions). */
inline std::size_t editDistance(const std::string &a, const std::string &b)
{
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j)
    prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

/*! The entry of \p allowed closest to \p key (edit distance). */
inline std::string closest(const std::string &key, const std::vector<std::string> &allowed)
{
  std::string best;
  std::size_t bestD = std::numeric_limits<std::size_t>::max();
  for (const auto &a : allowed) {
    const std::size_t d = editDistance(key, a);
    if (d < bestD) {
      bestD = d;
      best = a;
    }
  }
  return best;
}

/*! "a, b, c". */
inline std::string joinList(const std::vector<std::string> &v)
{
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + v[i];
  return s;
}

// Context of one load: the file name and the overridden paths (for locations).
class Reader
{
public:
  Reader(std::string file, std::vector<std::pair<std::string, std::string>> overrides)
    : m_file(std::move(file)), m_overrides(std::move(overrides))
  {
  }

  std::string location(const YAML::Node &n, const std::string &path) const
  {
    // The last override that covers this path wins (it replaced the file's value).
    for (auto it = m_overrides.rbegin(); it != m_overrides.rend(); ++it) {
      const std::string &p = it->first;
      if (!p.empty() && (path == p || path.compare(0, p.size() + 1, p + ".") == 0 ||
                         path.compare(0, p.size() + 1, p + "[") == 0))
        return m_file + " (--set " + p + "=" + printable(it->second) + ")";
    }
    const bool marked = n.IsDefined() && n.Mark().line >= 0;
    // A node the file does not hold (no line) under an override's path: that override made it
    // (e.g. --set contrl.lambda=1 creates the unknown section contrl).
    if (!marked && !path.empty())
      for (auto it = m_overrides.rbegin(); it != m_overrides.rend(); ++it) {
        const std::string &p = it->first;
        if (p.compare(0, path.size() + 1, path + ".") == 0 || p.compare(0, path.size() + 1, path + "[") == 0)
          return m_file + " (--set " + p + "=" + printable(it->second) + ")";
      }
    if (marked)
      return m_file + ":" + std::to_string(n.Mark().line + 1);
    return m_file;
  }

  [[noreturn]] void fail(const YAML::Node &n, const std::string &path, const std::string &what) const
  {
    throw Error(location(n, path) + ": key '" + path + "': " + what);
  }
  [[noreturn]] void failFile(const std::string &what) const { throw Error(m_file + ": " + what); }

  const std::string &file() const { return m_file; }

private:
  std::string m_file;
  std::vector<std::pair<std::string, std::string>> m_overrides;
};


// A YAML map whose keys are checked: duplicates are refused; an unknown key is refused naming the
// closest allowed one.
class MapView
{
public:
  /*! \p allowed: the keys of this map (an unknown key is rejected at once, before any missing
      key is reported); empty for a map of names (arrays:), checked by the caller. */
  MapView(const Reader &R, const YAML::Node &n, std::string path, std::vector<std::string> allowed)
    : m_R(&R), m_node(n), m_path(std::move(path)), m_allowed(std::move(allowed))
  {
    if (!n.IsMap())
      m_R->fail(n, m_path.empty() ? std::string("(document)") : m_path,
                "expected a map of keys, got " + describe(n));
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar())
        m_R->fail(k, m_path.empty() ? std::string("(document)") : m_path, "a key must be a plain name, got " + describe(k));
      const std::string name = k.Scalar();
      const auto seen = m_index.find(name);
      if (seen != m_index.end())
        m_R->fail(k, joinPath(m_path, name),
                  "duplicate key (also on line " + std::to_string(m_entries[seen->second].key.Mark().line + 1) + ")");
      m_index.emplace(name, m_entries.size());
      m_entries.push_back({name, k, it->second});
    }
    if (!m_allowed.empty())
      checkUnknown();
  }

  const std::string &path() const { return m_path; }
  const YAML::Node &node() const { return m_node; }
  std::string child(const std::string &key) const { return joinPath(m_path, key); }

  /*! The value of \p key, or an undefined node if absent. */
  YAML::Node get(const std::string &key) const
  {
    const auto it = m_index.find(key);
    return it != m_index.end() ? m_entries[it->second].value : YAML::Node(YAML::NodeType::Undefined);
  }
  YAML::Node req(const std::string &key, const std::string &allowed) const
  {
    YAML::Node v = get(key);
    if (!v.IsDefined())
      m_R->fail(m_node, child(key), "missing required key; allowed: " + allowed);
    return v;
  }
  bool has(const std::string &key) const { return m_index.count(key) != 0; }
  /*! Keys of the map, in order (for maps whose keys are names, such as arrays:). */
  std::vector<std::pair<std::string, YAML::Node>> entries() const
  {
    std::vector<std::pair<std::string, YAML::Node>> out;
    for (const auto &e : m_entries)
      out.emplace_back(e.name, e.value);
    return out;
  }
  YAML::Node keyNode(const std::string &key) const
  {
    const auto it = m_index.find(key);
    return it != m_index.end() ? m_entries[it->second].key : m_node;
  }

  void checkUnknown() const
  {
    for (const auto &e : m_entries) {
      if (std::find(m_allowed.begin(), m_allowed.end(), e.name) != m_allowed.end())
        continue;
      std::vector<std::string> full;
      for (const auto &a : m_allowed)
        full.push_back(joinPath(m_path, a));
      throw Error(m_R->location(e.key, child(e.name)) + ": unknown key '" + printable(child(e.name)) +
                  "'; did you mean '" + closest(child(e.name), full) + "'? (allowed here: " + joinList(m_allowed) +
                  ")");
    }
  }

private:
  struct Entry {
    std::string name;
    YAML::Node key;
    YAML::Node value;
  };
  const Reader *m_R;
  YAML::Node m_node;
  std::string m_path;
  std::vector<std::string> m_allowed;
  std::vector<Entry> m_entries;
  std::map<std::string, std::size_t> m_index;
};


// A numeric range with its description for messages.
struct Range {
  double lo{-kInf};
  double hi{kInf};
  bool loIn{true};
  bool hiIn{true};

  bool contains(double x) const { return (loIn ? x >= lo : x > lo) && (hiIn ? x <= hi : x < hi); }
  std::string text() const
  {
    if (lo == -kInf && hi == kInf)
      return "a finite number";
    if (hi == kInf)
      return std::string(loIn ? ">= " : "> ") + fmtNum(lo) + " (finite)";
    if (lo == -kInf)
      return std::string(hiIn ? "<= " : "< ") + fmtNum(hi) + " (finite)";
    return std::string("in ") + (loIn ? "[" : "(") + fmtNum(lo) + ", " + fmtNum(hi) + (hiIn ? "]" : ")");
  }
};

inline Range gt(double lo) { return {lo, kInf, false, true}; }
inline Range closed(double lo, double hi) { return {lo, hi, true, true}; }
inline Range openClosed(double lo, double hi) { return {lo, hi, false, true}; }
inline Range open(double lo, double hi) { return {lo, hi, false, false}; }

inline bool isYamlNonFinite(const std::string &s)
{
  static const char *const words[] = {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
                                      "-.inf", "-.Inf", "-.INF"};
  for (const char *w : words)
    if (s == w)
      return true;
  return false;
}

/*! Strict decimal number: optional sign, digits, optional fraction, optional exponent. */
inline bool isDecimal(const std::string &s)
{
  std::size_t i = 0, n = s.size();
  if (i < n && (s[i] == '+' || s[i] == '-'))
    ++i;
  std::size_t digits = 0;
  while (i < n && s[i] >= '0' && s[i] <= '9') {
    ++i;
    ++digits;
  }
  if (i < n && s[i] == '.') {
    ++i;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
      ++i;
      ++digits;
    }
  }
  if (digits == 0)
    return false;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < n && (s[i] == '+' || s[i] == '-'))
      ++i;
    std::size_t ed = 0;
    while (i < n && s[i] >= '0' && s[i] <= '9') {
      ++i;
      ++ed;
    }
    if (ed == 0)
      return false;
  }
  return i == n;
}

/*! Is \p n a text by its writing: a quoted scalar ("0.8", '0.8'), which yaml-cpp tags "!" (a plain
    one "?"), or a scalar tagged !!str (yaml-cpp: "tag:yaml.org,2002:str")? */
inline bool isQuoted(const YAML::Node &n)
{
  return n.IsScalar() && (n.Tag() == "!" || n.Tag() == "tag:yaml.org,2002:str");
}
/*! How \p n (isQuoted) is marked a text, for the messages. */
inline const char *quotedHow(const YAML::Node &n) { return n.Tag() == "!" ? "quoted" : "tagged !!str"; }

inline double readNumber(const Reader &R, const YAML::Node &n, const std::string &path, const Range &range,
                         const std::string &note = "")
{
  const std::string allowed = range.text() + note;
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected a number, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (isQuoted(n))
    R.fail(n, path, "value \"" + printable(s) + "\" is " + quotedHow(n) + ", a text, not a number; allowed: " + allowed +
                        " (write it without quotes or tag)");
  if (isYamlNonFinite(s))
    R.fail(n, path, "value " + s + " is not finite; allowed: " + allowed);
  if (!isDecimal(s))
    R.fail(n, path, "value '" + printable(s) + "' is not a number; allowed: " + allowed);
  errno = 0;
  const double x = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(x))
    R.fail(n, path, "value " + printable(s) + " is not finite (overflow); allowed: " + allowed);
  if (errno == ERANGE && std::fabs(x) < std::numeric_limits<double>::min())
    R.fail(n, path, "value " + printable(s) + " is out of range (underflow: nonzero but below the smallest normal double, " +
                        fmtNum(std::numeric_limits<double>::min()) + "); allowed: " + allowed);
  if (!range.contains(x))
    R.fail(n, path, "value " + printable(s) + " is out of range; allowed: " + allowed);
  return x;
}

inline long long readInteger(const Reader &R, const YAML::Node &n, const std::string &path, long long lo, long long hi)
{
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected an integer, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (isQuoted(n))
    R.fail(n, path, "value \"" + printable(s) + "\" is " + quotedHow(n) + ", a text, not an integer; allowed: " + allowed +
                        " (write it without quotes or tag)");
  std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  bool ok = i < s.size() && s.size() - i <= 19;
  for (std::size_t j = i; ok && j < s.size(); ++j)
    ok = s[j] >= '0' && s[j] <= '9';
  if (!ok) {
    if (isDecimal(s) && s.size() - i <= 19)
      R.fail(n, path, "value " + printable(s) + " is not an integer; allowed: " + allowed);
    if (isDecimal(s))
      R.fail(n, path, "value " + printable(s) + " is out of range; allowed: " + allowed);
    R.fail(n, path, "value '" + printable(s) + "' is not an integer; allowed: " + allowed);
  }
  errno = 0;
  const long long v = std::strtoll(s.c_str(), nullptr, 10);
  if (errno == ERANGE || v < lo || v > hi)
    R.fail(n, path, "value " + printable(s) + " is out of range; allowed: " + allowed);
  return v;
}

inline bool readBool(const Reader &R, const YAML::Node &n, const std::string &path)
{
  const std::string allowed = "true or false";
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected a boolean, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (!isQuoted(n)) {
    if (s == "true" || s == "True" || s == "TRUE")
      return true;
    if (s == "false" || s == "False" || s == "FALSE")
      return false;
  }
  R.fail(n, path, "value '" + printable(s) + "' is not a boolean; allowed: " + allowed);
}

inline std::string readString(const Reader &R, const YAML::Node &n, const std::string &path, const std::string &allowed,
                              std::size_t maxLen, bool nameChars)
{
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected a text, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (s.empty() || s.size() > maxLen)
    R.fail(n, path, "value '" + printable(s) + "' has length " + std::to_string(s.size()) + "; allowed: " + allowed);
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    const bool ok = nameChars ? ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')
                              : (u >= 0x20 || c == '\t');
    if (!ok)
      R.fail(n, path, "value '" + printable(s) + "' has a character not allowed; allowed: " + allowed);
  }
  return s;
}

inline std::string readEnum(const Reader &R, const YAML::Node &n, const std::string &path,
                            const std::vector<std::string> &values)
{
  const std::string allowed = "one of " + joinList(values);
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected a name, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (std::find(values.begin(), values.end(), s) == values.end())
    R.fail(n, path, "value '" + printable(s) + "' is not allowed; did you mean '" + closest(s, values) +
                        "'? allowed: " + allowed);
  return s;
}

/*! A list with a size in [minN, maxN]. */
inline std::vector<YAML::Node> readList(const Reader &R, const YAML::Node &n, const std::string &path,
                                        std::size_t minN, std::size_t maxN, const std::string &what)
{
  const std::string allowed = "a list of " +
                              (minN == maxN ? std::to_string(minN) : std::to_string(minN) + " to " + std::to_string(maxN)) +
                              " " + what;
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsSequence())
    R.fail(n, path, "expected a list, got " + describe(n) + "; allowed: " + allowed);
  if (n.size() < minN || n.size() > maxN)
    R.fail(n, path, "a list of " + std::to_string(n.size()) + " entries; allowed: " + allowed);
  std::vector<YAML::Node> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(n[i]);
  return out;
}

inline void readVector(const Reader &R, const YAML::Node &n, const std::string &path, double *out, std::size_t size,
                       const Range &range)
{
  const auto items = readList(R, n, path, size, size, "numbers " + range.text());
  for (std::size_t i = 0; i < size; ++i)
    out[i] = readNumber(R, items[i], indexPath(path, i), range);
}

// Rejects inputs nested deeper than kMaxNesting before yaml-cpp parses them (its parser recurses
// per level, so a deeply nested input would overflow the stack). The estimate only errs upward:
// - flow nesting: every '[' or '{' counts, even inside quotes; a ']' or '}' uncounts only outside
//   what may be a quoted scalar. A quote opens one unless it follows a letter, digit, '_' or '.'
//   (where YAML cannot start a quoted scalar), and it stays open across lines until its closing
//   quote, so any closer that yaml-cpp sees as text is also text here;
// - block nesting: the indentation and the '-', '?', ':' indicators that open a line.
inline void checkNesting(const std::string &text, const std::string &name)
{
  if (text.size() > kMaxTextBytes)
    throw Error(name + ": the file has " + std::to_string(text.size()) + " bytes; allowed: at most " +
                std::to_string(kMaxTextBytes));
  int flow = 0;
  int line = 1;
  bool lineStart = true;
  int lead = 0;  // indentation + indicators at the start of the current line
  char quote = 0;
  auto tooDeep = [&]() {
    throw Error(name + ":" + std::to_string(line) + ": YAML nesting too deep (more than " + std::to_string(kMaxNesting) +
                " levels of [ or {); allowed: at most " + std::to_string(kMaxNesting));
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      if (c == '\n')
        ++line;
      lineStart = true;
      lead = 0;
      continue;
    }
    // counted inside quotes too (an error upward only)
    if (lineStart) {
      if (c == ' ' || c == '\t' || c == '-' || c == '?' || c == ':') {
        if (++lead > 2 * kMaxNesting)
          throw Error(name + ":" + std::to_string(line) + ": YAML nesting too deep (indentation of " +
                      std::to_string(lead) + "+); allowed: at most " + std::to_string(2 * kMaxNesting) +
                      " leading spaces/indicators");
        continue;
      }
      lineStart = false;
    }
    if (quote) {
      if (c == '[' || c == '{') {
        if (++flow > kMaxNesting)
          tooDeep();
      } else if (c == '\\' && quote == '"' && i + 1 < text.size() && text[i + 1] != '\n' && text[i + 1] != '\r' &&
                 text[i + 1] != '[' && text[i + 1] != '{') {
        ++i;
      } else if (c == quote) {
        quote = 0;
      }
      continue;
    }
    const char prev = i > 0 ? text[i - 1] : '\n';
    if (c == '#' && (prev == ' ' || prev == '\t' || prev == '\n' || prev == '\r')) {
      while (i + 1 < text.size() && text[i + 1] != '\n' && text[i + 1] != '\r')
        ++i;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool plainChar = (prev >= 'a' && prev <= 'z') || (prev >= 'A' && prev <= 'Z') ||
                             (prev >= '0' && prev <= '9') || prev == '_' || prev == '.';
      if (!plainChar)
        quote = c;
      continue;
    }
    if (c == '[' || c == '{') {
      if (++flow > kMaxNesting)
        tooDeep();
    } else if ((c == ']' || c == '}') && flow > 0) {
      --flow;
    }
  }
}

/*! checkNesting, then YAML::Load; syntax errors give the line and column. */
/*! Where a second YAML document of \p text starts (its line, from 1), 0 when there is none. The
    events of the text are walked, two documents at most (YAML::LoadAll can loop forever on some
    malformed inputs; one or two calls of HandleNextDocument cannot). */
inline int secondDocumentLine(const std::string &text)
{
  struct Events : YAML::EventHandler {
    int line{0};
    void OnDocumentStart(const YAML::Mark &m) override { line = m.line + 1; }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark &, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark &, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark &, const std::string &, YAML::anchor_t, const std::string &) override {}
    void OnSequenceStart(const YAML::Mark &, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark &, const std::string &, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } events;
  std::istringstream in(text);
  YAML::Parser parser(in);
  if (!parser.HandleNextDocument(events)) return 0;
  events.line = 0;
  return parser.HandleNextDocument(events) ? std::max(1, events.line) : 0;
}

/*! False when \p text cannot hold a second document, so that secondDocumentLine() would return 0:
    a second document needs a line that starts with a document marker ("---", "...") or a
    directive ("%"), or a byte-order mark after the first byte; without any, the text is one
    document, which YAML::Load has read whole. (Conservative: any such line gives true.) */
inline bool mayHoldSecondDocument(const std::string &text)
{
  if (text.find("\xEF\xBB\xBF", 1) != std::string::npos) return true;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 3, "---") == 0 || text.compare(i, 3, "...") == 0 || text[i] == '%') return true;
    const std::size_t eol = text.find_first_of("\r\n", i);
    if (eol == std::string::npos) break;
    i = eol + 1;
  }
  return false;
}

inline YAML::Node parseYaml(const std::string &text, const std::string &name)
{
  checkNesting(text, name);
  if (text.find('\0') != std::string::npos)
    throw Error(name + ": the file holds a NUL byte; allowed: YAML text");
  YAML::Node doc;
  int second = 0;
  try {
    doc = YAML::Load(text);
    // The events walked again only when a second document is possible (a sweep parses its
    // configuration once per point: the second walk was half of that).
    second = mayHoldSecondDocument(text) ? secondDocumentLine(text) : 0;
  } catch (const YAML::Exception &e) {
    if (e.mark.line >= 0)
      throw Error(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                  ": YAML syntax error: " + e.msg);
    throw Error(name + ": YAML syntax error: " + e.msg);
  } catch (const std::exception &e) {
    throw Error(name + ": YAML error: " + e.what());
  }
  // One document: a second one (after ---) would be ignored, its keys never seen.
  if (second > 0)
    throw Error(name + ":" + std::to_string(second) + ": a second YAML document (after '---'); allowed: one document per file");
  return doc;
}

/*! The bytes of \p path, at most \p maxBytes: whatever the file is (a regular file, /dev/zero, a
    pipe), no more than maxBytes + 1 bytes are ever read. A folder is named as such.
    \throw Error "<path>: cannot open the file: <OS error>; ...", "<path>: is a folder; ...",
    "<path>: the file has more than N bytes; ...". */
inline std::string readTextFile(const std::string &path, std::size_t maxBytes = kMaxTextBytes)
{
  const std::string allowed = "; allowed: a readable YAML file of at most " + std::to_string(maxBytes) + " bytes";
  // O_NONBLOCK: a FIFO opens at once (and is refused below) instead of waiting for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    struct stat st{};
    if (err == EISDIR || (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)))
      throw Error(path + ": is a folder, not a file" + allowed);
    throw Error(path + ": cannot open the file: " + std::strerror(err) + allowed);
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st{};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode))
    throw Error(path + ": is a folder, not a file" + allowed);
  if (S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode))
    throw Error(path + ": is a " + (S_ISFIFO(st.st_mode) ? "FIFO (named pipe)" : "socket") + ", not a file" + allowed);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) (void)::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string text;
  const std::size_t cap = maxBytes + 1;  // one byte more tells "too large" from "exactly the limit"
  std::vector<char> buf(64 * 1024);
  while (text.size() < cap) {
    const std::size_t want = std::min(buf.size(), cap - text.size());
    const ssize_t got = ::read(fd, buf.data(), want);
    if (got < 0) {
      if (errno == EINTR)
        continue;
      const int err = errno;
      if (err == EISDIR)
        throw Error(path + ": is a folder, not a file" + allowed);
      throw Error(path + ": cannot read the file: " + std::strerror(err) + allowed);
    }
    if (got == 0)
      break;
    text.append(buf.data(), static_cast<std::size_t>(got));
  }
  if (text.size() > maxBytes)
    throw Error(path + ": the file has more than " + std::to_string(maxBytes) + " bytes" + allowed);
  return text;
}

// ------------------------------------------------------------------------------------------
// The schema: one entry per key, walked over a document, printed as documentation.
// ------------------------------------------------------------------------------------------

enum class Kind {
  map,      //!< a map of the keys listed below it
  names,    //!< a map of named entries: `arrays.<name>` describes each
  list,     //!< a list of maps: `cases[].id` describes their keys
  number,   //!< a finite number in a range
  integer,  //!< an integer in a range
  boolean,  //!< true or false
  text,     //!< a printable text
  name,     //!< a name of a-z 0-9 _ -
  choice,   //!< one of a set of names
  numbers,  //!< a list of numbers (fixed or bounded size), each in a range
  custom    //!< read by its setter (e.g. a matrix whose size depends on another key)
};

/*! One value as the walker read it; `present` is false for a default. */
struct Value {
  YAML::Node node;
  bool present{true};
  double x{0.0};
  long long i{0};
  bool b{false};
  std::string s;
  std::vector<double> v;
  std::size_t size{0};  //!< entries of a list or a map of names
};

/*! Where a value is: its reader (for messages), node, concrete path, the map holding it, and the
    names or indices that matched each `<name>` / `[]` of the entry's path, outermost first. */
struct Where {
  const Reader &R;
  YAML::Node node;
  std::string path;
  YAML::Node parent;
  std::vector<std::string> wild;
  std::size_t index(std::size_t k) const { return static_cast<std::size_t>(std::stoul(wild.at(k))); }
  [[noreturn]] void fail(const std::string &what) const { R.fail(node, path, what); }
};

template <class T> struct Entry {
  std::string path;
  Kind kind{Kind::number};
  Range range;
  std::vector<Range> elementRanges;  //!< numbers: one range per element (else `range` for all)
  std::string elementNote;           //!< numbers: added to each element's allowed text
  long long lo{0}, hi{0};            //!< integer range; sizes of a list / map of names / numbers
  std::vector<std::string> values;   //!< choice
  std::size_t maxLen{64};            //!< text, name
  bool required{true};
  std::string def;                   //!< default (YAML text) of an optional key; "" = none
  std::string defaultDoc;            //!< the default in words, when it is not a YAML value (documentation)
  std::string unit;
  std::string doc;
  std::string allowedDoc;            //!< what is allowed, for custom, map and extra constraints
  std::function<void(T &, const Value &, const Where &)> set;
  /*! Called once the keys below this entry are read: for a map after its keys, for a list after
      each item's keys (the Where is then the item's). Checks across the keys of one map. */
  std::function<void(T &, const Where &)> done;
  std::string doneDoc;  //!< what `done` checks (documentation, with the cross-key rules)
  std::string typeName; //!< the type in the documentation, when `kind` does not say it (custom)

  // Fluent construction: Entry<T>::num("control.lambda", openClosed(0, 1000)).unit("1/s")...
  static Entry make(std::string p, Kind k)
  {
    Entry e;
    e.path = std::move(p);
    e.kind = k;
    return e;
  }
  Entry &optional(std::string d = "")
  {
    required = false;
    def = std::move(d);
    return *this;
  }
  Entry &withUnit(std::string u)
  {
    unit = std::move(u);
    return *this;
  }
  Entry &withDoc(std::string d)
  {
    doc = std::move(d);
    return *this;
  }
  Entry &allowing(std::string a)
  {
    allowedDoc = std::move(a);
    return *this;
  }
  Entry &setter(std::function<void(T &, const Value &, const Where &)> f)
  {
    set = std::move(f);
    return *this;
  }

  /*! "in (0, 1000]", "an integer in [1, 16]", "one of a, b", ... (for messages and documentation). */
  std::string allowedText() const
  {
    std::string a;
    switch (kind) {
    case Kind::number:
      a = range.text();
      break;
    case Kind::integer:
      a = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
      break;
    case Kind::boolean:
      a = "true or false";
      break;
    case Kind::text:
      a = "a text of 1 to " + std::to_string(maxLen) + " characters";
      break;
    case Kind::name:
      a = "1 to " + std::to_string(maxLen) + " characters among a-z 0-9 _ -";
      break;
    case Kind::choice:
      a = "one of " + joinList(values);
      break;
    case Kind::numbers: {
      const std::string n = lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi);
      if (elementRanges.empty()) {
        a = n + " numbers " + range.text();
      } else {
        a = n + " numbers:";
        for (std::size_t k = 0; k < elementRanges.size(); ++k)
          a += (k ? "; " : " ") + elementRanges[k].text();
      }
      break;
    }
    case Kind::list:
      a = (lo == hi ? std::to_string(lo) : std::to_string(lo) + " to " + std::to_string(hi)) + " entries";
      break;
    case Kind::names:
      a = std::to_string(lo) + " to " + std::to_string(hi) + " named entries";
      break;
    case Kind::map:
    case Kind::custom:
      break;
    }
    if (!allowedDoc.empty())
      a = a.empty() ? allowedDoc : a + "; " + allowedDoc;
    return a;
  }
  std::string typeText() const
  {
    if (!typeName.empty())
      return typeName;
    switch (kind) {
    case Kind::map: return "map";
    case Kind::names: return "map of names";
    case Kind::list: return "list";
    case Kind::number: return "number";
    case Kind::integer: return "integer";
    case Kind::boolean: return "boolean";
    case Kind::text: return "text";
    case Kind::name: return "name";
    case Kind::choice: return "name";
    case Kind::numbers: return "numbers";
    case Kind::custom: return "list";
    }
    return "";
  }
};

/*! A check across keys, after every key has its own type and range. */
template <class T> struct Rule {
  std::string doc;
  std::function<void(const Reader &, const YAML::Node &doc, T &)> check;
};

/*! The node of the key \p key in the map \p map (its line, for a message about the key itself),
    or \p map when it has no such key. */
inline YAML::Node keyNodeOf(const YAML::Node &map, const std::string &key)
{
  if (map.IsMap())
    for (auto it = map.begin(); it != map.end(); ++it)
      if (it->first.IsScalar() && it->first.Scalar() == key)
        return it->first;
  return map;
}

/*! The YAML node at a dotted path without indices (for the line of a cross-key message). */
inline YAML::Node nodeAt(const YAML::Node &doc, const std::string &path)
{
  YAML::Node n(doc);
  std::size_t b = 0;
  while (b <= path.size()) {
    const std::size_t e = std::min(path.find('.', b), path.size());
    const std::string seg = path.substr(b, e - b);
    if (!n.IsMap())
      break;
    YAML::Node next = n[seg];
    if (!next.IsDefined())
      break;
    n.reset(next);
    b = e + 1;
  }
  return n;
}

// Entry builders shared by the schemas of every input file: \p ref(doc, where) gives the field
// (number: a double &; numbers: a double * to n values) that receives the value read.
template <class T, class F>
Entry<T> numberEntry(std::string path, Range r, std::string unit, std::string doc, F ref)
{
  Entry<T> e = Entry<T>::make(std::move(path), Kind::number);
  e.range = r;
  e.unit = std::move(unit);
  e.doc = std::move(doc);
  e.set = [ref](T &d, const Value &v, const Where &w) { ref(d, w) = v.x; };
  return e;
}
template <class T, class F>
Entry<T> numbersEntry(std::string path, std::size_t n, Range r, std::string unit, std::string doc, F ref)
{
  Entry<T> e = Entry<T>::make(std::move(path), Kind::numbers);
  e.lo = e.hi = static_cast<long long>(n);
  e.range = r;
  e.unit = std::move(unit);
  e.doc = std::move(doc);
  e.set = [ref](T &d, const Value &v, const Where &w) {
    double *out = ref(d, w);
    for (std::size_t i = 0; i < v.v.size(); ++i)
      out[i] = v.v[i];
  };
  return e;
}
template <class T> Entry<T> mapEntry(std::string path, std::string doc)
{
  Entry<T> e = Entry<T>::make(std::move(path), Kind::map);
  e.doc = std::move(doc);
  return e;
}

template <class T> class Schema
{
public:
  std::string fileDoc;  //!< what the schema describes (documentation title)
  std::vector<Entry<T>> entries;
  std::vector<Rule<T>> rules;

  Entry<T> &add(Entry<T> e)
  {
    entries.push_back(std::move(e));
    return entries.back();
  }

  /*! The entry of \p path (a pattern such as `arrays.<name>.sensors[].r`), or nullptr. */
  const Entry<T> *find(const std::string &path) const
  {
    for (const auto &e : entries)
      if (e.path == path)
        return &e;
    return nullptr;
  }

  /*! Walks \p doc (the whole document, a map) with the table, storing every value through the
      setters into \p target, then checks the rules. \throw Error at the first problem. */
  void load(const Reader &R, const YAML::Node &doc, T &target) const
  {
    walkMap(R, doc, "", "", {}, target);
    for (const auto &r : rules)
      r.check(R, doc, target);
  }

  /*! The markdown table: key, type, allowed, default, unit, meaning (maps are not listed, their
      keys are), then the cross-key rules. */
  std::string markdown() const
  {
    std::string s = "| key | type | allowed | default | unit | meaning |\n|---|---|---|---|---|---|\n";
    for (const auto &e : entries) {
      if (e.kind == Kind::map)
        continue;
      std::string d = e.required             ? "required"
                       : !e.defaultDoc.empty() ? e.defaultDoc
                       : e.def.empty()         ? "(none)"
                                               : "`" + e.def + "`";
      s += "| `" + displayPath(e.path) + "` | " + e.typeText() + " | " + escape(e.allowedText()) + " | " + d + " | " +
           (e.unit.empty() ? "-" : e.unit) + " | " + escape(e.doc) + " |\n";
    }
    const std::vector<std::string> checks = crossKeyChecks();
    if (!checks.empty()) {
      s += "\nChecked across keys, after each key's own type and range:\n\n";
      for (const auto &c : checks)
        s += "- " + c + "\n";
    }
    return s;
  }

  /*! The comment block of the keys under the top-level key \p section, written in the YAML file
      itself above that section: one key a paragraph, `#   key: type, allowed; unit; default. doc`,
      wrapped at \p width columns (the file's comments then say what the loader checks). */
  std::string yamlComments(const std::string &section, std::size_t width = 100) const
  {
    std::string out;
    for (const auto &e : entries) {
      // `control.lambda` is listed as `lambda`; a list's entries (`cases[].id`) as `id`.
      std::size_t skip = 0;
      if (e.path.compare(0, section.size() + 1, section + ".") == 0)
        skip = section.size() + 1;
      else if (e.path.compare(0, section.size() + 3, section + "[].") == 0)
        skip = section.size() + 3;
      if (e.kind == Kind::map || skip == 0)
        continue;
      std::string d = e.required ? "required" : !e.defaultDoc.empty() ? "default: " + e.defaultDoc
                                              : e.def.empty()          ? "optional"
                                                                       : "default " + e.def;
      const std::string allowed = e.allowedText(), type = e.typeText();
      const std::size_t said = allowed.find(type);  // "an integer in ...", "3 numbers in ..."
      std::string text = displayPath(e.path.substr(skip)) + ": " +
                         (said != std::string::npos && said < 12 ? "" : type + ", ") + allowed + "; " +
                         (e.unit.empty() || e.unit == "-" ? "" : e.unit + "; ") + d + ". " + e.doc;
      out += wrapComment(plain(text), "#   ", "#       ", width);
    }
    return out;
  }
  /*! The cross-key rules as a comment block (see yamlComments). */
  std::string yamlRules(std::size_t width = 100) const
  {
    std::string out;
    for (const auto &c : crossKeyChecks())
      out += wrapComment(plain(c), "#   - ", "#     ", width);
    return out;
  }

  /*! \p text (the YAML file \p name) with the lines between `# schema:<section> begin` and
      `# schema:<section> end` replaced by yamlComments(section), for every top-level key of the
      schema, and those between `# schema:rules begin` and `# schema:rules end` by yamlRules().
      \throw Error naming the marker when one is missing. */
  std::string updateComments(const std::string &text, const std::string &name) const
  {
    std::vector<std::string> blocks;
    for (const auto &e : entries)
      if (e.path.find('.') == std::string::npos && e.path.find('[') == std::string::npos)
        blocks.push_back(e.path);
    if (!crossKeyChecks().empty())
      blocks.push_back("rules");
    std::string out = text;
    for (const auto &b : blocks) {
      const std::string begin = "# schema:" + b + " begin\n", end = "# schema:" + b + " end\n";
      const std::size_t p = out.find(begin);
      const std::size_t q = p == std::string::npos ? p : out.find(end, p);
      if (q == std::string::npos)
        throw Error(name + ": no comment markers '" + begin.substr(0, begin.size() - 1) + "' ... '" +
                    end.substr(0, end.size() - 1) + "' (the keys of " + b + " generated from the schema go there)");
      out = out.substr(0, p + begin.size()) + (b == "rules" ? yamlRules() : yamlComments(b)) + out.substr(q);
    }
    return out;
  }

  /*! The key names and choice values, one `"word"` a line (libFuzzer dictionary entries). */
  std::vector<std::string> words() const
  {
    std::vector<std::string> w;
    auto addWord = [&](const std::string &x) {
      if (!x.empty() && x[0] != '<' && std::find(w.begin(), w.end(), x) == w.end())
        w.push_back(x);
    };
    for (const auto &e : entries) {
      std::string last = e.path.substr(e.path.rfind('.') == std::string::npos ? 0 : e.path.rfind('.') + 1);
      while (last.size() >= 2 && last.compare(last.size() - 2, 2, "[]") == 0)
        last.erase(last.size() - 2);
      addWord(last);
      for (const auto &v : e.values)
        addWord(v);
    }
    return w;
  }

private:
  // What is checked across keys: the entries' `done` checks (in table order), then the rules.
  std::vector<std::string> crossKeyChecks() const
  {
    std::vector<std::string> c;
    for (const auto &e : entries)
      if (!e.doneDoc.empty())
        c.push_back(e.doneDoc);
    for (const auto &r : rules)
      c.push_back(r.doc);
    return c;
  }
  // Markdown backticks dropped (a YAML comment is plain text).
  static std::string plain(const std::string &s)
  {
    std::string o;
    for (char c : s)
      if (c != '`')
        o += c;
    return o;
  }
  // \p text as comment lines of at most \p width columns: \p first on the first line, \p next on
  // the others (a word longer than a line gets a line of its own).
  static std::string wrapComment(const std::string &text, const std::string &first, const std::string &next,
                                 std::size_t width)
  {
    std::string out, line = first;
    bool empty = true;
    std::size_t b = 0;
    while (b < text.size()) {
      const std::size_t e = std::min(text.find(' ', b), text.size());
      const std::string word = text.substr(b, e - b);
      b = e + 1;
      if (word.empty())
        continue;
      if (!empty && line.size() + 1 + word.size() > width) {
        out += line + "\n";
        line = next;
        empty = true;
      }
      line += (empty ? "" : " ") + word;
      empty = false;
    }
    return out + line + "\n";
  }
  static std::string escape(const std::string &s)
  {
    std::string o;
    for (char c : s) {
      if (c == '|')
        o += "\\|";
      else
        o += c;
    }
    return o;
  }
  static std::string displayPath(const std::string &p)
  {
    // `cases[].id` reads `cases[i].id`, `axes[].linked[].key` reads `axes[i].linked[j].key`
    std::string o;
    char index = 'i';
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.compare(i, 2, "[]") == 0) {
        o += std::string("[") + index++ + "]";
        ++i;
      } else {
        o += p[i];
      }
    }
    return o;
  }
  static std::string parentOf(const std::string &p)
  {
    const std::size_t dot = p.rfind('.');
    return dot == std::string::npos ? std::string() : p.substr(0, dot);
  }
  static std::string lastOf(const std::string &p)
  {
    const std::size_t dot = p.rfind('.');
    return dot == std::string::npos ? p : p.substr(dot + 1);
  }

  void walkMap(const Reader &R, const YAML::Node &node, const std::string &pattern, const std::string &path,
               const std::vector<std::string> &wild, T &target) const
  {
    std::vector<const Entry<T> *> kids;
    std::vector<std::string> names;
    for (const auto &e : entries)
      if (parentOf(e.path) == pattern && lastOf(e.path)[0] != '<') {
        kids.push_back(&e);
        names.push_back(lastOf(e.path));
      }
    if (pattern.empty() && (!node.IsDefined() || node.IsNull()))
      R.failFile("the file is empty; allowed: a map with keys " + joinList(names));
    const MapView m(R, node, path, names);
    for (std::size_t k = 0; k < kids.size(); ++k) {
      const Entry<T> &e = *kids[k];
      const std::string cpath = joinPath(path, names[k]);
      const YAML::Node v = m.get(names[k]);
      if (!v.IsDefined()) {
        if (e.required) {
          std::string allowed = e.allowedText();
          if (e.kind == Kind::map) {
            std::vector<std::string> keys;
            for (const auto &c : entries)
              if (parentOf(c.path) == e.path)
                keys.push_back(lastOf(c.path));
            allowed = "a map {" + joinList(keys) + "}";
          }
          R.fail(node, cpath, "missing required key; allowed: " + allowed);
        }
        if (!e.def.empty()) {
          const Reader defaults("(default of " + cpath + ")", {});
          readValue(defaults, e, YAML::Load(e.def), cpath, node, wild, target, false);
        } else if (e.kind == Kind::custom && e.set) {
          Value val;
          val.present = false;
          e.set(target, val, Where{R, v, cpath, node, wild});
        }
        continue;
      }
      readValue(R, e, v, cpath, node, wild, target, true);
    }
  }

  void readValue(const Reader &R, const Entry<T> &e, const YAML::Node &n, const std::string &path,
                 const YAML::Node &parent, const std::vector<std::string> &wild, T &target, bool present) const
  {
    Value val;
    val.node = n;
    val.present = present;
    const Where w{R, n, path, parent, wild};
    auto store = [&]() {
      if (e.set)
        e.set(target, val, w);
    };
    switch (e.kind) {
    case Kind::map:
      store();
      walkMap(R, n, e.path, path, wild, target);
      if (e.done)
        e.done(target, w);
      return;
    case Kind::list: {
      const auto items = readList(R, n, path, static_cast<std::size_t>(e.lo), static_cast<std::size_t>(e.hi), e.doc);
      val.size = items.size();
      store();
      for (std::size_t i = 0; i < items.size(); ++i) {
        auto wi = wild;
        wi.push_back(std::to_string(i));
        walkMap(R, items[i], e.path + "[]", indexPath(path, i), wi, target);
        if (e.done)
          e.done(target, Where{R, items[i], indexPath(path, i), n, wi});
      }
      return;
    }
    case Kind::names: {
      const Entry<T> *each = nullptr;
      for (const auto &c : entries)
        if (parentOf(c.path) == e.path && lastOf(c.path)[0] == '<')
          each = &c;
      const bool empty = n.IsNull() && e.lo == 0;
      const MapView m = empty ? MapView(R, YAML::Node(YAML::NodeType::Map), path, {}) : MapView(R, n, path, {});
      const auto items = m.entries();
      val.size = items.size();
      if (items.size() < static_cast<std::size_t>(e.lo))
        R.fail(n, path, "has no entry; allowed: " + e.allowedText());
      if (items.size() > static_cast<std::size_t>(e.hi))
        R.fail(n, path, "has " + std::to_string(items.size()) + " entries; allowed: " + e.allowedText());
      store();
      for (const auto &kv : items) {
        auto wi = wild;
        wi.push_back(kv.first);
        if (each)
          readValue(R, *each, kv.second, joinPath(path, kv.first), n, wi, target, true);
      }
      return;
    }
    case Kind::number:
      val.x = readNumber(R, n, path, e.range, e.allowedDoc.empty() ? "" : "; " + e.allowedDoc);
      break;
    case Kind::integer:
      val.i = readInteger(R, n, path, e.lo, e.hi);
      break;
    case Kind::boolean:
      val.b = readBool(R, n, path);
      break;
    case Kind::text:
      val.s = readString(R, n, path, e.allowedText(), e.maxLen, false);
      break;
    case Kind::name:
      val.s = readString(R, n, path, e.allowedText(), e.maxLen, true);
      break;
    case Kind::choice:
      val.s = readEnum(R, n, path, e.values);
      break;
    case Kind::numbers: {
      const std::string what = e.elementRanges.empty() ? "numbers " + e.range.text() : "numbers (" + e.elementNote + " ranges)";
      const auto items = readList(R, n, path, static_cast<std::size_t>(e.lo), static_cast<std::size_t>(e.hi), what);
      for (std::size_t i = 0; i < items.size(); ++i) {
        const Range &r = i < e.elementRanges.size() ? e.elementRanges[i] : e.range;
        const std::string note = e.elementNote.empty() ? "" : " (" + e.elementNote + " " + std::to_string(i + 1) + ")";
        val.v.push_back(readNumber(R, items[i], indexPath(path, i), r, note));
      }
      val.size = items.size();
      break;
    }
    case Kind::custom:
      break;
    }
    store();
  }
};

/*! The schema's entry \p path, which must exist (a programming error otherwise). */
template <class T> const Entry<T> &entryOf(const Schema<T> &s, const std::string &path)
{
  const Entry<T> *e = s.find(path);
  if (!e)
    throw std::logic_error("vpYamlSchema: no entry '" + path + "'");
  return *e;
}
}  // namespace vpYamlSchema
