// SPDX-License-Identifier: GPL-2.0-or-later
// Nothing lost, nothing silently wrong (issue 15, items 2, 3, 5): checked and atomic result files
// (vpAtomicFile), output-folder locks (vpOutputLock), and both executables run as child processes
// against real write failures (a full 64 KiB tmpfs when mounting is permitted, RLIMIT_FSIZE and
// /dev/full always), signals, a second process on the same folder and links at result names.
#include <casestudy/vpCsvLog.h>
#include <casestudy/vpOutputFile.h>

#include <gtest/gtest.h>

#include <cmath>  // before vpTestCsv.h, which uses std::nan

#include "vpTestCsv.h"
#include "vpTestProcess.h"
#include "vpTestTempDir.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;

namespace
{
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("safety", name) {}
};

using vpprox_test::readBytes;

void writeBytes(const fs::path &path, const std::string &s)
{
  std::ofstream out(path, std::ios::binary);
  out << s;
}

bool contains(const std::string &s, const std::string &what) { return s.find(what) != std::string::npos; }

// Every entry of \p dir whose name starts with ".<name>.tmp." (the temporaries of result \p name).
std::vector<fs::path> temporaries(const fs::path &dir, const std::string &name)
{
  std::vector<fs::path> t;
  std::error_code ec;
  for (const auto &e : fs::directory_iterator(dir, ec))
    if (e.path().filename().string().rfind("." + name + ".tmp.", 0) == 0) t.push_back(e.path());
  return t;
}

// Any temporary of any result in \p dir.
bool anyTemporary(const fs::path &dir)
{
  std::error_code ec;
  for (const auto &e : fs::directory_iterator(dir, ec))
    if (contains(e.path().filename().string(), ".tmp.")) return true;
  return false;
}

