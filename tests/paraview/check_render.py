#!/usr/bin/python3
"""ParaView, for real (issue 10 item 7): a result's XDMF opened with ParaView's own reader.

Runs a coarse ogive shot with `crater run` (field snapshots on, so the XDMF holds a time series),
renders the damage on a cut through the shot line at the state where the projectile stopped with
`pvpython` (tests/paraview/render_damage.py, under xvfb-run: Debian's ParaView needs an X
display even off screen), and checks what ParaView read and drew:

- the reader found every snapshot the result has, and the one shown is the last;
- the cut has cells, and their damage runs from 0 (far field) to at least 0.9 (the crater: Table 1
  concrete under a 800 m/s nose is fully damaged there);
- the PNG is the size asked for and is not one flat colour.

    check_render.py --crater build/bin/crater [--keep DIR]
"""
import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

import h5py
import matplotlib.image

HERE = pathlib.Path(__file__).resolve().parent
SHOT = {
    "penetration": {
        "impactVelocity": 800, "erosion": "EROSION_OFF",
        "projectile": {"cylinder": {"length": 0.015, "nose": {"ogive": {"caliberRadiusHead": 3}}}, "mass": 0.0025},
        "target": {"box": {"sizeX": 0.04, "sizeY": 0.04, "sizeZ": 0.04}},
    },
    "numerics": {"elementSize": 0.0015, "endTime": 6e-5, "threads": 1},
    "output": {"fieldInterval": 2e-5},
}


def render(xdmf, png, attempts=3):
    """pvpython on a fresh Xvfb display. The X server's start-up can fail on a loaded machine
    (xvfb-run picks a display and waits a fixed time for it), so a run that exits non-zero is
    tried again, each failure printed; what a run that did complete drew is checked, never retried."""
    for attempt in range(1, attempts + 1):
        done = subprocess.run(["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24", "pvpython",
                               str(HERE / "render_damage.py"), str(xdmf), str(png), "--size", "800x600"],
                              capture_output=True, text=True, timeout=600)
        if done.returncode == 0 or attempt == attempts:
            return done
        print(f"check_render: attempt {attempt} of pvpython under xvfb-run exited {done.returncode}:\n"
              f"{done.stdout}\n{done.stderr}", file=sys.stderr)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--crater", default=os.path.join(os.environ.get("CRATER_BIN", "build/bin"), "crater"))
    parser.add_argument("--keep", help="leave the result and the PNG in this directory")
    args = parser.parse_args()
    for tool in ("pvpython", "xvfb-run"):
        if not shutil.which(tool):
            sys.exit(f"check_render: {tool} not found (deploy/install-deps.sh installs paraview and xvfb)")
    work = pathlib.Path(args.keep or tempfile.mkdtemp(prefix="crater-paraview-"))
    work.mkdir(parents=True, exist_ok=True)
    spec = work / "ogive.json"
    spec.write_text(json.dumps(SHOT))
    result = work / "ogive.h5"
    subprocess.run([args.crater, "run", "--spec", str(spec), "--out", str(result)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with h5py.File(result, "r") as f:
        snapshots = sorted(float(f["fields"][k].attrs["time"]) for k in f["fields"])
    png = work / "damage.png"
    done = render(result.with_suffix(".xdmf"), png)
    seen = [json.loads(line) for line in done.stdout.splitlines() if line.startswith("{")]
    problems = []
    if done.returncode != 0 or not seen:
        sys.exit(f"check_render: pvpython failed ({done.returncode}):\n{done.stdout}\n{done.stderr}")
    seen = seen[-1]
    if abs(seen["time"] - snapshots[-1]) > 1e-9 * max(1.0, snapshots[-1]):
        problems.append(f"shown time {seen['time']} is not the last snapshot {snapshots[-1]}")
    if seen["snapshots"] != len(snapshots):
        problems.append(f"ParaView found {seen['snapshots']} snapshots, the result has {len(snapshots)}")
    if seen["cells"] <= 0:
        problems.append("the cut has no cells")
    if not (seen["damage_min"] == 0.0 and seen["damage_max"] >= 0.9):
        problems.append(f"damage on the cut spans {seen['damage_min']}..{seen['damage_max']}, not 0..>=0.9")
    image = matplotlib.image.imread(png)
    if image.shape[:2] != (600, 800):
        problems.append(f"PNG is {image.shape[1]}x{image.shape[0]}, not 800x600")
    elif image[..., :3].std() < 0.02:
        problems.append("PNG is one flat colour")
    print(json.dumps(dict(seen, png=str(png), problems=problems)))
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
