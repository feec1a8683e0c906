#!/usr/bin/python3
"""Figures and a one-page report from pollen run folders (docs/figures.md).

    scripts/make_figures.py RUN_DIR [RUN_DIR2 ...] --out FIG_DIR

Reads runout.csv, summary.json, case_resolved.toml and, where present, run.h5 (layout in
docs/output.md) of every run folder and writes PNG figures and FIG_DIR/report.md:

  runout.png                          R_out(t) of every run (paper Fig. 6)
  concentration_xz_<run>_<t>.png      solid fraction, XZ plane y = 0.04 m (paper Table 2)
  concentration_yz_<run>_<t>.png      solid fraction, YZ plane x = 0.128 m (paper Table 3)
  velocity_xz_<run>_<t>.png           gas and particle velocity vectors, XZ (paper Figs. 3, 4)
  absorbance_<run>_<t>.png            8 + 8 laser beams beside the YZ map (paper Table 3)
  piv_<run>_<t>.png                   synthetic PIV at the PIV times (paper Fig. 5)
  series_<run>.png                    kinetic energy, contacts, max overlap / d against t

<t> is the snapshot time in seconds with three decimals (0.037, 0.100, ...).
Needs Debian's Python (/usr/bin/python3) with numpy, matplotlib and h5py.
Exit codes: 0 done, 2 a run folder is missing or is not a run folder.
"""
import argparse
import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import colors  # noqa: E402

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

try:
    import h5py
except ImportError:
    h5py = None

DPI = 110
# The paper's plateaus of R_out (Sec. 4, Fig. 6): a reference, not a target.
PAPER_PLATEAUS = [
    ("paper plateau, Case 2 (93 %)", 93.0, (0, (6, 3))),
    ("paper plateau, Case 1 (91 %)", 91.0, (0, (2, 2))),
]
# One fixed log scale for every concentration map, so that maps of different runs and times
# can be compared by colour. Bins with solid fraction 0 (no particle) are drawn in grey.
SF_MIN, SF_MAX = 1e-5, 1e-1
EMPTY_COLOUR = "0.85"
GAS_SPEED_MAX = 2.0  # [m/s], the paper's colour scale tops at 2 m/s (mean outlet velocity)
BOX = (0.20, 0.08, 0.08)  # fallback box size [m] when the grid is not in run.h5


def die(message):
    print(f"make_figures: {message}", file=sys.stderr)
    sys.exit(2)


# ---------------------------------------------------------------- reading a run folder

