// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpOutputFile.h
  \brief Result files that appear whole or not at all, and output folders that one process writes
  at a time.

  Every result file of the apps (run CSVs, summary.csv, the stability map, the sweep's points) is
  written through vpAtomicFile: the bytes go to a temporary file in the same folder, every write,
  the fsync and the close are checked, and only then is the temporary renamed onto the final name.
  So a reader never sees a half-written file under a final name: a failed write or an exception
  removes the temporary, and a process killed with SIGKILL leaves only the temporary
  (".<name>.tmp.<pid>.<n>"). The final name is never written through: an existing symbolic link
  or directory there is refused, not followed.

  \code
  vpOutputLock lock("results");                 // throws vpOutputBusyError if another process has it
  vpAtomicFile f("results/summary.csv");        // creates results/.summary.csv.tmp.<pid>.<n>
  f.write("case,array\n");
  f.commit();                                   // fsync, close, rename onto results/summary.csv
  \endcode
*/
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

/*! An output file or folder could not be written. The message names the file (the final name, and
    the temporary when it matters) and the OS error (strerror(errno)). */
class vpWriteError : public std::runtime_error
{
public:
  explicit vpWriteError(const std::string &msg, int osError = 0) : std::runtime_error(msg), m_osError(osError) {}
  /*! The errno of the failed call (ENOSPC, EFBIG, EISDIR, ...), 0 when no system call failed. */
  int osError() const { return m_osError; }

private:
  int m_osError{0};
};

/*! The output folder is locked by another process (vpOutputLock). */
class vpOutputBusyError : public vpWriteError
{
public:
  explicit vpOutputBusyError(const std::string &msg) : vpWriteError(msg, 0) {}
};

/*! Writes the \p n bytes at \p data to the descriptor \p fd, retrying short writes and EINTR.
    \throw vpWriteError "cannot write '<name>': <strerror>" on any failed write(2). */
void vpWriteAll(int fd, const char *data, std::size_t n, const std::string &name);

/*! Checks that \p path may receive a result file: it does not exist, or it is a regular file.
    \throw vpWriteError naming \p path when it is a symbolic link (output never follows a link),
    a directory or any other kind of file. */
void vpCheckOutputTarget(const std::string &path);

/*!
  \class vpAtomicFile
  \brief A result file written to a temporary in the same folder and renamed into place by commit().

  The temporary ".<name>.tmp.<pid>.<n>" is created with O_CREAT | O_EXCL | O_NOFOLLOW (never an
  existing file, never through a link), permissions 0666 minus the umask as for any new file.
  Writes are buffered (64 KiB); flush() hands the buffer to the kernel, so the bytes written so
  far are in the temporary if the process then dies. Without commit() the destructor closes and
  removes the temporary: on an exception nothing appears under the final name.
  A final name that is a character device (/dev/null, as the benchmarks use) is written directly,
  with the same checks (there is no file to replace); commit() then only flushes and closes.
  Not thread-safe (one writer per file).
*/
class vpAtomicFile
{
public:
  vpAtomicFile() = default;
  /*! open(\p path). */
  explicit vpAtomicFile(const std::string &path);
  /*! Removes the temporary unless commit() succeeded (abandon()). */
  ~vpAtomicFile();
  vpAtomicFile(const vpAtomicFile &) = delete;
  vpAtomicFile &operator=(const vpAtomicFile &) = delete;

  /*! Creates the temporary for the final name \p path (a file already open is abandoned first).
      \throw vpWriteError when \p path is a link, a directory, or exists and is neither a regular
      file nor a character device
      (vpCheckOutputTarget), or when the temporary cannot be created (missing folder, read-only
      file system, permissions). */
  void open(const std::string &path);
  bool isOpen() const { return m_fd >= 0; }

  /*! Appends \p n bytes. \throw vpWriteError (the file is then unusable: commit() refuses). */
  void write(const char *data, std::size_t n);
  void write(const std::string &s) { write(s.data(), s.size()); }
  /*! Writes the buffer to the temporary. \throw vpWriteError. */
  void flush();
  /*! flush(), fsync, close, then renames the temporary onto the final name (and syncs the folder).
      Refuses a final name that has become a link or a directory meanwhile. On any failure the
      temporary is removed and nothing is left under the final name by this file.
      \throw vpWriteError, std::logic_error when not open. */
  void commit();
  /*! Closes and removes the temporary; nothing is written under the final name. Never throws. */
  void abandon() noexcept;

  /*! The final name. */
  const std::string &path() const { return m_path; }
  /*! The temporary (empty when not open). */
  const std::string &tempPath() const { return m_temp; }

private:
  [[noreturn]] void fail(const std::string &what, int err);

  int m_fd{-1};
  bool m_failed{false};
  bool m_device{false};  //!< writing straight to a character device, no temporary
  std::string m_path, m_temp;
  std::string m_buffer;
};

/*!
  \class vpOutputLock
  \brief An exclusive lock on an output folder for the lifetime of the object: flock(2) on
  "<dir>/.vpprox.lock" (created if needed, left in place), non-blocking. The holder writes its pid
  in the file so that a refused process can name it. The lock is released when the object is
  destroyed or the process ends, however it ends (the kernel drops it with the descriptor).
*/
class vpOutputLock
{
public:
  /*! Locks the existing folder \p dir.
      \throw vpOutputBusyError naming the folder and the holder's pid when another process (or
      another vpOutputLock of this process) holds it; vpWriteError when the lock file cannot be
      created. */
  explicit vpOutputLock(const std::string &dir);
  ~vpOutputLock();
  vpOutputLock(const vpOutputLock &) = delete;
  vpOutputLock &operator=(const vpOutputLock &) = delete;

  /*! "<dir>/.vpprox.lock". */
  static std::string lockPath(const std::string &dir);

private:
  int m_fd{-1};
};
