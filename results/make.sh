#!/usr/bin/env bash
# Remakes every shipped result with the commands results/README.md lists.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
ares=target/release/ares
for e in obstacle-avoidance homing exploration wall-following; do
  rm -rf "results/$e"
  $ares evolve "experiments/$e.toml" --out "results/$e" --quiet
  $ares validate "results/$e" --quiet
  $ares plot "results/$e"
done
rm -rf results/reality-gap
for v in zero matched double; do
  $ares evolve "experiments/reality-gap/$v.toml" --out "results/reality-gap/$v" --quiet
  $ares validate "results/reality-gap/$v" --quiet
  $ares plot "results/reality-gap/$v"
done
$ares validate --matrix results/reality-gap/zero results/reality-gap/matched \
  results/reality-gap/double --trials 200 --out results/reality-gap/matrix.json --quiet
$ares plot results/reality-gap/zero results/reality-gap/matched results/reality-gap/double \
  --out results/reality-gap
$ares replay results/obstacle-avoidance --html results/obstacle-avoidance/replay.html
