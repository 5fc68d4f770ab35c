//! Parent selection: tournament and roulette wheel.

use rand::RngExt;
use rand_chacha::ChaCha8Rng;

use super::{GaParams, Selection};

/// A parent selector for one generation, prepared once from its fitnesses.
#[derive(Clone, Debug)]
pub(crate) enum Selector {
    /// Tournament of `size` distinct individuals; the best wins with `probability`.
    Tournament { size: usize, probability: f64 },
    /// Roulette wheel over `candidates` with cumulative weights `cumulative`.
    Wheel {
        candidates: Vec<usize>,
        cumulative: Vec<f64>,
        /// Index into `candidates` of the last one with a positive weight (guards rounding).
        last_positive: usize,
    },
    /// Uniform choice among `candidates` (a wheel whose weights are all equal).
    Uniform { candidates: Vec<usize> },
}

impl Selector {
    /// The selector of `params` for a generation of fitnesses `fitness` (non-empty, finite).
    pub(crate) fn new(params: &GaParams, fitness: &[f64]) -> Self {
        match params.selection {
            Selection::Tournament => Self::Tournament {
                size: params.tournament_size.clamp(1, fitness.len()),
                probability: params.tournament_probability,
            },
            Selection::RouletteWheel => Self::wheel(fitness),
        }
    }

    /// The roulette wheel: weights are fitness minus the minimum, over the individuals not
    /// scored `f64::MIN` (unless all are). Computed at half scale, relative to the range, so
    /// nothing overflows.
    fn wheel(fitness: &[f64]) -> Self {
        let mut candidates: Vec<usize> = (0..fitness.len())
            .filter(|&i| fitness[i] > f64::MIN)
            .collect();
        if candidates.is_empty() {
            candidates = (0..fitness.len()).collect();
        }
        let min = candidates
            .iter()
            .map(|&i| fitness[i])
            .fold(f64::INFINITY, f64::min);
        let max = candidates
            .iter()
            .map(|&i| fitness[i])
            .fold(f64::NEG_INFINITY, f64::max);
        let range = max / 2.0 - min / 2.0;
        // The candidates are finite, so the range is a number: 0 when all are equal.
        if range <= 0.0 {
            return Self::Uniform { candidates };
        }
        let mut total = 0.0;
        let mut last_positive = 0;
        let cumulative = candidates
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let weight = (fitness[i] / 2.0 - min / 2.0) / range;
                if weight > 0.0 {
                    last_positive = k;
                }
                total += weight;
                total
            })
            .collect();
        Self::Wheel {
            candidates,
            cumulative,
            last_positive,
        }
    }

    /// One parent's index. Draws, in order: tournament — the contestant draws, then (if
    /// `size > 1`) one uniform for the winner and, if the best loses, one for the other
    /// winner; wheel or uniform — one draw.
    pub(crate) fn select(&self, fitness: &[f64], rng: &mut ChaCha8Rng) -> usize {
        match self {
            Self::Tournament { size, probability } => tournament(fitness, *size, *probability, rng),
            Self::Wheel {
                candidates,
                cumulative,
                last_positive,
            } => {
                let total = cumulative[cumulative.len() - 1];
                let spin = rng.random::<f64>() * total;
                let k = cumulative.partition_point(|&c| c <= spin);
                candidates[k.min(*last_positive)]
            }
            Self::Uniform { candidates } => candidates[rng.random_range(0..candidates.len())],
        }
    }
}

/// A tournament among `size` distinct individuals drawn uniformly; the best (ties: lower
/// index) wins with `probability`, else a uniformly chosen other contestant.
///
/// Contestants are drawn by rejection (redraw an index already in the tournament) while the
/// tournament is at most half the population, so a selection costs O(size^2) whatever the
/// population; larger tournaments use a partial Fisher-Yates shuffle of all indices.
fn tournament(fitness: &[f64], size: usize, probability: f64, rng: &mut ChaCha8Rng) -> usize {
    let n = fitness.len();
    let contestants: Vec<usize> = if size * 2 <= n {
        let mut chosen = Vec::with_capacity(size);
        while chosen.len() < size {
            let r = rng.random_range(0..n);
            if !chosen.contains(&r) {
                chosen.push(r);
            }
        }
        chosen
    } else {
        let mut order: Vec<usize> = (0..n).collect();
        for j in 0..size {
            let r = rng.random_range(j..n);
            order.swap(j, r);
        }
        order.truncate(size);
        order
    };
    let best_pos = (0..size)
        .reduce(|a, b| {
            let (ia, ib) = (contestants[a], contestants[b]);
            if fitness[ib] > fitness[ia] || (fitness[ib] == fitness[ia] && ib < ia) {
                b
            } else {
                a
            }
        })
        .unwrap_or(0);
    if size == 1 || rng.random::<f64>() < probability {
        return contestants[best_pos];
    }
    let mut other = rng.random_range(0..size - 1);
    if other >= best_pos {
        other += 1;
    }
    contestants[other]
}

