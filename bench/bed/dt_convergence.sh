#!/usr/bin/env bash
# How K of the vibrated bed depends on the time step: one state equilibrated 100 time units at
# t_c/10 (same seed, so the same state for every N), then 10 units to relax and 20 sampled at
# t_c/N for each N. κ = 3/4, μ = 10, e_n = 0.95, Nd² = 4, 20 d × 20 d (the default scene otherwise).
#
#   bench/bed/dt_convergence.sh [BUILD_DIR] [WORK_DIR] [N ...]      (default N: 10 100 300 1000)
#   ENGINE=event bench/bed/dt_convergence.sh [BUILD_DIR] [WORK_DIR] [N ...]
#
# Cost on one core here: 1 min (N = 10), 3 min (100), 6.5 min (300), 21 min (1000).
# Writes WORK_DIR/N<N>/ (the bed outputs) and prints a CSV table of K against N on stdout.
# With ENGINE=event the same plan runs on the event-driven engine (a few seconds each): the verlet
# collision map at each N (the soft DEM's binary collisions at that dt), then the reference map
# (dt → 0) as the row N = ref; outputs in WORK_DIR/event_N<N>/.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build/release}
work=${2:-/tmp/stickslip-dt-convergence}
shift $(( $# >= 2 ? 2 : $# )) || true
steps=("$@"); [[ ${#steps[@]} -gt 0 ]] || steps=(10 100 300 1000)
engine=${ENGINE:-soft}
mkdir -p "$work"
if [[ $engine == event ]]; then
  prefix=event_N
  steps+=(ref)
else
  prefix=N
fi
for n in "${steps[@]}"; do
  extra=()
  if [[ $engine == event ]]; then
    extra=(--set engine=event)
    if [[ $n == ref ]]; then extra+=(--set event_map=reference); else extra+=(--set event_map=verlet --set "event_map_steps_per_tc=$n"); fi
  fi
  [[ $n == ref ]] && n_stage=100 || n_stage=$n
  stages="[{\"name\":\"equilibrate\",\"duration\":100,\"steps_per_tc\":10,\"sample\":false},{\"name\":\"relax\",\"duration\":10,\"steps_per_tc\":$n_stage,\"sample\":false},{\"name\":\"sample\",\"duration\":20,\"steps_per_tc\":$n_stage,\"sample\":true}]"
  [[ -f $work/$prefix$n/summary.json ]] || "$build/stickslip" bed --quiet --no-plots --set law.mu=10 --set law.kappa=0.75 \
    --set "stages=$stages" --set checkpoint_interval=10 "${extra[@]}" --out "$work/$prefix$n"
done
python3 - "$work" "$prefix" "${steps[@]}" <<'PY'
import json, sys
work, prefix, steps = sys.argv[1], sys.argv[2], sys.argv[3:]
first = json.load(open(f"{work}/{prefix}{steps[0]}/summary.json"))
print("# stickslip bed: K against the time step of the sampled stage (bench/bed/dt_convergence.sh), engine " + first.get("engine", "soft"))
print(f"# code_version: {first['code_version']}")
print(f"# command of N={steps[0]}: {first['command']}")
print("# K = height-averaged KE_T/KE_R; K_N = whole-bed sum ratio; +- = 10-block standard errors over 20 sampled time units")
print("steps_per_tc,dt,K,K_stderr,K_N,K_N_stderr,beta_q1,beta_q2,beta_q3,T_o_fit,T_o_fit_stderr,wall_seconds")
for n in steps:
    s = json.load(open(f"{work}/{prefix}{n}/summary.json"))
    if s.get("engine") == "event":  # the dt of the collision map (0: the reference map)
        dt = 0.0 if n == "ref" else s["t_c"] / float(n)
    else:
        dt = s["dt"][-1] if isinstance(s["dt"], list) else s["dt"]
        if isinstance(dt, dict):
            dt = dt.get("dt", dt)
    print(f"{n},{dt},{s['K']:.4f},{s['K_stderr']:.4f},{s['K_number_weighted']:.4f},{s['K_number_weighted_stderr']:.4f},"
          f"{s['beta_q1']:.4f},{s['beta_q2']:.4f},{s['beta_q3']:.4f},{s['T_o_fit']:.3f},{s['T_o_fit_stderr']:.3f},{s['wall_seconds']:.3g}")
PY
