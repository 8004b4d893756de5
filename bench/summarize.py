#!/usr/bin/env python3
"""Markdown table of bench_contact_kernel results: median ns per contact evaluation for each
variant (rows) and kernel (columns), and the ratio to the frictionless overlap-rule pair kernel
of the same column.

  bench_contact_kernel --benchmark_min_time=0.2 --benchmark_repetitions=5 \\
      --benchmark_report_aggregates_only=true --benchmark_out=out.json --benchmark_out_format=json
  bench/summarize.py out.json

`per_contact` is a rate counter, so it is CPU time per contact (less sensitive than wall time
to the other jobs on a shared machine).
"""
import json
import sys

KERNELS = ["single", "batch_aos", "batch_soa", "batch_soa_simd", "batch_sorted"]
BASELINE = "frictionless/overlap/pair"


def main():
    data = json.load(open(sys.argv[1]))
    median = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        kernel, variant = b["run_name"].split("/", 1)
        median[(kernel, variant)] = b["per_contact"] * 1e9
    variants = list(dict.fromkeys(v for _, v in median))
    kernels = [k for k in KERNELS if any(k == kk for kk, _ in median)]
    print("| variant | " + " | ".join(f"{k} ns (ratio)" for k in kernels) + " |")
    print("|---|" + "---:|" * len(kernels))
    for v in variants:
        cells = []
        for k in kernels:
            if (k, v) not in median:
                cells.append("–")
                continue
            base = median.get((k, BASELINE)) or median.get(("batch_aos", BASELINE))
            cells.append(f"{median[(k, v)]:.2f} ({median[(k, v)] / base:.2f})")
        print(f"| {v} | " + " | ".join(cells) + " |")
    ctx = data["context"]
    print(f"\n{ctx['date']}, {ctx['num_cpus']} CPUs at {ctx['mhz_per_cpu']} MHz, "
          f"load average {', '.join(f'{x:.2f}' for x in ctx.get('load_avg', []))}")


if __name__ == "__main__":
    main()
