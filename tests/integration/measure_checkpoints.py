#!/usr/bin/python3
"""What checkpoints cost (issue 12 item 1), a benchmark: the paper's shot at
the default mesh through craterd with a checkpoint every few seconds, stopped
with SIGTERM part-way and resumed by a second daemon. Prints each
checkpoint's size and write time (from the daemon's debug log), the time to
resume, and the wall time of both attempts.

    PYTHONPATH=client/python CRATER_BIN=build/bin /usr/bin/python3 tests/integration/measure_checkpoints.py
"""
from __future__ import annotations

import pathlib
import re
import signal
import statistics
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from service_testing import LocalDaemon  # noqa: E402

INTERVAL = 5.0  # s of wall time between checkpoints
STOP_AFTER = 15.0  # s of wall time before the SIGTERM
CHECKPOINT = re.compile(r"checkpoint at t = (\S+) s: (\S+) MB in (\S+) s")
RESUMED = re.compile(r"resumes from its checkpoint at t = (\S+) s \(cycle (\d+), (\d+) samples\) in (\S+) s")


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="crater-checkpoints-") as directory:
        data_dir = pathlib.Path(directory) / "data"
        options = dict(workers=1, threads_per_job=2, checkpoint_interval=INTERVAL,
                       extra_args=("--log-level", "debug"))
        first = LocalDaemon(data_dir, **options).start()
        client = first.client()
        job = client.submit({"penetration": {}})
        started = time.monotonic()
        time.sleep(STOP_AFTER)
        first.stop(signal.SIGTERM)
        first_wall = time.monotonic() - started
        second = LocalDaemon(data_dir, **options).start()
        started = time.monotonic()
        state = second.client().wait(job, timeout=3600)
        second_wall = time.monotonic() - started
        second.stop()
        log = second.log()  # both daemons append to the same log file
    checkpoints = [(float(t), float(mb), float(s)) for t, mb, s in CHECKPOINT.findall(log)]
    resumed = RESUMED.search(log)
    print(f"job {job}: {state}; first attempt {first_wall:.1f} s (SIGTERM), second {second_wall:.1f} s")
    if checkpoints:
        sizes = [mb for _, mb, _ in checkpoints]
        times = [s for _, _, s in checkpoints]
        print(f"{len(checkpoints)} checkpoints, every {INTERVAL:.0f} s and one at the SIGTERM: "
              f"{min(sizes):.1f}-{max(sizes):.1f} MB, write time median {1e3 * statistics.median(times):.0f} ms, "
              f"max {1e3 * max(times):.0f} ms")
    if resumed:
        t, cycle, samples, seconds = resumed.groups()
        print(f"resumed at t = {1e6 * float(t):.2f} us (cycle {cycle}, {samples} samples) in {1e3 * float(seconds):.0f} ms")
    return 0 if state == "SUCCEEDED" and checkpoints and resumed else 1


if __name__ == "__main__":
    sys.exit(main())
