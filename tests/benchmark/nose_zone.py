#!/usr/bin/python3
"""What lies next to the projectile in a penetration result's final field snapshot.

For each result file given:
  - the shear band beside the projectile: element plastic strain averaged in radial bins of h/2
    over the elements between 20% and 80% of the final depth below the struck face; its peak and
    the width over which it exceeds half the peak, in mm and in elements (h is read from the spec);
  - the active SPH particles' mass (whole model) within two projectile diameters of the shot line
    and above two diameters below the nose, and beyond four diameters from the line.

  /usr/bin/python3 tests/benchmark/nose_zone.py R1.h5 [R2.h5 ...]
"""
import json
import sys

import h5py
import numpy as np


def final_field(f: h5py.File) -> h5py.Group:
    return f["fields"][max(f["fields"].keys(), key=int)]


def shear_band(g: h5py.Group, depth: float, h: float, radius: float) -> tuple[float, float, float]:
    nodes, elements = g["nodes"][:], g["elements"][:]
    part, plastic = g["part"][:], g["plastic_strain"][:]
    centre = nodes[elements].mean(axis=1)
    band = (part == part.max()) & (centre[:, 2] < -0.2 * depth) & (centre[:, 2] > -0.8 * depth)
    r = np.hypot(centre[band, 0], centre[band, 1])
    edges = np.arange(0.0, 3.0 * radius, 0.5 * h)
    which = np.digitize(r, edges)
    profile = np.array([plastic[band][which == i].mean() if np.any(which == i) else np.nan
                        for i in range(1, len(edges))])
    middle = 0.5 * (edges[1:] + edges[:-1])
    peak = np.nanmax(profile)
    above = middle[profile > 0.5 * peak]
    return peak, middle[np.nanargmax(profile)], above.max() - above.min()


def particle_masses(g: h5py.Group, depth: float, diameter: float, factor: float) -> tuple[float, float, float]:
    if "particles" not in g:
        return 0.0, 0.0, 0.0
    p = g["particles"]
    active = p["active"][:].astype(bool)
    pos, mass = p["positions"][:], p["mass"][:]
    r = np.hypot(pos[:, 0], pos[:, 1])
    near = active & (r < 2 * diameter) & (pos[:, 2] > -depth - 2 * diameter)
    far = active & (r > 4 * diameter)
    return factor * mass[active].sum(), factor * mass[near].sum(), factor * mass[far].sum()


def main(paths: list[str]) -> None:
    for path in paths:
        with h5py.File(path, "r") as f:
            summary = f["summary"].attrs
            spec = json.loads(f.attrs["spec_json"])
            h = spec["numerics"]["element_size"]
            diameter = spec["penetration"]["projectile"]["cylinder"]["diameter"]
            depth = summary["penetration_depth"]
            factor = f.attrs["symmetry_factor"]
            g = final_field(f)
            peak, where, width = shear_band(g, depth, h, 0.5 * diameter)
            total, near, far = particle_masses(g, depth, diameter, factor)
            print(f"{path}: h {h * 1e3:.3g} mm, depth {depth * 1e3:.3f} mm; shear band peak plastic strain "
                  f"{peak:.2f} at r = {where * 1e3:.2f} mm, width {width * 1e3:.2f} mm = {width / h:.1f} h; "
                  f"particles {total * 1e3:.1f} g, within 2 D {near * 1e3:.1f} g, beyond 4 D {far * 1e3:.1f} g")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
