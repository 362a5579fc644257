#!/usr/bin/python3
"""Penetration campaign: the paper's shot over a velocity sweep in the three erosion modes.

Writes one job spec (DESIGN §4, penetration scene, defaults otherwise) per run, runs
`crater run` on each one after the other, reads each HDF5 result (DESIGN §5) and writes
out-dir/results.md with the tables and out-dir/*.png with the plots. Runs whose result file
already exists are not run again, so the script can be stopped and restarted. A run that fails
or is refused shows up in the tables with its status and message; it never stops the script.

Example:
  /usr/bin/python3 tests/benchmark/penetration_campaign.py --crater build/bin/crater \
      --out-dir out/campaign --element-size 1e-3 --velocities 300:1400:100 --modes off,delete,sph \
      --threads 1 --convergence 500 --sizes 1.5e-3,1e-3,7.5e-4
"""

import argparse
import datetime
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import forrestal  # noqa: E402

MODES = {"off": "EROSION_OFF", "delete": "EROSION_DELETE", "sph": "EROSION_TO_SPH"}
MODE_COLOURS = {"off": "tab:blue", "delete": "tab:red", "sph": "tab:green"}
SUMMARY_KEYS = ["penetration_depth", "max_penetration_depth", "residual_velocity", "end_reason",
                "wall_time", "cycles", "element_cycles", "particle_steps", "grind_time_element",
                "grind_time_particle", "time_sph_neighbours", "time_sph_forces", "elements",
                "eroded_by_damage", "eroded_by_distortion"]
HISTORY_KEYS = ["time", "active_particles", "target_mass", "sph_mass", "lost_mass", "energy_error",
                "penetration_depth", "projectile_velocity", "dt"]


# ----------------------------------------------------------------------------- arguments

parse_velocities = forrestal.parse_velocities  # one parser of "300:1400:100" and "a,b,c"


def parse_arguments(argv):
    parser = argparse.ArgumentParser(description="crater penetration campaign")
    parser.add_argument("--crater", default="build/bin/crater", help="crater executable")
    parser.add_argument("--out-dir", default="out/campaign")
    parser.add_argument("--element-size", type=float, default=1e-3, help="m, impact-zone element size")
    parser.add_argument("--velocities", default="300:1400:100", help="start:stop:step (inclusive) or a,b,c")
    parser.add_argument("--modes", default="off,delete,sph", help="comma list of off, delete, sph")
    parser.add_argument("--end-time", type=float, default=None, help="s; default: the scene's")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--convergence", type=float, default=None,
                        help="m/s: also run a mesh-convergence series at this velocity")
    parser.add_argument("--sizes", default="1.5e-3,1e-3,7.5e-4,5e-4", help="element sizes of the series")
    parser.add_argument("--convergence-modes", default="off", help="modes of the convergence series")
    parser.add_argument("--history-velocity", type=float, default=500.0,
                        help="m/s of the active-particle and mass-history plots (Figure 17)")
    parser.add_argument("--run-timeout", type=float, default=None, help="s; kill a run after this long")
    parser.add_argument("--no-launch-after", default=None,
                        help="UTC HH:MM; launch no new run after this time (results so far are reported)")
    parser.add_argument("--report-only", action="store_true", help="run nothing; tabulate existing results")
    args = parser.parse_args(argv)
    args.velocity_list = parse_velocities(args.velocities)
    args.mode_list = [m.strip() for m in args.modes.split(",") if m.strip()]
    args.size_list = [float(x) for x in args.sizes.split(",") if x]
    args.convergence_mode_list = [m.strip() for m in args.convergence_modes.split(",") if m.strip()]
    for mode in args.mode_list + args.convergence_mode_list:
        if mode not in MODES:
            parser.error("unknown mode %r (allowed: %s)" % (mode, ", ".join(MODES)))
    return args


# ----------------------------------------------------------------------------- runs

