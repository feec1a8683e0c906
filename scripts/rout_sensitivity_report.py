#!/usr/bin/python3
"""The R_out sensitivity study's table (cases/studies/rout_sensitivity.toml, docs/fidelity.md).

    scripts/rout_sensitivity_report.py SWEEP_DIR [--out DIR]

reads SWEEP_DIR/results.csv and each finished variant's folder (runout.csv, summary.json,
log.txt, the particle snapshots of run.h5) and writes into DIR (default docs/fidelity):
results.csv (the sweep's table as it is), stage1.csv (one row per variant: its reading, R_out
at 0.1, 0.2, 0.3 (0.5, 1, 2) s, the fraction of the layer's parcels above z = 4 mm and 20 mm and the
highest parcel centre at 0.037 s and 0.1 s, each outlet's share of the established jet's
outflow, the budget figures of budgets(), the wall time), rout_t.csv (R_out(t) of every
variant) and table.md (the same as a table, and Case 1 minus Case 2 of R_out at
0.3 s per reading). The fraction of the parcels near the right end wall (x > 0.18 m) at
0.1 s compares Case 1 with Case 2 (the paper: Case 1 has high concentrations there). Works on
a partial sweep: variants not finished are listed with their status only.

Every parcel stands for the same mass (one diameter, one density), so a fraction of parcels is
a fraction of the layer's mass; parcels that left through an outlet are not above any height.
Needs Debian's Python (/usr/bin/python3) with h5py for the snapshot fractions (without it those
cells stay empty).
"""
import argparse
import csv
import json
import os
import math
import re
import shutil
import tomllib

try:
    import h5py
except ImportError:  # the fractions are left empty
    h5py = None

HEIGHTS = (0.004, 0.02)  # [m]
SNAPSHOT_TIMES = (0.037, 0.1)  # [s]
RUNOUT_TIMES = (0.1, 0.2, 0.3, 0.5, 1.0, 2.0)  # [s]; the later ones empty for shorter runs
RIGHT_WALL_BAND = 0.18  # [m]: "near the right end wall", the last 20 mm of the box (x_max 0.2 m)


def reading(row):
    """The variant's reading of the case, from its axis values."""
    case = "Case 1" if "-2" in row.get("case", "") else "Case 2"
    outlets = "low on the end walls" if "x_min" in row.get("outlets", "") else "top face"
    mode = row.get("mode", "").strip("'")
    gas = row.get("initial_gas", "").strip("'")
    return case, outlets, mode, gas


def runout_at(folder, times):
    """R_out [%] at each time, from the runout.csv row nearest to it (within 0.006 s; the file
    holds percent)."""
    path = os.path.join(folder, "runout.csv")
    if not os.path.exists(path):
        return [None] * len(times)
    with open(path, newline="") as f:
        rows = [(float(r["t"]), float(r["R_out"])) for r in csv.DictReader(f)]
    out = []
    for t in times:
        near = min(rows, key=lambda r: abs(r[0] - t)) if rows else None
        out.append(near[1] if near and abs(near[0] - t) < 0.006 else None)
    return out


def fractions_above(folder, parcels):
    """{(t, h): fraction of the initial parcels above h at the snapshot nearest t; (t, "top"):
    the highest parcel centre then [m]; (t, "right"): the fraction with x > RIGHT_WALL_BAND}."""
    result = {}
    path = os.path.join(folder, "run.h5")
    if h5py is None or not os.path.exists(path) or not parcels:
        return result
    with h5py.File(path, "r") as f:
        if "particles" not in f:
            return result
        snaps = [(float(g.attrs["time"]), g) for g in f["particles"].values()]
        for t in SNAPSHOT_TIMES:
            near = min(snaps, key=lambda s: abs(s[0] - t)) if snaps else None
            if near is None or abs(near[0] - t) > 0.002:
                continue
            z = near[1]["position"][:, 2]
            for h in HEIGHTS:
                result[(t, h)] = float((z > h).sum()) / parcels
            result[(t, "top")] = float(z.max()) if len(z) else None
            x = near[1]["position"][:, 0]
            result[(t, "right")] = float((x > RIGHT_WALL_BAND).sum()) / parcels
    return result


