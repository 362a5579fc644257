#!/usr/bin/python3
"""`make paper`: the evidence of Kala & Husek (2016) regenerated as campaigns on a local daemon.

Writes OUT/paper-reproduction.md and its PNGs: Figures 4 and 5 (the specimen on the rigid base),
6 (wall time by mode), 13 (depth against velocity with the Forrestal band of DESIGN §8.1), 14 (a
damage slice through the shot line), 15 (projectile velocity, no erosion against SPH) and 17
(active particles). Each figure has its table, and each finding of the paper a paragraph that says,
from the numbers measured here, whether ours reproduces it.

    /usr/bin/python3 tests/paper/make_paper.py --out docs            # the default mesh (hours)
    /usr/bin/python3 tests/paper/make_paper.py --quick --out DIR     # coarse, a few minutes

The campaigns resume: run the same command again after an interruption and finished points are
kept (WORK/campaigns/<figure>/, WORK/daemon; --work, default out/paper-work or out/paper-work-quick).
"""
import argparse
import json
import math
import os
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "client" / "python"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import crater  # noqa: E402
from crater import forrestal  # noqa: E402
from crater.campaign import load_campaign  # noqa: E402
from crater.daemon import LocalDaemon, find_binary  # noqa: E402

MODES = ["EROSION_OFF", "EROSION_DELETE", "EROSION_TO_SPH"]
# numerics.minStepFraction of the Figure 13 sweep. QUICK: at 2 mm the 1400 m/s no-erosion step falls
# to 0.19 of the first and every erosion run keeps 0.44 or more, so 0.3 stops that one point and the
# smoke test goes through the stopped-point path too.
STEP_FLOOR = {False: 0.05, True: 0.3}
LABEL = {"EROSION_OFF": "no erosion", "EROSION_DELETE": "erosion (deletion)", "EROSION_TO_SPH": "erosion into SPH"}
COLOUR = {"EROSION_OFF": "tab:blue", "EROSION_DELETE": "tab:red", "EROSION_TO_SPH": "tab:green"}


def studies(quick):
    """The campaigns, by figure. QUICK: a 2 mm impact zone and three velocities."""
    velocities = [300, 800, 1400] if quick else list(range(300, 1401, 100))
    penetration = {"penetration": {}, "numerics": {"elementSize": 0.002 if quick else 7.5e-4}}
    # Without erosion the crushed elements under the nose cut the step up to 100-fold from about
    # 1000 m/s up and a run takes hours (README, "Penetration depth against impact velocity"): such
    # a point stops once its step is a twentieth of the first, as LS-DYNA's DTMIN would, and its
    # depth so far is a lower bound. At the default mesh no erosion run came near it (the smallest
    # sampled step: 0.10 of the first with deletion, 0.16 with SPH).
    sweep_base = {**penetration, "numerics": {**penetration["numerics"], "minStepFraction": STEP_FLOOR[quick]}}
    return {
        "figure4": {"name": "figure4", "base": {"rigidWall": {"impactVelocity": 150}, "numerics": {"endTime": 6e-4}},
                    "sweep": {"rigidWall.erosion": MODES}},
        "figure13": {"name": "figure13", "base": sweep_base,
                     "sweep": {"penetration.erosion": MODES, "penetration.impactVelocity": velocities}},
        "figure14": {"name": "figure14", "base": penetration,
                     "sweep": {"penetration.erosion": MODES, "penetration.impactVelocity": [500]}},
    }


def run_campaigns(work, quick, workers):
    crater_bin = find_binary("crater")
    with LocalDaemon(work / "daemon", workers=workers, threads_per_job=1) as daemon:
        for name, study in studies(quick).items():
            started = time.monotonic()
            code = crater.Campaign(study, work / "campaigns" / name, servers=[daemon.address], crater=crater_bin,
                                   retries=0).run(quiet=True)
            print(f"{name}: exit {code} in {time.monotonic() - started:.0f} s", flush=True)


