"""Start a private craterd on a free loopback port (tests, notebooks, demos).

    with LocalDaemon(workers=2) as daemon:
        client = daemon.client()
        ...
"""
from __future__ import annotations

import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path


def find_binary(name: str) -> str:
    """`name` from $CRATER_BIN, then build/bin of this checkout, then PATH."""
    candidates = []
    if os.environ.get("CRATER_BIN"):
        candidates.append(Path(os.environ["CRATER_BIN"]) / name)
    candidates.append(Path(__file__).resolve().parents[3] / "build" / "bin" / name)
    for candidate in candidates:
        if candidate.is_file() and os.access(candidate, os.X_OK):
            return str(candidate)
    found = shutil.which(name)
    if found:
        return found
    raise FileNotFoundError(f"{name} not found (set CRATER_BIN to the directory holding it)")


class LocalDaemon:
    def __init__(self, data_dir=None, *, workers=1, threads_per_job=1, max_queue=None,
                 token_file=None, extra_args=(), craterd=None, log_path=None, listen="127.0.0.1:0",
                 checkpoint_interval=None):
        self._own_dir = data_dir is None
        self.data_dir = Path(data_dir or tempfile.mkdtemp(prefix="craterd-"))
        self.craterd = craterd or find_binary("craterd")
        self.args = ["--workers", str(workers), "--threads-per-job", str(threads_per_job)]
        if max_queue is not None:
            self.args += ["--max-queue", str(max_queue)]
        if token_file is not None:
            self.args += ["--auth-token-file", str(token_file)]
        if checkpoint_interval is not None:
            self.args += ["--checkpoint-interval", str(checkpoint_interval)]
        self.args += list(extra_args)
        self.listen = listen
        self.log_path = Path(log_path) if log_path else self.data_dir / "craterd.log"
        self.process = None
        self.address = None

    def start(self, timeout: float = 30.0) -> "LocalDaemon":
        ready = self.data_dir / "ready"
        if ready.exists():
            ready.unlink()
        self.data_dir.mkdir(parents=True, exist_ok=True)
        log = open(self.log_path, "ab")
        self.process = subprocess.Popen(
            [self.craterd, "--listen", self.listen, "--data-dir", str(self.data_dir),
             "--ready-file", str(ready), *self.args],
            stdout=log, stderr=subprocess.STDOUT)
        log.close()
        deadline = time.monotonic() + timeout
        while not ready.exists():
            if self.process.poll() is not None:
                raise RuntimeError(f"craterd exited with {self.process.returncode}:\n{self.log()}")
            if time.monotonic() > deadline:
                self.kill()
                raise TimeoutError(f"craterd not ready after {timeout} s:\n{self.log()}")
            time.sleep(0.02)
        self.address = ready.read_text().strip()
        return self

    def log(self) -> str:
        try:
            return self.log_path.read_text(errors="replace")
        except OSError:
            return ""

    def client(self, token=None):
        from .client import Client

        return Client(self.address, token=token)

    def stop(self, sig=signal.SIGTERM, timeout: float = 60.0) -> int:
        """Sends `sig` and waits; returns the exit status."""
        if self.process is None:
            return 0
        if self.process.poll() is None:
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        code = self.process.returncode
        self.process = None
        return code

    def kill(self) -> int:
        return self.stop(signal.SIGKILL)

    def __enter__(self) -> "LocalDaemon":
        return self.start()

    def __exit__(self, *exc) -> None:
        self.stop()
        if self._own_dir:
            shutil.rmtree(self.data_dir, ignore_errors=True)
