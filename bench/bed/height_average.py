#!/usr/bin/env python3
"""K = KE_T/KE_R of a bed run recomputed from its profiles.csv with the product's height average
(bulk/sampling/sampler.cpp height_average): the mean over the populated bins below h whose upper edge lies
above R = d/2 (a bin entirely below R holds only centres overlapping the base, i.e. soft contacts in
progress). For runs made before that rule (their summary.json counted the bin below R).

    python3 bench/bed/height_average.py DIR [DIR ...]     (h = the run's bed_height from summary.json)

Standard library only. Prints DIR, h, K_summary (as recorded), K (z >= R).
"""
import csv
import json
import os
import sys


def height_average_k(profile_path, h, radius=0.5):
    rows = [line for line in open(profile_path) if not line.startswith("#")]
    ke_t = ke_r = 0.0
    bins = list(csv.DictReader(rows))
    width = float(bins[1]["z"]) - float(bins[0]["z"])
    for r in bins:
        z = float(r["z"])
        if z >= h:
            break
        if float(r["count"]) <= 1 or z + 0.5 * width <= radius:
            continue
        ke_t += float(r["T_x"]) + float(r["T_y"]) + float(r["T_z"])
        ke_r += float(r["T_Rx"]) + float(r["T_Ry"]) + float(r["T_Rz"])
    return ke_t / ke_r


def main(dirs):
    print("dir,bed_height,K_summary,K_z_ge_R")
    for d in dirs:
        s = json.load(open(os.path.join(d, "summary.json")))
        k = height_average_k(os.path.join(d, "profiles.csv"), s["bed_height"], 0.5 * s["scene"]["law"]["diameter"])
        print(f"{d},{s['bed_height']},{s['K']:.4f},{k:.4f}")


if __name__ == "__main__":
    main(sys.argv[1:])