def read_runout(path):
    """runout.csv -> dict column -> numpy array (floats)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        return {}
    header = [h.strip() for h in rows[0]]
    data = {h: [] for h in header}
    for row in rows[1:]:
        if len(row) != len(header):
            continue
        for h, v in zip(header, row):
            try:
                data[h].append(float(v))
            except ValueError:
                data[h].append(math.nan)
    return {h: np.asarray(v, dtype=float) for h, v in data.items()}


def read_description(path):
    if not os.path.isfile(path):
        return None
    text = open(path, encoding="utf-8").read()
    if tomllib is not None:
        try:
            return tomllib.loads(text).get("case", {}).get("description")
        except Exception:
            pass
    # Fallback: the first description = '...' after [case].
    m = re.search(r"^\[case\][^\[]*?^description\s*=\s*['\"](.*?)['\"]\s*$", text,
                  re.MULTILINE | re.DOTALL)
    return m.group(1) if m else None


class Run:
    def __init__(self, folder, name):
        self.folder = folder
        self.name = name
        self.runout = read_runout(os.path.join(folder, "runout.csv"))
        summary_path = os.path.join(folder, "summary.json")
        self.summary = {}
        if os.path.isfile(summary_path):
            try:
                with open(summary_path) as f:
                    self.summary = json.load(f)
            except (OSError, ValueError) as e:
                print(f"make_figures: {summary_path}: {e}; summary left out", file=sys.stderr)
        self.description = (read_description(os.path.join(folder, "case_resolved.toml"))
                            or name)
        self.h5_path = os.path.join(folder, "run.h5")
        self.has_h5 = os.path.isfile(self.h5_path)


def snapshot_indices(h5, group):
    if group not in h5:
        return []
    return sorted(k for k in h5[group].keys() if re.fullmatch(r"\d{5}", k))


def snapshot_time(group):
    if "time" in group.attrs:
        return float(np.asarray(group.attrs["time"]).ravel()[0])
    for child in group.values():
        if isinstance(child, h5py.Group) and "time" in child.attrs:
            return float(np.asarray(child.attrs["time"]).ravel()[0])
    return math.nan


def tlabel(t):
    return f"{t:.3f}"


def grid_edges(h5):
    """Cell edges in x, y, z [m] from /gas/grid (nx, ny, nz order): a graded grid's node
    coordinates x, y, z, else origin + i * spacing."""
    try:
        if all(f"gas/grid/{a}" in h5 for a in "xyz"):
            return [np.asarray(h5[f"gas/grid/{a}"][()], dtype=float) for a in "xyz"]
        cells = np.asarray(h5["gas/grid/cells"][()]).astype(int)
        spacing = np.asarray(h5["gas/grid/spacing"][()], dtype=float)
        origin = np.asarray(h5["gas/grid/origin"][()], dtype=float)
        return [origin[a] + spacing[a] * np.arange(cells[a] + 1) for a in range(3)]
    except KeyError:
        return None


def edges_for(h5, shape_hw, axes):
    """Edges for a plane map of shape [n_vertical][n_horizontal] on axes (h_axis, v_axis)."""
    edges = grid_edges(h5)
    out = []
    for n, a in zip((shape_hw[1], shape_hw[0]), axes):
        if edges is not None and len(edges[a]) == n + 1:
            out.append(edges[a])
        else:
            out.append(np.linspace(0.0, BOX[a], n + 1))
    return out


def centres(e):
    return 0.5 * (e[:-1] + e[1:])


# ---------------------------------------------------------------- figures

def save(fig, fig_dir, name):
    fig.savefig(os.path.join(fig_dir, name), dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return name


def fig_runout(runs, fig_dir):
    fig, ax = plt.subplots(figsize=(8, 5))
    t_max = 0.0
    descriptions = [run.description for run in runs]
    for run in runs:
        t, r = run.runout.get("t"), run.runout.get("R_out")
        if t is None or r is None or len(t) == 0:
            continue
        label = run.description
        if descriptions.count(label) > 1:  # the same case twice: tell them apart
            label += f" [{run.name}]"
        ax.plot(t, r, "o-", ms=4, label=label)
        t_max = max(t_max, float(np.nanmax(t)))
    for label, value, dashes in PAPER_PLATEAUS:
        ax.axhline(value, ls=dashes, lw=1.2, color="0.25", label=label)
    ax.set_xlim(0.0, max(t_max, 0.1) * 1.02)
    ax.set_ylim(-2.0, 100.0)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("run-out rate R_out [%]")
    ax.set_title("Run-out rate R_out(t) (paper Eq. 8, Fig. 6)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.15), ncol=1)
    fig.tight_layout()
    return save(fig, fig_dir, "runout.png")


def concentration_axes(ax, sf, he, ve, xlabel, ylabel):
    data = np.ma.masked_less_equal(np.asarray(sf, dtype=float), 0.0)
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad(EMPTY_COLOUR)
    cmap.set_under("black")
    mesh = ax.pcolormesh(he, ve, data, cmap=cmap, shading="flat",
                         norm=colors.LogNorm(vmin=SF_MIN, vmax=SF_MAX))
    ax.set_aspect("equal")
    ax.set_xlim(he[0], he[-1])
    ax.set_ylim(ve[0], ve[-1])
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    return mesh


def plane_title(run, plane, t, sf, count):
    n = int(np.sum(count)) if count is not None else 0
    occupied = int(np.sum(np.asarray(sf) > 0))
    return (f"{run.description}\nsolid fraction, {plane}, t = {t:.3f} s "
            f"({occupied} occupied bins, {n} parcels in the one-cell slab)")


# The two planes of the output (docs/output.md): the axes each spans, its normal and default
# position, the figure's size and title font.
PLANES = {
    "xz": dict(axes=(0, 2), labels=("x [m]", "z [m]"), normal="y", default=0.04,
               figsize=(10, 4.6), colorbar=dict(shrink=0.9), fontsize=10),
    "yz": dict(axes=(1, 2), labels=("y [m]", "z [m]"), normal="x", default=0.128,
               figsize=(6.4, 5.6), colorbar=dict(), fontsize=9),
}


def fig_concentration(run, h5, g, t, fig_dir, plane):
    p = PLANES[plane]
    sf = g["solid_fraction"][()]
    count = g["count"][()] if "count" in g else None
    at = float(g["position"][()][0]) if "position" in g else p["default"]
    he, ve = edges_for(h5, sf.shape, p["axes"])
    fig, ax = plt.subplots(figsize=p["figsize"])
    mesh = concentration_axes(ax, sf, he, ve, *p["labels"])
    fig.colorbar(mesh, ax=ax, extend="both",
                 label="solid volume fraction [1] (log; grey: empty)", **p["colorbar"])
    name = f"{plane.upper()} plane {p['normal']} = {at:.3f} m"
    ax.set_title(plane_title(run, name, t, sf, count), fontsize=p["fontsize"])
    fig.tight_layout()
    return save(fig, fig_dir, f"concentration_{plane}_{run.name}_{tlabel(t)}.png")


def quiver_panel(ax, X, Z, U, W, mask, cmap, norm, target_len, label_units, empty_text):
    """Vectors (U, W) at (X, Z) where mask; arrow length target_len [m] for the 95th
    percentile speed; returns the quiver or None when nothing is drawn."""
    speed = np.hypot(U, W)
    sel = mask & np.isfinite(speed)
    if not np.any(sel):
        ax.text(0.5, 0.5, empty_text, transform=ax.transAxes, ha="center", va="center",
                fontsize=11, color="0.3")
        return None
    ref = float(np.percentile(speed[sel], 95))
    if not ref > 0:
        ref = max(float(np.max(speed[sel])), 1e-12)
    q = ax.quiver(X[sel], Z[sel], U[sel], W[sel], speed[sel], cmap=cmap, norm=norm,
                  angles="xy", scale_units="xy", scale=ref / target_len, width=0.0025)
    key = float(f"{ref:.1g}")
    ax.quiverkey(q, 0.90, 1.015, key, f"{key:g} {label_units}", labelpos="E",
                 coordinates="axes", fontproperties={"size": 8})
    return q


def fig_velocity_xz(run, h5, g, t, fig_dir):
    count = g["count"][()] if "count" in g else None
    gas = g["gas_velocity"][()] if "gas_velocity" in g else None
    par = g["particle_velocity"][()] if "particle_velocity" in g else None
    shape = (count if count is not None else g["solid_fraction"][()]).shape
    he, ve = edges_for(h5, shape, (0, 2))
    X, Z = np.meshgrid(centres(he), centres(ve))
    y = float(g["position"][()][0]) if "position" in g else 0.04
    fig, axes = plt.subplots(2, 1, figsize=(10, 8.4), sharex=True)
    cell = float(he[1] - he[0])
    # (a) gas, like paper Fig. 3: colour by speed on the paper's 0-2 m/s scale.
    ax = axes[0]
    if gas is not None:
        q = quiver_panel(ax, X, Z, gas[..., 0], gas[..., 2], np.ones(shape, bool), "turbo",
                         colors.Normalize(0.0, GAS_SPEED_MAX), 1.5 * cell, "m/s",
                         "no gas velocity")
        if q is not None:
            fig.colorbar(q, ax=ax, label="|(u, w)| [m/s]", extend="max")
    ax.set_title(f"{run.description}\n(a) gas velocity (u, w), XZ plane y = {y:.3f} m, "
                 f"t = {t:.3f} s (paper Fig. 3)", fontsize=10, pad=14)
    # (b) particles, like paper Fig. 4: bins holding at least one parcel only.
    ax = axes[1]
    occupied = (count > 0) if count is not None else np.zeros(shape, bool)
    if par is not None:
        sp = np.hypot(par[..., 0], par[..., 2])
        vmax = float(np.max(sp[occupied])) if np.any(occupied) else 1.0
        q = quiver_panel(ax, X, Z, par[..., 0], par[..., 2], occupied, "plasma",
                         colors.Normalize(0.0, vmax if vmax > 0 else 1.0), 1.5 * cell, "m/s",
                         "no particle in the plane's bins")
        if q is not None:
            fig.colorbar(q, ax=ax, label="|(v_x, v_z)| [m/s]")
    n_occ = int(np.sum(occupied))
    ax.set_title(f"(b) mean particle velocity (v_x, v_z) in bins with count > 0 "
                 f"({n_occ} bins) (paper Fig. 4)", fontsize=10, pad=14)
    for ax in axes:
        ax.set_xlim(he[0], he[-1])
        ax.set_ylim(ve[0], ve[-1])
        ax.set_aspect("equal")
        ax.set_ylabel("z [m]")
        ax.grid(alpha=0.2)
    axes[1].set_xlabel("x [m]")
    fig.tight_layout()
    return save(fig, fig_dir, f"velocity_xz_{run.name}_{tlabel(t)}.png")


def fig_absorbance(run, h5, g_yz, laser, t, fig_dir):
    fig = plt.figure(figsize=(8.4, 7.6))
    gs = fig.add_gridspec(2, 3, width_ratios=[4, 1.6, 0.25], height_ratios=[4, 1.6],
                          wspace=0.08, hspace=0.08)
    ax_map = fig.add_subplot(gs[0, 0])
    ax_right = fig.add_subplot(gs[0, 1], sharey=ax_map)
    ax_below = fig.add_subplot(gs[1, 0], sharex=ax_map)
    cax = fig.add_subplot(gs[0, 2])
    if g_yz is not None and "solid_fraction" in g_yz:
        sf = g_yz["solid_fraction"][()]
        he, ve = edges_for(h5, sf.shape, (1, 2))
        mesh = concentration_axes(ax_map, sf, he, ve, "", "z [m]")
        fig.colorbar(mesh, cax=cax, extend="both", label="solid fraction (log; grey: empty)")
        ax_map.set_aspect("auto")
    else:
        ax_map.text(0.5, 0.5, "no YZ plane map", transform=ax_map.transAxes, ha="center")
        cax.axis("off")
        ax_map.set_xlim(0, BOX[1])
        ax_map.set_ylim(0, BOX[2])
    plt.setp(ax_map.get_xticklabels(), visible=False)
    a_y = laser["along_y"][()] if laser is not None and "along_y" in laser else None
    a_z = laser["along_z"][()] if laser is not None and "along_z" in laser else None
    zb = laser["z_of_y_beams"][()] if laser is not None and "z_of_y_beams" in laser else None
    yb = laser["y_of_z_beams"][()] if laser is not None and "y_of_z_beams" in laser else None
    # Beams parallel to y, at heights z: A_L(z) to the right of the map.
    if a_y is not None and zb is not None:
        ax_right.barh(zb, a_y, height=0.6 * np.min(np.diff(zb)) if len(zb) > 1 else 0.005,
                      color="tab:orange", alpha=0.8)
        ax_right.plot(a_y, zb, "o-", color="tab:red", ms=4)
        for z in zb:
            ax_map.axhline(z, color="0.35", lw=0.6, ls=":")
    ax_right.set_xlabel("A_L, beams along y")
    plt.setp(ax_right.get_yticklabels(), visible=False)
    ax_right.set_xlim(left=0.0)
    ax_right.grid(alpha=0.3)
    # Beams parallel to z, at positions y: A_L(y) below the map.
    if a_z is not None and yb is not None:
        ax_below.bar(yb, a_z, width=0.6 * np.min(np.diff(yb)) if len(yb) > 1 else 0.005,
                     color="tab:cyan", alpha=0.8)
        ax_below.plot(yb, a_z, "o-", color="tab:blue", ms=4)
        for y in yb:
            ax_map.axvline(y, color="0.35", lw=0.6, ls=":")
    ax_below.set_ylabel("A_L, beams along z")
    ax_below.set_xlabel("y [m]")
    ax_below.set_ylim(bottom=0.0)
    ax_below.grid(alpha=0.3)
    x = float(g_yz["position"][()][0]) if g_yz is not None and "position" in g_yz else 0.128
    fig.suptitle(f"{run.description}\nYZ plane x = {x:.3f} m, t = {t:.3f} s: solid fraction "
                 f"and laser absorbance A_L (paper Table 3, Eq. 7)", fontsize=10)
    return save(fig, fig_dir, f"absorbance_{run.name}_{tlabel(t)}.png")


def fig_piv(run, piv, t, fig_dir):
    wx = piv["window_x"][()]
    wz = piv["window_z"][()]
    X, Z = np.meshgrid(wx, wz)
    get = lambda k: piv[k][()] if k in piv else np.zeros(X.shape)  # noqa: E731
    count = get("projected_count")
    valid = get("image_valid") > 0
    both = valid & (count > 0)
    dx = float(wx[1] - wx[0]) if len(wx) > 1 else 0.0032
    lo_x, hi_x = wx[0] - dx, wx[-1] + dx
    lo_z, hi_z = wz[0] - dx, wz[-1] + dx
    panels = [
        ("(a) projected mean particle velocity per window (count > 0)",
         get("projected_vx"), get("projected_vz"), count > 0),
        ("(b) image PIV, FFT cross-correlation (valid windows) (paper Fig. 5)",
         get("image_vx"), get("image_vz"), valid),
        ("(b) - (a) where both have a value", get("difference_vx"), get("difference_vz"),
         both),
    ]
    speeds = [np.hypot(u, w)[m] for _, u, w, m in panels[:2] if np.any(m)]
    vmax = max([float(np.max(s)) for s in speeds] + [1e-12])
    fig, axes = plt.subplots(3, 1, figsize=(10, 11), sharex=True)
    for ax, (title, u, w, m) in zip(axes, panels):
        is_diff = title.startswith("(b) -")
        norm = colors.Normalize(0.0, vmax)
        if is_diff and np.any(m):
            d = np.hypot(u, w)[m]
            title += f": rms {np.sqrt(np.mean(d ** 2)):.3g} m/s, max {np.max(d):.3g} m/s"
            norm = colors.Normalize(0.0, max(float(np.max(d)), 1e-12))
        q = quiver_panel(ax, X, Z, u, w, m, "viridis", norm, 1.5 * dx, "m/s",
                         "no window with a value")
        if q is not None:
            fig.colorbar(q, ax=ax, label="|(v_x, v_z)| [m/s]")
        ax.set_title(title, fontsize=10, pad=14)
        ax.set_xlim(lo_x, hi_x)
        ax.set_ylim(lo_z, hi_z)
        ax.set_aspect("equal")
        ax.set_ylabel("z [m]")
        ax.grid(alpha=0.2)
    axes[-1].set_xlabel("x [m]")
    fig.suptitle(f"{run.description}\nsynthetic PIV, camera along y, t = {t:.3f} s "
                 f"({int(np.sum(valid))} valid of {valid.size} windows)", fontsize=10)
    fig.tight_layout()
    return save(fig, fig_dir, f"piv_{run.name}_{tlabel(t)}.png")


def fig_series(run, series, fig_dir):
    t = series["t"][()] if "t" in series else np.array([])
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, (key, label) in zip(axes, [("kinetic_energy", "kinetic energy [J]"),
                                       ("contacts", "contacts [1]"),
                                       ("max_overlap_over_d", "max overlap / d [1]")]):
        if key in series and len(series[key]) == len(t) and len(t) > 0:
            ax.plot(t, series[key][()], "o-", ms=3)
        else:
            ax.text(0.5, 0.5, f"no {key} in /series", transform=ax.transAxes, ha="center")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("t [s]")
    axes[0].set_title(f"{run.description}\n/series of run.h5 ({len(t)} rows)", fontsize=10)
    fig.tight_layout()
    return save(fig, fig_dir, f"series_{run.name}.png")


def snapshot_figures(run, fig_dir):
    """All figures from run.h5; returns (figures, notes), figures as (file, caption)."""
    figures, notes = [], []
    if h5py is None:
        notes.append("h5py is not available: run.h5 not read (use /usr/bin/python3)")
        return figures, notes
    try:
        h5 = h5py.File(run.h5_path, "r")
    except OSError as e:
        notes.append(f"run.h5 could not be opened ({e}); only the run-out figure")
        return figures, notes
    with h5:
        if "series" in h5:
            figures.append((fig_series(run, h5["series"], fig_dir),
                            "Kinetic energy of the parcels, number of contacts and the "
                            "largest overlap / diameter against t (/series)."))
        else:
            notes.append("no /series in run.h5")
        idx = snapshot_indices(h5, "planes")
        if not idx:
            notes.append("no /planes snapshot in run.h5")
        for i in idx:
            grp = h5["planes"][i]
            t = snapshot_time(grp)
            xz = grp["xz"] if "xz" in grp else None
            yz = grp["yz"] if "yz" in grp else None
            if xz is not None and "solid_fraction" in xz:
                figures.append((fig_concentration(run, h5, xz, t, fig_dir, "xz"),
                                f"t = {t:.3f} s: solid volume fraction on the XZ plane "
                                "(log scale, grey bins empty); cf. paper Table 2."))
            if yz is not None and "solid_fraction" in yz:
                figures.append((fig_concentration(run, h5, yz, t, fig_dir, "yz"),
                                f"t = {t:.3f} s: solid volume fraction on the YZ plane "
                                "(log scale, grey bins empty); cf. paper Table 3."))
            if xz is not None:
                figures.append((fig_velocity_xz(run, h5, xz, t, fig_dir),
                                f"t = {t:.3f} s: gas velocity vectors (a, cf. Fig. 3) and "
                                "mean particle velocity in occupied bins (b, cf. Fig. 4), "
                                "XZ plane."))
            laser = h5["laser"][i] if "laser" in h5 and i in h5["laser"] else None
            if laser is not None or yz is not None:
                figures.append((fig_absorbance(run, h5, yz, laser, t, fig_dir),
                                f"t = {t:.3f} s: laser absorbance A_L of the 8 beams along "
                                "y (right) and along z (below) beside the YZ map; cf. "
                                "Table 3."))
            if "piv" in h5 and i in h5["piv"]:
                figures.append((fig_piv(run, h5["piv"][i], t, fig_dir),
                                f"t = {t:.3f} s: projected mean particle velocity (a), "
                                "image PIV (b, cf. Fig. 5) and (b) - (a)."))
        piv_idx = snapshot_indices(h5, "piv")
        if not piv_idx:
            notes.append("no PIV snapshot in run.h5 (t_end before the first PIV time)")
    return figures, notes


# ---------------------------------------------------------------- report

def fmt(v, spec="{:,}"):
    if v is None:
        return "n/a"
    try:
        return spec.format(v)
    except (ValueError, TypeError):
        return str(v)


def summary_table(run):
    s = run.summary
    results, timings = s.get("results", {}), s.get("timings", {})
    rss = timings.get("peak_rss_bytes")
    rows = [
        ("status", fmt(s.get("status"), "{}")),
        ("parcels (initial)", fmt(results.get("parcels_initial"))),
        ("real particles (initial)", fmt(results.get("real_particles_initial"))),
        ("steps", fmt(results.get("steps"))),
        ("t_end [s]", fmt(results.get("t_end"), "{:.4g}")),
        ("wall time [s]", fmt(timings.get("wall_seconds"), "{:.1f}")),
        ("particle-steps/s", fmt(timings.get("particle_steps_per_second"), "{:.3g}")),
        ("R_out final [%]", fmt(results.get("R_out_final"), "{:.2f}")),
        ("peak memory [MB]", fmt(rss / 1e6 if rss is not None else None, "{:.0f}")),
        ("snapshots", fmt(timings.get("snapshots"))),
        ("output time [s]", fmt(timings.get("output_seconds"), "{:.2f}")),
    ]
    lines = ["| quantity | value |", "|---|---|"]
    lines += [f"| {k} | {v} |" for k, v in rows]
    if not s:
        lines.append("| (no summary.json) | |")
    return lines


def runout_table(run):
    ro = run.runout
    if "t" not in ro or len(ro["t"]) == 0:
        return ["(runout.csv holds no rows)"]
    outlets = [k for k in ro if k.startswith("N_out_")]
    cols = ["t [s]", "R_out [%]"] + [k.replace("N_out_", "N_out ") for k in outlets]
    if "N_inside" in ro:
        cols.append("N_inside")
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for j in range(len(ro["t"])):
        row = [f"{ro['t'][j]:.4f}", f"{ro['R_out'][j]:.2f}" if "R_out" in ro else "n/a"]
        row += [f"{ro[k][j]:.0f}" for k in outlets]
        if "N_inside" in ro:
            row.append(f"{ro['N_inside'][j]:.0f}")
        lines.append("| " + " | ".join(row) + " |")
    return lines


def combined_runout_table(runs):
    """R_out [%] of every run side by side, rows matched by t rounded to 1 ms."""
    table = {}
    for k, run in enumerate(runs):
        t, r = run.runout.get("t"), run.runout.get("R_out")
        if t is None or r is None:
            continue
        for tj, rj in zip(t, r):
            table.setdefault(round(float(tj), 3), [None] * len(runs))[k] = rj
    if not table:
        return ["(no runout.csv rows)"]
    lines = ["| t [s] | " + " | ".join(f"R_out [%] `{r.name}`" for r in runs) + " |",
             "|" + "---|" * (len(runs) + 1)]
    for t in sorted(table):
        cells = ["" if v is None else f"{v:.2f}" for v in table[t]]
        lines.append(f"| {t:.3f} | " + " | ".join(cells) + " |")
    return lines


def write_report(runs, runout_png, per_run, fig_dir):
    L = ["# pollen: figures of the run(s)", ""]
    L.append("Made by `scripts/make_figures.py` from " +
             ", ".join(f"`{r.folder}`" for r in runs) + " (docs/figures.md).")
    L.append("")
    L.append("The paper's values (the R_out plateaus of about 93 % for Case 2 and 91 % for "
             "Case 1, the concentration maps, vectors and absorbances) are shown as a "
             "**reference, not a target**: a reduced run (coarse-grained, shorter, thinner "
             "layer) need not reach them, and the figures are not tuned towards them.")
    L.append("")
    L.append("## Run-out rate")
    L.append("")
    L.append(f"![R_out(t) of every run; dashed: the paper's plateaus]({runout_png})")
    L.append("")
    L.append("R_out(t) (paper Eq. 8) of every run, counted at the runout interval; dashed "
             "lines: the paper's plateaus (Fig. 6), a reference only.")
    L.append("")
    L.extend(combined_runout_table(runs))
    L.append("")
    for run in runs:
        figures, notes = per_run[run.name]
        L.append(f"## Run `{run.name}`: {run.description}")
        L.append("")
        L.extend(summary_table(run))
        L.append("")
        L.append("R_out at each runout interval (runout.csv):")
        L.append("")
        L.extend(runout_table(run))
        L.append("")
        if not run.has_h5:
            L.append("No run.h5 in this folder: only the run-out figure.")
            L.append("")
        for n in notes:
            L.append(f"- note: {n}")
        if notes:
            L.append("")
        for name, caption in figures:
            L.append(f"![{name}]({name})")
            L.append("")
            L.append(f"*{name}*: {caption}")
            L.append("")
    with open(os.path.join(fig_dir, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(L))


def run_names(folders):
    names, seen = [], {}
    for folder in folders:
        base = re.sub(r"[^A-Za-z0-9_.-]", "_", os.path.basename(os.path.normpath(
            os.path.abspath(folder)))) or "run"
        n = seen.get(base, 0)
        seen[base] = n + 1
        names.append(base if n == 0 else f"{base}_{n + 1}")
    return names


def main(argv=None):
    p = argparse.ArgumentParser(
        description="PNG figures and a Markdown report (report.md) from pollen run folders.")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR",
                   help="run folder(s) written by `pollen run ... --out RUN_DIR`")
    p.add_argument("--out", required=True, metavar="FIG_DIR",
                   help="folder for the figures and report.md (created if missing)")
    args = p.parse_args(argv)
    for folder in args.runs:
        if not os.path.isdir(folder):
            die(f"run folder not found: {folder}")
        if not os.path.isfile(os.path.join(folder, "runout.csv")):
            die(f"not a run folder (no runout.csv): {folder}")
    os.makedirs(args.out, exist_ok=True)
    runs = [Run(f, n) for f, n in zip(args.runs, run_names(args.runs))]
    runout_png = fig_runout(runs, args.out)
    per_run = {}
    written = [runout_png]
    for run in runs:
        if run.has_h5:
            figures, notes = snapshot_figures(run, args.out)
        else:
            figures, notes = [], []
        per_run[run.name] = (figures, notes)
        written += [f for f, _ in figures]
    write_report(runs, runout_png, per_run, args.out)
    print(f"make_figures: wrote {len(written)} figures and report.md to {args.out}")
    for f in written:
        print(f"  {f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
