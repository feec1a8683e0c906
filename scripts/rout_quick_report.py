#!/usr/bin/python3
"""The R_out study's quick subset table (cases/studies/rout_quick.toml, docs/fidelity.md).

    scripts/rout_quick_report.py SWEEP_DIR [--out DIR]

writes into DIR (default docs/fidelity/quick) results.csv (the sweep's table as it is),
quick.csv, table.md and rout_t.csv: per variant its name and the metrics of
scripts/rout_sensitivity_report.py. Works on a partial sweep.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rout_switches_report  # noqa: E402

if __name__ == "__main__":
    rout_switches_report.report("docs/fidelity/quick", "quick", "name", __doc__)
