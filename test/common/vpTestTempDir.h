// SPDX-License-Identifier: GPL-2.0-or-later
// A fresh directory for one test, under the build directory (unique per process); removed at the
// end of the test unless it failed (then kept for inspection).
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>  // getpid

#include <gtest/gtest.h>

namespace vpprox_test
{
class TempDir
{
public:
  /*! \p prefix names the test binary, \p name the test: <build>/test-tmp/<prefix>-<name>-<pid>. */
  TempDir(const std::string &prefix, const std::string &name)
      : m_path(std::filesystem::path(VPPROX_BINARY_DIR) / "test-tmp" /
               (prefix + "-" + name + "-" + std::to_string(::getpid())))
  {
    std::filesystem::remove_all(m_path);
    std::filesystem::create_directories(m_path);
  }
  ~TempDir()
  {
    std::error_code ec;
    if (!::testing::Test::HasFailure()) std::filesystem::remove_all(m_path, ec);
  }
  TempDir(const TempDir &) = delete;
  TempDir &operator=(const TempDir &) = delete;
  operator const std::filesystem::path &() const { return m_path; }
  std::filesystem::path operator/(const std::filesystem::path &p) const { return m_path / p; }

private:
  std::filesystem::path m_path;
};
}  // namespace vpprox_test
