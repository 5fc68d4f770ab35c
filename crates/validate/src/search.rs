//! How groups of runs searched, from their fitness logs: how many runs solved the task (their
//! best fitness reached a threshold) and after how many evaluations, compared by Fisher's exact
//! test and by Mann-Whitney with A12 (an unsolved run counts at its whole budget); and for
//! quality-diversity runs the final QD-score and coverage, compared the same way.

use crate::a12::{Magnitude, a12};
use crate::bootstrap::a12_interval;
use crate::correction::Correction;
use crate::fisher::fisher_exact;
use crate::mann_whitney::{Method, mann_whitney_u};
use crate::quantiles::Spread;
use ares_evo::GenerationStats;
use ares_rng::RngKey;
use serde::{Deserialize, Serialize};

/// One run's search, from its fitness log.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSearch {
    /// The best fitness of any evaluation.
    pub best_fitness: f64,
    /// The evaluations spent when a generation's best first reached the threshold (None:
    /// never, or no threshold).
    pub solved_after: Option<u64>,
    /// The evaluations the run spent.
    pub evaluations: u64,
    /// The archive's QD-score after the last generation (QD runs).
    pub qd_score: Option<f64>,
    /// The archive's coverage after the last generation (grid and CVT archives).
    pub coverage: Option<f64>,
}

impl RunSearch {
    /// The search of a run whose fitness log is `curve`, solved at fitness `solved_at`.
    pub fn of(curve: &[GenerationStats], solved_at: Option<f64>) -> Self {
        let best_fitness = curve
            .iter()
            .map(|g| g.best)
            .fold(f64::NEG_INFINITY, f64::max);
        let solved_after =
            solved_at.and_then(|t| curve.iter().find(|g| g.best >= t).map(|g| g.evaluations));
        let last = curve.last();
        let qd = last.and_then(|g| g.qd.as_ref());
        RunSearch {
            best_fitness,
            solved_after,
            evaluations: last.map_or(0, |g| g.evaluations),
            qd_score: qd.map(|q| q.qd_score),
            coverage: qd.and_then(|q| q.coverage),
        }
    }

    /// The evaluations to solve, an unsolved run counting at its budget.
    pub fn evaluations_to_solve(&self) -> f64 {
        self.solved_after.unwrap_or(self.evaluations) as f64
    }
}

/// A group's search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupSearch {
    /// The group's name.
    pub name: String,
    /// Its runs, in order.
    pub runs: Vec<RunSearch>,
    /// Median and quartiles of the runs' best fitness.
    pub best_fitness: Spread,
    /// Runs that solved the task (with a threshold).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solved: Option<usize>,
    /// Median and quartiles of the evaluations to solve, unsolved runs at their budget.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evaluations_to_solve: Option<Spread>,
    /// Median and quartiles of the final QD-score (every run a QD run).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qd_score: Option<Spread>,
    /// Median and quartiles of the final coverage (every run with a grid or CVT archive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coverage: Option<Spread>,
}

/// A two-sided Mann-Whitney U test and the A12 of two samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Test {
    /// The two-sided p value.
    pub p: f64,
    /// `p` corrected over the pairs' tests of the same figure.
    #[serde(default)]
    pub p_corrected: f64,
    /// How `p` was computed.
    pub method: Method,
    /// P(a value of the first group beats one of the second), ties one half; for
    /// evaluations to solve, fewer beats more.
    pub a12: f64,
    /// A 95% bootstrap interval of `a12` ([`crate::bootstrap`]).
    #[serde(default)]
    pub a12_interval: [f64; 2],
    /// The conventional size of `a12`.
    pub magnitude: Magnitude,
}

impl Test {
    fn of(x: &[f64], y: &[f64], key: RngKey) -> Option<Self> {
        let t = mann_whitney_u(x, y)?;
        let e = a12(x, y)?;
        Some(Test {
            p: t.p,
            p_corrected: t.p,
            method: t.method,
            a12: e,
            a12_interval: a12_interval(x, y, key)?,
            magnitude: Magnitude::of(e),
        })
    }
}