def outlet_shares(folder):
    """Each outlet's share of the established jet's outflow, from the log of the run that
    solved it (the variant's own, or the shared gas folder it started from); {} for a gas
    started at rest."""
    path = os.path.join(folder, "log.txt")
    if not os.path.exists(path):
        return {}
    text = open(path).read()
    shared = re.search(r"established particle-free flow of (\S+)/gas_state\.bin", text)
    if shared and os.path.exists(os.path.join(shared.group(1), "log.txt")):
        text = open(os.path.join(shared.group(1), "log.txt")).read()
    flows = {}
    for m in re.finditer(r"^\s+(outlet_\w+): ([0-9.eE+-]+) m\^3/s out", text, re.M):
        flows.setdefault(m.group(1), float(m.group(2)))
    total = sum(flows.values())
    return {k: v / total for k, v in flows.items()} if total > 0 else {}


AXIS = {"x": 0, "y": 1, "z": 2}


def cell_faces(grid):
    """Face coordinates per axis of the run's gas grid (/gas/grid: graded x, y, z, or uniform
    cells, origin, spacing)."""
    if "x" in grid:
        return [grid[a][:] for a in "xyz"]
    n, o, h = grid["cells"][:], grid["origin"][:], grid["spacing"][:]
    return [[o[a] + h[a] * i for i in range(int(n[a]) + 1)] for a in range(3)]


def patch_pressure(pm, faces, patch):
    """Mean modified pressure of the cells next to a patch (their centres in its rectangle)."""
    face = patch["face"]
    normal = AXIS[face[0]]
    tang = [a for a in range(3) if a != normal]
    centres = [[0.5 * (f[i] + f[i + 1]) for i in range(len(f) - 1)] for f in faces]
    layer = len(centres[normal]) - 1 if face.endswith("max") else 0
    lo = [patch["centre"][t] - 0.5 * patch["size"][k] for k, t in enumerate(tang)]
    hi = [patch["centre"][t] + 0.5 * patch["size"][k] for k, t in enumerate(tang)]
    values = []
    for i, a in enumerate(centres[tang[0]]):
        for j, b in enumerate(centres[tang[1]]):
            if lo[0] <= a <= hi[0] and lo[1] <= b <= hi[1]:
                idx = [0, 0, 0]
                idx[normal], idx[tang[0]], idx[tang[1]] = layer, i, j
                values.append(pm(idx))
    return sum(values) / len(values) if values else None


