#!/usr/bin/env bash
# Statistics side by side: `stickslip bed` and LAMMPS on the same scene from the same initial state,
# both through stickslip's one analysis (export -> lmp -> stickslip analyze), then compared.
#
#   [STICKSLIP_CORE=c] [LMP_CORE=c] bench/lammps/compare_stats.sh [BUILD_DIR] [EQUILIBRATE] [SAMPLE] [WINDOW] [key=value ...]
#
# Scene: bench/lammps/scene.json with two stages at dt = t_c/10: EQUILIBRATE (default 20) not
# sampled, then SAMPLE (default 10) sampled; LAMMPS dumps every step over the first WINDOW
# (default 5) of the sampled stage for its contacts. Further key=value override scene keys.
# Prints K, K_number_weighted, KE_T, KE_R with their block errors, the T_z and T_R,z profiles
# bin by bin (difference over the combined error), and the binary pair beta quartiles and its
# binned distribution (counting errors) of both runs (bench/lammps/compare_outputs.py).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=${1:-$root/build/release}
t_eq=${2:-20}
t_s=${3:-10}
window=${4:-5}
extra=()
for kv in "${@:5}"; do extra+=(--set "$kv"); done
stickslip=$build/stickslip
command -v lmp >/dev/null || bash "$here/compare.sh" --install-only
export OMP_NUM_THREADS=1
pin_s=(); pin_l=()
if command -v taskset >/dev/null; then pin_s=(taskset -c "${STICKSLIP_CORE:-0}"); pin_l=(taskset -c "${LMP_CORE:-1}"); fi
work=$(mktemp -d /tmp/stickslip-lammps-stats.XXXXXX)
echo "# work directory: $work"
echo "# date: $(date -u +%Y-%m-%dT%H:%MZ)  machine: $(uname -n), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
stages="[{\"name\":\"equilibrate\",\"duration\":$t_eq,\"steps_per_tc\":10,\"sample\":false},{\"name\":\"sample\",\"duration\":$t_s,\"steps_per_tc\":10,\"sample\":true}]"
common=(--scene "$here/scene.json" --set "stages=$stages" --set bin_width=1 --set blocks=10 --set sample_interval=0.01 "${extra[@]}")
"$stickslip" bed "${common[@]}" --export-lammps "$work/in.bed" --lammps-contact-window "$window" --lammps-dump-limit 100
(cd "$work" && "${pin_l[@]}" lmp -in in.bed -log lammps.log -screen none) &
lmp_pid=$!
"${pin_s[@]}" "$stickslip" bed "${common[@]}" --out "$work/stickslip" --no-plots --quiet
wait "$lmp_pid"
"$stickslip" analyze --lammps "$work" --out "$work/lammps" --no-plots
python3 "$here/compare_outputs.py" "$work/stickslip" "$work/lammps"
