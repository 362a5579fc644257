"""Deployment checked, not just written (issue 12 item 8): the systemd unit
passes `systemd-analyze verify` and keeps its hardening score, and the
image of deploy/Containerfile is built and serves jobs to the host's CLI.

No registry can be reached here, so the Debian base image is made from the
Debian archive with debootstrap and imported into podman (once per
machine; podman keeps it). `podman run` is refused by this sandbox
(setrlimit), so the daemon is started from the built image with
`buildah run --isolation chroot`, which shares the host's network."""
import os
import pathlib
import shutil
import socket
import subprocess
import time

import pytest

from service_testing import ROOT, bin_path, tiny, wait_until

BASE_IMAGE = "localhost/debian-base:12"
IMAGE = "localhost/crater:test"
# systemd's own exposure score, 0 (locked down) to 10; the unit scores 1.5.
MAX_EXPOSURE = 2.0


def run(*args, timeout=1800, check=True, **kwargs):
    return subprocess.run([str(a) for a in args], capture_output=True, text=True, timeout=timeout, check=check,
                          **kwargs)


def unit_with_built_binary(tmp_path) -> pathlib.Path:
    """The unit as shipped, its ExecStart pointed at the binary built here
    (verify checks that the executable exists)."""
    unit = tmp_path / "craterd.service"
    text = (ROOT / "deploy" / "craterd.service").read_text()
    unit.write_text(text.replace("/usr/local/bin/craterd", bin_path("craterd")))
    return unit


def test_the_systemd_unit_verifies_and_stays_hardened(tmp_path):
    if shutil.which("systemd-analyze") is None:
        pytest.skip("systemd-analyze is not installed")
    unit = unit_with_built_binary(tmp_path)
    verified = run("systemd-analyze", "verify", unit, check=False)
    assert verified.returncode == 0, verified.stderr
    for directive in ("DynamicUser=yes", "ProtectSystem=strict", "StateDirectory=crater"):
        assert directive in unit.read_text()
    security = run("systemd-analyze", "security", "--offline=yes", unit, check=False)
    score = float(security.stdout.strip().splitlines()[-1].split("level for craterd.service:")[1].split()[0])
    assert score <= MAX_EXPOSURE, security.stdout


def container_tools():
    """podman, buildah and debootstrap, installed by install-deps.sh when missing."""
    if all(shutil.which(tool) for tool in ("podman", "buildah", "debootstrap")):
        return
    if os.geteuid() != 0:
        pytest.skip("podman, buildah and debootstrap are missing and installing them needs root")
    run("bash", ROOT / "deploy" / "install-deps.sh", "container")


def base_image(tmp_path):
    if run("podman", "image", "exists", BASE_IMAGE, check=False).returncode == 0:
        return
    root = tmp_path / "debian-root"
    run("debootstrap", "--variant=minbase", "bookworm", root)
    tar = subprocess.Popen(["tar", "-C", str(root), "-c", "."], stdout=subprocess.PIPE)
    run("podman", "import", "-", BASE_IMAGE, stdin=tar.stdout)
    tar.wait()
    shutil.rmtree(root, ignore_errors=True)


def build_context(tmp_path) -> pathlib.Path:
    """What the "prebuilt" variant takes: the executables built here, the
    Python client, the Containerfile."""
    context = tmp_path / "context"
    (context / "build" / "bin").mkdir(parents=True)
    for name in ("crater", "craterd"):
        shutil.copy2(bin_path(name), context / "build" / "bin" / name)
    shutil.copytree(ROOT / "client" / "python", context / "client" / "python",
                    ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(ROOT / "deploy", context / "deploy")
    return context


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_the_image_builds_and_serves_the_host_cli(tmp_path):
    container_tools()
    base_image(tmp_path)
    context = build_context(tmp_path)
    run("podman", "build", "--isolation", "chroot", "--build-arg", f"BASE={BASE_IMAGE}",
        "--build-arg", "BINARIES=prebuilt", "-f", context / "deploy" / "Containerfile", "-t", IMAGE, context)
    container = run("buildah", "from", IMAGE).stdout.strip()
    port = free_port()
    log = open(tmp_path / "craterd.log", "w")
    daemon = subprocess.Popen(["buildah", "run", "--isolation", "chroot", container, "--",
                               "/usr/local/bin/craterd", "--data-dir", "/var/lib/crater",
                               "--listen", f"127.0.0.1:{port}"], stdout=log, stderr=subprocess.STDOUT)
    try:
        address = f"127.0.0.1:{port}"
        wait_until(lambda: run(bin_path("crater"), "--server", address, "list", check=False).returncode == 0,
                   timeout=60, interval=0.5, what="craterd in the container")
        spec = tmp_path / "tiny.json"
        spec.write_text(__import__("json").dumps(tiny()))
        submitted = run(bin_path("crater"), "--server", address, "submit", "--spec", spec, "--watch")
        assert "SUCCEEDED" in submitted.stdout, submitted.stdout + submitted.stderr
        job = submitted.stdout.split()[0]
        fetched = run(bin_path("crater"), "--server", address, "fetch", job, "--out", tmp_path / "r.h5")
        assert (tmp_path / "r.h5").stat().st_size > 0, fetched.stderr
        # The image's own CLI and Python client work too.
        inside = run("buildah", "run", "--isolation", "chroot", container, "--", "/usr/bin/python3", "-c",
                     f"import crater; print(crater.Client('{address}').state('{job}'))")
        assert inside.stdout.strip() == "SUCCEEDED", inside.stderr
    finally:
        daemon.terminate()
        try:
            daemon.wait(timeout=30)
        except subprocess.TimeoutExpired:
            daemon.kill()
        subprocess.run(["pkill", "-f", f"--listen 127.0.0.1:{port}"], check=False)
        time.sleep(0.5)
        run("buildah", "rm", container, check=False)
        log.close()
