#!/usr/bin/python3
"""The R_out study's stage 2 table (cases/studies/rout_switches.toml, docs/fidelity.md).

    scripts/rout_switches_report.py SWEEP_DIR [--out DIR]

writes into DIR (default docs/fidelity/switches) results.csv (the sweep's table as it is),
stage2.csv and table.md: per variant its switch (the one thing it changes against the base)
and the metrics of scripts/rout_sensitivity_report.py. Works on a partial sweep.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rout_sensitivity_report as stage1  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", default="docs/fidelity/switches")
    args = ap.parse_args()
    rows = stage1.read_sweep(args.sweep_dir, args.out)
    header = ["index", "switch", "status"] + stage1.METRIC_COLUMNS
    table = []
    for r in rows:
        out = {"index": r["index"], "switch": r.get("switch", "").strip("'\""),
               "status": r["status"]}
        if r["status"] == "finished":
            out.update(stage1.metrics(os.path.join(args.sweep_dir, "variants", r["variant"])))
        table.append(out)
    stage1.write_tables(args.out, "stage2", header, table)


if __name__ == "__main__":
    main()
