#!/usr/bin/env bash
# Statistics side by side: `stickslip bed` and LAMMPS on the same scene from the same initial state.
#
#   [STICKSLIP_CORE=c] bench/lammps/compare_stats.sh [BUILD_DIR] [EQUILIBRATE] [SAMPLE] [key=value ...]
#
# Scene: bench/lammps/scene.json with two stages at dt = t_c/10: EQUILIBRATE (default 20) not
# sampled, then SAMPLE (default 20) sampled. Compares the whole-bed ratio
# K_N = <sum 1/2 m v^2> / <sum 1/2 I w^2> over the sampled stage (block-averaged standard errors,
# 10 blocks) and the T_z profile in 1 d bins of z from the vibrating base (LAMMPS: fix ave/chunk
# over an atom-style variable z - z_wall(t)), with block standard errors on both sides.
# Further arguments key=value override scene keys of both runs (e.g. law.mu=10 law.kappa=0.75).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build/release}
t_eq=${2:-20}
t_s=${3:-20}
extra=()
for kv in "${@:4}"; do extra+=(--set "$kv"); done
stickslip=$build/stickslip
command -v lmp >/dev/null || bash "$here/compare.sh" --install-only
export OMP_NUM_THREADS=1
pin=(); command -v taskset >/dev/null && pin=(taskset -c "${STICKSLIP_CORE:-0}")
work=$(mktemp -d /tmp/stickslip-lammps-stats.XXXXXX)
echo "# work directory: $work"
stages="[{\"name\":\"equilibrate\",\"duration\":$t_eq,\"steps_per_tc\":10,\"sample\":false},{\"name\":\"sample\",\"duration\":$t_s,\"steps_per_tc\":10,\"sample\":true}]"
common=(--scene "$here/scene.json" --set "stages=$stages" --set bin_width=1 --set blocks=10 --set sample_interval=0.01 "${extra[@]}")
"$stickslip" bed "${common[@]}" --export-lammps "$work/in.bed" 2>/dev/null
# Profile of T_z over the sampled stage (the last run of the deck), every 0.01 time units.
dt=$(awk '/^timestep/ {t=$2} END {print t}' "$work/in.bed")
every=$(python3 -c "import sys; print(max(1, round(0.01 / float(sys.argv[1]))))" "$dt")
steps=$(awk '/^run/ {s=$2} END {print s}' "$work/in.bed")
python3 - "$work/in.bed" "$every" "$steps" <<'PY'
import sys
path, every, steps = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
lines = open(path).read().splitlines()
last_run = max(i for i, l in enumerate(lines) if l.startswith("run "))
# Ten blocks (one output each) for standard errors, as stickslip's profile errors.
nrepeat = max(1, steps // 10 // every)
nfreq = nrepeat * every
# Bins of z measured from the vibrating base, as stickslip's: the wiggle wall is at
# A (1 - cos(2 pi t / P)), and an atom-style variable gives each atom its 1 d bin above it.
wiggle = [l.split() for l in lines if " wiggle z " in l]
if not wiggle:
    sys.exit("compare_stats.sh: the deck has no wiggle wall")
w = wiggle[0]
amplitude, period = w[w.index("wiggle") + 2], w[w.index("wiggle") + 3]
extra = [f"variable zwall equal {amplitude}*(1.0-cos(2.0*PI*time/{period}))",
         "variable zbin atom floor(z-v_zwall)+1",
         "compute zc all chunk/atom v_zbin nchunk once limit 1000 exact ids every",
         "variable vz2 atom vz*vz",
         f"fix tz all ave/chunk {every} {nrepeat} {nfreq} zc density/number vz v_vz2 file tz.profile",
         f"thermo {every}"]
lines[last_run:last_run] = extra
open(path, "w").write("\n".join(lines) + "\n")
PY
(cd "$work" && "${pin[@]}" lmp -in in.bed -log lammps.log -screen none)
"${pin[@]}" "$stickslip" bed "${common[@]}" --out "$work/stickslip" --quiet 2>/dev/null
python3 - "$work" <<'PY'
import json, math, sys
work = sys.argv[1]
s = json.load(open(f"{work}/stickslip/summary.json"))
u0 = s["U_0"]
# LAMMPS thermo of the last run: step time ke rke
rows, cur = [], None
for line in open(f"{work}/lammps.log"):
    p = line.split()
    if p[:4] == ["Step", "Time", "KinEng", "c_rke"]:
        cur = []
        rows.append(cur)
        continue
    if cur is not None:
        try:
            cur.append([float(x) for x in p[:4]])
        except ValueError:
            cur = None
data = rows[-1][1:]
def blocks(xs, n=10):
    m = len(xs) // n
    return [xs[i * m:(i + 1) * m] for i in range(n)]
ke = [r[2] for r in data]; rke = [r[3] for r in data]
K = sum(ke) / sum(rke)
kb = [sum(a) / sum(b) for a, b in zip(blocks(ke), blocks(rke))]
mean = sum(kb) / len(kb)
err = math.sqrt(sum((x - mean) ** 2 for x in kb) / (len(kb) - 1) / len(kb))
print(f"K_N (whole bed, <KE_T>/<KE_R>):  stickslip {s['K_number_weighted']:.4f} +- {s['K_number_weighted_stderr']:.4f}"
      f"   lammps {K:.4f} +- {err:.4f}   ({len(data)} lammps samples, {s['samples']} stickslip samples)")
n = s["N"]
# stickslip: from its profiles, sum over bins of count x (T_x + T_y + T_z + mean-flow energy).
prof = [l for l in open(f"{work}/stickslip/profiles.csv") if not l.startswith("#")]
hdr = {k: i for i, k in enumerate(prof[0].strip().split(","))}
tot = cnt = 0.0
for line in prof[1:]:
    p = line.strip().split(",")
    c = float(p[hdr["count"]])
    t = sum(float(p[hdr[k]]) for k in ("T_x", "T_y", "T_z"))
    t += 0.5 * sum(float(p[hdr[k]]) ** 2 for k in ("mean_vx", "mean_vy", "mean_vz"))
    tot += c * t
    cnt += c
print(f"KE_T per particle / U_0^2:       stickslip {tot / cnt:.4f}   lammps {sum(ke) / len(ke) / n / u0**2:.4f}")
# T_z profiles with block standard errors, z from the vibrating base in both. LAMMPS: the blocks
# of tz.profile (chunk ncount density vz vz2; chunk k = [k - 1, k) d); stickslip: profiles.csv
# T_z and T_z_err.
blocks_l, block = [], None
for line in open(f"{work}/tz.profile"):
    if line.startswith("#"):
        continue
    p = line.split()
    if len(p) == 3:
        block = {}
        blocks_l.append(block)
        continue
    r = [float(x) for x in p]
    if r[1] > 0:
        block[round(r[0]) - 1] = 0.5 * (r[4] - r[3] ** 2) / u0**2
def mean_err(xs):
    m = sum(xs) / len(xs)
    e = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs)) if len(xs) > 1 else math.nan
    return m, e
