//! The reality-gap matrix over groups of replicate runs: each group's champions, evolved at
//! one level of noise and model error, tested at every group's level.
//!
//! One run per level is one sample of evolution; with replicates a cell holds the median of
//! its champions' fresh-trial fitness, a distribution-free 95% interval of that median, and
//! against the diagonal (the champions evolved at the tested level itself) the Vargha-Delaney
//! A12 and the Mann-Whitney U test's p: the chance that a brain evolved at the row's level
//! beats one evolved for the column's, in the column's world.

use crate::a12::{Magnitude, a12};
use crate::bootstrap::a12_interval;
use crate::champion::LoadedChampion;
use crate::correction::Correction;
use crate::error::ValidateError;
use crate::level::evaluate_level;
use crate::mann_whitney::mann_whitney_u;
use crate::median_ci::{MedianInterval, median_interval};
use crate::quantiles::Spread;
use crate::stats::Summary;
use ares_evo::Evaluator;
use ares_experiment::NoiseConfig;
use serde::{Deserialize, Serialize};

/// The format tag of group-matrix files.
pub const GROUP_MATRIX_FORMAT: &str = "ares-reality-gap-groups-1";

/// One group of the matrix: its runs' champions, all evolved at the same level.
#[derive(Debug)]
pub struct MatrixGroup {
    /// A short label (the replicates folder's name).
    pub label: String,
    /// The champions, one per run.
    pub champions: Vec<LoadedChampion>,
}

/// One cell: the champions of the row's group tested at the column's level.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupCell {
    /// Each champion's mean fitness over the trials, in the group's order.
    pub fitness: Vec<f64>,
    /// Each champion's collision rate.
    pub collision_rate: Vec<f64>,
    /// Median and quartiles of `fitness`.
    pub spread: Spread,
    /// A distribution-free interval of the median of `fitness`.
    pub median_interval: MedianInterval,
    /// Median of `collision_rate`.
    pub median_collision_rate: f64,
    /// A12 of this cell's fitness against the diagonal cell of its column (0.5 on the
    /// diagonal).
    pub a12_vs_diagonal: f64,
    /// Its magnitude.
    pub magnitude: Magnitude,
    /// The two-sided Mann-Whitney p against the diagonal cell (1 on the diagonal).
    pub p_vs_diagonal: f64,
    /// `p_vs_diagonal` corrected over the off-diagonal cells ([`GroupMatrix::correction`];
    /// 1 on the diagonal).
    #[serde(default)]
    pub p_corrected: f64,
    /// A 95% bootstrap interval of `a12_vs_diagonal` ([`crate::bootstrap`]).
    #[serde(default)]
    pub a12_interval: [f64; 2],
}

/// A row's or column's group.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupLevel {
    /// Its label.
    pub label: String,
    /// Its champion files.
    pub champions: Vec<String>,
    /// The level its champions were evolved at (the column's tested level).
    pub evolved_noise: NoiseConfig,
}

/// `cells[i][j]`: the champions of group i tested at the evolved level of group j.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupMatrix {
    /// Always [`GROUP_MATRIX_FORMAT`].
    pub format: String,
    /// The ares version.
    pub ares_version: String,
    /// Trials per champion and cell.
    pub trials: u64,
    /// The seed of every cell's trials: every champion meets the same start poses and draws.
    pub trials_seed: u64,
    /// The groups: rows (evolved at) and columns (tested at).
    pub groups: Vec<GroupLevel>,
    /// The cells, row = evolved level, column = tested level.
    pub cells: Vec<Vec<GroupCell>>,
    /// How the cells' p values are corrected for their number.
    #[serde(default)]
    pub correction: Correction,
}

impl GroupMatrix {
    /// Corrects the off-diagonal cells' p values by `correction`.
    pub fn correct(&mut self, correction: Correction) {
        self.correction = correction;
        let off = |(i, j): &(usize, usize)| i != j;
        let n = self.cells.len();
        let places: Vec<(usize, usize)> = (0..n)
            .flat_map(|i| (0..self.cells[i].len()).map(move |j| (i, j)))
            .filter(off)
            .collect();
        let raw: Vec<f64> = places
            .iter()
            .map(|&(i, j)| self.cells[i][j].p_vs_diagonal)
            .collect();
        for (&(i, j), q) in places.iter().zip(correction.adjust(&raw)) {
            self.cells[i][j].p_corrected = q;
        }
    }
}

fn stat(what: &str) -> ValidateError {
    ValidateError::BadRequest(format!("the matrix has no {what} to summarise"))
}

