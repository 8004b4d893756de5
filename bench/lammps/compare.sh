#!/usr/bin/env bash
# Side-by-side: `stickslip bed` against LAMMPS (Debian lammps, serial, one core) on one scene.
#
#   bench/lammps/compare.sh [BUILD_DIR] [SCENE] [TIME]
#
# Installs lammps if `lmp` is missing, generates both inputs from SCENE (default
# bench/lammps/scene.json: 1600 spheres, 20d x 20d, Nd^2 = 4, k_n = 1e8, kappa = 2/7, mu = 0.5,
# e_n = 0.95, wiggle wall, dt = t_c/10), gives LAMMPS its best neighbour skin (short tuning runs
# over several skins with `neigh_modify delay 0 every 1 check yes`, bin style), runs both for the
# same simulated time TIME on one core, and prints particle-steps per second of each and the ratio.
set -euo pipefail
install_lammps() {
  if ! command -v lmp >/dev/null; then
    echo "compare.sh: installing lammps" >&2
    sudo_cmd=(); [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
    DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq lammps >/dev/null
  fi
}
if [[ ${1:-} == --install-only ]]; then install_lammps; exit 0; fi
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build/release}
scene=${2:-$here/scene.json}
time_total=${3:-2.0}
stickslip=$build/stickslip
[[ -x $stickslip ]] || { echo "compare.sh: build stickslip first (cmake --preset release && cmake --build --preset release)" >&2; exit 1; }
install_lammps
pin=(); command -v taskset >/dev/null && pin=(taskset -c 0)
export OMP_NUM_THREADS=1
work=$(mktemp -d /tmp/stickslip-lammps.XXXXXX)
echo "# work directory: $work"
echo "# date: $(date -u +%Y-%m-%dT%H:%MZ)  machine: $(uname -n), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc --all) cores"
echo "# lammps: $(lmp -h | grep -m1 'Large-scale' || true) $(dpkg-query -W -f='${Version}' lammps 2>/dev/null || true)"
echo "# stickslip: $($stickslip --version)"

# One scene -> both inputs. The tuning runs are 1/10 of the time.
"$stickslip" bed --scene "$scene" --time "$time_total" --export-lammps "$work/in.bed" 2>/dev/null
"$stickslip" bed --scene "$scene" --time "$(python3 -c "import sys; print(float(sys.argv[1]) / 10)" "$time_total")" --export-lammps "$work/in.tune" 2>/dev/null
cp "$work/in.bed.data" "$work/in.tune.data"

lammps_rate() {  # log file -> particle-steps per second from "Loop time of X on 1 procs for S steps with N atoms"
  awk '/^Loop time of/ {t=$4; s=$9; n=$12} END {if (t > 0) printf "%.6g\n", s*n/t}' "$1"
}

# LAMMPS's best settings: the neighbour skin tuned over a range whose optimum is inside it, and the
# deck as exported (top wall in the fix list, as the scene has one) or without the top wall (no
# particle reaches H = 1000 d; stickslip leaves it out of the force loop while that holds).
sed '/^fix top /d' "$work/in.tune" > "$work/in.tune_notop"
sed '/^fix top /d' "$work/in.bed" > "$work/in.bed_notop"
best_skin=0.2; best_rate=0; best_deck=in.bed
for deck in tune tune_notop; do
  for skin in 0.1 0.2 0.3 0.5 0.7 1.0 1.5; do
    (cd "$work" && "${pin[@]}" lmp -in in.$deck -var skin $skin -log "${deck}_$skin.log" -screen none)
    rate=$(lammps_rate "$work/${deck}_$skin.log")
    echo "# lammps tuning: $deck neighbor $skin bin -> $rate particle-steps/s"
    if awk -v a="$rate" -v b="$best_rate" 'BEGIN{exit !(a > b)}'; then
      best_rate=$rate; best_skin=$skin; best_deck=in.${deck/tune/bed}
    fi
  done
done
echo "# lammps best: $best_deck, neighbor $best_skin"

(cd "$work" && "${pin[@]}" lmp -in "$best_deck" -var skin "$best_skin" -var thermo 10000 -log lammps.log -screen none)
lmp_rate=$(lammps_rate "$work/lammps.log")
"${pin[@]}" "$stickslip" bed --scene "$scene" --time "$time_total" --out "$work/stickslip" --no-plots --quiet 2>/dev/null
ss_rate=$(python3 -c "import json,sys; print('%.6g' % json.load(open(sys.argv[1]))['particle_steps_per_second'])" "$work/stickslip/summary.json")
steps=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$work/stickslip/summary.json")
echo "simulated time: $time_total  steps: $steps  (dt = t_c/10)"
echo "lammps    particle-steps/s: $lmp_rate  ($best_deck, neighbor $best_skin bin, neigh_modify delay 0 every 1 check yes)"
echo "stickslip particle-steps/s: $ss_rate  (skin $(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['scene']['skin'])" "$work/stickslip/summary.json"))"
echo "ratio stickslip/lammps: $(python3 -c "import sys; print('%.2f' % (float(sys.argv[1]) / float(sys.argv[2])))" "$ss_rate" "$lmp_rate")"
