# SPDX-License-Identifier: GPL-2.0-or-later
"""The GIL is released in long calls (two runs overlap in time, the interpreter keeps running
Python code during a run), and a long loop of calls does not grow the process (no leak)."""
import gc
import os
import threading
import time

import numpy as np
import pytest

import visp_proximity as vp

# Under AddressSanitizer (the runtime preloaded, docs/python.md) freed blocks wait in its quarantine:
# the RSS then grows with every allocation, leaked or not, and measures nothing.
UNDER_ASAN = "libasan" in os.environ.get("LD_PRELOAD", "")


def rss_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_python_runs_during_a_case():
    """While runCase runs in a thread, the main thread executes Python bytecode: impossible if the
    call held the GIL (the main thread would be blocked for the whole run)."""
    started, done = threading.Event(), threading.Event()
    result = {}

    def work():
        started.set()
        result["run"] = vp.runCase(4, "redundant", "new")  # the Bullet plant: a few tenths of a second
        done.set()

    th = threading.Thread(target=work)
    th.start()
    started.wait()
    ticks = 0
    while not done.is_set():
        ticks += 1
    th.join()
    assert result["run"].status == "converged"
    assert ticks > 1000, ticks


def test_two_runs_overlap():
    """Two threads' runCase calls overlap in time: each enters while the other is inside."""
    spans = {}
    barrier = threading.Barrier(2)

    def work(k):
        barrier.wait()
        t0 = time.perf_counter()
        run = vp.runCase(1, "minimal", "classical" if k == 0 else "new")
        t1 = time.perf_counter()
        spans[k] = (t0, t1, run.status)

    ths = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in ths:
        t.start()
    for t in ths:
        t.join()
    (a0, a1, sa), (b0, b1, sb) = spans[0], spans[1]
    assert sa == sb == "converged"
    # Overlap: the later start is before the earlier end. With the GIL held, the second thread
    # could not even take its start time until the first call returned.
    assert max(a0, b0) < min(a1, b1), spans


@pytest.mark.skipif(UNDER_ASAN, reason="AddressSanitizer's quarantine grows the RSS: the Release build measures it")
def test_no_leak_over_a_long_loop():
    a = vp.ProximityArray.paperRedundant()
    task = vp.ServoProximity(a)
    task.setDesiredDistance(0.2)
    n = np.array([0.1, 0.98, -0.05])
    n /= np.linalg.norm(n)
    delta = a.measure(np.r_[n, 0.3])
    est = vp.ProximityPlaneEstimator(a)
    eJe = vp.PandaModel.loadDefault().get_eJe(vp.PandaModel.getQNeutral(), vp.PandaPaperScene().get_flMe())
    task.set_eJe(eJe)

    def calls(k):
        for _ in range(k):
            task.computeControlLaw(delta, n)
            task.computeJointControlLaw(delta, n)
            vp.ProximityStability.evaluate(a, delta, n, task)
            est.estimate(delta)
            a.interactionMatrix(delta, n)
            try:
                task.computeControlLaw(delta, [0.0, 0.0, 1.0])  # the exception path too
            except vp.ProximityError:
                pass
            try:
                task.computeControlLaw(delta[:2], n)
            except ValueError:
                pass

    calls(2000)  # warm-up: allocator pools, NumPy caches
    gc.collect()
    before = rss_kib()
    calls(10000)
    gc.collect()
    grown = rss_kib() - before
    # 10000 iterations of 7 calls: a leak of one 48-byte vector per call would be over 3 MiB.
    assert grown < 512, f"RSS grew by {grown} KiB over 10000 iterations"


def test_no_leak_of_runs_files_or_threads(tmp_path):
    fds = len(os.listdir("/proc/self/fd"))
    tmp = set(os.listdir("/tmp"))
    for _ in range(20):
        vp.runCase(1, "minimal", "new", plant="kinematic")
    assert len(os.listdir("/proc/self/fd")) == fds
    assert not [d for d in set(os.listdir("/tmp")) - tmp if d.startswith("vpprox_py.")]
