#!/usr/bin/env python3
"""Error of a verlet β table against the reference table, per κ (usage: REF.csv VERLET.csv ...).

Rows are matched on (kappa, mu, e_n_target, end_rule, contact, angle_deg); μ = 0 rows are left out
(β = −1 exactly for every integrator)."""
import csv
import statistics
import sys


def load(path):
    with open(path) as f:
        rows = csv.DictReader(l for l in f if not l.startswith("#"))
        return {(r["kappa"], r["mu"], r["e_n_target"], r["end_rule"], r["contact"], r["angle_deg"]): r for r in rows}


ref = load(sys.argv[1])
for path in sys.argv[2:]:
    other = load(path)
    print(f"{path} against {sys.argv[1]}")
    print(f"{'kappa':>8} {'rows':>6} {'median|dbeta|':>14} {'p90|dbeta|':>11} {'max|dbeta|':>11} {'max|de_n|':>10}"
          f" {'median beta_phase_std':>22}")
    by_kappa = {}
    for key, r in other.items():
        if float(key[1]) == 0.0 or key not in ref:
            continue
        by_kappa.setdefault(key[0], []).append(
            (abs(float(r["beta"]) - float(ref[key]["beta"])), abs(float(r["e_n"]) - float(ref[key]["e_n"])),
             float(r["beta_phase_std"])))
    for kappa in sorted(by_kappa, key=float):
        v = by_kappa[kappa]
        db = sorted(x[0] for x in v)
        print(f"{float(kappa):8.4f} {len(v):6d} {statistics.median(db):14.4g} {db[int(0.9 * len(db))]:11.4g}"
              f" {db[-1]:11.4g} {max(x[1] for x in v):10.3g} {statistics.median(x[2] for x in v):22.4g}")
