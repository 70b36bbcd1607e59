/*!
  \file vpYamlRead.h
  \brief Internal (not installed): the strict YAML reading of the case-study files, shared by the
  configuration loader (vpCaseConfig.cpp) and the sweep-file loader (vpSweep.cpp). Every reader
  checks a value's type and range and throws a vpConfigError whose message names the file (with
  the line when known), the key, the value and what is allowed; a map rejects an unknown key naming
  the closest allowed one (edit distance).
*/
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include <casestudy/vpCaseConfig.h>

namespace vpYamlRead
{
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxTextBytes = 1u << 20;  // a configuration is a few kB
constexpr int kMaxNesting = 64;                   // the schema nests 5 levels

/*! A number as it appears in messages ("%.10g"). */
std::string fmtNum(double x);
/*! A value as it appears in messages: printable, at most 60 characters. */
std::string printable(const std::string &s);
/*! "nothing", "an empty value", "'text'", "a list", "a map". */
std::string describe(const YAML::Node &n);
std::string joinPath(const std::string &path, const std::string &key);
std::string indexPath(const std::string &path, std::size_t i);
/*! The entry of \p allowed closest to \p key (edit distance). */
std::string closest(const std::string &key, const std::vector<std::string> &allowed);
/*! "a, b, c". */
std::string joinList(const std::vector<std::string> &v);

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
    if (n.IsDefined()) {
      const YAML::Mark m = n.Mark();
      if (m.line >= 0)
        return m_file + ":" + std::to_string(m.line + 1);
    }
    return m_file;
  }

  [[noreturn]] void fail(const YAML::Node &n, const std::string &path, const std::string &what) const
  {
    throw vpConfigError(location(n, path) + ": key '" + path + "': " + what);
  }
  [[noreturn]] void failFile(const std::string &what) const { throw vpConfigError(m_file + ": " + what); }

  const std::string &file() const { return m_file; }

private:
  std::string m_file;
  std::vector<std::pair<std::string, std::string>> m_overrides;
};


// A YAML map whose keys are checked: every key read is allowed; finish() rejects the others.
class MapView
{
public:
  /*! \p allowed: the keys of this map (an unknown key is rejected at once, before any missing
      key is reported); empty for a map of names (arrays:), checked by the caller. */
  MapView(const Reader &R, const YAML::Node &n, std::string path, std::vector<std::string> allowed)
    : m_R(R), m_node(n), m_path(std::move(path)), m_allowed(std::move(allowed))
  {
    if (!n.IsMap())
      m_R.fail(n, m_path.empty() ? std::string("(document)") : m_path,
               "expected a map of keys, got " + describe(n));
    for (auto it = n.begin(); it != n.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar())
        m_R.fail(k, m_path.empty() ? std::string("(document)") : m_path, "a key must be a plain name, got " + describe(k));
      const std::string name = k.Scalar();
      const auto seen = m_index.find(name);
      if (seen != m_index.end())
        m_R.fail(k, joinPath(m_path, name),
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
      m_R.fail(m_node, child(key), "missing required key; allowed: " + allowed);
    return v;
  }
  bool has(const std::string &key) const
  {
    for (const auto &e : m_entries)
      if (e.name == key)
        return true;
    return false;
  }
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
    for (const auto &e : m_entries)
      if (e.name == key)
        return e.key;
    return m_node;
  }

  void checkUnknown() const
  {
    for (const auto &e : m_entries) {
      if (std::find(m_allowed.begin(), m_allowed.end(), e.name) != m_allowed.end())
        continue;
      std::vector<std::string> full;
      for (const auto &a : m_allowed)
        full.push_back(joinPath(m_path, a));
      throw vpConfigError(m_R.location(e.key, child(e.name)) + ": unknown key '" + printable(child(e.name)) +
                          "'; did you mean '" + closest(child(e.name), full) + "'? (allowed here: " +
                          joinList(m_allowed) + ")");
    }
  }

private:
  struct Entry {
    std::string name;
    YAML::Node key;
    YAML::Node value;
  };
  const Reader &m_R;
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

  bool contains(double x) const
  {
    return (loIn ? x >= lo : x > lo) && (hiIn ? x <= hi : x < hi);
  }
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

bool isYamlNonFinite(const std::string &s);
/*! Strict decimal number: optional sign, digits, optional fraction, optional exponent. */
bool isDecimal(const std::string &s);

double readNumber(const Reader &R, const YAML::Node &n, const std::string &path, const Range &range,
                  const std::string &note = "");
long long readInteger(const Reader &R, const YAML::Node &n, const std::string &path, long long lo, long long hi);
bool readBool(const Reader &R, const YAML::Node &n, const std::string &path);
std::string readString(const Reader &R, const YAML::Node &n, const std::string &path, const std::string &allowed,
                       std::size_t maxLen, bool nameChars);
std::string readEnum(const Reader &R, const YAML::Node &n, const std::string &path, const std::vector<std::string> &values);
/*! A list with a size in [minN, maxN]. */
std::vector<YAML::Node> readList(const Reader &R, const YAML::Node &n, const std::string &path, std::size_t minN,
                                 std::size_t maxN, const std::string &what);
void readVector(const Reader &R, const YAML::Node &n, const std::string &path, double *out, std::size_t size,
                const Range &range);
/*! Rejects \p text larger than kMaxTextBytes or nested deeper than kMaxNesting (see the .cpp). */
void checkNesting(const std::string &text, const std::string &name);
/*! checkNesting, then YAML::Load; syntax errors give the line and column. */
YAML::Node parseYaml(const std::string &text, const std::string &name);
/*! The bytes of \p path, refusing a file larger than \p maxBytes before reading it whole.
    \throw vpConfigError "<path>: cannot open the file; ..." or "<path>: the file has N bytes; ...". */
std::string readTextFile(const std::string &path, std::size_t maxBytes = kMaxTextBytes);
}  // namespace vpYamlRead
