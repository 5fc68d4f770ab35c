//! A minimal ask/evaluate/tell loop for the optimisers' tests (the production executor lives
//! elsewhere).

use std::ops::Range;

use crate::Optimizer;

/// Runs `generations` of `optimizer` from `state`, maximising `fitness`, and returns the state
/// after the last `tell` and the best fitness seen.
pub(crate) fn run<O: Optimizer>(
    optimizer: &O,
    mut state: O::State,
    generations: Range<u64>,
    fitness: impl Fn(&[f64]) -> f64,
) -> (O::State, f64) {
    let mut best = f64::MIN;
    for generation in generations {
        let genomes = optimizer.ask(&state, generation);
        let scores: Vec<f64> = genomes.iter().map(|g| fitness(g)).collect();
        best = scores.iter().copied().fold(best, f64::max);
        state = optimizer.tell(state, generation, &genomes, &scores);
    }
    (state, best)
}
