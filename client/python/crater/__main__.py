"""python3 -m crater plot R.h5 -o F.png | summary R.h5 [--json] | campaign report DIR"""
from __future__ import annotations

import argparse
import json
import sys


def _grams(kilograms: float) -> str:
    text = f"{kilograms * 1e3:.4f}"
    return "0.0000" if text == "-0.0000" else text  # round-off below a tenth of a milligram


def _summary_text(result) -> str:
    summary, history = result.summary, result.history
    lines = [f"result      {result.path}", f"status      {result.status or '?'}"
             + (f" ({result.message})" if result.message else "")]
    if "end_reason" in summary:
        lines.append(f"end reason  {summary['end_reason']}")
    rigid_wall = "rigid_wall" in result.spec or "rigidWall" in result.spec
    label = "shortening " if rigid_wall else "depth      "
    if "penetration_depth" in summary:
        lines.append(f"{label} {summary['penetration_depth'] * 1e3:.3f} mm"
                     + (f" (max {summary['max_penetration_depth'] * 1e3:.3f} mm)"
                        if "max_penetration_depth" in summary else ""))
    if "residual_velocity" in summary:
        lines.append(f"residual v  {summary['residual_velocity']:.2f} m/s")
    balance = result.mass_balance()
    if balance:
        parts = ", ".join(
            f"{name[6:]} {_grams(balance[name])} g"
            for name in ("final_target_mass", "final_sph_mass", "final_lost_mass") if name in balance)
        lines.append(f"mass        initial {_grams(balance['initial'])} g -> {parts}"
                     f" (total change {balance['relative_change']:+.2e}, kept {balance['kept_fraction']:.6f})")
    if "energy_error" in history and len(history["energy_error"]):
        lines.append(f"energy err  {history['energy_error'][-1]:+.3e} (final)")
    if "wall_time" in summary:
        cycles = summary.get("cycles")
        lines.append(f"wall time   {summary['wall_time']:.3f} s"
                     + (f", {int(cycles)} cycles" if cycles is not None else "")
                     + (f", {int(summary['threads'])} threads" if "threads" in summary else ""))
    lines.append(f"samples     {len(history.get('time', []))}")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python3 -m crater", description=__doc__)
    verbs = parser.add_subparsers(dest="verb", required=True)
    plot = verbs.add_parser("plot", help="velocity, depth, masses and particles against time")
    plot.add_argument("result", help="HDF5 result file")
    plot.add_argument("-o", "--output", required=True, help="image file (PNG, PDF, SVG)")
    plot.add_argument("--title")
    plot.add_argument("--budget", action="store_true",
                      help="the resistance budget instead: force on the projectile by source, target work by mechanism")
    summary = verbs.add_parser("summary", help="the summary of a result file")
    summary.add_argument("result")
    summary.add_argument("--json", action="store_true", help="machine-readable")
    campaign = verbs.add_parser("campaign", help="a campaign directory of `crater campaign run`")
    campaign_verbs = campaign.add_subparsers(dest="campaign_verb", required=True)
    campaign_report = campaign_verbs.add_parser("report", help="DIR/report.md and the depth plot with the band")
    campaign_report.add_argument("dir")
    campaign_report.add_argument("-o", "--output-dir", help="where to write (default DIR)")
    args = parser.parse_args(argv)

    if args.verb == "campaign":
        from .campaign import report

        try:
            for path in report(args.dir, args.output_dir):
                print(path)
        except (OSError, KeyError, ValueError) as error:
            print(f"crater: cannot report on {args.dir}: {error}", file=sys.stderr)
            return 1
        return 0

    from . import results

    try:
        result = results.load(args.result)
    except (OSError, KeyError) as error:
        print(f"crater: cannot read {args.result}: {error}", file=sys.stderr)
        return 1
    if args.verb == "plot":
        from .plot import plot as draw, plot_budget

        try:
            (plot_budget if args.budget else draw)(result, args.output, title=args.title)
        except KeyError as error:
            print(f"crater: {args.result} has no history {error}", file=sys.stderr)
            return 1
        print(args.output)
        if args.budget:
            from .plot import budget_table

            for label, share in budget_table(result):
                print(f"  {label:45s} {share:7.3f}")
        return 0
    if args.json:
        json.dump({"summary": result.summary, "status": result.status, "message": result.message,
                   "mass_balance": result.mass_balance(), "samples": len(result.history.get("time", []))},
                  sys.stdout, indent=2, default=str)
        print()
    else:
        print(_summary_text(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
