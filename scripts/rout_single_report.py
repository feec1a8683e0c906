#!/usr/bin/python3
"""The R_out study's single runs (docs/fidelity.md, stage 4): the metrics of run folders.

    scripts/rout_single_report.py NAME=RUN_DIR [NAME=RUN_DIR ...] --out DIR

writes DIR/single_runs.csv, one row per run (its name and the metric columns of
scripts/rout_sensitivity_report.py), and DIR/rout_t.csv, their R_out(t); a folder that is not a
finished run (no summary.json) is left out with a warning.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rout_sensitivity_report as stage1  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="NAME=RUN_DIR")
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    header = ["run"] + stage1.METRIC_COLUMNS
    os.makedirs(args.out, exist_ok=True)
    series = {}
    with open(os.path.join(args.out, "single_runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        for item in args.runs:
            name, _, folder = item.partition("=")
            if not os.path.exists(os.path.join(folder, "summary.json")):
                print(f"rout_single_report.py: {folder} is not a finished run", file=sys.stderr)
                continue
            row = {"run": name}
            row.update(stage1.metrics(folder))
            w.writerow({k: row.get(k, "") for k in header})
            series[name] = folder
    stage1.write_series(args.out, series)


if __name__ == "__main__":
    main()