def budgets(folder, shares):
    """The budget figures of one run (docs/fidelity.md, stage 3): the inlet's pressure work
    Q (p_m,in - sum_k share_k p_m,out_k) at 0.1 s [mW], with p_m = p - rho_g (g - a_frame).x
    the modified pressure (docs/gas.md) of the cells next to each patch; the horizontal
    momentum of the particles, sum m |v_x|, and of the gas, rho_g sum eps |u_x| V over the
    cells, at 0.037 s [uN s]; the potential energy of what rose above
    the initial layer's top (2 mm), sum m g (z - 2 mm)+, at 0.1 s [uJ]."""
    out = {}
    h5 = os.path.join(folder, "run.h5")
    if h5py is None or not os.path.exists(h5):
        return out
    case = tomllib.load(open(os.path.join(folder, "case_resolved.toml"), "rb"))
    rho_g, rho_p = case["gas"]["density"], case["particles"]["density"]
    g = case["body"]["gravity"]
    b = [g[a] - case["body"]["frame_acceleration"][a] for a in range(3)]
    top = case["particles"].get("layer", {}).get("hi", [0, 0, 0.002])[2]
    patches = case.get("patches", {})
    with h5py.File(h5, "r") as f:
        faces = cell_faces(f["gas/grid"])
        centres = [[0.5 * (c[i] + c[i + 1]) for i in range(len(c) - 1)] for c in faces]
        gas = [(float(v.attrs["time"]), v) for k, v in f["gas"].items() if k != "grid"]
        near = min(gas, key=lambda s: abs(s[0] - 0.1)) if gas else None
        if near and abs(near[0] - 0.1) < 0.002:
            p = near[1]["pressure"]

            def pm(idx):
                x = [centres[a][idx[a]] for a in range(3)]
                return float(p[idx[2], idx[1], idx[0]]) - rho_g * sum(b[a] * x[a] for a in range(3))

            inlet = next((v for v in patches.values() if v.get("type") == "inlet"), None)
            outs = {k: v for k, v in patches.items() if v.get("type") == "outlet"}
            if inlet and outs:
                q = inlet["speed"] * inlet["size"][0] * inlet["size"][1]
                p_in = patch_pressure(pm, faces, inlet)
                p_out = sum(shares.get(k, 1.0 / len(outs)) * patch_pressure(pm, faces, v)
                            for k, v in outs.items())
                out["p_work_mW@0.1"] = f"{1e3 * q * (p_in - p_out):.3f}"
        near = min(gas, key=lambda s: abs(s[0] - 0.037)) if gas else None
        if near and abs(near[0] - 0.037) < 0.002:
            u = near[1]["velocity"][:, :, :, 0]
            eps = near[1]["void_fraction"][:]
            widths = [[c[i + 1] - c[i] for i in range(len(c) - 1)] for c in faces]
            total = 0.0
            for k, dz in enumerate(widths[2]):
                for j, dy in enumerate(widths[1]):
                    for i, dx in enumerate(widths[0]):
                        total += eps[k, j, i] * abs(float(u[k, j, i])) * dx * dy * dz
            out["gas_px_uNs@0.037"] = f"{1e6 * rho_g * total:.3f}"
        snaps = [(float(v.attrs["time"]), v) for v in f["particles"].values()]
        for t, key in ((0.037, "px_uNs@0.037"), (0.1, "raised_uJ@0.1")):
            near = min(snaps, key=lambda s: abs(s[0] - t)) if snaps else None
            if near is None or abs(near[0] - t) > 0.002:
                continue
            d = near[1]["diameter"][:]
            m = [rho_p * math.pi / 6.0 * x ** 3 for x in d]
            if key.startswith("px"):
                vx = near[1]["velocity"][:, 0]
                out[key] = f"{1e6 * sum(mi * abs(v) for mi, v in zip(m, vx)):.3f}"
            else:
                z = near[1]["position"][:, 2]
                gz = -g[2]
                out[key] = f"{1e6 * sum(mi * gz * max(zi - top, 0.0) for mi, zi in zip(m, z)):.4f}"
    return out


def fmt(x, digits=1):
    return "" if x is None else f"{x:.{digits}f}"


def metrics(folder):
    """The metric columns of one finished variant's folder."""
    out = {}
    summary = json.load(open(os.path.join(folder, "summary.json")))
    parcels = summary["results"]["parcels_initial"]
    for t, v in zip(RUNOUT_TIMES, runout_at(folder, RUNOUT_TIMES)):
        out[f"R_out@{t}"] = fmt(v, 2)
    fr = fractions_above(folder, parcels)
    for t in SNAPSHOT_TIMES:
        for h in HEIGHTS:
            v = fr.get((t, h))
            out[f"above_{h}@{t}"] = "" if v is None else f"{v:.4f}"
        top = fr.get((t, "top"))
        out[f"top_mm@{t}"] = "" if top is None else f"{1e3 * top:.2f}"
    right = fr.get((0.1, "right"))
    out["right_wall@0.1"] = "" if right is None else f"{right:.4f}"
    shares = outlet_shares(folder)
    out["share_outlet_left"] = fmt(shares.get("outlet_left"), 3)
    out["share_outlet_right"] = fmt(shares.get("outlet_right"), 3)
    out.update(budgets(folder, shares))
    out["wall_seconds"] = fmt(summary["timings"]["wall_seconds"], 0)
    return out