class Run:
    """One job: its spec, its files, and what its result says."""

    def __init__(self, out_dir, mode, velocity, element_size, end_time, threads):
        self.mode = mode
        self.velocity = velocity
        self.element_size = element_size
        stem = "%s_v%04d_h%.2e" % (mode, int(round(velocity)), element_size)
        self.spec_path = os.path.join(out_dir, "runs", stem + ".json")
        self.result_path = os.path.join(out_dir, "runs", stem + ".h5")
        self.log_path = os.path.join(out_dir, "runs", stem + ".log")
        self.status_path = os.path.join(out_dir, "runs", stem + ".status.json")
        numerics = {"elementSize": element_size, "threads": threads}
        if end_time is not None:
            numerics["endTime"] = end_time
        self.spec = {"name": "campaign %s v%g h%g" % (mode, velocity, element_size),
                     "penetration": {"impactVelocity": velocity, "erosion": MODES[mode]},
                     "numerics": numerics,
                     "labels": {"campaign": "penetration"}}
        self.result = None

    @property
    def key(self):
        return (self.mode, self.velocity, self.element_size)

    def execute(self, crater, threads, timeout):
        """Run crater unless the result exists. Never raises for a failed run."""
        if os.path.exists(self.result_path):
            return "skipped (result exists)"
        with open(self.spec_path, "w") as f:
            json.dump(self.spec, f, indent=1)
        command = [crater, "run", "--spec", self.spec_path, "--out", self.result_path,
                   "--threads", str(threads)]
        started = time.time()
        status = {"command": " ".join(command), "started_utc": utc_now()}
        try:
            with open(self.log_path, "w") as log:
                process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT)
                try:
                    status["exit_code"] = process.wait(timeout=timeout)
                except subprocess.TimeoutExpired:
                    # Ctrl-C: crater cancels and writes the partial result, whose
                    # depth so far the tables still show; kill only if it hangs.
                    process.send_signal(signal.SIGINT)
                    try:
                        process.wait(timeout=120)
                    except subprocess.TimeoutExpired:
                        process.kill()
                        process.wait()
                    status["exit_code"] = None
                    status["message"] = "cancelled after the run timeout of %g s" % timeout
        except OSError as error:
            status["exit_code"] = None
            status["message"] = "could not start crater: %s" % error
        status["process_wall_time"] = time.time() - started
        if status.get("exit_code") not in (0, None) and "message" not in status:
            status["message"] = last_log_line(self.log_path)
        with open(self.status_path, "w") as f:
            json.dump(status, f, indent=1)
        return "exit %s in %.1f s" % (status["exit_code"], status["process_wall_time"])

    def load(self):
        """Read the result (or the reason there is none) into self.result."""
        result = {"status": "not run", "message": ""}
        if os.path.exists(self.status_path):
            with open(self.status_path) as f:
                process = json.load(f)
            result["process_wall_time"] = process.get("process_wall_time")
            if process.get("exit_code") != 0:
                result["status"] = "failed"
                result["message"] = process.get("message", "")
        if os.path.exists(self.result_path):
            try:
                result.update(read_result(self.result_path))
            except Exception as error:  # a damaged file is reported, not fatal
                result["status"] = "unreadable"
                result["message"] = "%s: %s" % (type(error).__name__, error)
        self.result = result
        return result


def read_result(path):
    import h5py
    out = {}
    with h5py.File(path, "r") as f:
        out["status"] = text(f.attrs.get("status", "unknown"))
        out["message"] = text(f.attrs.get("message", ""))
        out["symmetry_factor"] = float(f.attrs.get("symmetry_factor", 1.0))
        summary = f["summary"].attrs if "summary" in f else {}
        for key in SUMMARY_KEYS:
            if key in summary:
                value = summary[key]
                out[key] = text(value) if isinstance(value, (bytes, str)) else float(value)
        history = {}
        if "history" in f:
            for key in HISTORY_KEYS:
                if key in f["history"]:
                    history[key] = np.asarray(f["history"][key][:], dtype=float)
        out["history"] = history
    if history.get("energy_error") is not None and history["energy_error"].size:
        out["max_energy_error"] = float(np.max(np.abs(history["energy_error"])))
    if all(k in history for k in ("target_mass", "sph_mass", "lost_mass")) and history["target_mass"].size:
        total = history["target_mass"] + history["sph_mass"] + history["lost_mass"]
        out["mass_balance_error"] = float(np.max(np.abs(total / total[0] - 1.0)))
        out["lost_mass_fraction"] = float(history["lost_mass"][-1] / total[0])
    if "active_particles" in history and history["active_particles"].size:
        out["max_active_particles"] = float(np.max(history["active_particles"]))
    if "time" in history and history["time"].size:
        out["end_time"] = float(history["time"][-1])
    return out


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def last_log_line(path):
    try:
        with open(path, errors="replace") as f:
            lines = [line.strip() for line in f.read().replace("\r", "\n").split("\n") if line.strip()]
        return lines[-1] if lines else ""
    except OSError:
        return ""


