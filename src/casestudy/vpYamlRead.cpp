// The strict YAML reading shared by the case-study loaders: see vpYamlRead.h.
#include "vpYamlRead.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace vpYamlRead
{
std::string fmtNum(double x)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", x);
  return buf;
}

// A value as it appears in messages: printable, at most 60 characters.
std::string printable(const std::string &s)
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

std::string describe(const YAML::Node &n)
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

std::string joinPath(const std::string &path, const std::string &key)
{
  return path.empty() ? key : path + "." + key;
}
std::string indexPath(const std::string &path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }


std::string closest(const std::string &key, const std::vector<std::string> &allowed)
{
  std::string best;
  std::size_t bestD = std::numeric_limits<std::size_t>::max();
  for (const auto &a : allowed) {
    const std::size_t d = vpEditDistance(key, a);
    if (d < bestD) {
      bestD = d;
      best = a;
    }
  }
  return best;
}

std::string joinList(const std::vector<std::string> &v)
{
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
    s += (i ? ", " : "") + v[i];
  return s;
}



bool isYamlNonFinite(const std::string &s)
{
  static const char *const words[] = {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
                                      "-.inf", "-.Inf", "-.INF"};
  for (const char *w : words)
    if (s == w)
      return true;
  return false;
}

// Strict decimal number: optional sign, digits, optional fraction, optional exponent.
bool isDecimal(const std::string &s)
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

double readNumber(const Reader &R, const YAML::Node &n, const std::string &path, const Range &range,
                  const std::string &note)
{
  const std::string allowed = range.text() + note;
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected a number, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (isYamlNonFinite(s))
    R.fail(n, path, "value " + s + " is not finite; allowed: " + allowed);
  if (!isDecimal(s))
    R.fail(n, path, "value '" + printable(s) + "' is not a number; allowed: " + allowed);
  errno = 0;
  const double x = std::strtod(s.c_str(), nullptr);
  if (!std::isfinite(x) || errno == ERANGE)
    R.fail(n, path, "value " + printable(s) + " is not finite (overflow); allowed: " + allowed);
  if (!range.contains(x))
    R.fail(n, path, "value " + printable(s) + " is out of range; allowed: " + allowed);
  return x;
}

long long readInteger(const Reader &R, const YAML::Node &n, const std::string &path, long long lo, long long hi)
{
  const std::string allowed = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected an integer, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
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
  const long long v = std::strtoll(s.c_str(), nullptr, 10);
  if (v < lo || v > hi)
    R.fail(n, path, "value " + printable(s) + " is out of range; allowed: " + allowed);
  return v;
}

bool readBool(const Reader &R, const YAML::Node &n, const std::string &path)
{
  const std::string allowed = "true or false";
  if (!n.IsDefined() || n.IsNull())
    R.fail(n, path, "has no value; allowed: " + allowed);
  if (!n.IsScalar())
    R.fail(n, path, "expected a boolean, got " + describe(n) + "; allowed: " + allowed);
  const std::string &s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE")
    return true;
  if (s == "false" || s == "False" || s == "FALSE")
    return false;
  R.fail(n, path, "value '" + printable(s) + "' is not a boolean; allowed: " + allowed);
}

std::string readString(const Reader &R, const YAML::Node &n, const std::string &path, const std::string &allowed,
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

std::string readEnum(const Reader &R, const YAML::Node &n, const std::string &path, const std::vector<std::string> &values)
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

// A list with a size in [minN, maxN].
std::vector<YAML::Node> readList(const Reader &R, const YAML::Node &n, const std::string &path, std::size_t minN,
                                 std::size_t maxN, const std::string &what)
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

void readVector(const Reader &R, const YAML::Node &n, const std::string &path, double *out, std::size_t size,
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
void checkNesting(const std::string &text, const std::string &name)
{
  if (text.size() > kMaxTextBytes)
    throw vpConfigError(name + ": the file has " + std::to_string(text.size()) + " bytes; allowed: at most " +
                        std::to_string(kMaxTextBytes));
  int flow = 0;
  int line = 1;
  bool lineStart = true;
  int lead = 0;  // indentation + indicators at the start of the current line
  char quote = 0;
  auto tooDeep = [&]() {
    throw vpConfigError(name + ":" + std::to_string(line) + ": YAML nesting too deep (more than " +
                        std::to_string(kMaxNesting) + " levels of [ or {); allowed: at most " +
                        std::to_string(kMaxNesting));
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
          throw vpConfigError(name + ":" + std::to_string(line) + ": YAML nesting too deep (indentation of " +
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
      } else if (c == '\\' && quote == '"' && i + 1 < text.size() && text[i + 1] != '\n' &&
                 text[i + 1] != '\r' && text[i + 1] != '[' && text[i + 1] != '{') {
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

YAML::Node parseYaml(const std::string &text, const std::string &name)
{
  checkNesting(text, name);
  if (text.find('\0') != std::string::npos)
    throw vpConfigError(name + ": the file holds a NUL byte; allowed: YAML text");
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception &e) {
    if (e.mark.line >= 0)
      throw vpConfigError(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                          ": YAML syntax error: " + e.msg);
    throw vpConfigError(name + ": YAML syntax error: " + e.msg);
  } catch (const std::exception &e) {
    throw vpConfigError(name + ": YAML error: " + e.what());
  }
}

std::string readTextFile(const std::string &path, std::size_t maxBytes)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw vpConfigError(path + ": cannot open the file; allowed: a readable YAML file");
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0)
    throw vpConfigError(path + ": cannot read the file; allowed: a readable YAML file");
  if (static_cast<unsigned long long>(size) > maxBytes)
    throw vpConfigError(path + ": the file has " + std::to_string(size) + " bytes; allowed: at most " +
                        std::to_string(maxBytes));
  in.seekg(0, std::ios::beg);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (!in.good() && !in.eof())
    throw vpConfigError(path + ": cannot read the file; allowed: a readable YAML file");
  return ss.str();
}
}  // namespace vpYamlRead
