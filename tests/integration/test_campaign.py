"""`crater campaign run | status` (DESIGN §6, Campaigns) against real daemons.

Every point must end exactly once: the daemons' own job lists are the
witness, not the campaign's record of itself.
"""
import csv
import json
import signal
import subprocess
import time

import pytest

from service_testing import HANG_TIMEOUT, bin_path, long, rigid_wall, small, tiny, wait_until


def write_study(path, name, base, sweep=None, zip_=None):
    study = {"name": name, "base": base}
    if sweep:
        study["sweep"] = sweep
    if zip_:
        study["zip"] = zip_
    path.write_text(json.dumps(study))
    return path


def campaign(*args, timeout=HANG_TIMEOUT):
    return subprocess.run([bin_path("crater"), "campaign", *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def record(out_dir):
    return json.loads((out_dir / "campaign.json").read_text())


def campaign_jobs(daemon):
    """This daemon's jobs of any campaign point, as (point, state) pairs."""
    return [(job["labels"]["campaign_point"], job["state"]) for job in daemon.client().jobs()
            if "campaign_point" in job.get("labels", {})]


def succeeded_points(daemons_):
    points = []
    for daemon in daemons_:
        points += [point for point, state in campaign_jobs(daemon) if state == "SUCCEEDED"]
    return points


def test_sweep_times_zip_gives_the_product_in_a_fixed_order(tmp_path):
    study = write_study(tmp_path / "s.json", "order", tiny(),
                        sweep={"rigidWall.impactVelocity": [50, 100], "rigidWall.friction": [0, 0.1, 0.2]},
                        zip_={"numerics.endTime": [1e-5, 2e-5], "output.historyInterval": [1e-6, 2e-6]})
    result = campaign("run", study, "--out", tmp_path / "out", "--dry-run")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[-1] == "12 points, every one valid"
    names = [line.split()[0] for line in lines[:-1]]
    assert names == ["p%03d" % i for i in range(12)]
    # Sweep paths in lexicographic order (friction before impactVelocity), the
    # last fastest, the zip index fastest of all.
    assert "rigidWall.friction=0," in lines[0] and "rigidWall.impactVelocity=50" in lines[0]
    assert "numerics.endTime=1e-05" in lines[0] and "numerics.endTime=2e-05" in lines[1]
    assert "rigidWall.impactVelocity=100" in lines[2] and "rigidWall.friction=0," in lines[2]
    assert "rigidWall.friction=0.1" in lines[4] and "rigidWall.impactVelocity=50" in lines[4]
    assert not (tmp_path / "out").exists(), "a dry run writes nothing"


def test_a_bad_point_is_refused_before_anything_runs(daemon, tmp_path):
    study = write_study(tmp_path / "s.json", "bad", tiny(), sweep={"rigidWall.impactVelocity": [100, -5, 200]})
    result = campaign("run", study, "--out", tmp_path / "out", "--server", daemon.address)
    assert result.returncode == 2
    assert "point p001 (rigidWall.impactVelocity=-5)" in result.stderr
    assert "rigid_wall.impact_velocity" in result.stderr
    assert daemon.client().jobs() == []
    assert not (tmp_path / "out" / "campaign.json").exists()
    uneven = write_study(tmp_path / "u.json", "uneven", tiny(),
                         zip_={"rigidWall.impactVelocity": [100, 200], "numerics.endTime": [1e-5]})
    result = campaign("run", uneven, "--out", tmp_path / "out2", "--server", daemon.address)
    assert result.returncode == 2
    assert "numerics.endTime has 1, rigidWall.impactVelocity has 2" in result.stderr


def test_six_points_over_two_daemons_end_exactly_once_through_sigint_and_a_killed_daemon(daemons, tmp_path):
    first, second = daemons(workers=1), daemons(workers=1)
    study = write_study(tmp_path / "s.json", "fanout", long(),
                        sweep={"rigidWall.impactVelocity": [60, 70, 80, 90, 100, 110]})
    out = tmp_path / "out"
    args = ["run", study, "--out", out, "--server", first.address, "--server", second.address,
            "--reattach-timeout", 600]
    command = [bin_path("crater"), "campaign", *map(str, args)]
    running = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Half-way: some points succeeded, some not yet.
    wait_until(lambda: len(succeeded_points([first, second])) >= 2, what="two points finished")
    running.send_signal(signal.SIGINT)
    _, err = running.communicate(timeout=HANG_TIMEOUT)
    assert running.returncode == 4, err  # interrupted: unfinished points remain
    interrupted = record(out)
    assert any(p["state"] != "POINT_SUCCEEDED" for p in interrupted["points"])
    # Both daemons got work: the placement spreads over them.
    assert campaign_jobs(first) and campaign_jobs(second)

    # Rerun, and kill -9 one daemon while one of its points runs.
    running = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    victim = first
    wait_until(lambda: any(state == "RUNNING" for _, state in campaign_jobs(victim)), what="a running point")
    data_dir, address = victim.data_dir, victim.address
    victim.kill()
    time.sleep(1.0)
    restarted = daemons(data_dir, workers=1, listen=address)
    out_text, err = running.communicate(timeout=HANG_TIMEOUT)
    assert running.returncode == 0, err + out_text

    final = record(out)
    assert [p["state"] for p in final["points"]] == ["POINT_SUCCEEDED"] * 6
    # Every point completed on exactly one daemon, once.
    assert sorted(succeeded_points([restarted, second])) == ["p%03d" % i for i in range(6)]
    for point in final["points"]:
        assert (out / point["result"]).is_file()
    # DESIGN §5: a campaign's results/ has the XDMF beside each file, the one `crater run` writes.
    spec = tmp_path / "p000.json"
    spec.write_text(json.dumps(dict(long(), rigidWall=dict(long()["rigidWall"], impactVelocity=60))))
    local = tmp_path / "local" / "p000.h5"
    local.parent.mkdir()
    subprocess.run([bin_path("crater"), "run", "--spec", spec, "--out", local], check=True, capture_output=True)
    assert (out / "results" / "p000.xdmf").read_text() == (local.parent / "p000.xdmf").read_text()
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert [row["point"] for row in rows] == ["p%03d" % i for i in range(6)]
    assert {"rigidWall.impactVelocity", "wall_time", "cycles", "end_reason"} <= set(rows[0])
    assert [float(row["rigidWall.impactVelocity"]) for row in rows] == [60, 70, 80, 90, 100, 110]

    status = campaign("status", out)
    assert status.returncode == 0
    assert "6 succeeded, 0 failed, 0 unfinished" in status.stdout


def test_a_daemon_away_past_the_reattach_timeout_has_its_point_run_elsewhere_once(daemons, tmp_path):
    first, second = daemons(workers=1), daemons(workers=1)
    # The returned daemon runs its copy from the start at once; the copy must
    # outlast the campaign's reconnect (at most about 1.2 s of backoff) and a
    # poll (0.5 s) for the cancel to find it running. At 2 mm elements a run
    # took 1.8 s in a fast hour of these machines and the copy finished before
    # the cancel (session 22), so 1.5 mm: about 3× that, 6 s a run.
    slow = rigid_wall(length=1.0, element_size=0.0015, end_time=8e-4)
    study = write_study(tmp_path / "s.json", "moved", slow, sweep={"rigidWall.impactVelocity": [60, 70]})
    out = tmp_path / "out"
    command = [bin_path("crater"), "campaign", "run", str(study), "--out", str(out), "--server", first.address,
               "--server", second.address, "--reattach-timeout", "2"]
    running = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_until(lambda: any(state == "RUNNING" for _, state in campaign_jobs(first)), what="a point running")
    moved = next(point for point, state in campaign_jobs(first) if state == "RUNNING")
    data_dir, address = first.data_dir, first.address
    first.kill()
    # Past the timeout the point is submitted to the daemon that is still there.
    wait_until(lambda: moved in [point for point, _ in campaign_jobs(second)], what="the point moved")
    # The first daemon returns and would run its copy again: the campaign cancels it.
    returned = daemons(data_dir, workers=1, listen=address)
    out_text, err = running.communicate(timeout=HANG_TIMEOUT)
    assert running.returncode == 0, err + out_text
    assert sorted(succeeded_points([returned, second])) == ["p000", "p001"]
    assert [state for point, state in campaign_jobs(returned) if point == moved] == ["CANCELLED"]
    final = record(out)
    assert all(not p.get("abandoned") for p in final["points"])
    assert [p["server"] for p in final["points"] if p["name"] == moved] == [second.address]


def test_a_lone_daemon_away_past_the_reattach_timeout_keeps_its_point(daemon, tmp_path):
    # With no other daemon to run it on, giving the point up would only cancel
    # its job (checkpoints and all) on the daemon it waits for.
    study = write_study(tmp_path / "s.json", "lone", long(), sweep={"rigidWall.impactVelocity": [60]})
    out = tmp_path / "out"
    command = [bin_path("crater"), "campaign", "run", str(study), "--out", str(out), "--server", daemon.address,
               "--reattach-timeout", "2"]
    running = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_until(lambda: any(state == "RUNNING" for _, state in campaign_jobs(daemon)), what="the point running")
    first_id = daemon.client().jobs()[0]["id"]
    # Each GetJob waits 5 s for the stopped daemon: stopped 12 s, two calls
    # fail more than the 2 s timeout apart.
    daemon.process.send_signal(signal.SIGSTOP)
    time.sleep(12)
    daemon.process.send_signal(signal.SIGCONT)
    out_text, err = running.communicate(timeout=HANG_TIMEOUT)
    assert running.returncode == 0, err + out_text
    assert campaign_jobs(daemon) == [("p000", "SUCCEEDED")]
    final = record(out)["points"]
    assert final[0]["jobId"] == first_id and final[0]["attempts"] == 1
    assert not final[0].get("abandoned")


def test_a_job_the_record_missed_is_adopted_not_submitted_again(daemon, tmp_path):
    # A campaign killed between SubmitJob and saving its record leaves a job
    # the record does not know; the rerun finds it by its labels.
    study = write_study(tmp_path / "s.json", "adopt", long(), sweep={"rigidWall.impactVelocity": [60, 70]})
    out = tmp_path / "out"
    command = [bin_path("crater"), "campaign", "run", str(study), "--out", str(out), "--server", daemon.address]
    running = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wait_until(lambda: len(campaign_jobs(daemon)) == 2, what="both points submitted")
    running.kill()
    running.communicate(timeout=HANG_TIMEOUT)
    lost = record(out)
    for point in lost["points"]:
        if point["name"] == "p001":
            point.update(state="POINT_PENDING", jobId="", server="")
    (out / "campaign.json").write_text(json.dumps(lost))
    result = campaign("run", study, "--out", out, "--server", daemon.address)
    assert result.returncode == 0, result.stderr
    jobs = campaign_jobs(daemon)
    assert sorted(jobs) == [("p000", "SUCCEEDED"), ("p001", "SUCCEEDED")], jobs


def test_a_failed_point_is_retried_and_then_reported(daemon, tmp_path):
    # An energy-balance limit no run can meet passes validation and fails
    # every attempt at its first check.
    study = write_study(tmp_path / "s.json", "retry", small(),
                        zip_={"numerics.energyErrorLimit": [0.5, 1e-300]})
    out = tmp_path / "out"
    result = campaign("run", study, "--out", out, "--server", daemon.address, "--retries", 2)
    assert result.returncode == 3, result.stderr + result.stdout
    points = record(out)["points"]
    assert points[0]["state"] == "POINT_SUCCEEDED" and points[0]["attempts"] == 1
    assert points[1]["state"] == "POINT_FAILED"
    assert points[1]["attempts"] == 3 and points[1]["failures"] == 3
    assert "energy" in points[1]["message"]
    assert [state for point, state in campaign_jobs(daemon) if point == "p001"] == ["FAILED"] * 3
    assert "p001" in result.stdout and "FAILED" in result.stdout
    # Running it again retries nothing more and runs nothing twice.
    again = campaign("run", study, "--out", out, "--server", daemon.address, "--retries", 2)
    assert again.returncode == 3
    assert len(campaign_jobs(daemon)) == 4


def test_the_local_backend_runs_in_process_and_resumes(tmp_path):
    study = write_study(tmp_path / "s.json", "local", tiny(), sweep={"rigidWall.impactVelocity": [50, 100]})
    out = tmp_path / "out"
    result = campaign("run", study, "--out", out, "--backend", "local", "--threads", 1)
    assert result.returncode == 0, result.stderr
    first = record(out)
    assert [p["state"] for p in first["points"]] == ["POINT_SUCCEEDED"] * 2
    stamp = (out / "results" / "p000.h5").stat().st_mtime_ns
    again = campaign("run", study, "--out", out, "--backend", "local")
    assert again.returncode == 0
    assert (out / "results" / "p000.h5").stat().st_mtime_ns == stamp, "a finished point never runs again"
    other = write_study(tmp_path / "o.json", "other", tiny(), sweep={"rigidWall.impactVelocity": [70]})
    refused = campaign("run", other, "--out", out, "--backend", "local")
    assert refused.returncode == 1 and "holds another study" in refused.stderr


def coarse_shot(**top):
    """The paper's shot into a 5 cm cube at 1.5 mm for 10 µs: a second a point."""
    spec = {"penetration": {"target": {"box": {"sizeX": 0.05, "sizeY": 0.05, "sizeZ": 0.05}}},
            "numerics": {"elementSize": 0.0015, "endTime": 1e-5}}
    spec.update(top)
    return spec


def test_python_campaign_load_campaign_and_report(tmp_path):
    import crater
    import forrestal_reference

    study = {"name": "py", "base": coarse_shot(),
             "sweep": {"penetration.erosion": ["EROSION_OFF", "EROSION_DELETE"],
                       "penetration.impactVelocity": [300, 800]}}
    run = crater.Campaign(study, tmp_path / "out", backend="local", threads=1, crater=bin_path("crater"))
    assert [p["point"] for p in run.points()] == ["p000", "p001", "p002", "p003"]
    assert run.run(quiet=True) == 0
    assert [p["state"] for p in run.status()["points"]] == ["POINT_SUCCEEDED"] * 4

    table = crater.results.load_campaign(tmp_path / "out")
    assert list(table["point"]) == ["p000", "p001", "p002", "p003"]
    promised = {"point", "state", "penetration.erosion", "penetration.impactVelocity", "max_penetration_depth",
                "wall_time", "grind_time_element", "end_reason", "forrestal_A", "forrestal_B", "forrestal_C",
                "forrestal_D", "band_lower", "band_upper", "depth_over_band_lower", "attempts"}
    assert promised <= set(table.columns)
    # The readings are the reference formula's for the spec that ran (the paper's FSP).
    row = table.iloc[1]
    assert row["penetration.impactVelocity"] == 800
    expected = forrestal_reference.readings(800.0)
    for reading in "ABCD":
        assert abs(row[f"forrestal_{reading}"] - expected[reading]) <= 1e-3 * expected[reading]
    assert abs(row["depth_over_band_lower"] - row["max_penetration_depth"] / row["band_lower"]) < 1e-12

    report = campaign("report", tmp_path / "out")
    assert report.returncode == 0, report.stderr
    text = (tmp_path / "out" / "report.md").read_text()
    assert text.count("| p00") == 4 and "band_lower" in text
    assert (tmp_path / "out" / "depth.png").stat().st_size > 1000

    bad = crater.Campaign({"name": "bad", "sweep": {"penetration.impactVelocity": [0]}}, tmp_path / "bad",
                          backend="local", crater=bin_path("crater"))
    with pytest.raises(ValueError, match="p000"):
        bad.points()