std::size_t lineCount(const fs::path &path)
{
  const std::string s = readBytes(path);
  return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

using vpprox_test::Table;
Table readTable(const fs::path &path) { return vpprox_test::readTable(path.string()); }

// ---- child processes -------------------------------------------------------------------------

struct Child {
  pid_t pid{-1};
  fs::path out, err;
};

// Starts \p exe with \p args (no shell: signals go to the program itself), stdout and stderr to
// files in \p dir named after \p tag. \p fileSizeLimit > 0: RLIMIT_FSIZE in bytes for the child,
// with SIGXFSZ ignored so that a write beyond it fails with EFBIG (a real write error, no mount).
Child spawn(const std::string &exe, const std::vector<std::string> &args, const fs::path &dir, const std::string &tag,
            rlim_t fileSizeLimit = 0)
{
  Child c;
  c.out = dir / (tag + ".stdout");
  c.err = dir / (tag + ".stderr");
  std::vector<std::string> all{exe};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char *> argv;
  for (std::string &s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string outPath = c.out.string(), errPath = c.err.string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(126);
    ::dup2(o, 1);
    ::dup2(e, 2);
    if (fileSizeLimit > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const struct rlimit rl {fileSizeLimit, fileSizeLimit};
      ::setrlimit(RLIMIT_FSIZE, &rl);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  c.pid = pid;
  return c;
}

// Exit code, or -signal when the child was killed by a signal.
int waitExit(const Child &c)
{
  int st = 0;
  while (::waitpid(c.pid, &st, 0) < 0)
    if (errno != EINTR) return -1000;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -WTERMSIG(st);
}

using vpprox_test::AppRun;

AppRun run(const std::string &exe, const std::vector<std::string> &args, const fs::path &dir, const std::string &tag,
           rlim_t fileSizeLimit = 0)
{
  const Child c = spawn(exe, args, dir, tag, fileSizeLimit);
  AppRun r;
  r.code = waitExit(c);
  r.out = readBytes(c.out);
  r.err = readBytes(c.err);
  return r;
}

AppRun runCaseApp(const std::vector<std::string> &args, const fs::path &dir, const std::string &tag,
                  rlim_t fileSizeLimit = 0)
{
  return run(VPPROX_CASE_EXE, args, dir, tag, fileSizeLimit);
}

// A run long enough to be signalled while it writes (killed within a second: the duration only
// keeps the window open on a loaded machine).
std::vector<std::string> longRun(const fs::path &out, const std::string &law = "classical")
{
  return {"--case", "1",     "--array", "minimal", "--law", law, "--set", "control.duration_s=600",
          "-q",     "-o", out.string()};
}

// Waits until the temporary of \p name in \p dir holds at least \p rows rows (header excluded).
// False if the child ended first or after 30 s.
bool waitForRows(const Child &c, const fs::path &dir, const std::string &name, std::size_t rows)
{
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    for (const fs::path &t : temporaries(dir, name))
      if (lineCount(t) >= rows + 1) return true;
    int st = 0;
    if (::waitpid(c.pid, &st, WNOHANG) == c.pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// A tmpfs of \p size mounted on \p dir for the scope (we run as root; a container may forbid it).
struct TmpfsMount {
  fs::path dir;
  bool mounted{false};
  std::string why;
  TmpfsMount(const fs::path &d, const std::string &size) : dir(d)
  {
    fs::create_directories(dir);
    if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0)
      mounted = true;
    else
      why = std::strerror(errno);
  }
  ~TmpfsMount()
  {
    if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
  }
};

// RLIMIT_FSIZE for this process for the scope, SIGXFSZ ignored (writes beyond it fail with EFBIG).
struct FileSizeLimit {
  struct rlimit old {};
  void (*oldHandler)(int){nullptr};
  explicit FileSizeLimit(rlim_t bytes)
  {
    ::getrlimit(RLIMIT_FSIZE, &old);
    oldHandler = ::signal(SIGXFSZ, SIG_IGN);
    const struct rlimit rl {bytes, old.rlim_max};
    ::setrlimit(RLIMIT_FSIZE, &rl);
  }
  ~FileSizeLimit()
  {
    ::setrlimit(RLIMIT_FSIZE, &old);
    ::signal(SIGXFSZ, oldHandler);
  }
};

const std::string kCsv = "case1-minimal-classical.csv";
}  // namespace

// ---- vpAtomicFile ----------------------------------------------------------------------------

// The bytes go to a temporary in the same folder; the final name appears only at commit(), whole.
TEST(AtomicFile, CommitRenamesTheTemporaryIntoPlace)
{
  const TempDir dir("commit");
  const fs::path final = dir / "a.csv";
  vpAtomicFile f(final.string());
  ASSERT_TRUE(f.isOpen());
  EXPECT_EQ(fs::path(f.tempPath()).parent_path(), final.parent_path()) << "same folder: rename is atomic";
  f.write("x,y\n");
  f.write(std::string("1,2\n"));
  f.flush();
  EXPECT_FALSE(fs::exists(final)) << "nothing under the final name before commit";
  EXPECT_EQ(readBytes(f.tempPath()), "x,y\n1,2\n") << "flush() hands the bytes to the kernel";
  const std::string temp = f.tempPath();
  f.commit();
  EXPECT_EQ(readBytes(final), "x,y\n1,2\n");
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_FALSE(f.isOpen());
}

// abandon() and the destructor without commit() leave nothing, and an older file of the final name
// keeps its bytes (whole or not at all).
TEST(AtomicFile, AbandonOrExceptionLeavesNothing)
{
  const TempDir dir("abandon");
  const fs::path final = dir / "a.csv";
  {
    vpAtomicFile f(final.string());
    f.write("partial");
    f.abandon();
    EXPECT_FALSE(f.isOpen());
  }
  EXPECT_FALSE(fs::exists(final));
  EXPECT_FALSE(anyTemporary(dir));

  writeBytes(final, "old\n");
  try {
    vpAtomicFile f(final.string());
    f.write("new, half written");
    f.flush();
    throw std::runtime_error("the run failed");
  } catch (const std::runtime_error &) {
  }
  EXPECT_EQ(readBytes(final), "old\n") << "the failed write did not touch the existing file";
  EXPECT_FALSE(anyTemporary(dir)) << "the destructor removed the temporary";

  vpAtomicFile g(final.string());
  g.write("new\n");
  g.commit();
  EXPECT_EQ(readBytes(final), "new\n") << "commit replaces the file whole";
}

// Output never follows a link: a link at the final name is refused at open() and at commit()
// (one put there while the file was being written), and its target is never written.
TEST(AtomicFile, RefusesASymlinkAtTheFinalName)
{
  const TempDir dir("symlink");
  const fs::path target = dir / "target.txt", link = dir / "a.csv";
  writeBytes(target, "precious\n");
  fs::create_symlink(target, link);
  try {
    vpAtomicFile f(link.string());
    FAIL() << "a link at the final name must be refused";
  } catch (const vpWriteError &ex) {
    EXPECT_TRUE(contains(ex.what(), link.string())) << ex.what();
    EXPECT_TRUE(contains(ex.what(), "symbolic link")) << ex.what();
  }
  EXPECT_EQ(readBytes(target), "precious\n");
  EXPECT_TRUE(fs::is_symlink(link));

  const fs::path late = dir / "b.csv";
  vpAtomicFile f(late.string());
  f.write("data\n");
  fs::create_symlink(target, late);
  EXPECT_THROW(f.commit(), vpWriteError);
  EXPECT_EQ(readBytes(target), "precious\n");
  EXPECT_TRUE(fs::is_symlink(late)) << "the link is left as it was";
  EXPECT_FALSE(anyTemporary(dir)) << "a refused commit removes the temporary";
}

TEST(AtomicFile, RefusesADirectoryAtTheFinalName)
{
  const TempDir dir("directory");
  const fs::path final = dir / "summary.csv";
  fs::create_directory(final);
  try {
    vpAtomicFile f(final.string());
    FAIL() << "a folder at the final name must be refused";
  } catch (const vpWriteError &ex) {
    EXPECT_TRUE(contains(ex.what(), final.string())) << ex.what();
    EXPECT_TRUE(contains(ex.what(), std::strerror(EISDIR))) << ex.what();
  }
  EXPECT_TRUE(fs::is_directory(final));
  EXPECT_FALSE(anyTemporary(dir));
}

TEST(AtomicFile, MissingFolderNamesTheFileAndTheOsError)
{
  const TempDir dir("missing");
  const fs::path final = dir / "no-such-folder" / "a.csv";
  try {
    vpAtomicFile f(final.string());
    FAIL();
  } catch (const vpWriteError &ex) {
    EXPECT_TRUE(contains(ex.what(), final.string())) << ex.what();
    EXPECT_TRUE(contains(ex.what(), std::strerror(ENOENT))) << ex.what();
    EXPECT_EQ(ex.osError(), ENOENT);
  }
}

// The checked low-level write on a device that is always full: ENOSPC, the name and strerror.
TEST(AtomicFile, WriteAllReportsENOSPCOnDevFull)
{
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  if (fd < 0) GTEST_SKIP() << "/dev/full cannot be opened: " << std::strerror(errno);
  const std::string block(4096, 'x');
  try {
    vpWriteAll(fd, block.data(), block.size(), "/dev/full");
    ::close(fd);
    FAIL() << "a write to /dev/full must fail";
  } catch (const vpWriteError &ex) {
    ::close(fd);
    EXPECT_EQ(ex.osError(), ENOSPC);
    EXPECT_TRUE(contains(ex.what(), "/dev/full")) << ex.what();
    EXPECT_TRUE(contains(ex.what(), std::strerror(ENOSPC))) << ex.what();
  }
}

// A character device is written directly (the benchmarks log to /dev/null) and never replaced;
// through /dev/full the checked writes of vpAtomicFile and vpCsvLog report ENOSPC.
TEST(AtomicFile, DevicesAreWrittenDirectlyAndChecked)
{
  struct stat st {};
  if (::stat("/dev/null", &st) != 0 || !S_ISCHR(st.st_mode) || ::stat("/dev/full", &st) != 0)
    GTEST_SKIP() << "no /dev/null or /dev/full here";
  {
    vpAtomicFile f("/dev/null");
    f.write("discarded\n");
    EXPECT_NO_THROW(f.commit());
  }
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode)) << "/dev/null is still the device, not a renamed file";

  vpAtomicFile full("/dev/full");
  full.write("x");
  try {
    full.flush();
    FAIL() << "a write to /dev/full must fail";
  } catch (const vpWriteError &ex) {
    EXPECT_EQ(ex.osError(), ENOSPC);
    EXPECT_TRUE(contains(ex.what(), "'/dev/full'")) << ex.what();
  }
  EXPECT_THROW(full.commit(), vpWriteError) << "a file whose write failed cannot be committed";

  vpCsvLog log;
  EXPECT_THROW(log.open("/dev/full", {"t"}), vpWriteError) << "the header's write is checked";
}

// A real write failure through vpAtomicFile without a mount: the file-size limit (EFBIG). The error
// names the final file; the temporary is removed when the file is dropped.
TEST(AtomicFile, WriteBeyondTheFileSizeLimitIsReported)
{
  const TempDir dir("efbig");
  const fs::path final = dir / "big.csv";
  std::optional<vpWriteError> error;
  {
    const FileSizeLimit limit(8192);
    vpAtomicFile f(final.string());
    const std::string row(100, 'r');
    try {
      for (int i = 0; i < 1000; ++i) {
        f.write(row);
        f.flush();
      }
      f.commit();
    } catch (const vpWriteError &ex) {
      error = ex;
    }
  }
  ASSERT_TRUE(error) << "100 kB through an 8 kB limit must fail";
  EXPECT_EQ(error->osError(), EFBIG);
  EXPECT_TRUE(contains(error->what(), final.string())) << error->what();
  EXPECT_TRUE(contains(error->what(), std::strerror(EFBIG))) << error->what();
  EXPECT_FALSE(fs::exists(final));
  EXPECT_FALSE(anyTemporary(dir));
}

// A full disk: 64 KiB tmpfs. The write, flush or commit fails with ENOSPC; nothing remains.
TEST(AtomicFile, FullTmpfsIsReported)
{
  const TempDir dir("tmpfs-unit");
  const TmpfsMount mnt(dir / "mnt", "64k");
  if (!mnt.mounted)
    GTEST_SKIP() << "cannot mount a tmpfs here (" << mnt.why << "); the RLIMIT_FSIZE test covers the path";
  const fs::path final = mnt.dir / "a.csv";
  std::optional<vpWriteError> error;
  {
    vpAtomicFile f(final.string());
    const std::string row(1000, 'r');
    try {
      for (int i = 0; i < 200; ++i) {
        f.write(row);
        f.flush();
      }
      f.commit();
    } catch (const vpWriteError &ex) {
      error = ex;
    }
  }
  ASSERT_TRUE(error) << "200 kB on a 64 KiB tmpfs must fail";
  EXPECT_EQ(error->osError(), ENOSPC);
  EXPECT_TRUE(contains(error->what(), final.string())) << error->what();
  EXPECT_FALSE(fs::exists(final));
  EXPECT_TRUE(fs::is_empty(mnt.dir)) << "the temporary is removed";
}

// vpCsvLog: rows reach the temporary as they end (a crash keeps them there); close() commits;
// a log destroyed without close() leaves nothing under the final name.
TEST(AtomicFile, CsvLogCommitsOnCloseOnly)
{
  const TempDir dir("csvlog");
  const fs::path final = dir / "run.csv";
  {
    vpCsvLog log;
    log.open(final.string(), {"t", "x"});
    log.add(0.0);
    log.add(1.5);
    log.endRow();
    const std::vector<fs::path> t = temporaries(dir, "run.csv");
    ASSERT_EQ(t.size(), 1u);
    EXPECT_EQ(readBytes(t[0]), "t,x\n0,1.5\n") << "the row is in the temporary once ended";
    EXPECT_FALSE(fs::exists(final));
  }
  EXPECT_FALSE(fs::exists(final)) << "destroyed without close(): nothing";
  EXPECT_FALSE(anyTemporary(dir));
  vpCsvLog log;
  log.open(final.string(), {"t"});
  log.add(2.0);
  log.endRow();
  log.close();
  EXPECT_EQ(readBytes(final), "t\n2\n");
}

// ---- vpOutputLock ----------------------------------------------------------------------------

TEST(OutputLock, SecondLockerIsRefusedWithTheFolderAndThePid)
{
  const TempDir dir("lock");
  std::optional<vpOutputLock> first;
  first.emplace(fs::path(dir).string());
  try {
    const vpOutputLock second(fs::path(dir).string());
    FAIL() << "the folder is locked";
  } catch (const vpOutputBusyError &ex) {
    EXPECT_TRUE(contains(ex.what(), fs::path(dir).string())) << ex.what();
    EXPECT_TRUE(contains(ex.what(), "pid " + std::to_string(::getpid()))) << ex.what();
  }
  first.reset();
  EXPECT_NO_THROW(vpOutputLock(fs::path(dir).string())) << "released with its owner";
}

// ---- vpprox_case: write errors ----------------------------------------------------------------

// Issue 15 Why 2: on a full disk the run exited 0, said "converged" and left a CSV cut mid-row.
TEST(CaseAppOutput, FullDiskExits3AndLeavesNoCsv)
{
  const TempDir dir("tmpfs-app");
  const TmpfsMount mnt(dir / "mnt", "64k");
  if (!mnt.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (" << mnt.why << "); FileSizeLimitExits3 covers it";
  const fs::path out = mnt.dir / "out";
  const AppRun r = runCaseApp({"--case", "1", "--array", "minimal", "--law", "classical", "-q", "-o", out.string()},
                              dir, "full");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, (out / kCsv).string())) << r.err;
  EXPECT_TRUE(contains(r.err, std::strerror(ENOSPC))) << r.err;
  EXPECT_FALSE(contains(r.err, "terminate")) << r.err;
  EXPECT_FALSE(fs::exists(out / kCsv));
  EXPECT_FALSE(fs::exists(out / "summary.csv")) << "no run finished: no summary";
  EXPECT_FALSE(anyTemporary(out));
}

