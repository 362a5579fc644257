"""Twenty small jobs: one worker runs them in submission order, one at a
time; two workers run them two at a time. What the second worker gains in
wall time depends on the machine's load, so it is a benchmark figure
(tests/integration/measure_service.py), not an assertion here."""
import time

from service_testing import small

JOBS = 20


def microseconds(timestamp: str) -> int:
    from google.protobuf.timestamp_pb2 import Timestamp

    parsed = Timestamp()
    parsed.FromJsonString(timestamp)
    return parsed.ToMicroseconds()


def run_batch(daemons, workers, tag):
    daemon = daemons(workers=workers, threads_per_job=1)
    client = daemon.client()
    started = time.monotonic()
    jobs = [client.submit(small(name=f"{tag}-{i}")) for i in range(JOBS)]
    states = [client.wait(job, timeout=600) for job in jobs]
    wall = time.monotonic() - started
    listed = {job["id"]: job for job in client.jobs()}
    daemon.stop()
    assert states == ["SUCCEEDED"] * JOBS
    assert list(listed) == jobs
    starts = [microseconds(listed[job]["start_time"]) for job in jobs]
    ends = [microseconds(listed[job]["end_time"]) for job in jobs]
    assert starts == sorted(starts), "jobs not taken in submission order"
    return wall, starts, ends


def most_at_once(starts, ends) -> int:
    """The largest number of jobs running at one instant."""
    events = sorted([(t, 1) for t in starts] + [(t, -1) for t in ends])
    running = peak = 0
    for _, change in events:
        running += change
        peak = max(peak, running)
    return peak


def test_twenty_jobs_in_order_one_at_a_time_or_two_at_a_time(daemons):
    _, starts, ends = run_batch(daemons, 1, "one")
    for i in range(1, JOBS):
        assert starts[i] >= ends[i - 1], f"job {i} started before job {i - 1} ended"
    _, starts, ends = run_batch(daemons, 2, "two")
    assert most_at_once(starts, ends) == 2, "two workers must run two jobs at once, never more"