def results_by_mode(directory, velocity=None):
    table = load_campaign(directory)
    mode_column = next(c for c in table.columns if c.endswith(".erosion"))
    found = {}
    for _, row in table.iterrows():
        if row["state"] != "SUCCEEDED":
            continue
        if velocity is not None and row.get("penetration.impactVelocity") != velocity:
            continue
        found[row[mode_column]] = crater.results.load(directory / "results" / f"{row['point']}.h5")
    return found


def table_lines(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---:|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return lines


def verdict(reproduced):
    return "**Reproduced.**" if reproduced else "**Not reproduced.**"


def save(figure, out, name):
    figure.tight_layout()
    figure.savefig(out / name, dpi=110)
    plt.close(figure)
    return name


# ----------------------------------------------------------------------------- figures

def figures_4_and_5(out, campaigns):
    runs = results_by_mode(campaigns / "figure4")
    figure, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    for mode, r in runs.items():
        h = r.history
        t = 1e6 * h["time"]
        left.plot(t, 1e3 * h["penetration_depth"], color=COLOUR[mode], label=LABEL[mode])
        elements_and_particles = h["target_mass"] + h["sph_mass"]
        right.plot(t, elements_and_particles, color=COLOUR[mode], label=LABEL[mode])
        initial = elements_and_particles[0]
        rows.append([LABEL[mode], f"{1e3 * h['penetration_depth'][-1]:.1f}",
                     f"{h['target_mass'][-1]:.4f}", f"{h['sph_mass'][-1]:.4f}", f"{h['lost_mass'][-1]:.4f}",
                     f"{(elements_and_particles[-1] - initial) / initial:+.1e}"])
    left.set(xlabel="time (µs)", ylabel="shortening of the specimen (mm)", title="Figure 4: specimen on a rigid base")
    right.set(xlabel="time (µs)", ylabel="mass in elements + particles (kg)", title="Figure 5: mass of the specimen")
    left.legend(), right.legend()
    image = save(figure, out, "figure4_5.png")
    short = {mode: r.history["penetration_depth"][-1] for mode, r in runs.items()}
    kept = {mode: (r.history["target_mass"][-1] + r.history["sph_mass"][-1]) / (r.history["target_mass"][0])
            for mode, r in runs.items()}
    height = 0.1
    off, delete, sph = (short.get(m, math.nan) for m in MODES)
    finding_4 = (off < 0.75 * height and sph < 0.75 * height and delete > 0.85 * height)
    finding_5 = abs(kept.get("EROSION_OFF", 0) - 1) < 1e-9 and abs(kept.get("EROSION_TO_SPH", 0) - 1) < 1e-9 \
        and kept.get("EROSION_DELETE", 1) < 0.9
    text = [f"## Figures 4 and 5: the specimen dropped on a rigid base (150 m/s)", "", f"![]({image})", ""]
    text += table_lines(["mode", "shortening (mm of 100)", "elements (kg)", "particles (kg)", "deleted (kg)",
                         "elements + particles, change"], rows)
    text += ["", f"*Paper:* with plain erosion the top surface falls almost onto the base; without erosion and with "
             f"erosion into SPH it stays at about half the height. {verdict(finding_4)} Ours shortens by "
             f"{1e3 * off:.1f} mm without erosion, {1e3 * delete:.1f} mm with deletion and {1e3 * sph:.1f} mm with SPH.",
             "", f"*Paper:* the mass is constant without erosion, falls with plain erosion and stays constant with "
             f"erosion into SPH. {verdict(finding_5)} Elements plus particles keep "
             + ", ".join(f"{kept[m]:.6f}" for m in MODES if m in kept) + " of the initial mass (off, delete, SPH).", ""]
    return text


def figure_6(out, campaigns):
    runs = results_by_mode(campaigns / "figure14", velocity=500)
    # Each run stops when the projectile is at rest, so runs cover different simulated times: the
    # cost that compares the modes is wall time per simulated microsecond.
    walls = {mode: r.summary.get("wall_time", math.nan) for mode, r in runs.items()}
    per_us = {mode: walls[mode] / (1e6 * r.history["time"][-1]) for mode, r in runs.items()}
    figure, axes = plt.subplots(figsize=(5, 3.5))
    axes.bar([LABEL[m] for m in per_us], list(per_us.values()), color=[COLOUR[m] for m in per_us])
    axes.set(ylabel="wall time per simulated µs (s)", title="Figure 6: cost by mode, 500 m/s")
    image = save(figure, out, "figure6.png")
    rows = [[LABEL[m], f"{walls[m]:.1f}", f"{1e6 * runs[m].history['time'][-1]:.0f}", f"{per_us[m]:.3f}",
             int(runs[m].summary.get("cycles", 0)), f"{runs[m].summary.get('grind_time_element', math.nan):.3f}"]
            for m in walls]
    ordered = per_us.get("EROSION_OFF", 0) >= per_us.get("EROSION_TO_SPH", 0) >= per_us.get("EROSION_DELETE", 0)
    floor_hits = stopped_by_step_floor(campaigns / "figure13", "penetration.impactVelocity", "penetration.erosion")
    stopped = sorted(v for v, m in floor_hits if m == "EROSION_OFF")
    others = sum(m != "EROSION_OFF" for _, m in floor_hits)
    collapse = (f" The paper's reason, crushed elements shrinking the step, shows from {stopped[0]:.0f} m/s up: "
                f"{len(stopped)} no-erosion point{'s' if len(stopped) != 1 else ''} of Figure 13 stopped with the "
                f"step below {next(iter(floor_hits.values()))[1]:g} of the first, against {others} with erosion."
                if stopped else "")
    return ["## Figure 6: cost by mode (500 m/s)", "", f"![]({image})", ""] + table_lines(
        ["mode", "wall time (s)", "simulated (µs)", "wall per µs (s)", "cycles", "grind (µs per element-cycle)"],
        rows) + [
        "", f"*Paper:* no erosion is the slowest (crushed elements shrink the step), erosion the fastest, erosion "
        f"into SPH between. {verdict(ordered)} Compared by wall time per simulated microsecond (each run stops "
        f"when the projectile is at rest); one thread per job, two jobs at a time.{collapse}", ""]


def figure_13(out, campaigns):
    directory = campaigns / "figure13"
    table = load_campaign(directory)
    velocity_column, mode_column = "penetration.impactVelocity", "penetration.erosion"
    done = table[table["state"] == "SUCCEEDED"]
    image = crater.campaign.depth_plot(done, out / "figure13.png").name
    stopped = stopped_by_step_floor(directory, velocity_column, mode_column)
    rows = []
    for velocity in sorted(set(done[velocity_column].unique()) | {v for v, _ in stopped}):
        at = done[done[velocity_column] == velocity]
        depth = {row[mode_column]: row["max_penetration_depth"] for _, row in at.iterrows()}
        ending = {row[mode_column]: depth_qualifier(row) for _, row in at.iterrows()}
        lower, upper = forrestal.band(float(velocity))
        cells = [f"{ending[m][0]}{1e3 * depth[m]:.2f}{ending[m][1]}" if m in depth else
                 f"≥ {1e3 * stopped[(velocity, m)][0]:.2f} (stopped: step below {stopped[(velocity, m)][1]:g} of the first)"
                 if (velocity, m) in stopped else "" for m in MODES]
        rows.append([f"{velocity:.0f}"] + cells + [f"{1e3 * lower:.2f}–{1e3 * upper:.2f}"]
                    + [f"{depth[m] / lower:.2f}" if m in depth else "" for m in MODES])
    by = {m: done[done[mode_column] == m].sort_values(velocity_column) for m in MODES}
    # Deletion against no erosion at the velocities both finished (a stopped point has no depth).
    paired = by["EROSION_DELETE"].merge(by["EROSION_OFF"], on=velocity_column, suffixes=("_delete", "_off"))
    over = (paired["max_penetration_depth_delete"].values /
            np.maximum(paired["max_penetration_depth_off"].values, 1e-12)) if len(paired) else np.array([math.nan])
    deletion_over = bool(np.nanmax(over) > 1.5)
    in_band = {m: bool(by[m]["in_band"].all()) if "in_band" in by[m] and len(by[m]) else False for m in MODES}
    ratios = {m: by[m]["depth_over_band_lower"] for m in MODES if len(by[m])}
    return ["## Figure 13: depth of penetration against impact velocity", "", f"![]({image})", ""] + table_lines(
        ["V (m/s)", "off (mm)", "delete (mm)", "SPH (mm)", "band (mm)", "off / lower edge", "delete / lower edge",
         "SPH / lower edge"], rows) + [
        "", f"*Paper:* plain erosion over-penetrates, increasingly with speed. {verdict(deletion_over)} Deletion "
        f"goes up to {np.nanmax(over):.1f}× the no-erosion depth.",
        "", f"*Paper:* no erosion and erosion into SPH both follow the experiment (lie in the band). "
        f"{verdict(in_band['EROSION_OFF'] and in_band['EROSION_TO_SPH'])} Ours lie at "
        f"{ratios['EROSION_OFF'].min():.2f}–{ratios['EROSION_OFF'].max():.2f} (off) and "
        f"{ratios['EROSION_TO_SPH'].min():.2f}–{ratios['EROSION_TO_SPH'].max():.2f} (SPH) of the band's lower edge "
        "(README, \"Penetration depth against impact velocity\": Table 1 concrete resists a cavity 40–50% more "
        "than Forrestal's fit).", ""]


def depth_qualifier(row):
    """(prefix, suffix) of a finished point's depth: a point through the cube or still moving at the
    end time went deeper than its depth says."""
    speed = row.get("residual_velocity", 0.0)
    if row.get("end_reason") == "perforation":
        return "≥ ", f" (perforated, {speed:.0f} m/s)"
    if row.get("end_reason") == "end_time" and speed > 0.01 * row["penetration.impactVelocity"]:
        return "≥ ", f" (still at {speed:.0f} m/s at the end time)"
    return "", ""


def stopped_by_step_floor(directory, velocity_column, mode_column):
    """{(velocity, mode): (depth when it stopped, the floor as a fraction of the first step)} of the
    points the step floor ended; the depth is a lower bound. Read from the failure message."""
    stopped = {}
    for point in crater.campaign.read_record(directory)["points"]:
        floor = re.search(r"below the floor .* \(([0-9.eE+-]+) of the first step\)", point.get("message", ""))
        if point.get("state") != "POINT_FAILED" or not floor:
            continue
        params = point.get("params", {})
        stopped[(float(params[velocity_column]), params[mode_column])] = (point.get("depth", 0.0),
                                                                          float(floor.group(1)))
    return stopped


def damage_slice(result):
    """Element centroids in the first layer beside the symmetry plane y = 0 and their damage, final snapshot."""
    import h5py

    with h5py.File(result.path, "r") as file:
        fields = file["fields"]
        last = fields[sorted(fields.keys(), key=int)[-1]]
        nodes, elements = last["nodes"][()], last["elements"][()]
        damage, part = last["damage"][()], last["part"][()]
        particles = None
        if "particles" in last:
            active = last["particles/active"][()].astype(bool)
            particles = last["particles/positions"][()][active], last["particles/damage"][()][active]
    corners = nodes[elements]
    centroid = corners.mean(axis=1)
    target = part == 1 if part.max() >= 1 else np.ones(len(part), bool)
    # The quarter model's plane y = 0 holds the shot line: the elements with a face on it.
    layer = np.min(np.abs(corners[:, :, 1]), axis=1) <= 1e-9
    keep = target & layer
    if particles is not None:
        depth = np.max(corners[keep][:, :, 1]) if np.any(keep) else 1e-3
        near = particles[0][:, 1] < depth
        particles = particles[0][near], particles[1][near]
    return centroid[keep], damage[keep], particles, int(np.sum(target & (damage > 0.5)))


def figure_14(out, campaigns):
    runs = results_by_mode(campaigns / "figure14", velocity=500)
    figure, axes = plt.subplots(1, len(runs), figsize=(4 * len(runs), 4), squeeze=False)
    rows = []
    for axis, (mode, r) in zip(axes[0], runs.items()):
        centroid, damage, particles, damaged = damage_slice(r)
        shown = axis.scatter(1e3 * centroid[:, 0], 1e3 * centroid[:, 2], c=damage, s=6, vmin=0, vmax=1, cmap="inferno")
        if particles is not None and len(particles[0]):
            axis.scatter(1e3 * particles[0][:, 0], 1e3 * particles[0][:, 2], s=4, c="tab:cyan", label="SPH")
            axis.legend(loc="lower right")
        reach = max(30.0, 1.3e3 * r.summary.get("max_penetration_depth", 0.0))
        axis.set(xlim=(0, 0.6 * reach), ylim=(-reach, 2), xlabel="x (mm)", ylabel="z (mm)", title=LABEL[mode],
                 aspect="equal")
        eroded = int(r.summary.get("eroded_by_damage", 0) + r.summary.get("eroded_by_distortion", 0))
        rows.append([LABEL[mode], damaged, eroded, damaged + eroded])
    figure.colorbar(shown, ax=axes[0].tolist(), label="damage D")
    figure.savefig(out / "figure14.png", dpi=110)
    plt.close(figure)
    sizes = {row[0]: row[3] for row in rows}
    larger = sizes.get(LABEL["EROSION_TO_SPH"], 0) > max(sizes.get(LABEL["EROSION_OFF"], 0),
                                                          sizes.get(LABEL["EROSION_DELETE"], 0), 1)
    return ["## Figure 14: damage through the shot line (500 m/s, final state)", "", "![](figure14.png)", ""] + \
        table_lines(["mode", "intact elements with D > 0.5", "eroded elements", "damaged zone (elements)"],
                    rows) + [
        "", f"*Paper:* the damage zone with erosion into SPH is larger and irregular, the others regular ovals. "
        f"{verdict(larger)} Measured as the elements of the quarter model with D > 0.5 plus those eroded; the "
        f"shape is the figure's to judge.", ""]


def figure_15(out, campaigns):
    runs = results_by_mode(campaigns / "figure14", velocity=500)
    figure, axes = plt.subplots(figsize=(6, 4))
    for mode in ("EROSION_OFF", "EROSION_TO_SPH"):
        if mode in runs:
            h = runs[mode].history
            axes.plot(1e6 * h["time"], h["projectile_velocity"], color=COLOUR[mode], label=LABEL[mode])
    axes.set(xlabel="time (µs)", ylabel="projectile velocity (m/s)", title="Figure 15: 500 m/s")
    axes.legend()
    image = save(figure, out, "figure15.png")
    a, b = runs["EROSION_OFF"].history, runs["EROSION_TO_SPH"].history
    common = np.linspace(0, min(a["time"][-1], b["time"][-1]), 200)
    gap = np.max(np.abs(np.interp(common, a["time"], a["projectile_velocity"])
                        - np.interp(common, b["time"], b["projectile_velocity"]))) / 500.0
    rows = [[LABEL[m], f"{1e6 * runs[m].history['time'][np.argmax(runs[m].history['projectile_velocity'] <= 1.0)]:.1f}"
             if np.any(runs[m].history["projectile_velocity"] <= 1.0) else "—",
             f"{1e3 * runs[m].summary.get('max_penetration_depth', math.nan):.2f}"] for m in ("EROSION_OFF", "EROSION_TO_SPH")]
    return ["## Figure 15: projectile velocity, no erosion against erosion into SPH (500 m/s)", "", f"![]({image})",
            ""] + table_lines(["mode", "time to 1 m/s (µs)", "depth (mm)"], rows) + [
        "", f"*Paper:* the two velocity histories are very similar. {verdict(gap < 0.1)} The largest difference "
        f"is {100 * gap:.1f}% of the impact velocity.", ""]


def figure_17(out, campaigns):
    directory = campaigns / "figure13"
    table = load_campaign(directory)
    done = table[(table["state"] == "SUCCEEDED") & (table["penetration.erosion"] == "EROSION_TO_SPH")]
    figure, axes = plt.subplots(figsize=(6, 4))
    rows, grows = [], True
    for _, row in done.sort_values("penetration.impactVelocity").iterrows():
        h = crater.results.load(directory / "results" / f"{row['point']}.h5").history
        axes.plot(1e6 * h["time"], h["active_particles"], label=f"{row['penetration.impactVelocity']:.0f} m/s")
        moving = h["projectile_velocity"] > 1.0
        during = h["active_particles"][moving]
        grows = grows and (len(during) < 2 or during[-1] > during[0])
        rows.append([f"{row['penetration.impactVelocity']:.0f}", int(h["active_particles"].max()),
                     int(h["active_particles"][-1])])
    axes.set(xlabel="time (µs)", ylabel="active SPH particles", title="Figure 17: erosion into SPH")
    axes.legend()
    image = save(figure, out, "figure17.png")
    return ["## Figure 17: active particles against time", "", f"![]({image})", ""] + table_lines(
        ["V (m/s)", "most active", "active at the end"], rows) + [
        "", f"*Paper:* the number of active particles grows during penetration. {verdict(grows)}", ""]


def write_report(out, work, quick, wall):
    lines = ["# Kala & Husek (2016) reproduced by crater", "",
             f"Generated by `make paper{' QUICK=1' if quick else ''}` (`tests/paper/make_paper.py`): "
             f"{'a 2 mm impact zone and three velocities (a smoke test of the pipeline, not a result)' if quick else 'the default 0.75 mm mesh'}, "
             f"campaigns on a local daemon, one thread per job; {wall / 60:.1f} min of wall time.", ""]
    for make in (figures_4_and_5, figure_6, figure_13, figure_14, figure_15, figure_17):
        lines += make(out, work / "campaigns")
    path = out / "paper-reproduction.md"
    path.write_text("\n".join(lines) + "\n")
    return path


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", required=True, help="where paper-reproduction.md, the PNGs and campaigns go")
    parser.add_argument("--quick", action="store_true", help="coarse mesh, three velocities: a few minutes")
    parser.add_argument("--work", help="campaigns and the daemon's data (default out/paper-work[-quick])")
    parser.add_argument("--workers", type=int, default=2, help="jobs the local daemon runs at once")
    args = parser.parse_args()
    out = Path(args.out).resolve()
    work = Path(args.work or ("out/paper-work-quick" if args.quick else "out/paper-work")).resolve()
    out.mkdir(parents=True, exist_ok=True)
    work.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    started = time.monotonic()
    run_campaigns(work, args.quick, args.workers)
    print(write_report(out, work, args.quick, add_wall_time(work, time.monotonic() - started)))
    return 0


def add_wall_time(work, seconds):
    """The campaigns' wall time summed over every invocation on this work directory (a resumed
    `make paper` reports the whole cost, not the last few seconds)."""
    path = work / "wall_time.json"
    total = json.loads(path.read_text())["seconds"] if path.exists() else 0.0
    total += seconds
    path.write_text(json.dumps({"seconds": total}))
    return total


if __name__ == "__main__":
    sys.exit(main())