// The same failure without a mount (RLIMIT_FSIZE: EFBIG), in a folder holding an earlier run's
// results: the earlier CSV of that name and the summary are gone, not left describing another run.
TEST(CaseAppOutput, FileSizeLimitExits3AndLeavesNoStaleResult)
{
  const TempDir dir("efbig-app");
  const fs::path out = dir / "out";
  const std::vector<std::string> args{"--case", "1", "--array", "minimal", "--law", "classical",
                                      "--set", "control.duration_s=1", "-q", "-o", out.string()};
  ASSERT_EQ(runCaseApp(args, dir, "earlier").code, 0);
  ASSERT_TRUE(fs::exists(out / kCsv));
  ASSERT_TRUE(fs::exists(out / "summary.csv"));
  const AppRun r = runCaseApp(args, dir, "limited", 16 * 1024);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, (out / kCsv).string())) << r.err;
  EXPECT_TRUE(contains(r.err, std::strerror(EFBIG))) << r.err;
  EXPECT_FALSE(contains(r.err, "terminate")) << r.err;
  EXPECT_FALSE(fs::exists(out / kCsv)) << "no CSV under its final name";
  EXPECT_FALSE(fs::exists(out / "summary.csv")) << "a summary never describes files that are not there";
  EXPECT_FALSE(anyTemporary(out));
}

