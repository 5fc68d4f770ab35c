//! A quality-diversity run's archive in its run folder: `archive.json` (every elite with its
//! cell, descriptor, fitness, trials and genome), `archive.svg` (the archive as a heat map) and,
//! for CVT-MAP-Elites, `centroids.json` (the centroids, made once when the run starts and read
//! back on every resume).

use crate::Failure;
use crate::run_folder::write_json;
use ares_evo::{AnyOptimizer, AnyState, ArchiveView, DescriptorSpace, Optimizer};
use ares_experiment::{Experiment, TrialOutcome};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The archive of a run folder.
pub const ARCHIVE_FILE: &str = "archive.json";
/// Its picture.
pub const ARCHIVE_SVG: &str = "archive.svg";
/// The CVT centroids of a `cvt-map-elites` run.
pub const CENTROIDS_FILE: &str = "centroids.json";
/// The format tag of `archive.json`.
pub const ARCHIVE_FORMAT: &str = "ares-archive/1";
/// The format tag of `centroids.json`.
pub const CENTROIDS_FORMAT: &str = "ares-centroids/1";

/// `archive.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArchiveFile {
    /// [`ARCHIVE_FORMAT`].
    pub format: String,
    /// The ares that wrote it.
    pub ares_version: String,
    /// The run's master seed (with an elite's generation, its evaluation's trials).
    pub seed: u64,
    /// The optimiser's kind.
    pub kind: String,
    /// The descriptor's names and bounds.
    pub descriptor: DescriptorSpace,
    /// Cells in all (0 for a novelty archive, which has none).
    pub cells: usize,
    /// Cells per dimension of a grid archive (empty otherwise).
    pub grid: Vec<usize>,
    /// The CVT centroids, in descriptor units (empty otherwise).
    pub centroids: Vec<Vec<f64>>,
    /// The fraction of cells filled (absent for a novelty archive).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coverage: Option<f64>,
    /// `sum(fitness - qd_offset)` over the elites.
    pub qd_score: f64,
    /// The offset of `qd_score` (`optimizer.qd_offset`).
    pub qd_offset: f64,
    /// The elites, in the order their cells were first filled.
    pub elites: Vec<ArchiveElite>,
}

/// One elite of `archive.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArchiveElite {
    /// Its cell (the flat grid index, the centroid's index, or a novelty entry's index).
    pub cell: usize,
    /// Its behaviour descriptor.
    pub descriptor: Vec<f64>,
    /// Its fitness (its trials combined as the task says).
    pub fitness: f64,
    /// The generation it was evaluated in (its trials are that generation's).
    pub generation: u64,
    /// Its index in that generation.
    pub individual: u64,
    /// Its evaluation's trials, re-run from its generation's keys.
    pub trials: Vec<TrialOutcome>,
    /// Its genome.
    pub genome: Vec<f64>,
}

/// `centroids.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct CentroidsFile {
    format: String,
    centroids: Vec<Vec<f64>>,
}

/// Writes `archive.json` and `archive.svg` for an optimiser that keeps an archive.
pub fn write_archive(
    dir: &Path,
    experiment: &Experiment,
    optimizer: &AnyOptimizer,
    state: &AnyState,
) -> Result<(), Failure> {
    let Some(view) = optimizer.archive(state) else {
        return Ok(());
    };
    let qd = optimizer.qd_stats(state);
    let file = archive_file(experiment, &view, qd.map_or(0.0, |q| q.qd_offset));
    write_json(&dir.join(ARCHIVE_FILE), &file)?;
    crate::archive_svg::write(&dir.join(ARCHIVE_SVG), &file)
}

