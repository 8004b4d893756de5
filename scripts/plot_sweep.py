#!/usr/bin/env python3
"""Plots of a `stickslip sweep`: python3 plot_sweep.py DIR NVARIED (reads DIR/sweep.csv).

The first NVARIED columns of sweep.csv are the varied keys. Each observable (K, K_number_weighted,
U0_sq_over_T_o_fit, theta_q2, the regime fractions) is plotted against the first varied key, one
curve per combination of the others, with error bars where a COLUMN_stderr exists; log x when the
key's values are all positive and span more than a factor 10. Writes DIR/sweep_<observable>.png,
each to a temporary name renamed into place (a failed plot never leaves a partial file).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PLOTS = [
    ("K", ["K"], "K = KE_T/KE_R (height average)"),
    ("K_number_weighted", ["K_number_weighted"], "K, number-weighted"),
    ("U0_sq_over_T_o_fit", ["U0_sq_over_T_o_fit"], "U_0^2 / T_o (fit)"),
    ("theta", "theta_", "Theta = E_exch/Delta E: quartiles and ratios"),
    ("regimes", "_fraction", "regime fractions"),
]
# A pattern instead of a list: every column starting (theta_) or ending (_fraction) with it, so that
# observables added to summary.json later are plotted too.


def matching(pattern, header):
    if isinstance(pattern, list):
        return [c for c in pattern if c in header]
    return [c for c in header if (c.startswith(pattern) if pattern.endswith("_") else c.endswith(pattern))
            and not c.endswith("_stderr")]


def number(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_sweep(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    reader = csv.reader(lines)
    header = next(reader)
    return header, [row for row in reader]


def save(fig, path):
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp.png")
    fig.savefig(tmp, dpi=120, bbox_inches="tight")
    plt.close(fig)
    os.replace(tmp, path)


def main(out, nvaried):
    header, rows = read_sweep(os.path.join(out, "sweep.csv"))
    if not rows:
        print("plot_sweep: no points", file=sys.stderr)
        return 0
    col = {name: i for i, name in enumerate(header)}
    xkey, others = header[0], header[1:nvaried]
    xs = [number(r[0]) for r in rows]
    if any(math.isnan(x) for x in xs):
        print("plot_sweep: the first varied key %s is not numeric; no plot" % xkey, file=sys.stderr)
        return 0
    positive = [x for x in xs if x > 0]
    logx = len(positive) == len(xs) and max(positive) > 10 * min(positive)
    groups = {}
    for r, x in zip(rows, xs):
        groups.setdefault(tuple(r[1:nvaried]), []).append((x, r))
    for name, columns, title in PLOTS:
        columns = matching(columns, header[nvaried:])
        if not columns:
            continue
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        # Colour by observable and line style by group when there are several observables.
        styles = ["-", "--", ":", "-."]
        for g, (group, members) in enumerate(sorted(groups.items())):
            members.sort(key=lambda m: m[0])
            label_group = ", ".join("%s = %s" % (k, v) for k, v in zip(others, group))
            for n, c in enumerate(columns):
                y = [number(m[1][col[c]]) for m in members]
                err = None
                if c + "_stderr" in col:
                    err = [number(m[1][col[c + "_stderr"]]) for m in members]
                    err = [0.0 if math.isnan(e) else e for e in err]
                label = ", ".join(s for s in (c if len(columns) > 1 else "", label_group) if s)
                style = {"color": "C%d" % (n % 10), "linestyle": styles[g % len(styles)]} if len(columns) > 1 else {}
                ax.errorbar([m[0] for m in members], y, yerr=err, marker="o", capsize=3, label=label or None, **style)
        if logx:
            ax.set_xscale("log")
        ax.set_xlabel(xkey)
        ax.set_ylabel(title)
        ax.set_title("stickslip sweep: %s" % title)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
        save(fig, os.path.join(out, "sweep_%s.png" % name))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], int(sys.argv[2])))