// Issue 15 Why 2: a folder named summary.csv aborted with "terminate called" (exit 134).
TEST(CaseAppOutput, SummaryThatIsAFolderExits3)
{
  const TempDir dir("summary-dir");
  const fs::path out = dir / "out";
  fs::create_directories(out / "summary.csv");
  const AppRun r = runCaseApp({"--case", "1", "--array", "minimal", "--law", "classical", "--set",
                               "control.duration_s=1", "-q", "-o", out.string()},
                              dir, "run");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, (out / "summary.csv").string())) << r.err;
  EXPECT_FALSE(contains(r.err, "terminate")) << r.err;
  EXPECT_TRUE(fs::is_directory(out / "summary.csv")) << "left as it was";
  EXPECT_FALSE(fs::exists(out / kCsv)) << "refused before any run";
}

// Issue 15 Why 3: output was written through existing links (e.g. to /dev/full, or to a file the
// user cares about).
TEST(CaseAppOutput, SymlinkAtTheCsvNameIsNotFollowed)
{
  const TempDir dir("symlink-app");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  writeBytes(dir / "precious.txt", "precious\n");
  fs::create_symlink(dir / "precious.txt", out / kCsv);
  const AppRun r = runCaseApp({"--case", "1", "--array", "minimal", "--law", "classical", "--set",
                               "control.duration_s=1", "-q", "-o", out.string()},
                              dir, "run");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, (out / kCsv).string())) << r.err;
  EXPECT_TRUE(contains(r.err, "symbolic link")) << r.err;
  EXPECT_EQ(readBytes(dir / "precious.txt"), "precious\n");
  EXPECT_TRUE(fs::is_symlink(out / kCsv));
}