METRIC_COLUMNS = ([f"R_out@{t}" for t in RUNOUT_TIMES] +
                  [f"above_{h}@{t}" for t in SNAPSHOT_TIMES for h in HEIGHTS] +
                  [f"top_mm@{t}" for t in SNAPSHOT_TIMES] + ["right_wall@0.1"] +
                  ["share_outlet_left", "share_outlet_right", "p_work_mW@0.1", "px_uNs@0.037",
                   "gas_px_uNs@0.037",
                   "raised_uJ@0.1", "wall_seconds"])


def write_tables(out_dir, name, header, table, extra_lines=()):
    """out_dir/name.csv and out_dir/table.md of the rows `table` (dicts) under `header`."""
    with open(os.path.join(out_dir, name + ".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        for out in table:
            w.writerow({k: out.get(k, "") for k in header})
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for out in table:
        lines.append("| " + " | ".join(str(out.get(k, "")) for k in header) + " |")
    lines += list(extra_lines)
    with open(os.path.join(out_dir, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


def write_series(out_dir, folders):
    """out_dir/rout_t.csv: R_out(t) [%] of every variant, one row per runout.csv row (columns
    variant, t, R_out); `folders` maps a variant's label to its folder."""
    with open(os.path.join(out_dir, "rout_t.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "t", "R_out"])
        for label, folder in folders.items():
            path = os.path.join(folder, "runout.csv")
            if not os.path.exists(path):
                continue
            with open(path, newline="") as r:
                for row in csv.DictReader(r):
                    w.writerow([label, row["t"], row["R_out"]])


def read_sweep(sweep_dir, out_dir):
    """The sweep's rows, its results.csv copied into out_dir."""
    source = os.path.join(sweep_dir, "results.csv")
    os.makedirs(out_dir, exist_ok=True)
    shutil.copyfile(source, os.path.join(out_dir, "results.csv"))
    with open(source, newline="") as f:
        rows = csv.reader(f)
        header = next(rows, [])
        # A column named twice (an axis named like one of the sweep's own columns, e.g.
        # "variant", the folder): the first keeps the name, the axis gets "<name>_axis".
        names = [h if h not in header[:i] else h + "_axis" for i, h in enumerate(header)]
        return [dict(zip(names, r)) for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep_dir")
    ap.add_argument("--out", default="docs/fidelity")
    args = ap.parse_args()
    rows = read_sweep(args.sweep_dir, args.out)
    header = ["index", "case", "outlets", "mode", "initial_gas", "status"] + METRIC_COLUMNS
    table, final, series = [], {}, {}
    for r in rows:
        case, outlets, mode, gas = reading(r)
        out = {"index": r["index"], "case": case, "outlets": outlets, "mode": mode,
               "initial_gas": gas, "status": r["status"]}
        if r["status"] == "finished":
            folder = os.path.join(args.sweep_dir, "variants", r["variant"])
            out.update(metrics(folder))
            final[(case, outlets, mode, gas)] = out["R_out@0.3"]
            series[f"{case}, {outlets}, {mode}, {gas}"] = folder
        table.append(out)
    extra = ["", "Case 1 minus Case 2, R_out at 0.3 s [percentage points]:", "",
             "| outlets | mode | initial gas | difference |", "|---|---|---|---|"]
    for (case, outlets, mode, gas), v in sorted(final.items()):
        other = final.get(("Case 2", outlets, mode, gas))
        if case == "Case 1" and v and other:
            extra.append(f"| {outlets} | {mode} | {gas} | {float(v) - float(other):.2f} |")
    write_tables(args.out, "stage1", header, table, extra)
    write_series(args.out, series)


if __name__ == "__main__":
    main()
