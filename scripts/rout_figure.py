#!/usr/bin/python3
"""R_out(t) of every variant of the R_out study (docs/fidelity.md), the paper's plateaus marked.

    scripts/rout_figure.py [--docs docs/fidelity]

writes DOCS/rout_t.png and DOCS/fig6_both_cases.png. The first reads the rout_t.csv that each
stage's report writes (stage 1 in DOCS, stage 2 in DOCS/switches and DOCS/switches_top, stage
3 in DOCS/combinations, the single runs in DOCS/single; a stage not yet run is left out) and
draws one panel per stage. Variants whose R_out stays 0 share one grey line (their names are in the
stage's table.md), so that the legend lists those that move. The second is the paper's
Fig. 6 for both cases: the shipped reading (single runs to 1 s, two-way, outlets on the top
face) and the one reading that empties the box (stage 3, outlets low on the end walls, one-way,
to 2 s).
Needs Debian's Python with matplotlib.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from make_figures import PAPER_PLATEAUS, plt  # noqa: E402

STAGES = [("", "Stage 1: the readings of the case"),
          ("switches", "Stage 2: one switch at a time (low outlets)"),
          ("switches_top", "Stage 2 on the top-face outlets"),
          ("combinations", "Stage 3: Eq. 5 as printed, top face, combinations"),
          ("single", "Single runs: cells, parcels, the shipped reading to 1 s")]


def read_series(path):
    """{variant: ([t], [R_out %])} in file order."""
    series = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            t, r = series.setdefault(row["variant"], ([], []))
            t.append(float(row["t"]))
            r.append(float(row["R_out"]))
    return series


def axes_of_runout(ax, t_end, title):
    """The paper's plateaus, the axes from 0 to t_end and 0 to 100 %, the title and a grid."""
    for label, value, dashes in PAPER_PLATEAUS:
        ax.axhline(value, color="k", lw=0.8, linestyle=dashes, label=label)
    ax.set_xlim(0.0, t_end)
    ax.set_ylim(-2.0, 100.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("R_out [%]")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)


# (stage folder, variant label, legend, colour, line style) of fig6_both_cases.png
FIG6_LINES = [
    ("single", "shipped_case2_1s", "Case 2, shipped reading", "C0", "-"),
    ("single", "shipped_case1_1s", "Case 1, shipped reading", "C3", "-"),
    ("combinations", "low_one_way_2s", "Case 2, low outlets, one-way", "C0", "--"),
    ("combinations", "low_one_way_case1_2s", "Case 1, low outlets, one-way", "C3", "--"),
]


def fig6_both_cases(docs, out):
    """R_out(t) of both cases for the shipped reading and the one that empties the box."""
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    cache, t_end = {}, 0.3
    for sub, label, legend, colour, style in FIG6_LINES:
        path = os.path.join(docs, sub, "rout_t.csv")
        if not os.path.exists(path):
            continue
        series = cache.setdefault(path, read_series(path))
        if label in series:
            t, r = series[label]
            ax.plot(t, r, color=colour, linestyle=style, lw=1.6, label=legend)
            t_end = max(t_end, t[-1])
    axes_of_runout(ax, t_end, "Run-out rate, both cases (paper Fig. 6): the shipped reading and "
                   "the\none reading of the study that empties the box (not physical: one-way)")
    ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", default="docs/fidelity")
    args = ap.parse_args()
    out = os.path.join(args.docs, "rout_t.png")
    panels = [(os.path.join(args.docs, sub, "rout_t.csv"), title) for sub, title in STAGES]
    panels = [(p, title) for p, title in panels if os.path.exists(p)]
    fig, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 6.5), squeeze=False)
    for ax, (path, title) in zip(axes[0], panels):
        series = read_series(path)
        flat = [v for v, (_, r) in series.items() if max(r, default=0.0) <= 0.0]
        t_end = max((t[-1] for t, _ in series.values() if t), default=0.3)
        for v, (t, r) in series.items():
            if v not in flat:
                ax.plot(t, r, label=v, lw=1.4)
        if flat:
            other = "the other " if len(flat) < len(series) else "all "
            ax.plot([0.0, t_end], [0.0, 0.0], color="0.6", lw=2.5,
                    label=f"{other}{len(flat)} variants: 0 %")
        axes_of_runout(ax, t_end, title)
        ax.legend(fontsize=6.5, loc="upper left", bbox_to_anchor=(0.0, -0.14), ncol=1,
                  frameon=False)
    fig.suptitle("Run-out rate R_out(t) of the study's variants (paper Eq. 8; the paper's "
                 "plateaus a reference, not a target)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)
    fig6_both_cases(args.docs, os.path.join(args.docs, "fig6_both_cases.png"))


if __name__ == "__main__":
    main()