// A failed fsync or close of a result's temporary (EIO, injected by an LD_PRELOAD shim): exit 3
// naming the file and the error, nothing under the final name.
TEST(CaseAppOutput, FsyncOrCloseFailureExits3)
{
#if defined(__SANITIZE_ADDRESS__)
  // The shim would have to come before the ASan runtime in the library list, which ASan refuses
  // (exit 1, "ASan runtime does not come first"); the Release suite runs this test.
  GTEST_SKIP() << "LD_PRELOAD shim and AddressSanitizer: run in the Release suite";
#endif
  for (const char *call : {"fsync", "close"}) {
    SCOPED_TRACE(call);
    const TempDir dir(std::string("eio-") + call);
    const fs::path out = dir / "out";
    const AppRun r = run("/usr/bin/env", {std::string("LD_PRELOAD=") + VPPROX_EIO_SHIM, std::string("VPPROX_TEST_EIO=") + call,
                                          VPPROX_CASE_EXE, "--case", "1", "--array", "minimal", "--law", "classical",
                                          "--plant", "kinematic", "--set", "control.duration_s=1", "-q", "-o", out.string()},
                         dir, "run", 0);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_TRUE(contains(r.err, (out / kCsv).string())) << r.err;
    EXPECT_TRUE(contains(r.err, std::strerror(EIO))) << r.err;
    EXPECT_FALSE(fs::exists(out / kCsv));
    EXPECT_FALSE(anyTemporary(out));
  }
}