#[cfg(test)]
mod tests {
    use super::*;
    use ares_rng::{Purpose, RngKey};

    fn rng(i: u64) -> ChaCha8Rng {
        RngKey::individual(5, 1, i).stream(Purpose::Breeding)
    }

    fn params(selection: Selection, size: usize, probability: f64) -> GaParams {
        GaParams {
            population: 8,
            selection,
            tournament_size: size,
            tournament_probability: probability,
            ..GaParams::default()
        }
    }

    #[test]
    fn full_tournament_with_probability_one_always_picks_the_best() {
        let fitness = [3.0, -1.0, 7.5, 7.5, 0.0, 2.0, 7.0, -9.0];
        let s = Selector::new(&params(Selection::Tournament, 8, 1.0), &fitness);
        for i in 0..500 {
            // 7.5 twice: the tie goes to the lower index.
            assert_eq!(s.select(&fitness, &mut rng(i)), 2);
        }
    }

    #[test]
    fn full_tournament_with_probability_zero_never_picks_the_best() {
        let fitness = [3.0, -1.0, 7.5, 7.5, 0.0, 2.0, 7.0, -9.0];
        let s = Selector::new(&params(Selection::Tournament, 8, 0.0), &fitness);
        let mut seen = [0u32; 8];
        for i in 0..800 {
            seen[s.select(&fitness, &mut rng(i))] += 1;
        }
        assert_eq!(seen[2], 0);
        assert!(
            seen.iter().enumerate().all(|(i, &c)| i == 2 || c > 50),
            "{seen:?}"
        );
    }

    #[test]
    fn tournament_pressure_matches_its_probability() {
        // Size 2 over 4 distinct fitnesses, p = 0.75: the best individual (index 0) is in a
        // pair with probability 1/2 and wins it with 0.75, so it is picked 3/8 of the time.
        let fitness = [4.0, 3.0, 2.0, 1.0];
        let p = GaParams {
            population: 4,
            ..params(Selection::Tournament, 2, 0.75)
        };
        let s = Selector::new(&p, &fitness);
        let n = 20_000;
        let wins = (0..n)
            .filter(|&i| s.select(&fitness, &mut rng(i)) == 0)
            .count();
        let share = wins as f64 / n as f64;
        assert!((share - 0.375).abs() < 0.015, "{share}");
    }

    #[test]
    fn roulette_shifts_by_the_minimum() {
        // Shifted weights 0, 1, 3: index 0 never, index 2 three times as often as index 1.
        let fitness = [-5.0, -4.0, -2.0];
        let s = Selector::new(&params(Selection::RouletteWheel, 2, 0.75), &fitness);
        let mut seen = [0u32; 3];
        for i in 0..20_000 {
            seen[s.select(&fitness, &mut rng(i))] += 1;
        }
        assert_eq!(seen[0], 0);
        let ratio = f64::from(seen[2]) / f64::from(seen[1]);
        assert!((ratio - 3.0).abs() < 0.15, "{seen:?}");
    }

    #[test]
    fn roulette_with_equal_fitness_is_uniform_and_avoids_non_finite_scores() {
        let fitness = [1.0, 1.0, f64::MIN, 1.0];
        let s = Selector::new(&params(Selection::RouletteWheel, 2, 0.75), &fitness);
        let mut seen = [0u32; 4];
        for i in 0..3_000 {
            seen[s.select(&fitness, &mut rng(i))] += 1;
        }
        assert_eq!(seen[2], 0);
        assert!(
            seen.iter().enumerate().all(|(i, &c)| i == 2 || c > 900),
            "{seen:?}"
        );
        // Extreme but finite values do not overflow the wheel.
        let fitness = [f64::MAX, -f64::MAX / 2.0, 0.0];
        let s = Selector::new(&params(Selection::RouletteWheel, 2, 0.75), &fitness);
        for i in 0..100 {
            assert!(s.select(&fitness, &mut rng(i)) != 1);
        }
    }
}
