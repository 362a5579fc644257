"""Service figures (not a test): submission-to-first-sample latency, the
solver's per-sample streaming overhead with three watchers, result sizes.

    PYTHONPATH=client/python CRATER_BIN=build/bin /usr/bin/python3 tests/integration/measure_service.py
"""
import os
import statistics
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from service_testing import LocalDaemon, rigid_wall, tiny  # noqa: E402

import crater  # noqa: E402


def first_sample_latency(client, spec, repeats):
    latencies = []
    for _ in range(repeats):
        started = time.perf_counter()
        job = client.submit(spec)
        for _sample in client.watch(job):
            latencies.append(time.perf_counter() - started)
            break
        client.wait(job)
    return latencies


def solver_wall_time(daemon, spec, watchers):
    client = daemon.client()
    job = client.submit(spec)
    threads = [threading.Thread(target=lambda: sum(1 for _ in daemon.client().watch(job)))
               for _ in range(watchers)]
    for thread in threads:
        thread.start()
    assert client.wait(job) == "SUCCEEDED"
    for thread in threads:
        thread.join()
    info = client.job(job)
    with tempfile.TemporaryDirectory() as directory:
        summary = crater.results.load(client.fetch(job, os.path.join(directory, "r.h5"))).summary
    # time_output: the solver's time in history sampling, observer call included.
    return float(summary["wall_time"]), float(summary["time_output"]), int(info["sample_count"])


def batch_wall_time(workers, jobs=20):
    """Wall time of `jobs` small jobs on a daemon with `workers` workers."""
    from service_testing import small

    with LocalDaemon(workers=workers, threads_per_job=1) as daemon:
        client = daemon.client()
        started = time.monotonic()
        ids = [client.submit(small(name=f"batch-{i}")) for i in range(jobs)]
        for job in ids:
            client.wait(job)
        return time.monotonic() - started


def main():
    one, two = batch_wall_time(1), batch_wall_time(2)
    print(f"20 small jobs: {one:.2f} s on one worker, {two:.2f} s on two ({one / two:.2f}x)")
    with LocalDaemon(workers=1, threads_per_job=1) as daemon:
        client = daemon.client()
        latencies = first_sample_latency(client, tiny(), 20)
        print(f"submission -> first sample, tiny rigid_wall (36 elements): median "
              f"{1e3 * statistics.median(latencies):.1f} ms, min {1e3 * min(latencies):.1f} ms (20 runs)")
        penetration = {"penetration": {"impactVelocity": 500, "erosion": "EROSION_DELETE"},
                       "numerics": {"elementSize": 0.001, "endTime": 2e-6}}
        try:
            latencies = first_sample_latency(client, penetration, 3)
            print(f"submission -> first sample, penetration at 1 mm (model build included): median "
                  f"{1e3 * statistics.median(latencies):.0f} ms (3 runs)")
        except crater.SpecError as error:
            print(f"penetration refused by this core: {error}")

        # Many samples, so that any per-sample cost shows: a sample every 5 cycles or so.
        dense = rigid_wall(length=1.0, element_size=0.002, end_time=3e-4, history_interval=1e-7)
        walls, outputs = {0: [], 3: []}, {0: [], 3: []}
        for _ in range(5):
            for watchers in (0, 3):
                wall, output, samples = solver_wall_time(daemon, dense, watchers)
                walls[watchers].append(wall)
                outputs[watchers].append(output)
        quiet, watched = statistics.median(walls[0]), statistics.median(walls[3])
        print(f"solver wall time, {samples} samples: {quiet:.3f} s without watchers, {watched:.3f} s "
              f"with three (median of 5 each; {1e6 * (watched - quiet) / samples:+.1f} us per sample, "
              f"{100 * (watched / quiet - 1):+.1f}%)")
        quiet, watched = statistics.median(outputs[0]), statistics.median(outputs[3])
        print(f"solver time in sampling + observer: {1e6 * quiet / samples:.1f} us per sample without "
              f"watchers, {1e6 * watched / samples:.1f} us with three")

        with tempfile.TemporaryDirectory() as directory:
            for name, spec in (("tiny rigid_wall (15 rows)", tiny()),
                               ("rigid_wall bar 1 m, 301 rows", rigid_wall(length=1.0, element_size=0.002,
                                                                            end_time=3e-4)),
                               ("penetration 500 m/s, 1 mm, EROSION_DELETE, 151 rows",
                                {"penetration": {"impactVelocity": 500, "erosion": "EROSION_DELETE"},
                                 "numerics": {"elementSize": 0.001}})):
                try:
                    job = client.submit(spec)
                except crater.SpecError as error:
                    print(f"{name}: refused ({error})")
                    continue
                client.wait(job)
                path = client.fetch(job, os.path.join(directory, "r.h5"))
                print(f"result size, {name}: {os.path.getsize(path) / 1e3:.0f} kB")


if __name__ == "__main__":
    main()