lmp = {}
for z in {z for b in blocks_l for z in b}:
    xs = [b[z] for b in blocks_l if z in b]
    if len(xs) >= 2:
        lmp[z] = mean_err(xs)
ours = {}
lines = [l for l in open(f"{work}/stickslip/profiles.csv") if not l.startswith("#")]
head = lines[0].strip().split(",")
col = {k: i for i, k in enumerate(head)}
for line in lines[1:]:
    p = line.strip().split(",")
    err = float(p[col["T_z_err"]]) if p[col["T_z_err"]] else math.nan
    ours[round(float(p[col["z"]]) - 0.5)] = (float(p[col["count"]]), float(p[col["T_z"]]), err)
print(f"T_z = 1/2 <(v_z - <v_z>)^2>/U_0^2 +- standard error over blocks ({len(blocks_l)} lammps blocks, "
      f"{s['blocks']} stickslip blocks); bins with > 1000 stickslip particle-samples")
print("z_bin   T_z(stickslip)          T_z(lammps)             difference/combined error")
chi2 = []
for z in sorted(ours):
    if z in lmp and ours[z][0] > 1000 and not math.isnan(ours[z][2]):
        a, ea = ours[z][1], ours[z][2]
        b, eb = lmp[z]
        d = (a - b) / math.hypot(ea, eb)
        chi2.append(d * d)
        if z % 5 == 0:
            print(f"{z:5d}   {a:.4f} +- {ea:.4f}      {b:.4f} +- {eb:.4f}      {d:+.2f}")
if chi2:
    print(f"all {len(chi2)} bins: chi2/bin = {sum(chi2) / len(chi2):.2f} (neighbouring bins are correlated)")
PY
