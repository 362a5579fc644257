#!/usr/bin/python3
"""How much of a run a quiet-element skip could save (issue 11, lever 6): per field snapshot of a
result, the nodes whose velocity is exactly zero and the target elements whose pressure is exactly
zero, and at t = 0 the pressures that are not zero (rounding of mu = rho/rho0 - 1).

    crater run --spec SPEC --out R.h5   (with "output": {"fieldInterval": 1e-6} and a short endTime)
    /usr/bin/python3 tests/benchmark/quiet_elements.py R.h5
"""
import sys

import h5py
import numpy as np


def main(path):
    with h5py.File(path, "r") as result:
        fields = result["fields"]
        for key in sorted(fields.keys(), key=int):
            snapshot = fields[key]
            velocity, pressure, part = snapshot["velocities"][()], snapshot["pressure"][()], snapshot["part"][()]
            target = pressure[part == 1] if part.max() >= 1 else pressure
            still = int(np.all(velocity == 0.0, axis=1).sum())
            print(f"t = {1e6 * float(snapshot.attrs['time']):6.3f} us: {still} of {len(velocity)} nodes at exactly "
                  f"zero velocity, {int((target == 0.0).sum())} of {len(target)} target elements at zero pressure")
            speed = np.linalg.norm(velocity, axis=1)
            if np.any(speed > 0.0):
                low, high = np.quantile(speed[speed > 0.0], [0.1, 0.9])
                print(f"  moving nodes' speeds, 10th-90th percentile: {low:.2g}-{high:.2g} m/s")
            if key == "0" and np.any(target != 0.0):
                loaded = np.abs(target[target != 0.0])
                print(f"  at t = 0, {len(loaded)} target elements carry {loaded.min():.3g}-{loaded.max():.3g} Pa")


if __name__ == "__main__":
    main(sys.argv[1])