fn archive_file(experiment: &Experiment, view: &ArchiveView, offset: f64) -> ArchiveFile {
    let elites = view
        .elites
        .iter()
        .map(|e| {
            let trials = experiment
                .checked_spec()
                .decode(&e.genome)
                .map(|mut n| experiment.evaluate_network(&mut n, e.generation).1)
                .unwrap_or_default();
            ArchiveElite {
                cell: e.cell,
                descriptor: e.descriptor.clone(),
                fitness: e.fitness,
                generation: e.generation,
                individual: e.individual,
                trials,
                genome: e.genome.clone(),
            }
        })
        .collect();
    ArchiveFile {
        format: ARCHIVE_FORMAT.into(),
        ares_version: env!("CARGO_PKG_VERSION").into(),
        seed: experiment.config().seed,
        kind: view.kind.clone(),
        descriptor: view.space.clone(),
        cells: view.cells,
        grid: view.grid.clone(),
        centroids: view.centroids.clone(),
        coverage: view.coverage(),
        qd_score: view.qd_score(offset),
        qd_offset: offset,
        elites,
    }
}

/// Stores a `cvt-map-elites`'s centroids in the run folder as it starts.
pub fn store_centroids(dir: &Path, optimizer: &AnyOptimizer) -> Result<(), Failure> {
    let Some(centroids) = optimizer.centroids() else {
        return Ok(());
    };
    let file = CentroidsFile {
        format: CENTROIDS_FORMAT.into(),
        centroids: centroids.to_vec(),
    };
    write_json(&dir.join(CENTROIDS_FILE), &file)
}

/// The optimiser of a run being resumed: for `cvt-map-elites`, with the centroids stored in
/// its folder; for the other kinds, built as when the run started.
pub fn stored_optimizer(experiment: &Experiment, dir: &Path) -> Result<AnyOptimizer, Failure> {
    let c = experiment.config();
    let (bounds, space) = (experiment.spec().bounds(), experiment.descriptor_space());
    if c.optimizer.kind() != "cvt-map-elites" {
        return AnyOptimizer::new_described(&c.optimizer, bounds, &space, c.seed)
            .map_err(Failure::bad_input);
    }
    let path = dir.join(CENTROIDS_FILE);
    let bad = |why: String| Failure::bad_input(format!("{}: {why}", path.display()));
    let text = ares_rng::input::read_capped_text(&path, ares_rng::input::MAX_STATE_BYTES)
        .map_err(|e| bad(format!("cannot read the run's centroids: {e}")))?;
    let file: CentroidsFile =
        serde_json::from_str(&text).map_err(|e| bad(format!("not an ares centroids file: {e}")))?;
    if file.format != CENTROIDS_FORMAT {
        return Err(bad(format!(
            "format {:?} is not supported: this ares reads {CENTROIDS_FORMAT:?}",
            file.format
        )));
    }
    AnyOptimizer::with_centroids(&c.optimizer, bounds, &space, c.seed, file.centroids)
        .map_err(|e| bad(e.to_string()))
}

/// Reads `archive.json` from the run folder `dir`.
pub fn read_archive(dir: &Path) -> Result<ArchiveFile, Failure> {
    let path = dir.join(ARCHIVE_FILE);
    let bad = |why: String| Failure::bad_input(format!("{}: {why}", path.display()));
    let text = ares_rng::input::read_capped_text(&path, ares_rng::input::MAX_STATE_BYTES).map_err(|e| {
        bad(format!(
            "cannot read the run's archive: {e}; --elite and --archive-html need a run folder of a \
             quality-diversity or novelty-search run"
        ))
    })?;
    let file: ArchiveFile =
        serde_json::from_str(&text).map_err(|e| bad(format!("not an ares archive: {e}")))?;
    if file.format != ARCHIVE_FORMAT {
        return Err(bad(format!(
            "format {:?} is not supported: this ares reads {ARCHIVE_FORMAT:?}",
            file.format
        )));
    }
    Ok(file)
}

