"""Campaigns from Python (DESIGN §6, Campaigns).

    study = {"name": "sweep", "base": {"penetration": {}},
             "sweep": {"penetration.impactVelocity": [300, 500, 1000]}}
    run = crater.Campaign(study, "out/sweep", servers=["127.0.0.1:50051"])
    run.run()                      # the exit code of `crater campaign run`
    table = crater.results.load_campaign("out/sweep")   # a pandas.DataFrame

`Campaign` drives the `crater campaign` verbs, so a study behaves the same and leaves the same
directory whether it is started from Python or from a shell: one engine, not two. The tables and
plots of `report` are drawn here from the directory alone.
"""
from __future__ import annotations

import json
import os
import subprocess
import tempfile
from pathlib import Path

from . import forrestal

POINT_DONE = ("POINT_SUCCEEDED", "POINT_FAILED")


class Campaign:
    def __init__(self, study, out_dir, *, servers=(), backend="daemon", retries=None, max_in_flight=None,
                 reattach_timeout=None, threads=None, crater=None, token_file=None):
        """`study`: a dict in the study-file form, or the path of a study file."""
        self.out_dir = Path(out_dir)
        self.study = study
        self.servers = list(servers)
        self.backend = backend
        self.options = {"--retries": retries, "--max-in-flight": max_in_flight,
                        "--reattach-timeout": reattach_timeout, "--threads": threads}
        self.token_file = token_file
        if crater is None:
            from .daemon import find_binary

            crater = find_binary("crater")
        self.crater = crater

    def _study_path(self, scratch):
        if isinstance(self.study, (str, os.PathLike)):
            return os.fspath(self.study)
        path = os.path.join(scratch, "study.json")
        with open(path, "w") as file:
            json.dump(self.study, file)
        return path

    def _command(self, study_path, *extra):
        command = [self.crater]
        if self.token_file:
            command += ["--token-file", os.fspath(self.token_file)]
        command += ["campaign", "run", study_path, "--out", os.fspath(self.out_dir), "--backend", self.backend]
        for server in self.servers:
            command += ["--server", server]
        for flag, value in self.options.items():
            if value is not None:
                command += [flag, str(value)]
        return command + list(extra)

    def run(self, *, quiet=False) -> int:
        """Runs (or resumes) every point; returns `crater campaign run`'s exit code:
        0 all succeeded, 2 a point refused, 3 a point failed, 4 points unfinished."""
        with tempfile.TemporaryDirectory() as scratch:
            output = subprocess.DEVNULL if quiet else None
            return subprocess.run(self._command(self._study_path(scratch)), stdout=output).returncode

    def points(self):
        """The study's points without running anything: [{"point": "p000", "params": {...}}, ...].
        Raises ValueError with the CLI's message if a point is refused."""
        with tempfile.TemporaryDirectory() as scratch:
            command = self._command(self._study_path(scratch), "--dry-run")
            command.insert(1, "--json")
            done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            raise ValueError(done.stderr.strip())
        return [json.loads(line) for line in done.stdout.splitlines() if line.strip()]

    def status(self) -> dict:
        """DIR/campaign.json as a dict."""
        return read_record(self.out_dir)

    def results(self):
        return load_campaign(self.out_dir)


def read_record(out_dir) -> dict:
    with open(Path(out_dir) / "campaign.json") as file:
        return json.load(file)


def _forrestal_columns(result_path):
    """Forrestal's four readings and the band for a penetration point's result, in m."""
    from . import results

    result = results.load(result_path)
    parameters = forrestal.parameters_of_spec(result.spec, mass=result.summary.get("projectile_mass"))
    if parameters is None:
        return {}
    velocity = result.spec["penetration"]["impact_velocity"]
    row = {f"forrestal_{reading}": depth for reading, depth in forrestal.readings(velocity, **parameters).items()}
    lower, upper = forrestal.band(velocity, **parameters)
    row.update(band_lower=lower, band_upper=upper)
    depth = result.summary.get("max_penetration_depth")
    if depth is not None:
        row["depth_over_band_lower"] = depth / lower
        row["in_band"] = bool(lower <= depth <= upper)
    return row


def load_campaign(out_dir):
    """One row per point of a campaign directory (pandas.DataFrame): the point's parameters, every
    /summary figure of its result (DIR/results.csv) and, for penetration points, Forrestal's four
    readings, the band of DESIGN §8.1 and the depth over its lower edge."""
    import pandas

    out_dir = Path(out_dir)
    table = pandas.read_csv(out_dir / "results.csv", keep_default_na=True)
    record = {point["name"]: point for point in read_record(out_dir)["points"]}
    extra = []
    for name in table["point"]:
        point = record.get(name, {})
        row = {"attempts": point.get("attempts", 0), "server": point.get("server", ""),
               "job_id": point.get("jobId", "")}
        if point.get("state") == "POINT_SUCCEEDED" and point.get("result"):
            row.update(_forrestal_columns(out_dir / point["result"]))
        extra.append(row)
    return table.join(pandas.DataFrame(extra, index=table.index))


def report(out_dir, output_dir=None) -> list:
    """Tables and plots of a campaign directory: DIR/report.md and, for penetration studies, the
    depth against velocity per erosion mode with the Forrestal band (DIR/depth.png). Returns the
    files written."""
    out_dir = Path(out_dir)
    output_dir = Path(output_dir or out_dir)
    output_dir.mkdir(parents=True, exist_ok=True)
    table = load_campaign(out_dir)
    record = read_record(out_dir)
    params = sorted({path for point in record["points"] for path in point.get("params", {})})
    columns = ["point", "state", *params]
    figures = [c for c in ("max_penetration_depth", "residual_velocity", "wall_time", "cycles",
                           "band_lower", "band_upper", "depth_over_band_lower", "end_reason") if c in table]
    lines = [f"# Campaign {record['name']}", "",
             "| " + " | ".join(columns + figures) + " |", "|" + "---|" * len(columns + figures)]
    for _, row in table.iterrows():
        cells = [str(row[c]) for c in columns]
        for c in figures:
            value = row[c]
            if c in ("max_penetration_depth", "band_lower", "band_upper") and value == value:
                cells.append(f"{1e3 * value:.2f} mm")
            elif isinstance(value, float):
                cells.append("" if value != value else f"{value:.3g}")
            else:
                cells.append(str(value))
        lines.append("| " + " | ".join(cells) + " |")
    written = []
    if "band_lower" in table and table["band_lower"].notna().any():
        written.append(depth_plot(table, output_dir / "depth.png"))
        lines += ["", f"![depth against velocity]({written[-1].name})"]
    markdown = output_dir / "report.md"
    markdown.write_text("\n".join(lines) + "\n")
    return [markdown, *written]


def depth_plot(table, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    velocity_column = next(c for c in table.columns if c.endswith("impactVelocity"))
    erosion_column = next((c for c in table.columns if c.endswith(".erosion")), None)
    done = table[table["band_lower"].notna()].sort_values(velocity_column)
    figure, axes = plt.subplots(figsize=(7, 4.5))
    axes.fill_between(done[velocity_column], 1e3 * done["band_lower"], 1e3 * done["band_upper"],
                      color="tab:blue", alpha=0.15, label="Forrestal band (DESIGN §8.1)")
    groups = done.groupby(erosion_column) if erosion_column else [("", done)]
    for mode, rows in groups:
        axes.plot(rows[velocity_column], 1e3 * rows["max_penetration_depth"], "o-", label=str(mode) or "depth")
    axes.set_xlabel("impact velocity (m/s)")
    axes.set_ylabel("depth of penetration (mm)")
    axes.legend()
    axes.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return Path(path)
