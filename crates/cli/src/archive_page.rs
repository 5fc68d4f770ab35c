//! The archive viewer (`ares replay RUN --archive-html FILE`): one self-contained page with the
//! archive's heat map beside the arena; clicking an elite's cell plays that elite's trial.
//!
//! Every elite's trial is replayed here, once, and the page holds robot 0's path of each (the
//! pose at every `stride`-th step and the last, rounded to 0.1 mm), so that the page stays a
//! few megabytes for an archive of thousands of elites and needs no server to play any of them.

use crate::Failure;
use crate::archive::{ArchiveFile, put_elite};
use anyhow::Context;
use ares_validate::{LoadedChampion, TrialSet, replay_in};
use serde::Serialize;

/// The page: markup, style and script; the data goes where [`DATA_MARKER`] stands and the heat
/// map where [`MAP_MARKER`] stands.
const TEMPLATE: &str = include_str!("archive_viewer.html");
const DATA_MARKER: &str = "__ARES_ARCHIVE_DATA__";
const MAP_MARKER: &str = "<!--ARES_ARCHIVE_MAP-->";

/// The path points the page holds over all its elites (about 14 bytes each).
const POINT_BUDGET: usize = 400_000;
/// The fewest points of one elite's path, however large the archive.
const MIN_POINTS: usize = 50;

/// Everything the page draws, in the shape its script reads.
#[derive(Serialize)]
struct PageData<'a> {
    title: &'a str,
    kind: &'a str,
    trial: u64,
    fresh_seed: Option<u64>,
    /// Time step (s).
    dt: f64,
    /// Body radius (m).
    radius: f64,
    polygons: Vec<Vec<[f64; 2]>>,
    names: &'a [String],
    elites: Vec<ElitePath>,
}

/// One elite and the path of its replayed trial.
#[derive(Serialize)]
struct ElitePath {
    cell: usize,
    fitness: f64,
    descriptor: Vec<f64>,
    generation: u64,
    individual: u64,
    /// The replayed trial's fitness, success and whether it collided.
    trial_fitness: f64,
    success: f64,
    collided: bool,
    /// The trial's step of path point i is `i * stride` (the last point: the trial's end).
    stride: usize,
    steps: usize,
    x: Vec<f64>,
    y: Vec<f64>,
}

/// `v` rounded to 0.1 mm, which prints in a few digits.
fn short(v: f64) -> f64 {
    (v * 1e4).round() / 1e4
}

/// Every `stride`-th value of `column` and its last.
fn thinned(column: &[f64], stride: usize) -> Vec<f64> {
    let mut out: Vec<f64> = column.iter().step_by(stride).map(|&v| short(v)).collect();
    if !(column.len() - 1).is_multiple_of(stride) {
        out.push(short(column[column.len() - 1]));
    }
    out
}

/// Replays elite `index` (put in `loaded`'s champion's place) and returns its path.
fn elite_path(
    loaded: &LoadedChampion,
    archive: &ArchiveFile,
    index: usize,
    (trial, set): (u64, TrialSet),
    per_elite: usize,
) -> Result<ElitePath, Failure> {
    let elite = &archive.elites[index];
    let r = replay_in(loaded, trial, set).map_err(Failure::bad_input)?;
    let column = |name: &str| -> Result<Vec<f64>, Failure> {
        Ok(r.record
            .column(name)
            .with_context(|| format!("the motion record has no column {name}"))?)
    };
    let (x, y) = (column("x")?, column("y")?);
    let stride = x.len().div_ceil(per_elite).max(1);
    Ok(ElitePath {
        cell: elite.cell,
        fitness: elite.fitness,
        descriptor: elite.descriptor.clone(),
        generation: elite.generation,
        individual: elite.individual,
        trial_fitness: r.outcome.fitness,
        success: r.outcome.success,
        collided: r.outcome.collided,
        stride,
        steps: x.len() - 1,
        x: thinned(&x, stride),
        y: thinned(&y, stride),
    })
}

/// The archive page of `archive` (the archive of `loaded`'s run): each elite plays trial
/// `trial` of `set`. `loaded`'s champion is left as the last elite.
pub fn archive_html(
    loaded: &mut LoadedChampion,
    archive: &ArchiveFile,
    trial: u64,
    set: TrialSet,
) -> Result<String, Failure> {
    if archive.elites.is_empty() {
        return Err(Failure::bad_input(
            "--archive-html: the archive has no elites to show",
        ));
    }
    let per_elite = (POINT_BUDGET / archive.elites.len()).max(MIN_POINTS);
    let mut elites = Vec::with_capacity(archive.elites.len());
    for (i, elite) in archive.elites.iter().enumerate() {
        put_elite(loaded, elite.clone(), i)?;
        elites.push(elite_path(loaded, archive, i, (trial, set), per_elite)?);
    }
    let world = loaded.experiment.world(&loaded.experiment.trial_key(0, 0));
    let data = PageData {
        title: &loaded.experiment.config().name,
        kind: &archive.kind,
        trial,
        fresh_seed: set.seed(),
        dt: world.dt(),
        radius: world.robot().body.radius,
        polygons: crate::viewer::arena_polygons(&world),
        names: &archive.descriptor.names,
        elites,
    };
    let json = crate::viewer::script_json(&data, "the archive page's data")?;
    // Inline SVG needs no namespace, and the page then names no outside address at all.
    let map =
        crate::archive_svg::draw(archive).replacen(" xmlns=\"http://www.w3.org/2000/svg\"", "", 1);
    Ok(TEMPLATE
        .replacen(DATA_MARKER, &json, 1)
        .replacen(MAP_MARKER, &map, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_path_keeps_every_stride_th_point_and_the_last() {
        let column: Vec<f64> = (0..11).map(|i| f64::from(i) * 0.1).collect();
        assert_eq!(thinned(&column, 5), vec![0.0, 0.5, 1.0]);
        assert_eq!(thinned(&column, 4), vec![0.0, 0.4, 0.8, 1.0]);
        assert_eq!(thinned(&column, 1).len(), 11);
        assert_eq!(short(0.123_456), 0.1235);
        assert_eq!(short(-2.000_04), -2.0);
    }
}