/// The run's champion replaced by elite `index` of its archive (in `archive.json`'s order):
/// its genome, and the generation, trials and fitness of its evaluation, so that replaying
/// its trial i replays trial i of that evaluation.
pub fn elite_as_champion(
    mut loaded: ares_validate::LoadedChampion,
    dir: &Path,
    index: usize,
) -> Result<ares_validate::LoadedChampion, Failure> {
    let archive = read_archive(dir)?;
    let count = archive.elites.len();
    let Some(elite) = archive.elites.into_iter().nth(index) else {
        return Err(Failure::bad_input(format!(
            "--elite {index}: the archive has {count} elites: give 0 to {}",
            count.saturating_sub(1)
        )));
    };
    put_elite(&mut loaded, elite, index)?;
    Ok(loaded)
}

/// Puts elite `index` (`elite`) in the place of `loaded`'s champion.
pub fn put_elite(
    loaded: &mut ares_validate::LoadedChampion,
    elite: ArchiveElite,
    index: usize,
) -> Result<(), Failure> {
    let network = loaded
        .experiment
        .checked_spec()
        .decode(&elite.genome)
        .map_err(|e| Failure::bad_input(format!("elite {index}: {e}")))?;
    let c = &mut loaded.champion;
    c.generation = elite.generation;
    c.individual = elite.individual;
    c.fitness = elite.fitness;
    c.trials = elite.trials;
    c.genome = elite.genome;
    c.network = network;
    c.selection_fitness = None;
    c.measured_fitness = None;
    Ok(())
}

/// The file `ares validate` writes beside `archive.json`.
pub const ARCHIVE_VALIDATION_FILE: &str = "archive-validation.json";
/// Its format tag.
pub const ARCHIVE_VALIDATION_FORMAT: &str = "ares-archive-validation/1";

/// An archive re-measured on fresh trials: each elite's fitness and descriptor anew, and the
/// archive they would make (an archive's figures are as optimistic as a champion's: each elite
/// won its cell on the trials it was evaluated on).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArchiveValidation {
    /// [`ARCHIVE_VALIDATION_FORMAT`].
    pub format: String,
    /// Fresh trials per elite, at the noise the run was evolved with.
    pub trials: u64,
    /// The seed of the fresh trials (`ares validate --trials-seed`).
    pub trials_seed: u64,
    /// Elites re-measured.
    pub elites: usize,
    /// The recorded coverage and QD-score (`archive.json`).
    pub recorded_coverage: Option<f64>,
    /// The recorded QD-score.
    pub recorded_qd_score: f64,
    /// The coverage of the re-measured elites (each in the cell of its fresh descriptor, the
    /// fitter kept where two meet); None for a novelty archive.
    pub coverage: Option<f64>,
    /// Their QD-score, with the recorded offset.
    pub qd_score: f64,
    /// Each elite's fresh fitness, in `archive.json`'s order.
    pub fitness: Vec<f64>,
    /// Each elite's fresh descriptor (the mean over the trials).
    pub descriptors: Vec<Vec<f64>>,
}

/// Re-measures every elite of `archive` on `trials` fresh trials of `trials_seed` (the keys of
/// `ares validate`), on `evaluator`'s workers.
pub fn remeasure(
    experiment: &Experiment,
    archive: &ArchiveFile,
    trials: u64,
    trials_seed: u64,
    evaluator: &impl ares_evo::Evaluator,
) -> ArchiveValidation {
    let keys: Vec<_> = (0..trials)
        .map(|t| ares_validate::keys::validation_key(trials_seed, t))
        .collect();
    let measured: Vec<(f64, Vec<f64>)> = evaluator.map(&archive.elites, &|_, e| {
        let Ok(network) = experiment.checked_spec().decode(&e.genome) else {
            return (f64::NAN, Vec::new());
        };
        let (fits, descriptors): (Vec<f64>, Vec<Vec<f64>>) = keys
            .iter()
            .map(|k| {
                let (o, d) = experiment.run_described_trial(&mut network.clone(), k);
                (o.fitness, d)
            })
            .unzip();
        let fitness = experiment.combine_fitness(&fits);
        (fitness, ares_evo::mean_descriptor(&descriptors))
    });
    let (fitness, descriptors): (Vec<f64>, Vec<Vec<f64>>) = measured.into_iter().unzip();
    let (coverage, qd_score) = refill(archive, &fitness, &descriptors);
    ArchiveValidation {
        format: ARCHIVE_VALIDATION_FORMAT.into(),
        trials,
        trials_seed,
        elites: archive.elites.len(),
        recorded_coverage: archive.coverage,
        recorded_qd_score: archive.qd_score,
        coverage,
        qd_score,
        fitness,
        descriptors,
    }
}

