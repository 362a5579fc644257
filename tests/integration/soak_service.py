#!/usr/bin/python3
"""Soak of craterd (issue 12 item 6), a benchmark, not a timed test.

1,000 tiny jobs are queued in ten waves of 100 while 50 watcher threads
follow random jobs (a third of them drop their stream part-way), and a
cancel storm hits every wave. After each wave the daemon's resident memory
and open file descriptors are read from /proc. At the end every job must be
in a terminal state exactly once in the job store (SQLite, read directly),
each SUCCEEDED job with its result on disk of the recorded size, and the
RSS and descriptor count of the last wave within 10% of the first's.

    PYTHONPATH=client/python CRATER_BIN=build/bin /usr/bin/python3 tests/integration/soak_service.py [JOBS]

Exit status 0 when every check holds.
"""
from __future__ import annotations

import os
import pathlib
import random
import sqlite3
import sys
import tempfile
import threading
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from service_testing import LocalDaemon, tiny  # noqa: E402

import crater  # noqa: E402

JOBS, WAVE, WATCHERS = 1000, 100, 50
TERMINAL = {"SUCCEEDED", "FAILED", "CANCELLED"}


def resident_kib(pid: int) -> int:
    for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0


def open_descriptors(pid: int) -> int:
    return len(os.listdir(f"/proc/{pid}/fd"))


class Watchers:
    """WATCHERS threads, each watching one random submitted job after another;
    every third watch is dropped after a few samples."""

    def __init__(self, address: str):
        self.address, self.ids, self.lock = address, [], threading.Lock()
        self.stop, self.watches, self.dropped, self.errors = threading.Event(), 0, 0, []
        self.threads = [threading.Thread(target=self.run, args=(i,), daemon=True) for i in range(WATCHERS)]

    def start(self):
        for thread in self.threads:
            thread.start()

    def run(self, index: int):
        client = crater.Client(self.address)
        rng = random.Random(index)
        while not self.stop.is_set():
            with self.lock:
                job = rng.choice(self.ids) if self.ids else None
            if job is None:
                time.sleep(0.05)
                continue
            drop_after = rng.randint(1, 5) if rng.random() < 1 / 3 else None
            try:
                for count, _ in enumerate(client.watch(job, reconnect_timeout=0), start=1):
                    if drop_after is not None and count >= drop_after:
                        with self.lock:
                            self.dropped += 1
                        break
                with self.lock:
                    self.watches += 1
            except Exception as error:  # noqa: BLE001 - counted and reported
                with self.lock:
                    self.errors.append(repr(error))

    def finish(self):
        self.stop.set()
        for thread in self.threads:
            thread.join(timeout=60)


def check_store(data_dir: pathlib.Path, submitted: list[str]) -> list[str]:
    """Every submitted job exactly once, terminal, with a consistent record."""
    problems = []
    with sqlite3.connect(f"file:{data_dir / 'jobs.db'}?mode=ro", uri=True) as db:
        rows = db.execute("SELECT id, state, attempts, result_size, result_sha256, sample_count, message, "
                          "start_us, end_us FROM jobs").fetchall()
    by_id = {}
    for row in rows:
        if row[0] in by_id:
            problems.append(f"job {row[0]} twice in the store")
        by_id[row[0]] = row
    if sorted(by_id) != sorted(submitted):
        problems.append(f"{len(by_id)} jobs in the store, {len(submitted)} submitted")
    names = {3: "SUCCEEDED", 4: "FAILED", 5: "CANCELLED"}
    for job in submitted:
        row = by_id.get(job)
        if row is None:
            problems.append(f"job {job} lost")
            continue
        _, state, attempts, size, digest, samples, message, start, end = row
        if state not in names:
            problems.append(f"job {job} left in state {state}")
        elif names[state] == "SUCCEEDED":
            result = data_dir / "results" / f"{job}.h5"
            if attempts != 1 or samples == 0 or not digest or not result.exists() or \
                    result.stat().st_size != size or end < start:
                problems.append(f"job {job} SUCCEEDED with an inconsistent record {row}")
        elif names[state] == "CANCELLED" and not message:
            problems.append(f"job {job} CANCELLED without a message")
    return problems


def main() -> int:
    global JOBS
    if len(sys.argv) > 1:
        JOBS = int(sys.argv[1])  # more waves, to see where the memory settles
    with tempfile.TemporaryDirectory(prefix="crater-soak-") as directory:
        data_dir = pathlib.Path(directory) / "data"
        daemon = LocalDaemon(data_dir, workers=2, max_queue=2 * JOBS)
        daemon.start()
        pid = daemon.process.pid
        client = crater.Client(daemon.address)
        watchers = Watchers(daemon.address)
        watchers.start()
        rng = random.Random(7)
        submitted, cancels, samples = [], 0, []
        started = time.monotonic()
        for wave in range(JOBS // WAVE):
            ids = [client.submit(tiny(name=f"soak-{wave}-{i}")) for i in range(WAVE)]
            submitted += ids
            with watchers.lock:
                watchers.ids.extend(ids)
            # The storm: a fifth of the wave cancelled at once, drawn from its
            # last third, which is still queued when the wave is in.
            for job in rng.sample(ids[-WAVE // 3:], WAVE // 5):
                client.cancel(job)
                cancels += 1
            for job in ids:
                client.wait(job, timeout=600)
            samples.append((len(submitted), resident_kib(pid), open_descriptors(pid)))
            print(f"after {len(submitted):5d} jobs: RSS {samples[-1][1] / 1024:7.1f} MiB, "
                  f"{samples[-1][2]:4d} fds, {time.monotonic() - started:6.1f} s", flush=True)
        watchers.finish()
        states = {}
        for job in client.jobs():
            states[job["state"]] = states.get(job["state"], 0) + 1
        daemon.stop()
        problems = check_store(data_dir, submitted)
    _, rss_first, fds_first = samples[0]
    _, rss_last, fds_last = samples[-1]
    rss_growth, fd_growth = rss_last / rss_first - 1, fds_last / fds_first - 1
    print(f"{len(submitted)} jobs in {time.monotonic() - started:.0f} s: {states}; {cancels} cancels; "
          f"{watchers.watches} watches ({watchers.dropped} dropped part-way), {len(watchers.errors)} watch errors")
    print(f"RSS {rss_first / 1024:.1f} -> {rss_last / 1024:.1f} MiB ({100 * rss_growth:+.1f}%), "
          f"fds {fds_first} -> {fds_last} ({100 * fd_growth:+.1f}%)")
    if rss_growth > 0.10:
        problems.append(f"RSS grew {100 * rss_growth:.1f}% from the first wave to the last")
    if fd_growth > 0.10:
        problems.append(f"open descriptors grew {100 * fd_growth:.1f}%")
    problems += [f"watch error: {error}" for error in watchers.errors[:5]]
    for problem in problems:
        print("PROBLEM", problem)
    print("soak:", "passed" if not problems else f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
