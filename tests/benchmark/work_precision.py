#!/usr/bin/python3
"""Run time against error (issue 11, DESIGN §7): the penetration depth's error against the
Richardson-extrapolated depth, over the wall time of each run, per impact velocity and erosion mode.

    /usr/bin/python3 tests/benchmark/work_precision.py out/conv300b out/conv500b --out out/wp

Reads the finished points of one or more campaign directories (a study that sweeps
numerics.elementSize, e.g. tests/benchmark/studies/work-precision.json), groups them by velocity
and mode, and writes OUT/work-precision.md (the table) and OUT/work-precision.png (error against
wall time, both on log axes; a group without an extrapolated depth is drawn dashed, with its lower
bounds against the finest run).

The extrapolation fits d(h) = d0 + C h^p through the three finest sizes of a group (any ratios).
It is only meaningful in the asymptotic range: the observed order p is printed, and a group whose
three finest depths do not change monotonically, or whose p is below 0.5 (the depth still moves by
about as much at each refinement, so d0 is far outside the measured range), has no extrapolated
depth; its errors are then given against the finest run and marked as lower bounds.
"""
import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "client" / "python"))

from crater import results  # noqa: E402

MIN_ORDER = 0.5  # below it the three finest sizes are not in the asymptotic range (see above)


def field(message, name):
    """A field of the spec echo, which is written with proto names (JSON names accepted too)."""
    camel = name.split("_")[0] + "".join(word.title() for word in name.split("_")[1:])
    return message.get(name, message.get(camel, 0.0))


def runs_of(campaign_dir):
    """(velocity, mode, h, depth, wall, elements, end) of every finished point of a campaign."""
    record = json.loads((Path(campaign_dir) / "campaign.json").read_text())
    for point in record["points"]:
        if point.get("state") != "POINT_SUCCEEDED" or not point.get("result"):
            continue
        result = results.load(Path(campaign_dir) / point["result"])
        shot, numerics = result.spec.get("penetration", {}), result.spec.get("numerics", {})
        yield {"velocity": float(field(shot, "impact_velocity")), "mode": shot.get("erosion", "EROSION_OFF"),
               "h": float(field(numerics, "element_size")),
               "depth": float(result.summary["max_penetration_depth"]),
               "wall": float(result.summary["wall_time"]), "elements": int(result.summary["elements"]),
               "end": result.summary.get("end_reason", "")}


LOWEST_ORDER, HIGHEST_ORDER = 0.01, 10.0  # the bisection's bracket for p


def observed_order(h, d):
    """(p, why) with (d1-d2)/(d2-d3) = (h1^p-h2^p)/(h2^p-h3^p) for h1 > h2 > h3; p None when no
    p in [0.01, 10] fits, and then `why` says how the depths behave."""
    steps = (d[0] - d[1], d[1] - d[2])
    if steps[0] * steps[1] <= 0.0:
        return None, "the depth oscillates" if steps[0] * steps[1] < 0.0 else "a step without change"

    def ratio(p):
        return (h[0] ** p - h[1] ** p) / (h[1] ** p - h[2] ** p)

    measured, low, high = steps[0] / steps[1], LOWEST_ORDER, HIGHEST_ORDER  # ratio(p) grows with p
    if measured < ratio(low):
        return None, f"observed order p below {LOWEST_ORDER}: the change barely shrinks, or grows, with refinement"
    if measured > ratio(high):
        return None, f"observed order p above {HIGHEST_ORDER}"
    for _ in range(100):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if ratio(mid) < measured else (low, mid)
    p = 0.5 * (low + high)
    return p, f"observed order p = {p:.2f}"


def extrapolate(group):
    """(d0, p, why) of a group sorted coarse to fine; d0 None outside the asymptotic range
    (p < MIN_ORDER or no p), and then `why` says how the three finest depths behave."""
    if len(group) < 3:
        return None, None, "fewer than three sizes"
    h = [run["h"] for run in group[-3:]]
    d = [run["depth"] for run in group[-3:]]
    p, why = observed_order(h, d)
    if p is None or p < MIN_ORDER:
        return None, p, why
    c = (d[1] - d[2]) / (h[1] ** p - h[2] ** p)
    return d[2] - c * h[2] ** p, p, why


def groups_of(runs):
    groups = {}
    for run in runs:
        groups.setdefault((run["velocity"], run["mode"]), []).append(run)
    for group in groups.values():
        group.sort(key=lambda run: -run["h"])
    return dict(sorted(groups.items()))


def table(groups):
    lines = ["| V (m/s) | mode | h (mm) | elements | depth (mm) | error | wall (s) | end |",
             "|---:|---|---:|---:|---:|---:|---:|---|"]
    notes = []
    for (velocity, mode), group in groups.items():
        d0, p, why = extrapolate(group)
        reference = d0 if d0 is not None else group[-1]["depth"]
        bound = "" if d0 is not None else "≥ "
        for run in group:
            error = abs(run["depth"] - reference) / reference
            lines.append(f"| {velocity:.0f} | {mode} | {1e3 * run['h']:.3g} | {run['elements']} | "
                         f"{1e3 * run['depth']:.3f} | {bound}{100 * error:.1f}% | {run['wall']:.0f} | {run['end']} |")
        if d0 is not None:
            notes.append(f"- {velocity:.0f} m/s {mode}: extrapolated depth {1e3 * d0:.3f} mm, {why}.")
        else:
            notes.append(f"- {velocity:.0f} m/s {mode}: no extrapolated depth ({why}; needs p ≥ {MIN_ORDER} over "
                         f"the three finest sizes); errors are against the finest run, so lower bounds.")
    return lines, notes


def plot(groups, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 5))
    for (velocity, mode), group in groups.items():
        d0 = extrapolate(group)[0]
        label = f"{velocity:.0f} m/s {mode}"
        # Without an extrapolation, the table's lower bounds against the finest run, dashed and
        # hollow; the finest run itself (zero by construction) is left out.
        bound = d0 is None
        reference = group[-1]["depth"] if bound else d0
        runs = group[:-1] if bound else group
        if not runs:
            continue
        errors = [max(abs(run["depth"] - reference) / reference, 1e-4) for run in runs]
        axes.plot([run["wall"] for run in runs], errors, "o--" if bound else "o-", mfc="none" if bound else None,
                  label=label + (" (lower bound, against the finest run)" if bound else ""))
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("wall time (s)")
    axes.set_ylabel("relative depth error (extrapolated, or ≥ against the finest run)")
    axes.grid(True, which="both", alpha=0.3)
    if axes.lines:
        axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("campaigns", nargs="+", help="campaign directories")
    parser.add_argument("--out", required=True, help="directory for work-precision.md and .png")
    args = parser.parse_args()
    groups = groups_of(run for directory in args.campaigns for run in runs_of(directory))
    if not groups:
        sys.exit("work_precision: no finished penetration points in " + ", ".join(args.campaigns))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    lines, notes = table(groups)
    text = "\n".join(["# Depth error against wall time", "", *lines, "", *notes, ""])
    (out / "work-precision.md").write_text(text)
    plot(groups, out / "work-precision.png")
    print(text)


if __name__ == "__main__":
    main()