// PNG snapshots and videos, as every result: through a temporary and a rename.
TEST(CaseAppOutput, SnapshotsAndVideoAppearWhole)
{
  const TempDir dir("png-avi");
  const fs::path out = dir / "out";
  const AppRun r = runCaseApp({"--case", "1", "--array", "minimal", "--law", "new", "--plant", "kinematic", "--render",
                               "--video", "10", "--set", "control.duration_s=1", "-q", "-o", out.string()},
                              dir, "run");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const fs::path &f : {out / "figures" / "case1-minimal-new-initial.png", out / "figures" / "case1-minimal-new-final.png",
                           out / "videos" / "case1-minimal-new.avi"}) {
    EXPECT_TRUE(fs::is_regular_file(f)) << f;
    EXPECT_GT(fs::file_size(f), 1000u) << f;
  }
  EXPECT_FALSE(anyTemporary(out / "figures"));
  EXPECT_FALSE(anyTemporary(out / "videos"));
  // A video that does not fit (OpenCV does not report its failed writes: the file is read back):
  // exit 3 naming it, nothing under its name.
  const TmpfsMount mnt(dir / "mnt", "256k");
  if (!mnt.mounted) GTEST_SKIP() << "cannot mount a tmpfs here (" << mnt.why << ")";
  const fs::path full = mnt.dir / "out";
  const AppRun f = runCaseApp({"--case", "1", "--array", "minimal", "--law", "new", "--plant", "kinematic", "--video",
                               "20", "--set", "control.duration_s=2", "-q", "-o", full.string()},
                              dir, "full");
  EXPECT_EQ(f.code, 3) << f.err;
  EXPECT_TRUE(contains(f.err, "case1-minimal-new")) << f.err;
  EXPECT_FALSE(fs::exists(full / "videos" / "case1-minimal-new.avi"));
  EXPECT_FALSE(anyTemporary(full / "videos"));
}

// ---- vpprox_case: interruptions, kills, concurrent processes ----------------------------------

// Issue 15 Why 3: after SIGTERM / SIGINT the CSV looked finished and no summary row said otherwise.
void expectInterruptedBy(int sig, int expectedCode)
{
  const TempDir dir(sig == SIGINT ? "sigint" : "sigterm");
  const fs::path out = dir / "out";
  const Child c = spawn(VPPROX_CASE_EXE, longRun(out), dir, "run");
  ASSERT_TRUE(waitForRows(c, out, kCsv, 5)) << readBytes(c.err);
  ASSERT_EQ(::kill(c.pid, sig), 0);
  EXPECT_EQ(waitExit(c), expectedCode) << readBytes(c.err);
  EXPECT_FALSE(contains(readBytes(c.err), "terminate"));
  ASSERT_TRUE(fs::exists(out / "summary.csv")) << readBytes(c.err);
  ASSERT_TRUE(fs::exists(out / kCsv)) << "the interrupted run's CSV is committed";
  EXPECT_FALSE(anyTemporary(out));
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 1u);
  EXPECT_EQ(sum.get(0, "status"), "interrupted") << sum.get(0, "message");
  const Table csv = readTable(out / kCsv);
  ASSERT_GE(csv.rows.size(), 5u);
  EXPECT_EQ(std::to_string(csv.rows.size()), sum.get(0, "steps"));
  for (const auto &row : csv.rows) ASSERT_EQ(row.size(), csv.header.size()) << "no row cut";
  EXPECT_NEAR(std::stod(csv.rows.back()[0]), std::stod(sum.get(0, "t_end_s")), 1e-9);
  EXPECT_LT(std::stod(sum.get(0, "t_end_s")), 600.0) << "stopped early";
  // The message gives the time as the CSV writes it: its last row's (not 13.490000).
  EXPECT_TRUE(contains(sum.get(0, "message"), "interrupted after t = " + csv.rows.back()[0] + " s")) << sum.get(0, "message");
}

TEST(CaseAppSignals, SigtermStopsTheRunAndRecordsIt) { expectInterruptedBy(SIGTERM, 143); }

