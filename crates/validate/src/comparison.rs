//! Comparing groups of runs (for example one group per optimiser): every champion is tested at
//! the noise it was evolved with on the very same fresh trials, each group is summarised by the
//! median and quartiles of its runs, and every two groups are compared by the Mann-Whitney U
//! test and the Vargha-Delaney A12 of their runs' fresh-trial mean fitness. An optional
//! baseline champion (say a hand-written controller) is tested on the same trials as a
//! reference.

use crate::a12::{Magnitude, a12};
use crate::bootstrap::a12_interval;
use crate::champion::LoadedChampion;
use crate::correction::Correction;
use crate::error::ValidateError;
use crate::mann_whitney::{Method, mann_whitney_u};
use crate::noise_grid::NoiseLevel;
use crate::quantiles::Spread;
use crate::stats::Summary;
use crate::validation::validate;
use ares_evo::Evaluator;
use ares_rng::RngKey;
use serde::{Deserialize, Serialize};

/// The format tag of comparison files.
pub const COMPARE_FORMAT: &str = "ares-compare-1";

/// The relative difference of the groups' median robot-steps above which `ares compare` warns.
pub const COMPUTE_TOLERANCE: f64 = 0.05;

/// The seed of the fresh trials when none is given: every champion of every group meets the
/// trials drawn from it.
pub const DEFAULT_TRIALS_SEED: u64 = 1000;

/// One run to compare: its champion and what its run record says.
#[derive(Debug)]
pub struct RunInput {
    /// The run folder, as given.
    pub folder: String,
    /// Its champion.
    pub champion: LoadedChampion,
    /// Generations the run completed.
    pub generations: u64,
    /// Genome evaluations the run spent.
    pub evaluations: u64,
    /// Robot-steps the run simulated (selection re-tests and end-of-run measurements included).
    pub robot_steps: u64,
}

/// A named group of runs.
#[derive(Debug)]
pub struct GroupInput {
    /// The group's name.
    pub name: String,
    /// How the group was given (a replicates folder, a run folder, or a list of them).
    pub spec: String,
    /// Its runs, in order.
    pub runs: Vec<RunInput>,
}

/// One run's champion: its recorded figures and its fresh trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// The run folder.
    pub folder: String,
    /// The champion file.
    pub champion: String,
    /// The run's master seed.
    pub seed: u64,
    /// Generations completed.
    pub generations: u64,
    /// Genome evaluations spent.
    pub evaluations: u64,
    /// Robot-steps simulated (0 in files written before ares counted them here).
    #[serde(default)]
    pub robot_steps: u64,
    /// The champion's fitness in the evaluation that found it.
    pub champion_fitness: f64,
    /// Its fitness on the selection set, if the experiment has one.
    pub selection_fitness: Option<f64>,
    /// Its fitness re-measured on fresh trials when its session ended, if it was.
    pub measured_fitness: Option<f64>,
    /// Its fitness, collisions and success on the common fresh trials at its evolved noise.
    pub fresh: Summary,
}

/// A group: its runs and the spread of their fresh-trial figures.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupReport {
    /// The group's name.
    pub name: String,
    /// How it was given.
    pub spec: String,
    /// Its number of runs.
    pub n: usize,
    /// Median and quartiles of the runs' fresh mean fitness.
    pub fitness: Spread,
    /// Median and quartiles of the runs' fresh collision rates.
    pub collision_rate: Spread,
    /// Median and quartiles of the runs' fresh success.
    pub success: Spread,
    /// Median and quartiles of the runs' shares of completely successful fresh trials
    /// ([`crate::Summary::complete`]).
    #[serde(default)]
    pub complete: Spread,
    /// Median and quartiles of the runs' robot-steps: the compute the group spent.
    #[serde(default)]
    pub robot_steps: Spread,
    /// The runs, in order.
    pub runs: Vec<RunReport>,
}

impl GroupReport {
    /// The runs' fresh mean fitness, in order.
    pub fn fitnesses(&self) -> Vec<f64> {
        self.runs.iter().map(|r| r.fresh.mean).collect()
    }
}

