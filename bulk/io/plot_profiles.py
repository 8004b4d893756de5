#!/usr/bin/env python3
"""Plots of `stickslip bed` profiles: python3 plot_profiles.py DIR (reads DIR/profiles.csv).

Writes DIR/temperatures.png (T_i, T_R,i vs z), DIR/ratios.png (T_i/T_R,i, T/T_R) and
DIR/volume_fraction.png (log scale, with the T_o fit of summary.json). Each PNG is written to a
temporary name and renamed, so a failed plot never leaves a partial file.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_profiles(path):
    meta, rows = {}, []
    with open(path) as f:
        lines = []
        for line in f:
            if line.startswith("#"):
                key, _, value = line[1:].strip().partition(": ")
                meta[key] = value
            else:
                lines.append(line)
    reader = csv.DictReader(lines)
    for r in reader:
        rows.append({k: float(v) if v not in ("", "nan") else math.nan for k, v in r.items()})
    return meta, rows


def save(fig, path):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def main(out):
    meta, rows = read_profiles(os.path.join(out, "profiles.csv"))
    summary = {}
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    except OSError:
        pass
    # Bins with fewer than 200 particle-samples (a relative error of T above ~10%) are left out.
    rows = [r for r in rows if r["count"] >= 200]
    if not rows:
        print("plot_profiles: no populated bins", file=sys.stderr)
        return 0
    z = [r["z"] for r in rows]
    k, k_err = summary.get("K"), summary.get("K_stderr")
    title = "stickslip bed: K = KE_T/KE_R = %.4g ± %.2g (sampled %.4g √(d/g))" % (
        k if k is not None else math.nan, k_err if k_err is not None else math.nan,
        summary.get("sampled_time") or math.nan)

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for key, style in (("T_x", "s-"), ("T_y", "o-"), ("T_z", "^-"), ("T_Rx", "v--"), ("T_Ry", "d--"), ("T_Rz", "<--")):
        err = [r.get(key + "_err", math.nan) for r in rows]
        err = None if all(math.isnan(e) for e in err) else [0.0 if math.isnan(e) else e for e in err]
        ax.errorbar(z, [r[key] for r in rows], yerr=err, fmt=style, ms=3, elinewidth=0.6, capsize=0,
                    label=key.replace("T_R", "T_R,"))
    ax.set_xlabel("z/d from the vibrating base")
    ax.set_ylabel("T / U_0²  (bars: block standard errors)")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    save(fig, os.path.join(out, "temperatures.png"))

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for key, style in (("T_x_over_T_Rx", "s-"), ("T_y_over_T_Ry", "o-"), ("T_z_over_T_Rz", "^-"), ("T_over_T_R", "v-")):
        ax.plot(z, [r[key] for r in rows], style, ms=3, label=key.replace("_over_", "/"))
    ax.set_xlabel("z/d from the vibrating base")
    ax.set_ylabel("ratio")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    save(fig, os.path.join(out, "ratios.png"))

    fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.plot(z, [r["volume_fraction"] for r in rows], "o", ms=3, label="volume fraction")
    to = summary.get("T_o_fit")
    rng = summary.get("T_o_fit_range")
    if to and rng:
        zs = [r["z"] for r in rows if rng[0] <= r["z"] <= rng[1]]
        phis = [r["volume_fraction"] for r in rows if rng[0] <= r["z"] <= rng[1]]
        if zs:
            g = summary.get("scene", {}).get("gravity", 1.0)
            c = sum(math.log(p) + g * zz / to for zz, p in zip(zs, phis)) / len(zs)
            ax.plot(zs, [math.exp(c - g * zz / to) for zz in zs], "-",
                    label="fit: T_o = %.4g ± %.2g (g d)" % (to, summary.get("T_o_fit_stderr") or 0))
    ax.set_xlabel("z/d from the vibrating base")
    ax.set_ylabel("solid volume fraction")
    ax.set_yscale("log")
    ax.legend(fontsize=8)
    ax.set_title(title, fontsize=9)
    save(fig, os.path.join(out, "volume_fraction.png"))

    # beta of the bed's binary pair contacts against the impact solver's table.
    try:
        _, table = read_profiles(os.path.join(out, "beta_table.csv"))
        _, contacts = read_profiles_raw(os.path.join(out, "contacts.csv"))
    except (OSError, ValueError):
        table, contacts = [], []
    # (an undefined beta is an empty cell)
    pairs = [c for c in contacts if c["kind"] == "pair" and c["binary"] == "1" and c["beta"] and c["impact_angle_deg"]]
    if table and pairs:
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot([float(c["impact_angle_deg"]) for c in pairs], [float(c["beta"]) for c in pairs], ".", ms=1.5,
                alpha=0.4, label="bed: binary pair contacts")
        ax.plot([t["angle_deg"] for t in table], [t["beta_pair"] for t in table], "r-", lw=2,
                label="impact solver (same integrator and dt)")
        ax.set_xlabel("impact angle γ (deg)")
        ax.set_ylabel("β")
        ax.legend(fontsize=8)
        ax.set_title("bed β vs table β", fontsize=9)
        save(fig, os.path.join(out, "beta.png"))
    return 0


def read_profiles_raw(path):
    meta, lines = {}, []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            lines.append(line)
    return meta, list(csv.DictReader(lines))


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "."))
