// SPDX-License-Identifier: GPL-2.0-or-later
// Running the project's executables from the tests: a command through the shell, its exit code
// and its captured output, and reading a file whole.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace vpprox_test
{
/*! The outcome of a child process: exit code (-1 when it did not exit normally), stdout, stderr. */
struct AppRun {
  int code{-1};
  std::string out, err;
};

/*! The bytes of \p path ("" when it cannot be read). */
inline std::string readBytes(const std::filesystem::path &path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/*! \p p single-quoted for the shell. */
inline std::string shellQuote(const std::filesystem::path &p) { return "'" + p.string() + "'"; }

/*! Runs \p exe with \p args (already shell-quoted where needed) through the shell, stdout and stderr
    captured in files of \p dir. */
inline AppRun runExe(const std::string &exe, const std::string &args, const std::filesystem::path &dir)
{
  const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = shellQuote(exe) + " " + args + " > " + shellQuote(out) + " 2> " + shellQuote(err);
  const int st = std::system(cmd.c_str());
  AppRun r;
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.out = readBytes(out);
  r.err = readBytes(err);
  return r;
}
}  // namespace vpprox_test
