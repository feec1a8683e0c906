#!/usr/bin/python3
"""The R_out study's stage 3 table (cases/studies/rout_combinations.toml, docs/fidelity.md).

    scripts/rout_combinations_report.py SWEEP_DIR [--out DIR]

writes into DIR (default docs/fidelity/combinations) results.csv (the sweep's table as it is),
stage3.csv, table.md and rout_t.csv: per variant its name and the metrics of
scripts/rout_sensitivity_report.py. Works on a partial sweep.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rout_switches_report  # noqa: E402

if __name__ == "__main__":
    rout_switches_report.report("docs/fidelity/combinations", "stage3", "variant", __doc__)