TEST(CaseAppSignals, SigintStopsTheRunAndRecordsIt) { expectInterruptedBy(SIGINT, 130); }

// SIGKILL cannot be handled: only the temporary remains, and no summary describes anything (the
// earlier one was removed when the runs started).
TEST(CaseAppSignals, SigkillLeavesNoFileUnderAFinalName)
{
  const TempDir dir("sigkill");
  const fs::path out = dir / "out";
  fs::create_directories(out);
  writeBytes(out / "summary.csv", "an earlier invocation's summary\n");
  const Child c = spawn(VPPROX_CASE_EXE, longRun(out), dir, "run");
  ASSERT_TRUE(waitForRows(c, out, kCsv, 5)) << readBytes(c.err);
  ASSERT_EQ(::kill(c.pid, SIGKILL), 0);
  EXPECT_EQ(waitExit(c), -SIGKILL);
  EXPECT_FALSE(fs::exists(out / kCsv));
  EXPECT_FALSE(fs::exists(out / "summary.csv"));
  EXPECT_EQ(temporaries(out, kCsv).size(), 1u) << "the rows written so far stay in the temporary";
}

// Issue 15 Why 3: two processes on one folder tore a CSV. The second stops before writing.
TEST(CaseAppSignals, SecondProcessOnTheSameFolderIsRefused)
{
  const TempDir dir("two-processes");
  const fs::path out = dir / "out";
  const Child first = spawn(VPPROX_CASE_EXE, longRun(out), dir, "first");
  ASSERT_TRUE(waitForRows(first, out, kCsv, 5)) << readBytes(first.err);
  const AppRun second = runCaseApp(longRun(out, "new"), dir, "second");
  ::kill(first.pid, SIGTERM);
  EXPECT_EQ(waitExit(first), 143) << readBytes(first.err);
  EXPECT_EQ(second.code, 3) << second.err;
  EXPECT_TRUE(contains(second.err, "in use")) << second.err;
  EXPECT_TRUE(contains(second.err, out.string())) << second.err;
  EXPECT_TRUE(contains(second.err, "pid " + std::to_string(first.pid))) << second.err;
  EXPECT_FALSE(fs::exists(out / "case1-minimal-new.csv"));
  EXPECT_TRUE(temporaries(out, "case1-minimal-new.csv").empty());
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 1u) << "the first process's summary only";
  EXPECT_EQ(sum.get(0, "law"), "classical");
}

// ---- vpprox_case: refused runs, stale summaries, CLI -----------------------------------------

// Issue 15 Why 3 / item 5: a refused run deleted an earlier CSV, kept its summary, and left an empty
// folder. Now nothing is touched: no folder when there was none, the earlier results byte-identical.
TEST(CaseAppOutput, RefusedRunWritesNothingNotEvenAFolder)
{
  const TempDir dir("refused");
  const std::vector<std::string> refuse{"--case", "1", "--array", "minimal", "--law", "classical",
                                        "--set", "scene.target.size_m=[0.35,0.35]", "-q", "-o"};
  std::vector<std::string> a = refuse;
  a.push_back((dir / "fresh").string());
  const AppRun r = runCaseApp(a, dir, "fresh");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "does not see the target")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "fresh")) << "not even the folder";

  const fs::path out = dir / "out";
  ASSERT_EQ(runCaseApp({"--case", "1", "--array", "minimal", "--law", "classical", "--set", "control.duration_s=1",
                        "-q", "-o", out.string()},
                       dir, "earlier")
                .code,
            0);
  const std::string csv = readBytes(out / kCsv), summary = readBytes(out / "summary.csv");
  std::vector<std::string> b = refuse;
  b.push_back(out.string());
  EXPECT_EQ(runCaseApp(b, dir, "again").code, 2);
  EXPECT_EQ(readBytes(out / kCsv), csv) << "the earlier CSV is kept";
  EXPECT_EQ(readBytes(out / "summary.csv"), summary) << "and the summary that describes it";
}

