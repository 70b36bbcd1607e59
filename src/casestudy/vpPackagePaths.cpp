// SPDX-License-Identifier: GPL-2.0-or-later
#include <casestudy/vpPackagePaths.h>

#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace
{
// The installed root next to the running executable, or "" when this executable is not installed.
std::string installedRoot()
{
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return {};
  const fs::path root = (exe.parent_path() / VPPROX_BIN_TO_PKGDATA).lexically_normal();
  if (!fs::is_regular_file(root / "config" / "paper.yaml", ec)) return {};
  std::string s = root.string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  return s;
}

std::string &givenRoot()
{
  static std::string root;
  return root;
}
}  // namespace

bool vpSetPackageRoot(const std::string &root)
{
  std::error_code ec;
  if (root.empty() || !fs::is_regular_file(fs::path(root) / "config" / "paper.yaml", ec)) return false;
  std::string s = fs::path(root).lexically_normal().string();
  while (s.size() > 1 && s.back() == '/') s.pop_back();
  givenRoot() = s;
  return true;
}

std::string vpPackageRoot()
{
  static const std::string root = [] {
    if (!givenRoot().empty()) return givenRoot();
    const std::string installed = installedRoot();
    return installed.empty() ? std::string(VPPROX_SOURCE_ROOT) : installed;
  }();
  return root;
}

std::string vpDefaultConfigFile() { return vpPackageRoot() + "/config/paper.yaml"; }

std::string vpPackagePath(const std::string &path)
{
  if (path.empty() || path[0] == '/') return path;
  return vpPackageRoot() + "/" + path;
}
