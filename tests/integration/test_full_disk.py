"""Faults of the disk (issue 12 item 7): a result that cannot be written
fails its job with the cause, never the daemon or the job store; a result
changed on disk after it was written is reported corrupt, never served."""
import subprocess

import pytest

from crater.client import CraterError
from service_testing import long, tiny

# tiny() writes a 36 kB result, long() 0.7 MB: a 256 kB file system holds
# several of the first and none of the second.
SMALL_FILE_SYSTEM = "256k"


@pytest.fixture
def small_results_dir(tmp_path):
    """data/results on a tmpfs of its own, so that only the results fill up
    (the job store stays on the real disk, as it would in production)."""
    results = tmp_path / "data" / "results"
    results.mkdir(parents=True)
    mounted = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={SMALL_FILE_SYSTEM}", "tmpfs", str(results)],
                             capture_output=True, text=True)
    if mounted.returncode != 0:
        pytest.skip(f"a small file system needs root to mount a tmpfs here: {mounted.stderr.strip()}")
    yield results
    subprocess.run(["umount", "-l", str(results)], check=False)


def test_a_full_disk_fails_the_job_with_its_cause_and_the_daemon_keeps_serving(daemons, small_results_dir):
    daemon = daemons(small_results_dir.parent, workers=1)
    client = daemon.client()
    before = client.submit(tiny(name="before"))
    assert client.wait(before, timeout=120) == "SUCCEEDED"

    too_big = client.submit(long(name="too big"))
    assert client.wait(too_big, timeout=300) == "FAILED"
    job = client.job(too_big)
    assert "No space left on device" in job["message"], job["message"]
    assert int(job.get("result_size", 0)) == 0
    assert not any(small_results_dir.glob(f"{too_big}*")), "a partial result was left behind"

    # A disk so full that not even the file can be made: the job ends before
    # its first sample, and its end is recorded all the same.
    filler = small_results_dir / "filler"
    with open(filler, "wb", buffering=0) as out:
        try:
            while True:
                out.write(b"\0" * 4096)
        except OSError:
            pass
    no_room = client.submit(tiny(name="no room"))
    assert client.wait(no_room, timeout=120) == "FAILED"
    assert "cannot create result file" in client.job(no_room)["message"]
    filler.unlink()

    # The store is intact and the daemon goes on: every job listed in its
    # state, the earlier result served, a new job run.
    assert [(j["id"], j["state"]) for j in client.jobs()] == [
        (before, "SUCCEEDED"), (too_big, "FAILED"), (no_room, "FAILED")]
    client.fetch(before, small_results_dir.parent.parent / "before.h5")
    after = client.submit(tiny(name="after"))
    assert client.wait(after, timeout=120) == "SUCCEEDED"
    assert daemon.process.poll() is None


def test_a_result_changed_on_disk_is_reported_corrupt_not_served(daemon, tmp_path):
    client = daemon.client()
    job = client.submit(tiny())
    assert client.wait(job, timeout=120) == "SUCCEEDED"
    path = daemon.data_dir / "results" / f"{job}.h5"
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF  # one bit flipped on the disk, the size unchanged
    path.write_bytes(bytes(data))
    with pytest.raises(CraterError) as refused:
        client.fetch(job, tmp_path / "served.h5")
    assert "corrupt" in str(refused.value) and "DATA_LOSS" in str(refused.value)
    assert not (tmp_path / "served.h5").exists()
    assert "result corrupt" in daemon.log()