// The summary is rewritten whole for the runs of the invocation: never rows of an earlier one.
TEST(CaseAppOutput, SummaryDescribesOnlyThisInvocation)
{
  const TempDir dir("stale-summary");
  const fs::path out = dir / "out";
  ASSERT_EQ(runCaseApp({"--case", "1", "--all", "--set", "control.duration_s=1", "-q", "-j", "2", "-o", out.string()},
                       dir, "all")
                .code,
            0);
  ASSERT_EQ(readTable(out / "summary.csv").rows.size(), 4u);
  ASSERT_EQ(runCaseApp({"--case", "1", "--array", "redundant", "--law", "new", "--set", "control.duration_s=1", "-q",
                        "-o", out.string()},
                       dir, "one")
                .code,
            0);
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 1u);
  EXPECT_EQ(sum.get(0, "array"), "redundant");
  EXPECT_EQ(sum.get(0, "law"), "new");
}

// Issue 19 item 5: the progress line said "converged at t = 10.00 s" (the end time) while the
// summary said 7.05 s. It now prints the summary's convergence time.
TEST(CaseAppOutput, ProgressLinePrintsTheConvergenceTime)
{
  const TempDir dir("progress");
  const fs::path out = dir / "out";
  const AppRun r = runCaseApp({"--case", "1", "--array", "minimal", "--law", "new", "-o", out.string()}, dir, "run");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table sum = readTable(out / "summary.csv");
  ASSERT_EQ(sum.rows.size(), 1u);
  ASSERT_EQ(sum.get(0, "status"), "converged");
  char expected[64];
  std::snprintf(expected, sizeof(expected), "converged (in %.2f s)", std::stod(sum.get(0, "time_to_converge_s")));
  EXPECT_TRUE(contains(r.err, expected)) << r.err;
  EXPECT_FALSE(contains(r.err, "at t = 10.00")) << r.err;
}

// --case accepts the configuration's ids [1, 1000] (it said [1, 99]); the configuration then
// decides whether the case exists. Bad input exits 2 and creates no folder.
TEST(CaseAppOutput, CaseRangeMatchesTheConfiguration)
{
  const TempDir dir("case-range");
  const AppRun absent =
      runCaseApp({"--case", "1000", "--array", "minimal", "--law", "new", "-o", (dir / "a").string()}, dir, "absent");
  EXPECT_EQ(absent.code, 2) << absent.err;
  EXPECT_TRUE(contains(absent.err, "1000")) << absent.err;
  EXPECT_FALSE(contains(absent.err, "not in range"))
      << "1000 is a valid id, refused by the configuration: " << absent.err;
  const AppRun outOfRange =
      runCaseApp({"--case", "1001", "--array", "minimal", "--law", "new", "-o", (dir / "b").string()}, dir, "range");
  EXPECT_EQ(outOfRange.code, 2) << outOfRange.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
  EXPECT_FALSE(fs::exists(dir / "b"));
}

TEST(CaseAppOutput, HelpListsTheExitCodes)
{
  const TempDir dir("help");
  const AppRun r = runCaseApp({"--help"}, dir, "help");
  EXPECT_EQ(r.code, 0);
  for (const char *s : {"Exit codes", "130", "143", "  3 ", "interrupted", "symbolic link"})
    EXPECT_TRUE(contains(r.out, s)) << "--help mentions '" << s << "'";
}

// ---- vpprox_stability_map -------------------------------------------------------------------

// Issue 15 Why 4: --theta-max nan was accepted (CLI::Range lets NaN through).
TEST(StabilityMapOutput, NanThetaMaxIsRefusedAndWritesNothing)
{
  const TempDir dir("map-nan");
  for (const char *v : {"nan", "NaN", "inf"}) {
    const AppRun r = run(VPPROX_STABILITY_MAP_EXE, {"--theta-max", v, "-o", (dir / "out").string()}, dir, "nan");
    EXPECT_EQ(r.code, 2) << v << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir / "out")) << v;
  }
}

// Issue 15 Why 2: the stability map ignored write errors. Exit 3, the file named, no partial CSV.
TEST(StabilityMapOutput, WriteErrorExits3AndLeavesNoCsv)
{
  const TempDir dir("map-efbig");
  const fs::path out = dir / "out";
  const AppRun r = run(VPPROX_STABILITY_MAP_EXE, {"-o", out.string()}, dir, "limited", 4096);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_TRUE(contains(r.err, (out / "stability_map.csv").string())) << r.err;
  EXPECT_TRUE(contains(r.err, std::strerror(EFBIG))) << r.err;
  EXPECT_FALSE(fs::exists(out / "stability_map.csv"));
  EXPECT_FALSE(anyTemporary(out));

  const AppRun ok = run(VPPROX_STABILITY_MAP_EXE, {"-o", out.string()}, dir, "ok");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_GT(readTable(out / "stability_map.csv").rows.size(), 100u);
}
