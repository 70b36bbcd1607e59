// SPDX-License-Identifier: GPL-2.0-or-later
// LD_PRELOAD shim for the tests of checked writes: fsync(2) or close(2) of a result's temporary
// (a descriptor whose path holds ".tmp.") fails with EIO, as a failing disk or a network file
// system reports a lost write. VPPROX_TEST_EIO=fsync or close chooses the call; other
// descriptors, and every call without the variable, go to the C library unchanged.
#include <dlfcn.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace
{
bool isTemporary(int fd)
{
  char link[64], path[4096];
  std::snprintf(link, sizeof(link), "/proc/self/fd/%d", fd);
  const ssize_t n = ::readlink(link, path, sizeof(path) - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  return std::strstr(path, ".tmp.") != nullptr;
}

bool fails(const char *call)
{
  const char *v = std::getenv("VPPROX_TEST_EIO");
  return v && std::strcmp(v, call) == 0;
}
}  // namespace

extern "C" int fsync(int fd)
{
  using Fn = int (*)(int);
  static Fn real = reinterpret_cast<Fn>(::dlsym(RTLD_NEXT, "fsync"));
  if (fails("fsync") && isTemporary(fd)) {
    errno = EIO;
    return -1;
  }
  return real(fd);
}

extern "C" int close(int fd)
{
  using Fn = int (*)(int);
  static Fn real = reinterpret_cast<Fn>(::dlsym(RTLD_NEXT, "close"));
  const bool fail = fails("close") && isTemporary(fd);
  const int r = real(fd);
  if (fail && r == 0) {
    errno = EIO;
    return -1;
  }
  return r;
}