def utc_now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S UTC")


def past_deadline(deadline):
    if not deadline:
        return False
    now = datetime.datetime.now(datetime.timezone.utc)
    hour, minute = (int(x) for x in deadline.split(":"))
    return (now.hour, now.minute) >= (hour, minute)


# ----------------------------------------------------------------------------- tables

def fmt(value, scale=1.0, digits=2):
    if value is None or (isinstance(value, float) and not np.isfinite(value)):
        return "—"
    return "%.*f" % (digits, value * scale)


def status_cell(result):
    if result is None:
        return "not run"
    if result["status"] == "completed":
        return result.get("end_reason", "completed")
    message = result.get("message", "").replace("|", "/").replace("\n", " ")
    if len(message) > 160:
        message = message[:157] + "..."
    return "**%s**: %s" % (result["status"], message) if message else "**%s**" % result["status"]


def depth_of(result):
    if result is None or "max_penetration_depth" not in result:
        return None
    return result["max_penetration_depth"]


def sweep_table(runs, modes, velocities, element_size):
    """Depth per mode against the Forrestal band (DESIGN §8.1); "/ lower" is depth over the band's lower edge."""
    lines = ["| V (m/s) | " + " | ".join("depth %s (mm)" % m for m in modes)
             + " | band lower (mm) | band upper (mm) | "
             + " | ".join("%s / lower" % m for m in modes) + " | "
             + " | ".join("wall %s (s)" % m for m in modes) + " | "
             + " | ".join("end %s" % m for m in modes) + " | "
             + " | ".join("max abs energy error %s" % m for m in modes) + " |"]
    lines.append("|" + "---:|" * (3 + 3 * len(modes)) + "---|" * len(modes) + "---:|" * len(modes))
    for velocity in velocities:
        results = [runs.get((m, velocity, element_size)) for m in modes]
        results = [r.result if r else None for r in results]
        lower, upper = forrestal.band(velocity)
        cells = ["%.0f" % velocity]
        cells += [fmt(depth_of(r), 1e3) for r in results]
        cells += [fmt(lower, 1e3), fmt(upper, 1e3)]
        cells += [fmt(depth_of(r) / lower if depth_of(r) is not None else None, 1.0, 2) for r in results]
        cells += [fmt(r.get("wall_time") if r else None, 1.0, 1) for r in results]
        cells += [status_cell(r) for r in results]
        cells += [fmt(r.get("max_energy_error") if r else None, 100.0, 2) + ("%" if r and "max_energy_error" in r else "")
                  for r in results]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def detail_table(run_list):
    header = ("| mode | V (m/s) | h (mm) | status | final depth (mm) | max depth (mm) | residual v (m/s) | "
              "end time (µs) | wall (s) | cycles | element cycles | particle steps | grind elem (µs) | "
              "grind part (µs) | SPH neighbours (s) | SPH forces (s) | max particles | eroded (damage/distortion) | "
              "lost mass | mass balance | max abs energy error |")
    lines = [header, "|---|---:|---:|---|" + "---:|" * 16]
    for run in run_list:
        r = run.result or {}
        eroded = "—"
        if "eroded_by_damage" in r:
            eroded = "%d / %d" % (r["eroded_by_damage"], r.get("eroded_by_distortion", 0))
        cells = [run.mode, "%.0f" % run.velocity, fmt(run.element_size, 1e3, 3), status_cell(r or None),
                 fmt(r.get("penetration_depth"), 1e3), fmt(r.get("max_penetration_depth"), 1e3),
                 fmt(r.get("residual_velocity"), 1.0, 1), fmt(r.get("end_time"), 1e6, 1),
                 fmt(r.get("wall_time"), 1.0, 1), fmt(r.get("cycles"), 1.0, 0), "%.3g" % r["element_cycles"]
                 if "element_cycles" in r else "—", "%.3g" % r["particle_steps"] if "particle_steps" in r else "—",
                 fmt(r.get("grind_time_element"), 1.0, 3), fmt(r.get("grind_time_particle"), 1.0, 3),
                 fmt(r.get("time_sph_neighbours"), 1.0, 2), fmt(r.get("time_sph_forces"), 1.0, 2),
                 fmt(r.get("max_active_particles"), 1.0, 0), eroded,
                 fmt(r.get("lost_mass_fraction"), 100.0, 3) + ("%" if "lost_mass_fraction" in r else ""),
                 "%.1e" % r["mass_balance_error"] if "mass_balance_error" in r else "—",
                 fmt(r.get("max_energy_error"), 100.0, 2) + ("%" if "max_energy_error" in r else "")]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def convergence_table(run_list):
    lines = ["| mode | h (mm) | elements | max depth (mm) | final depth (mm) | change vs previous h | wall (s) | "
             "cycles | element cycles | grind elem (µs) | end | max abs energy error |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"]
    previous = {}
    for run in run_list:
        r = run.result or {}
        depth = depth_of(r)
        change = "—"
        if depth is not None and previous.get(run.mode):
            change = "%+.1f%%" % (100.0 * (depth / previous[run.mode] - 1.0))
        if depth is not None:
            previous[run.mode] = depth
        lines.append("| " + " | ".join([
            run.mode, fmt(run.element_size, 1e3, 3), fmt(r.get("elements"), 1.0, 0), fmt(depth, 1e3),
            fmt(r.get("penetration_depth"), 1e3), change, fmt(r.get("wall_time"), 1.0, 1),
            fmt(r.get("cycles"), 1.0, 0), "%.3g" % r["element_cycles"] if "element_cycles" in r else "—",
            fmt(r.get("grind_time_element"), 1.0, 3), status_cell(r or None),
            fmt(r.get("max_energy_error"), 100.0, 2) + ("%" if "max_energy_error" in r else "")]) + " |")
    return "\n".join(lines)


