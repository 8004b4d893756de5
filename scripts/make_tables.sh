#!/usr/bin/env bash
# Regenerates the shipped β tables in data/tables/ (the paper's grid). Run from the project root after
# building; each file's header records the exact command and code version.
set -euo pipefail
B=${STICKSLIP:-build/release/stickslip}
$B table --paper --out data/tables/beta_reference.csv --boundaries data/tables/regimes_reference.csv
$B table --paper --integrator verlet --steps-per-tc 10 --phases 16 --out data/tables/beta_verlet_N10.csv
$B table --paper --integrator verlet --steps-per-tc 100 --phases 16 --out data/tables/beta_verlet_N100.csv