/// Two groups' searches compared.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairSearch {
    /// The first group.
    pub a: String,
    /// The second group.
    pub b: String,
    /// Their best fitness.
    pub best_fitness: Option<Test>,
    /// Fisher's exact test of their solved counts (two-sided p).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solved_p: Option<f64>,
    /// `solved_p` corrected over the pairs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solved_p_corrected: Option<f64>,
    /// Their evaluations to solve (A12: P(a run of `a` needs fewer)).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub evaluations_to_solve: Option<Test>,
    /// Their final QD-scores (only between archives of one kind: cells, or a novelty archive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub qd_score: Option<Test>,
    /// Their final coverage.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coverage: Option<Test>,
}

/// The search of every group, and every two groups compared.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SearchReport {
    /// The fitness at which a run counts as having solved the task (`--solved-at`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub solved_at: Option<f64>,
    /// The groups, in order.
    pub groups: Vec<GroupSearch>,
    /// Every two groups, in order.
    pub pairs: Vec<PairSearch>,
}

/// Every value of `runs` if each run has one.
fn all(runs: &[RunSearch], f: impl Fn(&RunSearch) -> Option<f64>) -> Option<Vec<f64>> {
    runs.iter().map(f).collect()
}

fn group(name: &str, runs: Vec<RunSearch>, solved_at: Option<f64>) -> GroupSearch {
    let best: Vec<f64> = runs.iter().map(|r| r.best_fitness).collect();
    let to_solve: Vec<f64> = runs.iter().map(RunSearch::evaluations_to_solve).collect();
    GroupSearch {
        name: name.into(),
        best_fitness: Spread::of(&best).unwrap_or_default(),
        solved: solved_at.map(|_| runs.iter().filter(|r| r.solved_after.is_some()).count()),
        evaluations_to_solve: solved_at.and_then(|_| Spread::of(&to_solve)),
        qd_score: all(&runs, |r| r.qd_score).and_then(|v| Spread::of(&v)),
        coverage: all(&runs, |r| r.coverage).and_then(|v| Spread::of(&v)),
        runs,
    }
}

/// Groups `a` and `b` compared: pair `index` of the report, whose A12 intervals resample from
/// the keys (seed 0, generation `index`, individual: the figure's place in [`PairSearch`]).
fn pair(a: &GroupSearch, b: &GroupSearch, solved_at: Option<f64>, index: u64) -> PairSearch {
    let of = |figure: u64, f: &dyn Fn(&RunSearch) -> Option<f64>| {
        let key = RngKey::individual(0, index, figure);
        Test::of(&all(&a.runs, f)?, &all(&b.runs, f)?, key)
    };
    let solved_p = solved_at.and_then(|_| {
        let (sa, sb) = (a.solved? as u64, b.solved? as u64);
        fisher_exact(sa, a.runs.len() as u64, sb, b.runs.len() as u64)
    });
    PairSearch {
        a: a.name.clone(),
        b: b.name.clone(),
        best_fitness: of(0, &|r| Some(r.best_fitness)),
        solved_p,
        solved_p_corrected: solved_p,
        evaluations_to_solve: solved_at.and_then(|_| of(1, &|r| Some(-r.evaluations_to_solve()))),
        // A novelty archive's QD-score sums every entry, a grid's or CVT's one elite per cell:
        // the two are not compared.
        qd_score: (a.coverage.is_some() == b.coverage.is_some())
            .then(|| of(2, &|r| r.qd_score))
            .flatten(),
        coverage: of(3, &|r| r.coverage),
    }
}

