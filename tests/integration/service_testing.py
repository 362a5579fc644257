"""Shared helpers of the integration and Python tests: small specs that run
in well under a second on the rigid_wall scene, a daemon fixture factory,
and polling without wall-clock limits on speed (timeouts only against hangs)."""
from __future__ import annotations

import copy
import os
import pathlib
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
if str(ROOT / "client" / "python") not in sys.path:
    sys.path.insert(0, str(ROOT / "client" / "python"))

from crater.daemon import LocalDaemon, find_binary  # noqa: E402

HANG_TIMEOUT = 120.0  # seconds: only to turn a hang into a failure


def rigid_wall(length=0.03, element_size=0.0025, end_time=2e-5, history_interval=1e-6,
               velocity=100.0, **top):
    """A steel bar on the rigid wall (the lead's fast scene)."""
    spec = {
        "rigidWall": {
            "impactVelocity": velocity,
            "body": {
                "cylinder": {"diameter": 0.01, "length": length},
                "material": {"density": 7850, "elastic": {"youngsModulus": 2e11, "poissonRatio": 0.3}},
            },
        },
        "numerics": {"elementSize": element_size, "endTime": end_time},
        "output": {"historyInterval": history_interval},
    }
    spec.update(copy.deepcopy(top))
    return spec


def tiny(**top):
    """~15 samples, tens of milliseconds."""
    return rigid_wall(**top)


def small(**top):
    """~60 samples, a few tenths of a second."""
    return rigid_wall(length=0.3, element_size=0.002, end_time=6e-5, **top)


def long(**top):
    """~300 samples, a few seconds: for cancelling, killing and filling the queue."""
    return rigid_wall(length=1.0, element_size=0.002, end_time=3e-4, **top)


def resumable(**top):
    """~300 samples and 7 field snapshots over about ten seconds: long enough
    to checkpoint several times and be killed between checkpoints."""
    spec = rigid_wall(length=1.0, element_size=0.0015, end_time=3e-4, **top)
    spec["output"]["fieldInterval"] = 5e-5
    return spec


def datasets_of(path, skip=("history/wall_time",)) -> dict:
    """Every dataset of a result file by path, as numpy arrays; the
    wall-clock ones are left out (they time the machine, not the physics)."""
    import h5py
    import numpy as np

    out = {}
    with h5py.File(path, "r") as file:
        def visit(name, item):
            if isinstance(item, h5py.Dataset) and name not in skip:
                out[name] = np.asarray(item[()])
        file.visititems(visit)
    return out


def assert_same_datasets(expected_path, actual_path):
    """The two result files hold the same datasets, bit for bit."""
    import numpy as np

    expected, actual = datasets_of(expected_path), datasets_of(actual_path)
    assert sorted(expected) == sorted(actual)
    for name, values in expected.items():
        assert values.dtype == actual[name].dtype and values.shape == actual[name].shape, name
        assert values.tobytes() == actual[name].tobytes(), f"{name} differs"
    assert any(name.startswith("fields/3/") for name in expected)


def bin_path(name: str) -> str:
    return find_binary(name)


def wait_until(predicate, timeout=HANG_TIMEOUT, interval=0.02, what="condition"):
    deadline = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out waiting for {what}")
        time.sleep(interval)


class DaemonFactory:
    """Starts daemons on free loopback ports; stops every one at teardown."""

    def __init__(self, base: pathlib.Path):
        self.base = base
        self.daemons = []

    def __call__(self, data_dir=None, **options) -> LocalDaemon:
        if data_dir is None:
            data_dir = self.base / f"data{len(self.daemons)}"
        daemon = LocalDaemon(data_dir, **options)
        daemon.start()
        self.daemons.append(daemon)
        return daemon

    def close(self, failed: bool):
        for daemon in self.daemons:
            if daemon.process is not None:
                daemon.stop(timeout=30)
            if failed:
                sys.stderr.write(f"--- craterd log {daemon.log_path}\n{daemon.log()}\n")


def history_of(path) -> dict:
    import h5py
    import numpy as np

    with h5py.File(path, "r") as file:
        return {name: np.asarray(file["history"][name][()]) for name in file["history"]}


def assert_samples_equal_history(samples, path):
    """Every streamed sample equals its /history row, every name, exactly."""
    import numpy as np

    history = history_of(path)
    count = len(history["time"])
    assert len(samples) == count, f"{len(samples)} samples streamed, {count} rows in {path}"
    from crater.client import HISTORY_NAMES

    for name in HISTORY_NAMES:
        assert name in history, f"/history/{name} missing"
        streamed = np.array([sample[name] for sample in samples])
        assert np.array_equal(streamed, history[name]), f"{name} differs"


def env_bin_dir():
    return os.environ.get("CRATER_BIN", "")
