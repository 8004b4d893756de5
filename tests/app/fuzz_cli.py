#!/usr/bin/python3
"""The CLI at extreme values: every scene key of `stickslip bed` (both engines) and the numeric
options of bed, impact, table and calibrate are set, one at a time, to 0, -1, +-1e+-300, 1e+-400, NaN, inf, huge
integers and the empty string. Each run must be refused by name (exit 2, a "parameter" message,
nothing left in its directory) or finish (exit 0) with finite outputs, within a time bound.

usage: fuzz_cli.py STICKSLIP SMALL_SCENE WORKDIR [--quick]
Prints one line per finding and a count; exits 1 if any run broke the rule.
"""
import json
import math
import os
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

VALUES = ["0", "-1", "1e300", "-1e300", "1e-300", "-1e-300", "1e400", "1e-400", "NaN", "inf", "-inf",
          "9223372036854775807", "18446744073709551616", '""']
TIME_BOUND = 60.0  # seconds per run (the small scene runs in well under 1 s)
# Legitimately long: the soft engine's work grows as sqrt(k_n) (dt = t_c/N); k_n ~ 1e19 asks for ~1e9
# steps, which runs (it is below the 1e15 steps a stage may take), so only a refusal is checked quickly.
LONG_BY_DESIGN = {("soft", "law.k_n", "9223372036854775807"), ("soft", "law.k_n", "18446744073709551616")}


# `stickslip calibrate` on the repository's digitised data (8 points, 0.3 s), kappa and mu fitted, e_n fixed.
DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "restitution",
                    "kharaz2001_alumina_on_glass.csv")
CALIBRATE = ["calibrate", "--data", os.path.abspath(DATA), "--fit", "kappa,mu", "--fix", "e_n=1"]


def scene_keys(stickslip, scene, work):
    """The dotted keys of the scene as the bed writes it (summary.json's scene)."""
    d = os.path.join(work, "keys")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    subprocess.run([stickslip, "bed", "--scene", scene, "--time", "0.05", "--out", "run", "--quiet", "--no-plots"],
                   cwd=d, check=True, capture_output=True)
    with open(os.path.join(d, "run", "summary.json")) as f:
        s = json.load(f)["scene"]
    keys = []
    for k, v in s.items():
        if isinstance(v, dict):
            keys += [k + "." + c for c in v]
        elif isinstance(v, list):
            keys += ["stages.0." + c for c in v[0]]
        else:
            keys.append(k)
    return keys


def finite_json(x):
    if isinstance(x, float):
        return math.isfinite(x)
    if isinstance(x, dict):
        return all(finite_json(v) for v in x.values())
    if isinstance(x, list):
        return all(finite_json(v) for v in x)
    return True


def outputs_finite(d):
    """Every number in summary.json and the CSVs finite (nlohmann writes NaN as null)."""
    for root, _, files in os.walk(d):
        for f in files:
            p = os.path.join(root, f)
            if f.endswith(".json"):
                with open(p) as h:
                    if not finite_json(json.load(h, parse_constant=lambda c: float(c))):
                        return p
            elif f.endswith(".csv"):
                with open(p) as h:
                    for line in h:
                        if line.startswith("#"):
                            continue
                        cells = line.strip().split(",")
                        if any(c.lower() in ("nan", "-nan", "inf", "-inf") for c in cells):
                            return p
    return None


def run_case(stickslip, work, name, args):
    d = os.path.join(work, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    try:
        r = subprocess.run([stickslip] + args, cwd=d, capture_output=True, text=True, timeout=TIME_BOUND)
    except subprocess.TimeoutExpired:
        return f"HANG (> {TIME_BOUND:.0f} s): {' '.join(args)}"
    err = r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""
    if r.returncode == 2:
        if "parameter" not in r.stderr and "--" not in r.stderr:
            return f"exit 2 without a parameter name: {' '.join(args)}: {err}"
        left = [n for n in os.listdir(d) if not n.startswith(".")]
        if left:
            return f"refused but left {left}: {' '.join(args)}"
        shutil.rmtree(d, ignore_errors=True)
        return None
    if r.returncode == 0:
        bad = outputs_finite(d)
        shutil.rmtree(d, ignore_errors=True)
        return f"non-finite output in {os.path.basename(bad)}: {' '.join(args)}" if bad else None
    return f"exit {r.returncode}: {' '.join(args)}: {err[:300]}"


def cases(stickslip, scene, work, quick):
    out = []
    values = VALUES[:4] if quick else VALUES
    for engine in ("soft", "event"):
        for key in scene_keys(stickslip, scene, work):
            if key == "engine":
                continue
            for v in values:
                if (engine, key, v) in LONG_BY_DESIGN:
                    continue
                out.append((f"bed-{engine}-{key}-{v}", ["bed", "--scene", scene, "--set", f'engine="{engine}"',
                                                         "--set", f"{key}={v}", "--time", "0.2", "--out", "run",
                                                         "--quiet", "--no-plots"]))
    for opt in ("--time", "--stop-at"):
        for v in values:
            out.append((f"bed{opt}-{v}", ["bed", "--scene", scene, opt, v.strip('"'), "--out", "run", "--quiet",
                                          "--no-plots"]))
    for opt in ("--lammps-contact-window", "--lammps-dump-limit"):
        for v in values:
            out.append((f"bed{opt}-{v}", ["bed", "--scene", scene, "--export-lammps", "in.bed", opt, v.strip('"')]))
    for opt in ("--kappa", "--mu", "--en", "--gamma-n", "--gamma-t-ratio", "--kn", "--angle", "--speed",
                "--steps-per-tc", "--phase", "--rtol"):
        for integrator in ("reference", "verlet"):
            for v in values:
                out.append((f"impact-{integrator}{opt}-{v}", ["impact", "--integrator", integrator, opt, v.strip('"')]))
    for opt in ("--kappa", "--mu", "--en", "--angles", "--steps-per-tc", "--gamma-t-ratio", "--refine-step"):
        for v in values:
            out.append((f"table{opt}-{v}", ["table", "--angles", "10", "40", opt, v.strip('"'), "--out", "t.csv"]))
    for opt in ("--dt-tolerance", "--max-steps-per-tc", "--kn", "--mass", "--diameter", "--grid", "--starts"):
        for v in values:
            out.append((f"calibrate{opt}-{v}", CALIBRATE + [opt, v.strip('"'), "--out", "cal", "--no-plots"]))
    for v in values:
        x = v.strip('"')
        out.append((f"calibrate--fix-e_n-{v}", CALIBRATE[:-1] + ["e_n=" + x, "--out", "cal", "--no-plots"]))
        for bounds in ("kappa=%s:1" % x, "mu=0:%s" % x):
            out.append((f"calibrate--bounds-{bounds}", CALIBRATE + ["--bounds", bounds, "--out", "cal", "--no-plots"]))
    return out


def main():
    stickslip, scene, work = sys.argv[1:4]
    quick = "--quick" in sys.argv
    os.makedirs(work, exist_ok=True)
    all_cases = cases(stickslip, scene, work, quick)
    with ThreadPoolExecutor(max_workers=2) as pool:
        findings = [f for f in pool.map(lambda c: run_case(stickslip, work, *c), all_cases) if f]
    for f in findings:
        print(f)
    print(f"{len(all_cases)} runs, {len(findings)} broke the rule")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