impl SearchReport {
    /// Corrects each figure's p values over the pairs that test it.
    pub fn correct(&mut self, correction: Correction) {
        let tests: [fn(&mut PairSearch) -> Option<&mut Test>; 4] = [
            |p| p.best_fitness.as_mut(),
            |p| p.evaluations_to_solve.as_mut(),
            |p| p.qd_score.as_mut(),
            |p| p.coverage.as_mut(),
        ];
        for test in tests {
            let raw: Vec<f64> = self
                .pairs
                .iter_mut()
                .filter_map(test)
                .map(|t| t.p)
                .collect();
            let mut adjusted = correction.adjust(&raw).into_iter();
            for t in self.pairs.iter_mut().filter_map(test) {
                t.p_corrected = adjusted.next().unwrap_or(t.p);
            }
        }
        let raw: Vec<f64> = self.pairs.iter().filter_map(|p| p.solved_p).collect();
        let mut adjusted = correction.adjust(&raw).into_iter();
        for p in self.pairs.iter_mut().filter(|p| p.solved_p.is_some()) {
            p.solved_p_corrected = adjusted.next();
        }
    }
}

/// The search report of the named groups, each a list of its runs' fitness logs.
pub fn search_report(
    groups: &[(String, Vec<Vec<GenerationStats>>)],
    solved_at: Option<f64>,
) -> SearchReport {
    let groups: Vec<GroupSearch> = groups
        .iter()
        .map(|(name, curves)| {
            let runs = curves.iter().map(|c| RunSearch::of(c, solved_at)).collect();
            group(name, runs, solved_at)
        })
        .collect();
    let mut pairs = Vec::new();
    for (i, a) in groups.iter().enumerate() {
        for b in &groups[i + 1..] {
            pairs.push(pair(a, b, solved_at, pairs.len() as u64));
        }
    }
    let mut report = SearchReport {
        solved_at,
        groups,
        pairs,
    };
    report.correct(Correction::Holm);
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fitness log whose generation g has best fitness `bests[g]`, 10 evaluations each.
    fn curve(bests: &[f64]) -> Vec<GenerationStats> {
        bests
            .iter()
            .enumerate()
            .map(|(g, &b)| {
                GenerationStats::from_fitness(g as u64, &[b, 0.0], 0, 10 * (g as u64 + 1), 0.0)
            })
            .collect()
    }

    #[test]
    fn solved_runs_count_their_evaluations_and_unsolved_ones_their_budget() {
        let solved = RunSearch::of(&curve(&[0.2, 0.9, 1.0, 0.8]), Some(1.0));
        assert_eq!((solved.solved_after, solved.evaluations), (Some(30), 40));
        assert_eq!(solved.evaluations_to_solve(), 30.0);
        let stuck = RunSearch::of(&curve(&[0.2, 0.9, 0.95, 0.97]), Some(1.0));
        assert_eq!(stuck.solved_after, None);
        assert_eq!(stuck.evaluations_to_solve(), 40.0);
        assert_eq!(stuck.best_fitness, 0.97);
    }

    #[test]
    fn groups_are_compared_by_fisher_and_by_evaluations_to_solve() {
        let fast: Vec<_> = (0..8)
            .map(|k| curve(&[0.5, if k < 7 { 1.0 } else { 0.6 }, 1.0]))
            .collect();
        let slow: Vec<_> = (0..8)
            .map(|k| curve(&[0.5, 0.6, if k < 1 { 1.0 } else { 0.7 }]))
            .collect();
        let r = search_report(&[("fast".into(), fast), ("slow".into(), slow)], Some(1.0));
        assert_eq!(r.groups[0].solved, Some(8));
        assert_eq!(r.groups[1].solved, Some(1));
        let p = &r.pairs[0];
        // 8 of 8 against 1 of 8: Fisher's two-sided p = 2 * C(8, 1) / C(16, 9)... = 0.0014
        let fisher = p.solved_p.unwrap();
        assert!((fisher - fisher_exact(8, 8, 1, 8).unwrap()).abs() < 1e-15 && fisher < 0.01);
        // Fewer evaluations beat more: fast's A12 is near 1.
        assert!(p.evaluations_to_solve.as_ref().unwrap().a12 > 0.9);
        assert!(r.groups[0].qd_score.is_none() && p.qd_score.is_none());
        // Without a threshold nothing is said of solving.
        let r = search_report(
            &[
                ("a".into(), vec![curve(&[0.1])]),
                ("b".into(), vec![curve(&[0.2])]),
            ],
            None,
        );
        assert!(r.groups[0].solved.is_none() && r.pairs[0].solved_p.is_none());
    }
}
