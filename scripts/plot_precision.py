#!/usr/bin/env python3
"""Plot the precision report: |beta - beta_ref| and |e_n - e_n,ref| against wall time per impact (usage: CSV PNG)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
meta, rows = [], []
with open(src) as f:
    lines = [l for l in f if not (l.startswith("#") and meta.append(l.strip("# \n")) is None)]
rows = list(csv.DictReader(lines))
cases = sorted({r["case"] for r in rows}, key=lambda c: [r["case"] for r in rows].index(c))
fig, grid = plt.subplots(2, len(cases), figsize=(5 * len(cases), 8), sharey="row", squeeze=False)
styles = {"verlet": ("o-", "verlet (mean over phases)"), "cvode-adams": ("s--", "CVODE Adams"),
          "cvode-bdf": ("^:", "CVODE BDF")}
for row, (key, ylabel) in enumerate([("beta_err_mean", "|β − β_ref|"), ("e_n_err_mean", "|e_n − e_n,ref|")]):
    axes = grid[row]
    for ax, case in zip(axes, cases):
        for integ, (style, label) in styles.items():
            pts = [r for r in rows if r["case"] == case and r["integrator"] == integ]
            if not pts:
                continue
            t = [float(r["seconds_per_impact"]) * 1e6 for r in pts]
            e = [max(float(r[key]), 1e-16) for r in pts]
            ax.loglog(t, e, style, label=label, ms=4)
            for r, x, y in zip(pts, t, e):
                if integ == "verlet" and float(r["setting"]) in (10, 100, 1000, 10000, 100000):
                    ax.annotate(f"N={int(float(r['setting']))}", (x, y), fontsize=7, xytext=(3, 3),
                                textcoords="offset points")
        ax.set_title(case, fontsize=9)
        ax.set_xlabel("wall time per impact [µs]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel(ylabel)
grid[0][0].legend(fontsize=8)
fig.suptitle("stickslip precision: error against cost, e_n = 0.95 (" +
             next((m for m in meta if m.startswith("code_version")), "") + ")", fontsize=9)
fig.tight_layout()
fig.savefig(dst, dpi=110)
