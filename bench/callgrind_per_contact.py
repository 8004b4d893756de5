#!/usr/bin/env python3
"""Instructions, conditional branches and simulated branch mispredictions per contact evaluation
of the batched kernels of bench_contact_kernel, counted by callgrind (deterministic, unlike the
timings on a shared machine).

  bench/callgrind_per_contact.py build/release/bench/bench_contact_kernel [filter-regex]

Each batched benchmark runs under `valgrind --tool=callgrind --branch-sim=yes` with collection
switched on only inside evaluate_batch_*; the counts of that function are divided by its number
of calls times the contacts per call (10^5). Branch mispredictions come from callgrind's simple
predictor model: a trend, not the real CPU's number.
"""
import re
import subprocess
import sys
import tempfile

CONTACTS_PER_CALL = 100000


def run(binary, name):
    with tempfile.NamedTemporaryFile(suffix=".callgrind") as out:
        subprocess.run(
            ["valgrind", "--tool=callgrind", "--branch-sim=yes", f"--callgrind-out-file={out.name}",
             "--toggle-collect=*evaluate_batch_*", binary, f"--benchmark_filter=^{re.escape(name)}$",
             "--benchmark_min_time=0.001"],
            check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        text = open(out.name).read()
    events = re.search(r"^events: (.*)$", text, re.M).group(1).split()
    totals = [int(x) for x in re.search(r"^totals: (.*)$", text, re.M).group(1).split()]
    # Function names are compressed: "(id) name" the first time, "(id)" afterwards.
    names = dict(re.findall(r"\((\d+)\) ([^\n]+)", text))
    calls = sum(int(n) for fid, n in re.findall(r"^cfn=\((\d+)\)[^\n]*\ncalls=(\d+)", text, re.M)
                if "evaluate_batch_" in names.get(fid, ""))
    counts = dict(zip(events, totals))
    per = CONTACTS_PER_CALL * calls
    return {k: counts.get(k, 0) / per for k in ("Ir", "Bc", "Bcm")}, calls


def main():
    binary = sys.argv[1]
    pattern = re.compile(sys.argv[2] if len(sys.argv) > 2 else "^batch_")
    names = subprocess.run([binary, "--benchmark_list_tests=true"], check=True, capture_output=True,
                           text=True).stdout.split()
    print(f"| benchmark | Ir/contact | branches/contact | mispredicted/contact | calls |")
    print(f"|---|---:|---:|---:|---:|")
    for name in names:
        if not pattern.search(name):
            continue
        c, calls = run(binary, name)
        print(f"| {name} | {c['Ir']:.1f} | {c['Bc']:.2f} | {c['Bcm']:.3f} | {calls} |", flush=True)


if __name__ == "__main__":
    main()
