"""The Slurm backend of `crater campaign run` end to end on a one-node cluster the test starts."""
import csv
import json
import subprocess

import pytest

from service_testing import HANG_TIMEOUT, bin_path, small
from slurm_cluster import SlurmCluster, cannot_start


@pytest.fixture
def cluster(tmp_path):
    reason = cannot_start()
    if reason:
        pytest.skip("no Slurm cluster: " + reason)
    cluster = SlurmCluster(tmp_path / "slurm")
    try:
        started = cluster.start()
    except (OSError, subprocess.CalledProcessError, TimeoutError) as error:
        cluster.stop()
        pytest.skip(f"the Slurm daemons did not start here ({error}):\n{cluster.logs()}")
    yield started
    started.stop()


def test_four_points_as_slurm_jobs(cluster, tmp_path):
    study = tmp_path / "s.json"
    study.write_text(json.dumps({"name": "slurm", "base": small(),
                                 "sweep": {"rigidWall.impactVelocity": [60, 80, 100, 120]}}))
    out = tmp_path / "out"
    command = [bin_path("crater"), "campaign", "run", str(study), "--out", str(out), "--backend", "slurm",
               "--threads", "1"]
    done = subprocess.run(command, capture_output=True, text=True, env=cluster.env, timeout=HANG_TIMEOUT)
    assert done.returncode == 0, done.stdout + done.stderr + cluster.logs()
    record = json.loads((out / "campaign.json").read_text())
    assert [p["state"] for p in record["points"]] == ["POINT_SUCCEEDED"] * 4
    assert all(p["server"] == "slurm" and p["jobId"].isdigit() for p in record["points"])
    # Slurm ran them: scontrol knows each job as COMPLETED under the campaign's job name.
    for point in record["points"]:
        shown = subprocess.run(["scontrol", "show", "job", "-o", point["jobId"]], capture_output=True, text=True,
                               env=cluster.env).stdout
        assert "JobState=COMPLETED" in shown and f"-{point['name']}" in shown
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert [row["point"] for row in rows] == ["p000", "p001", "p002", "p003"]
    assert {"point", "state", "rigidWall.impactVelocity", "wall_time", "cycles", "end_reason",
            "penetration_depth"} <= set(rows[0])
    assert [float(row["rigidWall.impactVelocity"]) for row in rows] == [60, 80, 100, 120]
    # Running it again runs nothing: no new Slurm job.
    jobs_before = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%i"], capture_output=True, text=True,
                                 env=cluster.env).stdout.split()
    again = subprocess.run(command, capture_output=True, text=True, env=cluster.env, timeout=HANG_TIMEOUT)
    assert again.returncode == 0
    jobs_after = subprocess.run(["squeue", "-h", "-t", "all", "-o", "%i"], capture_output=True, text=True,
                                env=cluster.env).stdout.split()
    assert jobs_after == jobs_before


def test_a_failing_slurm_point_is_retried_then_reported(cluster, tmp_path):
    study = tmp_path / "s.json"
    study.write_text(json.dumps({"name": "slurm-fail", "base": small(),
                                 "zip": {"numerics.energyErrorLimit": [1e-300]}}))
    out = tmp_path / "out"
    done = subprocess.run([bin_path("crater"), "campaign", "run", str(study), "--out", str(out), "--backend",
                           "slurm", "--retries", "1"], capture_output=True, text=True, env=cluster.env,
                          timeout=HANG_TIMEOUT)
    assert done.returncode == 3, done.stdout + done.stderr
    point = json.loads((out / "campaign.json").read_text())["points"][0]
    assert point["state"] == "POINT_FAILED" and point["attempts"] == 2 and point["failures"] == 2
    assert "Slurm job FAILED" in point["message"] and "energy" in point["message"]
