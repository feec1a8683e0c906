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


def report(default_out, stage, label, doc=__doc__):
    """Writes the table of a one-axis study (the axis `label` names each variant); `doc` is
    the calling script's docstring, for its --help."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", default=default_out)
    args = ap.parse_args()
    rows = stage1.read_sweep(args.sweep_dir, args.out)
    header = ["index", label, "status"] + stage1.METRIC_COLUMNS
    table, series = [], {}
    for r in rows:
        name = r.get(label + "_axis", r.get(label, "")).strip("'\"")
        out = {"index": r["index"], label: name, "status": r["status"]}
        if r["status"] == "finished":
            folder = os.path.join(args.sweep_dir, "variants", r["variant"])
            out.update(stage1.metrics(folder))
            series[name] = folder
        table.append(out)
    stage1.write_tables(args.out, stage, header, table)
    stage1.write_series(args.out, series)


def main():
    report("docs/fidelity/switches", "stage2", "switch")


if __name__ == "__main__":
    main()
