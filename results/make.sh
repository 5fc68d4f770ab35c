#!/usr/bin/env bash
# Remakes every shipped result with the commands results/README.md lists (about 2 hours 20
# minutes on the 2-core development machine, half of it the deceptive maze).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
cargo build --release --quiet -p ares-experiment --example tune_braitenberg
ares=target/release/ares

# The shipped experiments, one run each.
for e in obstacle-avoidance homing exploration wall-following; do
  rm -rf "results/$e"
  $ares evolve "experiments/$e.toml" --out "results/$e" --quiet
  $ares validate "results/$e" --quiet
  $ares plot "results/$e"
done
$ares replay results/obstacle-avoidance --html results/obstacle-avoidance/replay.html

# The baseline to beat: a linear Braitenberg obstacle avoider, its five gains tuned by CMA-ES
# on 100 trials of its own seed (7001).
rm -rf results/baselines/braitenberg
target/release/examples/tune_braitenberg experiments/obstacle-avoidance.toml results/baselines/braitenberg
$ares validate results/baselines/braitenberg --quiet

# The optimisers on obstacle avoidance: 20 replicates each on the reporting seeds 201-220, 25
# million robot-steps each, and the main job's setting; 200 fresh trials of seed 5000.
for k in ga cmaes openai-es; do
  rm -rf "results/optimizers/$k"
  $ares evolve "experiments/obstacle-avoidance-$k.toml" --replicates 20 --seed 201 \
    --out "results/optimizers/$k" --quiet
done
rm -rf results/optimizers/cmaes-selection-60
$ares evolve experiments/obstacle-avoidance.toml --replicates 20 --seed 201 \
  --out results/optimizers/cmaes-selection-60 --quiet
$ares compare --group ga=results/optimizers/ga --group cmaes=results/optimizers/cmaes \
  --group openai-es=results/optimizers/openai-es \
  --group cmaes-selection-60=results/optimizers/cmaes-selection-60 \
  --baseline results/baselines/braitenberg --trials 200 --trials-seed 5000 \
  --out results/optimizers --quiet

# The reality gap: 10 replicates per evolved level, every champion at every level.
for v in zero half real double; do
  rm -rf "results/reality-gap/$v"
  $ares evolve "experiments/reality-gap/$v.toml" --replicates 10 --seed 1 \
    --out "results/reality-gap/$v" --quiet
done
$ares validate --matrix results/reality-gap/zero results/reality-gap/half \
  results/reality-gap/real results/reality-gap/double --out results/reality-gap/matrix.json --quiet

# Swarms: aggregation and dispersion with and without the range-and-bearing board, 5 replicates
# each, compared on common fresh trials.
for v in aggregation aggregation-ir; do
  rm -rf "results/aggregation/$v"
  $ares evolve "experiments/$v.toml" --replicates 5 --seed 1 --out "results/aggregation/$v" --quiet
done
$ares compare --group range-and-bearing=results/aggregation/aggregation \
  --group ir-only=results/aggregation/aggregation-ir --out results/aggregation --quiet
$ares replay results/aggregation/aggregation/seed-1 --html results/aggregation/replay.html
for v in dispersion dispersion-ir; do
  rm -rf "results/dispersion/$v"
  $ares evolve "experiments/$v.toml" --replicates 5 --seed 1 --out "results/dispersion/$v" --quiet
done
$ares compare --group range-and-bearing=results/dispersion/dispersion \
  --group ir-only=results/dispersion/dispersion-ir --out results/dispersion --quiet
$ares replay results/dispersion/dispersion/seed-1 --html results/dispersion/replay.html

# The deceptive maze (Lehman and Stanley 2011): 20 replicates per method at 250,000
# evaluations each, compared by how they searched.
for m in novelty-search map-elites ga cmaes; do
  rm -rf "results/deceptive-maze/$m"
  $ares evolve "experiments/deceptive-maze-$m.toml" --replicates 20 --seed 1 \
    --out "results/deceptive-maze/$m" --quiet
done
$ares compare --group novelty-search=results/deceptive-maze/novelty-search \
  --group map-elites=results/deceptive-maze/map-elites --group ga=results/deceptive-maze/ga \
  --group cmaes=results/deceptive-maze/cmaes --solved-at 1 --trials 1 \
  --out results/deceptive-maze --quiet

# Exploration by MAP-Elites over the final position, 5 replicates at the shipped CMA-ES run's
# budget.
rm -rf results/exploration-map-elites
$ares evolve experiments/exploration-map-elites.toml --replicates 5 --seed 1 \
  --out results/exploration-map-elites --quiet
for s in 1 2 3 4 5; do $ares validate "results/exploration-map-elites/seed-$s" --quiet; done
