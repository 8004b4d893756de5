#!/usr/bin/env python3
"""Simulated time per wall second of the whole `stickslip bed` process, event engine over soft DEM,
measured side by side in one run, both from the CLI as a user runs them (default threads, default
outputs, --no-plots):

  event: the default scene, 10 time units to equilibrate + 20 sampled (--set engine=event);
  soft:  1 sampled time unit at t_c/100 from a settled bed: the default scene with a 1-unit sampling
         stage, equilibrated for 20 units by the event engine and stopped at the stage's end
         (--stop-at 20), then continued by the soft DEM (--restart DIR --set engine=soft).

Each is timed `--repeats` times (the median is reported); ratio = (30 / t_event) / (1 / t_soft), of
the wall time and, for a loaded machine, of the CPU time (user + system of all the process's threads).
Extra arguments after `--` go to both runs (e.g. `-- --keep none`).

usage: python3 bench/bed/whole_process_ratio.py build/release/stickslip WORKDIR [--repeats 3] [-- ARGS]
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time


def timed(argv):
    """Wall seconds and CPU seconds (user + system, all threads) of one process (argument vector, no shell)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    extra = []
    if "--" in sys.argv:
        k = sys.argv.index("--")
        sys.argv, extra = sys.argv[:k], sys.argv[k + 1:]
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("stickslip")
    ap.add_argument("workdir")
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    if a.repeats < 1:
        sys.exit("parameter --repeats = %d is not accepted; required: >= 1" % a.repeats)
    os.makedirs(a.workdir, exist_ok=True)
    common = ["--quiet", "--no-plots"] + extra
    event_time, soft_time = 30.0, 1.0
    settled = os.path.join(a.workdir, "settled")
    shutil.rmtree(settled, ignore_errors=True)
    subprocess.run([a.stickslip, "bed", "--set", "engine=event", "--set", "stages.1.duration=1", "--stop-at", "20",
                    "--out", settled, "--quiet", "--no-plots"], check=True, stderr=subprocess.PIPE)
    t_event, t_soft = [], []
    for r in range(a.repeats):
        ev, so = os.path.join(a.workdir, "event"), os.path.join(a.workdir, "soft")
        shutil.rmtree(ev, ignore_errors=True)
        shutil.rmtree(so, ignore_errors=True)
        t_event.append(timed([a.stickslip, "bed", "--set", "engine=event", "--set", "stages.0.duration=10",
                              "--set", "stages.1.duration=20", "--out", ev] + common))
        t_soft.append(timed([a.stickslip, "bed", "--restart", settled, "--set", "engine=soft", "--out", so] + common))
    te, ts = statistics.median(w for w, _ in t_event), statistics.median(w for w, _ in t_soft)
    ce, cs = statistics.median(c for _, c in t_event), statistics.median(c for _, c in t_soft)
    for name, d in (("event", ev), ("soft", so)):
        s = json.load(open(os.path.join(d, "summary.json")))
        size = sum(os.path.getsize(os.path.join(d, f)) for f in os.listdir(d))
        print("%-5s engine wall %.3f s of the run's simulated %.4g (summary.json wall_seconds); directory %.1f MB"
              % (name, s["wall_seconds"], s["simulated_time"] - (20.0 if name == "soft" else 0.0), size / 1e6))
    print("event: %g time units, whole process %.3f s wall, %.3f s CPU (runs: %s) -> %.4g time units per wall second"
          % (event_time, te, ce, ", ".join("%.3f" % w for w, _ in t_event), event_time / te))
    print("soft:  %g time unit at t_c/100, whole process %.3f s wall, %.3f s CPU (runs: %s) -> %.4g time units per "
          "wall second" % (soft_time, ts, cs, ", ".join("%.3f" % w for w, _ in t_soft), soft_time / ts))
    print("ratio event/soft (whole process): %.0f of the wall time, %.0f of the CPU time"
          % ((event_time / te) / (soft_time / ts), (event_time / ce) / (soft_time / cs)))


if __name__ == "__main__":
    main()