# ----------------------------------------------------------------------------- plots

def plot_all(out_dir, runs, args):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    made = []
    h = args.element_size

    # depth against velocity, with Forrestal
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    v_curve = np.linspace(min(args.velocity_list + [300.0]), max(args.velocity_list + [1400.0]), 200)
    plot_forrestal_band(ax, v_curve)
    for mode in args.mode_list:
        points = [(v, depth_of(runs[(mode, v, h)].result)) for v in args.velocity_list
                  if (mode, v, h) in runs and runs[(mode, v, h)].result]
        points = [(v, d) for v, d in points if d is not None]
        if points:
            v, d = zip(*points)
            ax.plot(v, 1e3 * np.array(d), "o-", color=MODE_COLOURS[mode], label=MODES[mode])
        mark_failed(ax, runs, mode, args.velocity_list, h, lambda r: depth_of(r), 1e3)
    ax.set_xlabel("impact velocity (m/s)")
    ax.set_ylabel("max penetration depth (mm)")
    ax.set_title("Depth of penetration, h = %g mm" % (1e3 * h))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    made.append(save(fig, out_dir, "depth_vs_velocity.png"))

    # wall time against velocity
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for mode in args.mode_list:
        points = [(v, runs[(mode, v, h)].result.get("wall_time")) for v in args.velocity_list
                  if (mode, v, h) in runs and runs[(mode, v, h)].result]
        points = [(v, w) for v, w in points if w is not None]
        if points:
            v, w = zip(*points)
            ax.semilogy(v, w, "o-", color=MODE_COLOURS[mode], label=MODES[mode])
        mark_failed(ax, runs, mode, args.velocity_list, h, lambda r: r.get("wall_time"), 1.0)
    ax.set_xlabel("impact velocity (m/s)")
    ax.set_ylabel("wall time (s), %d thread(s)" % args.threads)
    ax.set_title("Cost of a run, h = %g mm" % (1e3 * h))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    made.append(save(fig, out_dir, "wall_time_vs_velocity.png"))

    # active particles against time (the paper's Figure 17) and mass histories
    v0 = args.history_velocity
    sph = runs.get(("sph", v0, h))
    if sph and sph.result and sph.result.get("history", {}).get("time") is not None:
        history = sph.result["history"]
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        ax.plot(1e6 * history["time"], history["active_particles"], color=MODE_COLOURS["sph"])
        ax.set_xlabel("time (µs)")
        ax.set_ylabel("active SPH particles (whole model)")
        ax.set_title("Active particles, EROSION_TO_SPH, %g m/s, h = %g mm" % (v0, 1e3 * h))
        ax.grid(True, alpha=0.3)
        made.append(save(fig, out_dir, "active_particles_v%04d.png" % int(v0)))

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    any_mass = False
    for mode in args.mode_list:
        run = runs.get((mode, v0, h))
        history = run.result.get("history", {}) if run and run.result else {}
        if "target_mass" not in history or not history["target_mass"].size:
            continue
        any_mass = True
        t = 1e6 * history["time"]
        initial = history["target_mass"][0] + history["sph_mass"][0] + history["lost_mass"][0]
        colour = MODE_COLOURS[mode]
        axes[0].plot(t, 1e3 * (initial - history["target_mass"]), "-", color=colour,
                     label="%s: left the elements" % mode)
        axes[1].plot(t, 1e3 * history["lost_mass"], "-", color=colour, label="%s: lost" % mode)
        if mode == "sph":
            axes[1].plot(t, 1e3 * history["sph_mass"], "--", color=colour, label="sph: in particles")
        balance = history["target_mass"] + history["sph_mass"] + history["lost_mass"] - initial
        axes[1].plot(t, 1e3 * balance, ":", color=colour, label="%s: elements + particles + lost - initial" % mode)
    if any_mass:
        axes[0].set_xlabel("time (µs)")
        axes[0].set_ylabel("mass no longer in target elements (g, whole model)")
        axes[0].grid(True, alpha=0.3)
        axes[0].legend(fontsize=8)
        axes[1].set_xlabel("time (µs)")
        axes[1].set_ylabel("mass (g, whole model)")
        axes[1].grid(True, alpha=0.3)
        axes[1].legend(fontsize=8)
        fig.suptitle("Target mass histories, %g m/s, h = %g mm" % (v0, 1e3 * h))
        made.append(save(fig, out_dir, "mass_history_v%04d.png" % int(v0)))
    else:
        plt.close(fig)

    # convergence
    if args.convergence is not None:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
        plotted = False
        for mode in args.convergence_mode_list:
            points = []
            for size in args.size_list:
                run = runs.get((mode, args.convergence, size))
                if run and run.result and depth_of(run.result) is not None:
                    points.append((size, depth_of(run.result), run.result.get("wall_time")))
            if points:
                plotted = True
                s, d, w = zip(*points)
                axes[0].plot(1e3 * np.array(s), 1e3 * np.array(d), "o-", color=MODE_COLOURS[mode], label=MODES[mode])
                axes[1].loglog(1e3 * np.array(s), w, "o-", color=MODE_COLOURS[mode], label=MODES[mode])
        if plotted:
            lower, upper = forrestal.band(args.convergence)
            axes[0].axhspan(1e3 * lower, 1e3 * upper, color="0.85", label="Forrestal band")
            axes[0].set_xlabel("element size h (mm)")
            axes[0].set_ylabel("max penetration depth (mm)")
            axes[0].invert_xaxis()
            axes[0].grid(True, alpha=0.3)
            axes[0].legend(fontsize=8)
            axes[1].set_xlabel("element size h (mm)")
            axes[1].set_ylabel("wall time (s)")
            axes[1].invert_xaxis()
            axes[1].grid(True, which="both", alpha=0.3)
            fig.suptitle("Mesh convergence at %g m/s" % args.convergence)
            made.append(save(fig, out_dir, "convergence_v%04d.png" % int(args.convergence)))
        else:
            plt.close(fig)
    return made


