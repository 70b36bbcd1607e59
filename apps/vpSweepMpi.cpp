// SPDX-License-Identifier: GPL-2.0-or-later
// MPI mode of vpprox_sweep: see vpSweepMpi.h.
#include "vpSweepMpi.h"

#include <cstdlib>

bool vpSweepLaunchedByMpi()
{
  for (const char *v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}

#ifndef VPPROX_HAVE_MPI

bool vpSweepHasMpi() { return false; }
int vpSweepRunMpi(const vpSweepPlan &, const vpSweepOptions &) { return 2; }

#else

#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include <casestudy/vpOutputFile.h>

bool vpSweepHasMpi() { return true; }

namespace
{
// Messages: a worker sends kTagResults (the points.csv lines of its last chunk, possibly none)
// to ask for work; rank 0 answers kTagWork with the run indices of the next chunk (none: stop).
constexpr int kTagResults = 1;
constexpr int kTagWork = 2;

void sendText(const std::string &text, int dest, int tag)
{
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

std::string recvText(int source, int tag, int *from = nullptr)
{
  MPI_Status st;
  MPI_Probe(source, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_CHAR, &n);
  std::string text(static_cast<std::size_t>(n), '\0');
  MPI_Recv(text.data(), n, MPI_CHAR, st.MPI_SOURCE, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (from) *from = st.MPI_SOURCE;
  return text;
}

// Rank 0: the session, its local threads, and the hand-out of chunks to the other ranks.
int coordinator(const vpSweepPlan &plan, const vpSweepOptions &opt, int size)
{
  std::unique_ptr<vpSweepSession> session;
  std::string refusal;
  int code = 0;
  try {
    session = std::make_unique<vpSweepSession>(plan, opt);
  } catch (const vpConfigError &e) {
    refusal = e.what();
    code = 2;
  } catch (const vpWriteError &e) {
    refusal = e.what();
    code = 3;
  }
  // Tell every rank whether the sweep starts (the same exit code everywhere).
  int start = code;
  MPI_Bcast(&start, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (code) {
    std::cerr << "vpprox_sweep: " << refusal << "\n";
    return code;
  }
  std::deque<std::size_t> queue(session->pending().begin(), session->pending().end());
  std::mutex queueMutex;
  // Chunks: a few per thread of the job at first, shrinking as the queue empties (at least 1).
  const std::size_t threads = static_cast<std::size_t>(size) * static_cast<std::size_t>(std::max(1, opt.jobs));
  auto take = [&](std::vector<std::uint64_t> &chunk) {
    std::lock_guard<std::mutex> lock(queueMutex);
    chunk.clear();
    if (opt.interrupt && opt.interrupt->load()) return;
    const std::size_t n = std::max<std::size_t>(1, std::min<std::size_t>(64, queue.size() / (4 * threads)));
    for (std::size_t k = 0; k < n && !queue.empty(); ++k) {
      chunk.push_back(queue.front());
      queue.pop_front();
    }
  };
  std::exception_ptr writeError;
  std::mutex errorMutex;
  auto record = [&](const std::string &lines) {
    std::size_t pos = 0;
    while (pos < lines.size()) {
      const std::size_t eol = lines.find('\n', pos);
      session->recordLine(lines.substr(pos, eol - pos + 1));
      pos = eol + 1;
    }
  };
  // Rank 0's own threads take from the same queue, one run at a time.
  bool localOk = true;
  std::thread local([&] {
    try {
      localOk = vpSweepRunPool(
          plan, opt.jobs,
          [&]() -> std::optional<std::size_t> {
            std::lock_guard<std::mutex> lock(queueMutex);
            if (queue.empty() || (opt.interrupt && opt.interrupt->load())) return std::nullopt;
            const std::size_t r = queue.front();
            queue.pop_front();
            return r;
          },
          [&](std::size_t run, const std::string &line) { session->record(run, line); }, opt.interrupt);
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!writeError) writeError = std::current_exception();
    }
  });
  // The other ranks: answer each request with a chunk, until every rank has been told to stop.
  int active = size - 1;
  std::vector<std::uint64_t> chunk;
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResults, MPI_COMM_WORLD, &flag, &st);
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
      continue;
    }
    int from = 0;
    const std::string lines = recvText(st.MPI_SOURCE, kTagResults, &from);
    try {
      record(lines);
    } catch (...) {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (!writeError) writeError = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(errorMutex);
      if (writeError) chunk.clear();
      else take(chunk);
    }
    MPI_Send(chunk.data(), static_cast<int>(chunk.size()), MPI_UINT64_T, from, kTagWork, MPI_COMM_WORLD);
    if (chunk.empty()) --active;
  }
  local.join();
  if (writeError) {
    try {
      std::rethrow_exception(writeError);
    } catch (const vpWriteError &e) {
      std::cerr << "vpprox_sweep: " << e.what() << "\n";
      return 3;
    }
  }
  if (!localOk || !session->complete()) {
    session->keep();
    return 130;
  }
  try {
    session->finish(true);
  } catch (const vpWriteError &e) {
    std::cerr << "vpprox_sweep: " << e.what() << "\n";
    return 3;
  }
  return 0;
}

// Ranks > 0: ask, run the chunk on --jobs threads, send its lines back with the next request.
int worker(const vpSweepPlan &plan, const vpSweepOptions &opt)
{
  int start = 0;
  MPI_Bcast(&start, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (start) return start;
  std::string results;
  std::vector<std::uint64_t> chunk;
  bool ok = true;
  for (;;) {
    sendText(results, 0, kTagResults);
    results.clear();
    MPI_Status st;
    MPI_Probe(0, kTagWork, MPI_COMM_WORLD, &st);
    int n = 0;
    MPI_Get_count(&st, MPI_UINT64_T, &n);
    chunk.resize(static_cast<std::size_t>(n));
    MPI_Recv(chunk.data(), n, MPI_UINT64_T, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (chunk.empty()) break;
    std::size_t i = 0;
    std::mutex resultsMutex;
    ok = vpSweepRunPool(
             plan, opt.jobs,
             [&]() -> std::optional<std::size_t> {
               return i < chunk.size() ? std::optional<std::size_t>(static_cast<std::size_t>(chunk[i++])) : std::nullopt;
             },
             [&](std::size_t, const std::string &line) {
               std::lock_guard<std::mutex> lock(resultsMutex);
               results += line;  // in any order: rank 0 reads each line's run from the line
             },
             opt.interrupt) &&
         ok;
  }
  return ok ? 0 : 130;
}
}  // namespace

int vpSweepRunMpi(const vpSweepPlan &plan, const vpSweepOptions &opt)
{
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  // Every rank must run the same sweep: compare the fingerprints (sweep file, configuration, --set).
  char mine[65] = {0}, root[65] = {0};
  std::snprintf(mine, sizeof(mine), "%s", opt.provenance.fingerprint.c_str());
  std::snprintf(root, sizeof(root), "%s", mine);
  MPI_Bcast(root, 65, MPI_CHAR, 0, MPI_COMM_WORLD);
  int same = std::string(root) == mine, all = 0;
  MPI_Allreduce(&same, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  int code = 0;
  if (!all) {
    if (rank == 0) std::cerr << "vpprox_sweep: the MPI ranks were not given the same sweep (sweep file, configuration, robot data file, --set or tool version differ)\n";
    code = 2;
  } else {
    code = rank == 0 ? coordinator(plan, opt, size) : worker(plan, opt);
  }
  MPI_Allreduce(MPI_IN_PLACE, &code, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return code;
}

#endif
