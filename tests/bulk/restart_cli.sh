#!/bin/sh
# `stickslip bed` run to the end vs stopped half-way (--stop-at, as if killed after a checkpoint)
# and continued with --restart: the final checkpoints (the whole state) are byte-identical and so
# are the contact records; a truncated checkpoint is refused with a non-zero exit.
set -eu
exe=$1; scene=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
"$exe" bed --scene "$scene" --out "$work/full" --quiet --no-plots 2>/dev/null
"$exe" bed --scene "$scene" --out "$work/split" --quiet --no-plots --stop-at 1.3 2>/dev/null
test ! -e "$work/split/summary.json"
"$exe" bed --restart "$work/split" --quiet --no-plots 2>/dev/null
cmp "$work/full/checkpoint.bin" "$work/split/checkpoint.bin"
grep -v '^#' "$work/full/contacts.csv" > "$work/a.csv"
grep -v '^#' "$work/split/contacts.csv" > "$work/b.csv"
cmp "$work/a.csv" "$work/b.csv"
test "$(wc -l < "$work/a.csv")" -gt 10
# Corrupt checkpoint: refused, nothing written.
"$exe" bed --scene "$scene" --out "$work/bad" --quiet --no-plots --stop-at 0.5 2>/dev/null
head -c 1000 "$work/bad/checkpoint.bin" > "$work/bad/c" && mv "$work/bad/c" "$work/bad/checkpoint.bin"
if "$exe" bed --restart "$work/bad" --quiet --no-plots 2>"$work/err"; then exit 1; fi
grep -q checkpoint "$work/err"
test ! -e "$work/bad/summary.json"
echo "restart_cli: ok"