/// The coverage and QD-score of an archive refilled with these fitnesses and descriptors.
fn refill(archive: &ArchiveFile, fitness: &[f64], descriptors: &[Vec<f64>]) -> (Option<f64>, f64) {
    let bounds = archive.descriptor.bounds.clone();
    let tessellation = if !archive.grid.is_empty() {
        Some(ares_evo::Tessellation::Grid {
            dims: archive.grid.clone(),
            bounds,
        })
    } else if !archive.centroids.is_empty() {
        Some(ares_evo::Tessellation::cvt(
            archive.centroids.clone(),
            bounds,
        ))
    } else {
        None
    };
    let offset = archive.qd_offset;
    let Some(t) = tessellation else {
        // A novelty archive has no cells: every entry counts.
        let qd = fitness
            .iter()
            .filter(|f| f.is_finite())
            .map(|f| f - offset)
            .sum();
        return (None, qd);
    };
    let mut best: std::collections::BTreeMap<usize, f64> = Default::default();
    for (f, d) in fitness.iter().zip(descriptors) {
        if f.is_finite() && d.len() == archive.descriptor.bounds.len() {
            let slot = best.entry(t.cell_of(d)).or_insert(f64::NEG_INFINITY);
            *slot = slot.max(*f);
        }
    }
    let qd = best.values().map(|f| f - offset).sum();
    (Some(best.len() as f64 / archive.cells.max(1) as f64), qd)
}

/// For a champion in a run folder with an archive: every elite re-measured on the validation's
/// fresh trials (the champion's seed when `trials_seed` is None). None without an archive.
pub fn remeasure_run(
    loaded: &ares_validate::LoadedChampion,
    trials: u64,
    trials_seed: Option<u64>,
    evaluator: &impl ares_evo::Evaluator,
) -> Result<Option<ArchiveValidation>, Failure> {
    let dir = loaded.path.parent().unwrap_or(Path::new("."));
    if !dir.join(ARCHIVE_FILE).is_file() {
        return Ok(None);
    }
    let archive = read_archive(dir)?;
    let seed = trials_seed.unwrap_or(loaded.champion.seed);
    Ok(Some(remeasure(
        &loaded.experiment,
        &archive,
        trials,
        seed,
        evaluator,
    )))
}

/// Writes `v` into `folder` (if `write`) and gives the line `ares validate` prints of it.
pub fn report_remeasured(
    v: &ArchiveValidation,
    folder: &Path,
    write: bool,
) -> Result<String, Failure> {
    let path = folder.join(ARCHIVE_VALIDATION_FILE);
    if write {
        write_json(&path, v)?;
    }
    let coverage = |c: Option<f64>| c.map_or_else(|| "-".into(), |c| format!("{:.1}%", 100.0 * c));
    Ok(format!(
        "archive: {} elites re-measured on {} fresh trials each: coverage {} (recorded {}), \
         QD-score {:.4} (recorded {:.4}){}\n",
        v.elites,
        v.trials,
        coverage(v.coverage),
        coverage(v.recorded_coverage),
        v.qd_score,
        v.recorded_qd_score,
        if write {
            format!("; wrote {}", path.display())
        } else {
            String::new()
        }
    ))
}