def plot_forrestal_band(ax, velocities):
    """The DESIGN §8.1 band (shaded, edges solid) and its four readings (thin lines)."""
    edges = np.array([forrestal.band(v) for v in velocities])
    ax.fill_between(velocities, 1e3 * edges[:, 0], 1e3 * edges[:, 1], color="0.9", zorder=0)
    ax.plot(velocities, 1e3 * edges[:, 0], "k-", lw=1.2, label="Forrestal 1994 band (0.9 lowest, 1.1 highest)")
    ax.plot(velocities, 1e3 * edges[:, 1], "k-", lw=1.2)
    styles = {"A": ":", "B": "--", "C": "-.", "D": (0, (6, 2, 1, 2, 1, 2))}
    for reading in forrestal.READINGS:
        z_crater, z_energy = forrestal.crater_depths(reading)
        ax.plot(velocities, [1e3 * forrestal.penetration_depth(v, reading=reading) for v in velocities],
                color="0.4", ls=styles[reading], lw=0.9,
                label="reading %s (z_c = %.3g d, z_c' = %.3g d)" % (
                    reading, z_crater / (2.0 * forrestal.DEFAULT_RADIUS), z_energy / (2.0 * forrestal.DEFAULT_RADIUS)))


def mark_failed(ax, runs, mode, velocities, element_size, value_of, scale):
    """Circle-and-cross the runs that did not complete, so a failed run is not read as a result."""
    points = []
    for v in velocities:
        run = runs.get((mode, v, element_size))
        if run and run.result and run.result["status"] != "completed" and value_of(run.result) is not None:
            points.append((v, scale * value_of(run.result)))
    if points:
        v, y = zip(*points)
        ax.plot(v, y, "x", color="k", markersize=10, label="%s: run failed (last state)" % mode)


