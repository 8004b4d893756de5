#!/usr/bin/env python3
"""docs/python.md's worked example: β(γ) of the paper's κ = 2/7 and 3/4, a small bed run's profiles, and
κ, μ calibrated to measured restitution (Kharaz et al. 2001, as digitised in data/restitution/).

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/beta_and_bed.py OUT_DIR

Writes OUT_DIR/beta_gamma.png, OUT_DIR/bed_profiles.png, OUT_DIR/calibration.png and the bed run OUT_DIR/bed
(replaced if present).
"""
import os
import sys

import matplotlib

matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))  # non-interactive unless asked for
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import stickslip  # noqa: E402

out = sys.argv[1] if len(sys.argv) > 1 else "python_example"
os.makedirs(out, exist_ok=True)

# 1. β(γ): one table over γ = 0.5° ... 89.5° for both κ (all cores, the reference solver).
t = stickslip.table(kappa=[2 / 7, 0.75], mu=0.5, e_n=0.95, angle_range=(0.5, 89.5, 0.5))
c = t["columns"]
fig, ax = plt.subplots(figsize=(6, 4))
for kappa, label in ((2 / 7, "κ = 2/7"), (0.75, "κ = 3/4")):
    rows = c["kappa"] == kappa
    ax.plot(c["angle_deg"][rows], c["beta"][rows], label=label)
gamma = np.linspace(45, 89.5, 200)
ax.plot(gamma, -1 + 3.5 * 0.5 * 1.95 / np.tan(np.radians(gamma)), "k:", label="Walton (gross sliding)")
ax.set(xlabel="impact angle γ [deg]", ylabel="β", ylim=(-1.05, 1.05), title="μ = 0.5, e_n = 0.95, pair")
ax.legend()
fig.savefig(os.path.join(out, "beta_gamma.png"), dpi=120)
for kappa in (2 / 7, 0.75):
    s = (t["series"]["kappa"] == kappa) & (t["series"]["contact"] == "pair")
    i = int(np.flatnonzero(s)[0])
    print("kappa = %.4f: regimes %s, boundaries at %s deg, gross-sliding fraction %.4f"
          % (kappa, " | ".join(t["series"]["regimes"][i]), np.round(t["series"]["boundaries_deg"][i], 3),
             t["series"]["gross_sliding_fraction"][i]))

# 2. A small bed: the paper's scene (Nd² = 4, μ = 0.5, e_n = 0.95) on an 8 x 8 base (256 spheres),
#    the event-driven engine, 10 time units to equilibrate and 10 sampled.
scene = stickslip.Scene().set("base_length", 8)
scene.set("stages.0.duration", 10).set("stages.1.duration", 10)
run = stickslip.run_bed(scene, out=os.path.join(out, "bed"), engine="event", force=True)
p = run.profiles
print("bed: N = %d, %d samples, K = KE_T/KE_R = %.3f +- %.3f" % (run.summary["N"], run.summary["samples"],
                                                                   run.summary["K"], run.summary["K_stderr"]))
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 4), sharey=True)
populated = p["count"] >= scene["fit_min_count"]  # bins with enough samples to mean something
for name in ("T_x", "T_z", "T_Rx", "T_Rz"):
    left.plot(p[name][populated], p["z"][populated], label=name)
left.set(xlabel="granular temperature [U_0^2]", ylabel="z [d] above the vibrating base")
left.legend()
right.semilogx(p["volume_fraction"][populated], p["z"][populated])
right.set(xlabel="volume fraction φ")
fig.suptitle("event engine, N = %d, μ = %g, e_n = %g" % (run.summary["N"], scene["law.mu"], scene["law.e_n"]))
fig.tight_layout()
fig.savefig(os.path.join(out, "bed_profiles.png"), dpi=120)

# 3. Calibration: κ and μ of alumina on glass from e_t against γ (e_n = 1 fixed), as
#    `stickslip calibrate --data data/restitution/kharaz2001_alumina_on_glass.csv --fit kappa,mu --fix e_n=1`.
data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "restitution",
                    "kharaz2001_alumina_on_glass.csv")
cal = stickslip.calibrate(data=data, fit=["kappa", "mu"], fix={"e_n": 1})
best, fit = cal["calibration"]["best"], cal["fit"]
print("calibration: kappa = %.3f +- %.3f, mu = %.4f +- %.4f, N >= %g steps per t_c"
      % (best["kappa"]["value"], best["kappa"]["stderr"], best["mu"]["value"], best["mu"]["stderr"],
         cal["calibration"]["time_step"]["steps_per_tc"]))
measured = [(row["angle"], row["e_t"]) for row in cal["calibration"]["data"]]
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(*zip(*measured), "ko", label="Kharaz et al. 2001 (digitised)")
ax.plot(fit["angle_deg"], fit["e_t"], label="LSD fit")
ax.plot(fit["angle_deg"], fit["walton_e_t"], ":", label="Walton fit")
ax.set(xlabel="impact angle γ [deg]", ylabel="e_t", xlim=(0, 65))
ax.legend()
fig.savefig(os.path.join(out, "calibration.png"), dpi=120)
print("wrote %s/beta_gamma.png, %s/bed_profiles.png, %s/calibration.png" % (out, out, out))
