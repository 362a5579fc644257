"""DESIGN §5: every tool that leaves a result where a user opens it writes the XDMF beside it, and
it is the same file whichever tool wrote it (crater run, crater fetch, the Python client's fetch)."""
import json
import subprocess

from service_testing import bin_path, small

from crater.xdmf import write_xdmf_beside


def test_run_cli_fetch_and_python_fetch_leave_the_same_xdmf(daemon, tmp_path):
    spec = small()
    spec["output"]["fieldInterval"] = 2e-5  # several snapshots
    spec_path = tmp_path / "spec.json"
    spec_path.write_text(json.dumps(spec))
    local = tmp_path / "local" / "r.h5"
    local.parent.mkdir()
    subprocess.run([bin_path("crater"), "run", "--spec", spec_path, "--out", local], check=True, capture_output=True)
    written_by_run = (local.parent / "r.xdmf").read_text()
    assert written_by_run.count('<Grid Name="step') >= 3

    client = daemon.client()
    job = client.submit(spec)
    assert client.wait(job) == "SUCCEEDED"
    by_cli = tmp_path / "cli" / "r.h5"
    by_cli.parent.mkdir()
    subprocess.run([bin_path("crater"), "--server", daemon.address, "fetch", job, "-o", by_cli], check=True,
                   capture_output=True)
    by_python = tmp_path / "python" / "r.h5"
    by_python.parent.mkdir()
    client.fetch(job, by_python)
    assert (by_cli.parent / "r.xdmf").read_text() == written_by_run
    assert (by_python.parent / "r.xdmf").read_text() == written_by_run
    # And the Python writer alone on the file crater run wrote.
    copy = tmp_path / "copy" / "r.h5"
    copy.parent.mkdir()
    copy.write_bytes(local.read_bytes())
    assert write_xdmf_beside(copy).read_text() == written_by_run