/// Two groups compared by their runs' fresh mean fitness.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PairReport {
    /// The first group.
    pub a: String,
    /// The second group.
    pub b: String,
    /// The Mann-Whitney U of `a`'s runs: the pairs of runs in which `a`'s is fitter.
    pub u: f64,
    /// The two-sided p value.
    pub p: f64,
    /// How `p` was computed.
    pub method: Method,
    /// `p` corrected over every pair of the comparison ([`Comparison::correction`]).
    #[serde(default)]
    pub p_corrected: f64,
    /// P(a run of `a` is fitter than one of `b`), ties counting one half.
    pub a12: f64,
    /// A 95% bootstrap interval of `a12` ([`crate::bootstrap`]).
    #[serde(default)]
    pub a12_interval: [f64; 2],
    /// The conventional size of `a12`.
    pub magnitude: Magnitude,
}

/// A group against the baseline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineGroup {
    /// The group.
    pub group: String,
    /// How many of its runs have a higher fresh mean fitness than the baseline.
    pub beat: usize,
    /// Its number of runs.
    pub n: usize,
    /// The median over its runs of (run's fresh mean fitness - the baseline's).
    pub median_difference: f64,
    /// The two-sided sign test of its runs above against below the baseline
    /// ([`sign_test`](crate::sign_test::sign_test)).
    #[serde(default = "one")]
    pub p: f64,
    /// `p` corrected over every group ([`Comparison::correction`]).
    #[serde(default = "one")]
    pub p_corrected: f64,
}

/// A p value read from a report written before it had one.
fn one() -> f64 {
    1.0
}

/// The baseline champion on the same trials.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineReport {
    /// The champion file.
    pub champion: String,
    /// Its fitness, collisions and success on the common fresh trials at its evolved noise.
    pub fresh: Summary,
    /// Every group against it.
    pub groups: Vec<BaselineGroup>,
}

/// A comparison of groups of runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Always [`COMPARE_FORMAT`].
    pub format: String,
    /// The ares version.
    pub ares_version: String,
    /// Fresh trials per champion.
    pub trials: u64,
    /// The seed every champion's fresh trials (start poses and noise draws) derive from.
    pub trials_seed: u64,
    /// The groups, in the order given.
    pub groups: Vec<GroupReport>,
    /// Every two groups, in the order given (first with second, first with third, ...).
    pub pairs: Vec<PairReport>,
    /// How the pairs' p values (and the search report's) are corrected for their number.
    #[serde(default)]
    pub correction: Correction,
    /// The baseline, if one was given.
    pub baseline: Option<BaselineReport>,
    /// How far the groups' median robot-steps lie apart: the largest over the smallest, less
    /// 1 (0 when they are equal). Above [`COMPUTE_TOLERANCE`] the groups did not get equal
    /// compute, whatever their evaluations.
    #[serde(default)]
    pub compute_difference: f64,
    /// How the groups searched, from their fitness logs (solved counts with `--solved-at`,
    /// QD-score and coverage of quality-diversity runs); written when there is something to
    /// say beyond best fitness.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<crate::search::SearchReport>,
}

/// The level a champion was evolved at: its own noise, every source.
pub fn matched_level(loaded: &LoadedChampion) -> NoiseLevel {
    NoiseLevel {
        label: "matched".into(),
        scale: Some(1.0),
        noise: loaded.experiment.config().noise,
    }
}