/// Refuses fewer than 2 groups, a group without a champion, or no trials.
fn check_request(groups: &[MatrixGroup], trials: u64) -> Result<(), ValidateError> {
    if groups.len() < 2 || groups.iter().any(|g| g.champions.is_empty()) {
        return Err(ValidateError::BadRequest(format!(
            "--matrix needs at least 2 groups of runs evolved at different levels, each with a champion; {} given",
            groups.len()
        )));
    }
    if trials == 0 {
        return Err(ValidateError::BadRequest(
            "--trials 0: give at least 1 trial".into(),
        ));
    }
    Ok(())
}

/// Every champion of every group measured at every level: `[group][level][champion]`;
/// `(trials, trials_seed)`: the common trials.
fn measure(
    groups: &[MatrixGroup],
    levels: &[NoiseConfig],
    (trials, trials_seed): (u64, u64),
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<Vec<Summary>>>, ValidateError> {
    groups
        .iter()
        .map(|g| {
            levels
                .iter()
                .map(|noise| {
                    g.champions
                        .iter()
                        .map(|c| {
                            let level = (noise, trials, trials_seed);
                            evaluate_champion(c, level, evaluator, done).map(|o| Summary::of(&o))
                        })
                        .collect::<Result<Vec<_>, _>>()
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()
}

/// One cell: the champions' fitnesses `f` at a level against the `diagonal` (the fitnesses
/// of the champions evolved at that level), with their `summaries`; `key` seeds the A12
/// interval.
fn cell(
    f: Vec<f64>,
    diagonal: &[f64],
    summaries: &[Summary],
    key: ares_rng::RngKey,
) -> Result<GroupCell, ValidateError> {
    let collisions: Vec<f64> = summaries.iter().map(|s| s.collision_rate).collect();
    let a = a12(&f, diagonal).ok_or_else(|| stat("fitness"))?;
    let a12_interval = a12_interval(&f, diagonal, key).ok_or_else(|| stat("fitness"))?;
    let p = mann_whitney_u(&f, diagonal)
        .ok_or_else(|| stat("fitness"))?
        .p;
    Ok(GroupCell {
        spread: Spread::of(&f).ok_or_else(|| stat("fitness"))?,
        median_interval: median_interval(&f).ok_or_else(|| stat("fitness"))?,
        median_collision_rate: Spread::of(&collisions)
            .ok_or_else(|| stat("collision rate"))?
            .median,
        a12_vs_diagonal: a,
        magnitude: Magnitude::of(a),
        p_vs_diagonal: p,
        p_corrected: p,
        a12_interval,
        fitness: f,
        collision_rate: collisions,
    })
}

/// Tests every champion of every group at every group's evolved level on `trials` trials
/// drawn from `trials_seed`.
pub fn group_matrix(
    groups: &[MatrixGroup],
    trials: u64,
    trials_seed: u64,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<GroupMatrix, ValidateError> {
    check_request(groups, trials)?;
    let levels: Vec<NoiseConfig> = groups
        .iter()
        .map(|g| g.champions[0].experiment.config().noise)
        .collect();
    // raw[i][j]: per champion of group i, its summary at level j.
    let raw = measure(groups, &levels, (trials, trials_seed), evaluator, done)?;
    let fitness = |i: usize, j: usize| -> Vec<f64> { raw[i][j].iter().map(|s| s.mean).collect() };
    let mut cells = Vec::with_capacity(groups.len());
    for (i, raw_row) in raw.iter().enumerate() {
        let mut row = Vec::with_capacity(groups.len());
        for (j, summaries) in raw_row.iter().enumerate() {
            // Cell (i, j)'s interval resamples from (trials seed, generation i, individual j).
            let key = ares_rng::RngKey::individual(trials_seed, i as u64, j as u64);
            row.push(cell(fitness(i, j), &fitness(j, j), summaries, key)?);
        }
        cells.push(row);
    }
    let mut matrix = GroupMatrix {
        format: GROUP_MATRIX_FORMAT.into(),
        ares_version: env!("CARGO_PKG_VERSION").into(),
        trials,
        trials_seed,
        groups: groups
            .iter()
            .zip(&levels)
            .map(|(g, noise)| GroupLevel {
                label: g.label.clone(),
                champions: g
                    .champions
                    .iter()
                    .map(|c| c.path.display().to_string())
                    .collect(),
                evolved_noise: *noise,
            })
            .collect(),
        cells,
        correction: Correction::Holm,
    };
    matrix.correct(Correction::Holm);
    Ok(matrix)
}

/// [`evaluate_level`] of one loaded champion at `(noise, trials, trials_seed)`.
fn evaluate_champion(
    c: &crate::LoadedChampion,
    (noise, trials, trials_seed): (&NoiseConfig, u64, u64),
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<Vec<ares_experiment::TrialOutcome>, ValidateError> {
    evaluate_level(
        &c.experiment,
        &c.champion,
        noise,
        trials,
        trials_seed,
        evaluator,
        done,
    )
}
