// SPDX-License-Identifier: GPL-2.0-or-later
// Checked, atomic result files and output-folder locks: see vpOutputFile.h.
#include <casestudy/vpOutputFile.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace
{
constexpr std::size_t kBufferSize = 64 * 1024;

std::string osMessage(int err) { return std::strerror(err); }

std::string inQuotes(const std::string &s) { return "'" + s + "'"; }

// The folder holding \p path ("." for a bare name).
std::string folderOf(const std::string &path)
{
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// Makes a rename in \p dir durable. Best effort: some file systems refuse fsync on a folder
// (EINVAL), and the rename itself has already succeeded.
void syncFolder(const std::string &dir)
{
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  (void)::close(fd);
}
}  // namespace

void vpWriteAll(int fd, const char *data, std::size_t n, const std::string &name)
{
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      throw vpWriteError("cannot write " + inQuotes(name) + ": " + osMessage(err), err);
    }
    if (w == 0)  // no progress and no error: treat as a full device rather than loop forever
      throw vpWriteError("cannot write " + inQuotes(name) + ": " + osMessage(ENOSPC), ENOSPC);
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

void vpCheckOutputTarget(const std::string &path)
{
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return;
    const int err = errno;
    throw vpWriteError("cannot write " + inQuotes(path) + ": " + osMessage(err), err);
  }
  if (S_ISLNK(st.st_mode))
    throw vpWriteError("cannot write " + inQuotes(path) +
                           ": it is a symbolic link (result files never follow a link: remove it or choose another "
                           "output folder)",
                       ELOOP);
  if (S_ISDIR(st.st_mode))
    throw vpWriteError("cannot write " + inQuotes(path) + ": " + osMessage(EISDIR) +
                           " (a folder has the result file's name: remove it or choose another output folder)",
                       EISDIR);
  if (!S_ISREG(st.st_mode))
    throw vpWriteError("cannot write " + inQuotes(path) + ": not a regular file (result files are replaced whole, so "
                                                        "they cannot be devices or pipes)",
                       EINVAL);
}

vpAtomicFile::vpAtomicFile(const std::string &path) { open(path); }

vpAtomicFile::~vpAtomicFile() { abandon(); }

void vpAtomicFile::open(const std::string &path)
{
  abandon();
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISCHR(st.st_mode)) {
    // A character device (/dev/null for benchmarks) holds no file to replace: written directly,
    // every write still checked.
    const int fd = ::open(path.c_str(), O_WRONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
      const int err = errno;
      throw vpWriteError("cannot write " + inQuotes(path) + ": " + osMessage(err), err);
    }
    m_fd = fd;
    m_failed = false;
    m_device = true;
    m_path = path;
    m_temp.clear();
    m_buffer.clear();
    m_buffer.reserve(kBufferSize);
    return;
  }
  vpCheckOutputTarget(path);
  static std::atomic<unsigned long> counter{0};
  const fs::path p(path);
  const std::string temp =
      (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(::getpid()) + "." +
                          std::to_string(counter++)))
          .string();
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    throw vpWriteError("cannot write " + inQuotes(path) + ": cannot create its temporary file " + inQuotes(temp) +
                           ": " + osMessage(err),
                       err);
  }
  m_fd = fd;
  m_failed = false;
  m_device = false;
  m_path = path;
  m_temp = temp;
  m_buffer.clear();
  m_buffer.reserve(kBufferSize);
}

void vpAtomicFile::fail(const std::string &what, int err)
{
  m_failed = true;
  if (m_device) throw vpWriteError("cannot write " + inQuotes(m_path) + " (" + what + "): " + osMessage(err), err);
  throw vpWriteError(
      "cannot write " + inQuotes(m_path) + " (" + what + " of " + inQuotes(m_temp) + "): " + osMessage(err), err);
}

void vpAtomicFile::write(const char *data, std::size_t n)
{
  if (m_fd < 0) throw std::logic_error("vpAtomicFile: write to a file that is not open");
  if (m_failed) throw vpWriteError("cannot write " + inQuotes(m_path) + ": an earlier write failed");
  if (m_buffer.size() + n > kBufferSize) flush();
  if (n >= kBufferSize) {  // large block: straight to the file
    try {
      vpWriteAll(m_fd, data, n, m_temp);
    } catch (const vpWriteError &ex) {
      fail("write", ex.osError());
    }
    return;
  }
  m_buffer.append(data, n);
}

void vpAtomicFile::flush()
{
  if (m_fd < 0) throw std::logic_error("vpAtomicFile: flush of a file that is not open");
  if (m_failed) throw vpWriteError("cannot write " + inQuotes(m_path) + ": an earlier write failed");
  if (m_buffer.empty()) return;
  try {
    vpWriteAll(m_fd, m_buffer.data(), m_buffer.size(), m_temp);
  } catch (const vpWriteError &ex) {
    fail("write", ex.osError());
  }
  m_buffer.clear();
}

void vpAtomicFile::commit()
{
  if (m_fd < 0) throw std::logic_error("vpAtomicFile: commit of a file that is not open");
  try {
    flush();
    if (m_device) {
      const int fd = m_fd;
      m_fd = -1;
      if (::close(fd) != 0) fail("close", errno);
      return;
    }
    if (::fsync(m_fd) != 0) fail("fsync", errno);
    const int fd = m_fd;
    m_fd = -1;
    // close() can report a deferred write error (NFS, some FUSE file systems): checked.
    if (::close(fd) != 0) fail("close", errno);
    vpCheckOutputTarget(m_path);  // a link or folder put there during the run is refused, not replaced
    if (::rename(m_temp.c_str(), m_path.c_str()) != 0) fail("rename", errno);
  } catch (...) {
    abandon();
    throw;
  }
  syncFolder(folderOf(m_path));
  m_temp.clear();
  m_buffer.clear();
}

void vpAtomicFile::abandon() noexcept
{
  if (m_fd >= 0) {
    (void)::close(m_fd);
    m_fd = -1;
  }
  if (!m_temp.empty()) {
    (void)::unlink(m_temp.c_str());
    m_temp.clear();
  }
  m_buffer.clear();
}

std::string vpOutputLock::lockPath(const std::string &dir) { return (fs::path(dir) / ".vpprox.lock").string(); }

vpOutputLock::vpOutputLock(const std::string &dir)
{
  const std::string path = lockPath(dir);
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int err = errno;
    throw vpWriteError("cannot lock the output folder " + inQuotes(dir) + ": cannot open " + inQuotes(path) + ": " +
                           osMessage(err),
                       err);
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    if (err == EWOULDBLOCK) {
      char buf[32] = {};
      const ssize_t r = ::pread(fd, buf, sizeof(buf) - 1, 0);
      std::string holder = r > 0 ? std::string(buf, static_cast<std::size_t>(r)) : std::string();
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      (void)::close(fd);
      throw vpOutputBusyError("the output folder " + inQuotes(dir) + " is in use by another process" +
                              (holder.empty() ? std::string() : " (pid " + holder + ")") + ", which holds " +
                              inQuotes(path) + ": wait for it to finish or choose another output folder (-o)");
    }
    (void)::close(fd);
    throw vpWriteError(
        "cannot lock the output folder " + inQuotes(dir) + " (" + inQuotes(path) + "): " + osMessage(err), err);
  }
  // Our pid, for the message of a refused process. Only informative: a failure here does not
  // weaken the lock.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, pid.data(), pid.size(), 0);
  m_fd = fd;
}

vpOutputLock::~vpOutputLock()
{
  if (m_fd >= 0) (void)::close(m_fd);
}