def save(fig, out_dir, name):
    import matplotlib.pyplot as plt
    path = os.path.join(out_dir, name)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


# ----------------------------------------------------------------------------- main

def planned_runs(args):
    order = []
    if args.convergence is not None:
        for mode in args.convergence_mode_list:
            for size in args.size_list:
                order.append((mode, args.convergence, size))
    for velocity in args.velocity_list:
        for mode in args.mode_list:
            order.append((mode, velocity, args.element_size))
    unique = []
    for key in order:
        if key not in unique:
            unique.append(key)
    return unique


def main(argv=None):
    args = parse_arguments(argv if argv is not None else sys.argv[1:])
    os.makedirs(os.path.join(args.out_dir, "runs"), exist_ok=True)
    runs = {}
    for mode, velocity, size in planned_runs(args):
        runs[(mode, velocity, size)] = Run(args.out_dir, mode, velocity, size, args.end_time, args.threads)

    stopped_at_deadline = []
    if not args.report_only:
        for run in runs.values():
            if not os.path.exists(run.result_path) and past_deadline(args.no_launch_after):
                stopped_at_deadline.append(run)
                continue
            outcome = run.execute(args.crater, args.threads, args.run_timeout)
            print("%s  %-6s V=%6.0f h=%.2e  %s" % (utc_now(), run.mode, run.velocity, run.element_size, outcome),
                  flush=True)

    for run in runs.values():
        run.load()
    plots = plot_all(args.out_dir, runs, args)
    write_report(args, runs, plots, stopped_at_deadline)
    print("wrote %s" % os.path.join(args.out_dir, "results.md"))
    return 0


def write_report(args, runs, plots, stopped_at_deadline):
    h = args.element_size
    lines = ["# Penetration campaign", "",
             "Generated %s by `tests/benchmark/penetration_campaign.py`." % utc_now(), "",
             "Command: `/usr/bin/python3 tests/benchmark/penetration_campaign.py %s`" % " ".join(sys.argv[1:]), "",
             "Depth is `/summary/max_penetration_depth` (the deepest nose position; the final depth is in the "
             "detail table). Forrestal band (DESIGN §8.1): `tests/benchmark/forrestal.py`, four readings of the "
             "crater region, flat nose N = 1, from 0.9 x the lowest to 1.1 x the highest reading; "
             "\"/ lower\" is the depth over the band's lower edge. "
             "Wall time is `/summary/wall_time` on %d thread(s)." % args.threads, ""]
    if args.convergence is not None:
        series = [runs[(m, args.convergence, s)] for m in args.convergence_mode_list for s in args.size_list]
        lower, upper = forrestal.band(args.convergence)
        lines += ["## Mesh convergence at %g m/s (Forrestal band: %.2f–%.2f mm)" % (
            args.convergence, 1e3 * lower, 1e3 * upper), "",
            convergence_table(series), ""]
    lines += ["## Sweep, h = %g mm" % (1e3 * h), "",
              sweep_table(runs, args.mode_list, args.velocity_list, h), ""]
    lines += ["## Every run", "", detail_table(list(runs.values())), ""]
    if stopped_at_deadline:
        lines += ["Not launched (past --no-launch-after %s): %s" % (
            args.no_launch_after, ", ".join("%s/%g/%g" % r.key for r in stopped_at_deadline)), ""]
    lines += ["## Plots", ""] + ["- `%s`" % p for p in plots] + [""]
    with open(os.path.join(args.out_dir, "results.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    sys.exit(main())
