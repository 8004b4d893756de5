#!/usr/bin/env python3
"""Two run directories of stickslip (summary.json, profiles.csv, contacts.csv), side by side with
their errors: the whole-bed ratios, the T_z and T_R,z profiles bin by bin, the beta distribution of
binary pair contacts. Compares only; every number is the product's (stickslip bed / analyze)."""
import csv, json, math, sys

a_dir, b_dir = sys.argv[1], sys.argv[2]
a, b = (json.load(open(f"{d}/summary.json")) for d in (a_dir, b_dir))
name_a, name_b = a["engine"], b["engine"]
print(f"# {a_dir} ({name_a}) against {b_dir} ({name_b})")
for k in ("K", "K_number_weighted", "KE_T", "KE_R", "T_o_fit"):
    x, ex, y, ey = a[k], a[k + "_stderr"], b[k], b[k + "_stderr"]
    print(f"{k:18s} {name_a} {x:.4f} +- {ex:.4f}   {name_b} {y:.4f} +- {ey:.4f}   diff/err {(x - y) / math.hypot(ex, ey):+.2f}")

def rows(d):
    lines = [l for l in open(f"{d}/profiles.csv") if not l.startswith("#")]
    return {round(float(r["z"]), 3): r for r in csv.DictReader(lines)}

pa, pb = rows(a_dir), rows(b_dir)
for col in ("T_z", "T_Rz"):
    chi2, shown = [], []
    for z in sorted(set(pa) & set(pb)):
        ra, rb = pa[z], pb[z]
        if not ra[col + "_err"] or not rb[col + "_err"] or float(ra["count"]) < 1000:
            continue
        x, ex, y, ey = float(ra[col]), float(ra[col + "_err"]), float(rb[col]), float(rb[col + "_err"])
        dd = (x - y) / math.hypot(ex, ey)
        chi2.append(dd * dd)
        shown.append(f"  z={z:5.1f}  {x:.4f} +- {ex:.4f}   {y:.4f} +- {ey:.4f}   {dd:+.2f}")
    print(f"{col} profile ({len(chi2)} bins with > 1000 particle-samples): chi2/bin = {sum(chi2) / max(1, len(chi2)):.2f}")
    for s in shown[:: max(1, len(shown) // 8)]:
        print(s)

def betas(d):
    lines = [l for l in open(f"{d}/contacts.csv") if not l.startswith("#")]
    return [float(r["beta"]) for r in csv.DictReader(lines) if r["kind"] == "pair" and r["binary"] == "1"]

ba, bb = betas(a_dir), betas(b_dir)
for s, n in ((a, name_a), (b, name_b)):
    print(f"beta quartiles {n:6s} Q1 {s['beta_q1']:.4f}  median {s['beta_q2']:.4f}  Q3 {s['beta_q3']:.4f}  "
          f"({s['binary_pair_contacts_recorded']} binary pair contacts; regimes: sticking {s['sticking_fraction']:.3f}, "
          f"gross sliding {s['gross_sliding_fraction']:.3f}, stick-slip {s['stick_slip_fraction']:.3f})")
def quartile_err(x, q):  # binomial error of the q-quantile, as a spread in beta
    x = sorted(x); n = len(x); k = q * (n - 1); s = math.sqrt(n * q * (1 - q))
    lo, hi = x[max(0, int(k - s))], x[min(n - 1, int(k + s) + 1)]
    return 0.5 * (hi - lo)
for q, key in ((0.25, "beta_q1"), (0.5, "beta_q2"), (0.75, "beta_q3")):
    ea, eb = quartile_err(ba, q), quartile_err(bb, q)
    d = (a[key] - b[key]) / math.hypot(ea, eb) if ea + eb > 0 else float("nan")
    print(f"  {key}: {a[key]:.4f} +- {ea:.4f} vs {b[key]:.4f} +- {eb:.4f}   diff/err {d:+.2f}")
edges = [-1 + 0.2 * k for k in range(11)]
print("beta bin        fraction " + name_a + "          fraction " + name_b + "      diff/err")
for lo, hi in zip(edges[:-1], edges[1:]):
    na = sum(lo <= x < hi or (hi == 1 and x == 1) for x in ba); nb = sum(lo <= x < hi or (hi == 1 and x == 1) for x in bb)
    fa, fb = na / len(ba), nb / len(bb)
    ea, eb = math.sqrt(max(na, 1)) / len(ba), math.sqrt(max(nb, 1)) / len(bb)
    print(f"[{lo:+.1f},{hi:+.1f})   {fa:.4f} +- {ea:.4f}      {fb:.4f} +- {eb:.4f}      {(fa - fb) / math.hypot(ea, eb):+.2f}")
