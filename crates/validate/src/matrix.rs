//! The reality-gap matrix of Jakobi, Husbands and Harvey (1995): champions evolved at
//! different noise levels, each tested at each of those levels.

use crate::champion::LoadedChampion;
use crate::error::ValidateError;
use crate::level::evaluate_level;
use crate::stats::Summary;
use ares_evo::Evaluator;
use ares_experiment::NoiseConfig;
use serde::{Deserialize, Serialize};

/// The format tag of matrix files.
pub const MATRIX_FORMAT: &str = "ares-reality-gap-1";

/// One run of the matrix: its champion and the noise it was evolved with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MatrixRun {
    /// A short label (the run folder's name).
    pub label: String,
    /// The champion file.
    pub champion: String,
    /// The noise its champion was evolved with (also the level of its column).
    pub evolved_noise: NoiseConfig,
}

/// `cells[i][j]`: the champion of run i tested with the evolved noise of run j.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RealityGapMatrix {
    /// Always [`MATRIX_FORMAT`].
    pub format: String,
    /// The ares version.
    pub ares_version: String,
    /// Trials per cell.
    pub trials: u64,
    /// The seed of every cell's trials (None: each champion's own).
    #[serde(default)]
    pub trials_seed: Option<u64>,
    /// The runs, in the order given: rows (evolved with) and columns (tested with).
    pub runs: Vec<MatrixRun>,
    /// Summaries, row = evolved noise, column = tested noise.
    pub cells: Vec<Vec<Summary>>,
}

/// Tests every champion of `runs` (labelled) at the evolved noise of every run, on trials
/// drawn from `trials_seed` (None: each champion's own seed).
pub fn reality_gap_matrix(
    runs: &[(String, LoadedChampion)],
    trials: u64,
    trials_seed: Option<u64>,
    evaluator: &impl Evaluator,
    done: &(dyn Fn() + Sync),
) -> Result<RealityGapMatrix, ValidateError> {
    if runs.len() < 2 {
        return Err(ValidateError::BadRequest(format!(
            "--matrix needs at least 2 runs evolved at different noise levels; {} given",
            runs.len()
        )));
    }
    if trials == 0 {
        return Err(ValidateError::BadRequest(
            "--trials 0: give at least 1 trial".into(),
        ));
    }
    let noises: Vec<NoiseConfig> = runs
        .iter()
        .map(|(_, r)| r.experiment.config().noise)
        .collect();
    let cells = runs
        .iter()
        .map(|(_, r)| {
            noises
                .iter()
                .map(|noise| {
                    evaluate_level(
                        &r.experiment,
                        &r.champion,
                        noise,
                        trials,
                        trials_seed.unwrap_or(r.champion.seed),
                        evaluator,
                        done,
                    )
                    .map(|o| Summary::of(&o))
                })
                .collect::<Result<Vec<_>, _>>()
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(RealityGapMatrix {
        format: MATRIX_FORMAT.into(),
        ares_version: env!("CARGO_PKG_VERSION").into(),
        trials,
        trials_seed,
        runs: runs
            .iter()
            .zip(&noises)
            .map(|((label, r), noise)| MatrixRun {
                label: label.clone(),
                champion: r.path.display().to_string(),
                evolved_noise: *noise,
            })
            .collect(),
        cells,
    })
}