/// `loaded` on `trials` fresh trials drawn from `trials_seed`, at its evolved noise.
pub fn fresh_summary(
    loaded: &LoadedChampion,
    trials: u64,
    trials_seed: u64,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Summary, ValidateError> {
    let v = validate(
        loaded,
        &[matched_level(loaded)],
        trials,
        Some(trials_seed),
        evaluator,
        done,
    )?;
    Ok(v.levels[0].summary.clone())
}

fn spread(values: &[f64], what: &str, group: &str) -> Result<Spread, ValidateError> {
    Spread::of(values).ok_or_else(|| {
        ValidateError::BadRequest(format!(
            "group {group}: no {what} to summarise (no runs, or NaN)"
        ))
    })
}

/// The summary of the group `name` (given as `spec`) of these runs.
pub fn group_report(
    name: &str,
    spec: &str,
    runs: Vec<RunReport>,
) -> Result<GroupReport, ValidateError> {
    let of = |f: fn(&Summary) -> f64| runs.iter().map(|r| f(&r.fresh)).collect::<Vec<_>>();
    Ok(GroupReport {
        name: name.into(),
        spec: spec.into(),
        n: runs.len(),
        fitness: spread(&of(|s| s.mean), "fitness", name)?,
        collision_rate: spread(&of(|s| s.collision_rate), "collision rate", name)?,
        success: spread(&of(|s| s.success), "success", name)?,
        complete: spread(&of(|s| s.complete), "complete", name)?,
        robot_steps: spread(
            &runs
                .iter()
                .map(|r| r.robot_steps as f64)
                .collect::<Vec<_>>(),
            "robot-steps",
            name,
        )?,
        runs,
    })
}

/// Groups `a` and `b` compared by their runs' fresh mean fitness; `key` seeds the A12
/// interval's resampling. `p_corrected` is `p` until [`Comparison::correct`] sets it.
pub fn pair_report(
    a: &GroupReport,
    b: &GroupReport,
    key: RngKey,
) -> Result<PairReport, ValidateError> {
    let (x, y) = (a.fitnesses(), b.fitnesses());
    let missing = || {
        ValidateError::BadRequest(format!(
            "groups {} and {}: cannot compare empty samples or NaN fitness",
            a.name, b.name
        ))
    };
    let test = mann_whitney_u(&x, &y).ok_or_else(missing)?;
    let effect = a12(&x, &y).ok_or_else(missing)?;
    Ok(PairReport {
        a: a.name.clone(),
        b: b.name.clone(),
        u: test.u,
        p: test.p,
        p_corrected: test.p,
        method: test.method,
        a12: effect,
        a12_interval: a12_interval(&x, &y, key).ok_or_else(missing)?,
        magnitude: Magnitude::of(effect),
    })
}

/// Group `g` against a baseline of fresh mean fitness `baseline`.
pub fn baseline_group(g: &GroupReport, baseline: f64) -> Result<BaselineGroup, ValidateError> {
    let differences: Vec<f64> = g.fitnesses().iter().map(|f| f - baseline).collect();
    let beat = differences.iter().filter(|&&d| d > 0.0).count();
    let below = differences.iter().filter(|&&d| d < 0.0).count();
    let p = crate::sign_test::sign_test(beat as u64, below as u64);
    Ok(BaselineGroup {
        group: g.name.clone(),
        beat,
        n: g.n,
        median_difference: spread(&differences, "fitness", &g.name)?.median,
        p,
        p_corrected: p,
    })
}

/// Compares `groups` (and `baseline`, if given): every champion on `trials` fresh trials drawn
/// from `trials_seed` at its evolved noise. `done` is called after each trial.
pub fn compare(
    groups: &[GroupInput],
    baseline: Option<&LoadedChampion>,
    trials: u64,
    trials_seed: u64,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Comparison, ValidateError> {
    let things = groups.len() + usize::from(baseline.is_some());
    if things < 2 {
        return Err(ValidateError::BadRequest(format!(
            "{things} group(s) and no baseline: give at least 2 groups, or 1 group and a baseline"
        )));
    }
    let reports = groups
        .iter()
        .map(|g| {
            let runs = g
                .runs
                .iter()
                .map(|r| {
                    let c = &r.champion.champion;
                    Ok(RunReport {
                        folder: r.folder.clone(),
                        champion: r.champion.path.display().to_string(),
                        seed: c.seed,
                        generations: r.generations,
                        evaluations: r.evaluations,
                        robot_steps: r.robot_steps,
                        champion_fitness: c.fitness,
                        selection_fitness: c.selection_fitness,
                        measured_fitness: c.measured_fitness,
                        fresh: fresh_summary(&r.champion, trials, trials_seed, evaluator, done)?,
                    })
                })
                .collect::<Result<Vec<_>, ValidateError>>()?;
            group_report(&g.name, &g.spec, runs)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut pairs = Vec::new();
    for (i, a) in reports.iter().enumerate() {
        for b in &reports[i + 1..] {
            // The interval of pair k resamples from (trials seed, generation k).
            let key = RngKey::individual(trials_seed, pairs.len() as u64, 0);
            pairs.push(pair_report(a, b, key)?);
        }
    }
    let baseline = match baseline {
        Some(loaded) => {
            let fresh = fresh_summary(loaded, trials, trials_seed, evaluator, done)?;
            Some(BaselineReport {
                champion: loaded.path.display().to_string(),
                groups: reports
                    .iter()
                    .map(|g| baseline_group(g, fresh.mean))
                    .collect::<Result<_, _>>()?,
                fresh,
            })
        }
        None => None,
    };
    let compute_difference = compute_difference(&reports);
    let mut comparison = Comparison {
        format: COMPARE_FORMAT.into(),
        ares_version: env!("CARGO_PKG_VERSION").into(),
        trials,
        trials_seed,
        groups: reports,
        pairs,
        correction: Correction::Holm,
        compute_difference,
        baseline,
        search: None,
    };
    comparison.correct(Correction::Holm);
    Ok(comparison)
}

/// The largest of the groups' median robot-steps over the smallest, less 1 (0 if the smallest
/// is 0: files that do not count them).
fn compute_difference(groups: &[GroupReport]) -> f64 {
    let medians = groups.iter().map(|g| g.robot_steps.median);
    let (low, high) = medians.fold((f64::INFINITY, 0.0_f64), |(l, h), m| (l.min(m), h.max(m)));
    if low > 0.0 && low.is_finite() {
        high / low - 1.0
    } else {
        0.0
    }
}

impl Comparison {
    /// Corrects the pairs' p values (and the search report's, each test over the pairs) by
    /// `correction`.
    pub fn correct(&mut self, correction: Correction) {
        self.correction = correction;
        let raw: Vec<f64> = self.pairs.iter().map(|p| p.p).collect();
        for (pair, q) in self.pairs.iter_mut().zip(correction.adjust(&raw)) {
            pair.p_corrected = q;
        }
        if let Some(search) = &mut self.search {
            search.correct(correction);
        }
        if let Some(baseline) = &mut self.baseline {
            let raw: Vec<f64> = baseline.groups.iter().map(|g| g.p).collect();
            for (group, q) in baseline.groups.iter_mut().zip(correction.adjust(&raw)) {
                group.p_corrected = q;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(mean: f64, collision_rate: f64) -> RunReport {
        RunReport {
            folder: "run".into(),
            champion: "run/champion.json".into(),
            seed: 1,
            generations: 1,
            evaluations: 8,
            robot_steps: 80,
            champion_fitness: mean,
            selection_fitness: None,
            measured_fitness: None,
            fresh: Summary {
                trials: 10,
                mean,
                std: 0.0,
                ci95: [mean, mean],
                min: mean,
                max: mean,
                collision_rate,
                success: 1.0 - collision_rate,
                complete: 1.0 - collision_rate,
            },
        }
    }

    fn group(name: &str, means: &[f64]) -> GroupReport {
        let runs = means.iter().map(|&m| run(m, 0.1 * m)).collect();
        group_report(name, name, runs).unwrap()
    }

    #[test]
    fn groups_are_summarised_by_their_runs_quartiles() {
        let g = group("a", &[0.4, 0.1, 0.3, 0.2]);
        assert_eq!(g.n, 4);
        assert_eq!(g.fitness.median, 0.25);
        assert!((g.fitness.q1 - 0.175).abs() < 1e-15);
        assert!((g.collision_rate.median - 0.025).abs() < 1e-15);
    }

    #[test]
    fn pairs_and_baselines_by_hand() {
        let (a, b) = (group("a", &[1.0, 2.0, 3.0]), group("b", &[4.0, 5.0]));
        let p = pair_report(&a, &b, RngKey::from_seed(1)).unwrap();
        assert_eq!((p.u, p.a12, p.magnitude), (0.0, 0.0, Magnitude::Large));
        assert!((p.p - 0.2).abs() < 1e-15);
        let vs = baseline_group(&a, 1.5).unwrap();
        assert_eq!((vs.beat, vs.n, vs.median_difference), (2, 3, 0.5));
    }
}
