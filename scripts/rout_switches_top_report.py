#!/usr/bin/python3
"""The R_out study's stage 2 on the top face (cases/studies/rout_switches_top.toml, docs/fidelity.md).

    scripts/rout_switches_top_report.py SWEEP_DIR [--out DIR]

writes into DIR (default docs/fidelity/switches_top) results.csv (the sweep's table as it is),
stage2_top.csv, table.md and rout_t.csv: per variant its switch and the metrics of
scripts/rout_sensitivity_report.py. Works on a partial sweep.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rout_switches_report  # noqa: E402

if __name__ == "__main__":
    rout_switches_report.report("docs/fidelity/switches_top", "stage2_top", "switch", __doc__)
