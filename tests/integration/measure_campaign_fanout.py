#!/usr/bin/python3
"""Campaign fan-out (issue 13): the wall time of one 12-point study on 1 daemon against 2 daemons,
`--workers 1` each, through `crater campaign run`. A measurement, not a test: run it on an idle
machine.

    /usr/bin/python3 tests/integration/measure_campaign_fanout.py [--points 12]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parents[1] / "client" / "python"))
from service_testing import bin_path, rigid_wall  # noqa: E402

from crater.daemon import LocalDaemon  # noqa: E402


def run_study(addresses, points, scratch):
    study = Path(scratch) / f"study-{len(addresses)}.json"
    velocities = [60 + 5 * i for i in range(points)]
    # A bar of about 2 s a point on one thread.
    base = rigid_wall(length=1.0, element_size=0.0015, end_time=3e-4)
    study.write_text(json.dumps({"name": f"fanout{len(addresses)}", "base": base,
                                 "sweep": {"rigidWall.impactVelocity": velocities}}))
    command = [bin_path("crater"), "campaign", "run", str(study), "--out", str(Path(scratch) / study.stem)]
    for address in addresses:
        command += ["--server", address]
    started = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(done.stdout + done.stderr)
    return time.monotonic() - started


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--points", type=int, default=12)
    args = parser.parse_args()
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    with tempfile.TemporaryDirectory() as scratch:
        with LocalDaemon(Path(scratch) / "d1", workers=1) as one:
            single = run_study([one.address], args.points, scratch)
        with LocalDaemon(Path(scratch) / "d2", workers=1) as a, LocalDaemon(Path(scratch) / "d3", workers=1) as b:
            double = run_study([a.address, b.address], args.points, scratch)
    print(f"{args.points} points: 1 daemon {single:.1f} s, 2 daemons {double:.1f} s, speed-up {single / double:.2f} "
          f"({os.cpu_count()} cores, --workers 1 and 1 thread per job each)")


if __name__ == "__main__":
    main()
