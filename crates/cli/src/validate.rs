//! `ares validate`: a champion on fresh trials under a noise grid, or the reality-gap matrix.

use crate::io_paths::IoPaths;
use crate::output::write_stdout;
use crate::staging::write_all;
use crate::{Cluster, Engine, Failure};
use anyhow::Context;
use ares_sim::export::write_atomic;
use ares_validate::noise_grid::{default_grid, parse_grid};
use ares_validate::{load_champion, reality_gap_matrix, validate};
use clap::Args;
use std::fmt::Write;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The most fresh trials `--trials` may ask for (per level, champion or cell).
pub const MAX_TRIALS: u64 = 1_000_000;

/// Refuses a `--trials` of 0 or beyond [`MAX_TRIALS`].
pub(crate) fn check_trials(trials: u64) -> Result<(), Failure> {
    if (1..=MAX_TRIALS).contains(&trials) {
        Ok(())
    } else {
        Err(Failure::bad_input(format!(
            "--trials {trials}: give from 1 to {MAX_TRIALS} trials"
        )))
    }
}

/// Arguments of `ares validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// A run folder or champion file; with --matrix, two or more run folders.
    #[arg(required = true)]
    targets: Vec<PathBuf>,
    /// Fresh trials per noise level (per cell with --matrix).
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// The noise grid: scales of the evolved noise ("0,0.5,1,2,4", the default), or levels per
    /// source ("ir=0,odometer=0;ir=0.02,odometer=0.0001").
    #[arg(long, value_name = "GRID", allow_hyphen_values = true)]
    noise: Option<String>,
    /// Test each run's champion at each run's evolved noise (Jakobi et al.'s matrix).
    #[arg(long)]
    matrix: bool,
    /// The folder for validation.json and validation.svg (matrix.json and matrix.svg with
    /// --matrix), made if missing. Default: the run folder (with --matrix, the folder holding
    /// the first run), where an existing file is kept, not replaced: give --out to replace it.
    /// A value ending in `.json` is the JSON file itself, the plot beside it (the older
    /// spelling, kept for scripts).
    #[arg(short, long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Draw the fresh trials (start poses and noise) from this seed instead of the champion's
    /// own, so that champions of different runs meet the very same trials.
    #[arg(long, value_name = "K")]
    trials_seed: Option<u64>,
    /// With --matrix: how the cells' p values are corrected for their number, Holm's
    /// step-down (family-wise error) or Benjamini-Hochberg (false discovery rate).
    #[arg(long, value_name = "METHOD", default_value = "holm", value_parser = ares_validate::Correction::NAMES)]
    correction: String,
    /// Threads (default: all cores). Results do not depend on it.
    #[arg(short = 'j', long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// A progress bar of `total` trials on stderr (hidden with `quiet` or when stderr is no terminal).
pub(crate) fn progress(total: u64, quiet: bool) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} trials, {per_sec}, ETA {eta}")
    {
        bar.set_style(style);
    }
    bar
}

/// Writes `text` to `path` atomically.
pub(crate) fn write(path: &Path, text: &str) -> Result<(), Failure> {
    write_atomic(path, text.as_bytes())
        .with_context(|| format!("{}: cannot write the file", path.display()))?;
    Ok(())
}

/// Refuses outputs (`out`, and `plot` beside it if drawn) that are a champion file read or
/// each other: `flag` is how the command names `out`.
fn check_outputs<'a>(
    flag: &str,
    out: &Path,
    plot: Option<&Path>,
    champions: impl IntoIterator<Item = &'a Path>,
) -> Result<(), Failure> {
    crate::trace::check_output_path(out)?;
    let mut paths = IoPaths::new();
    for champion in champions {
        paths.input("a champion file", champion);
    }
    paths.output(flag, out);
    if let Some(plot) = plot {
        paths.output(&format!("the plot of {flag}"), plot);
    }
    paths.check()
}

/// How the command names its output: `--out`, or its default.
fn out_flag(args: &ValidateArgs) -> &'static str {
    match args.out {
        Some(_) => "--out",
        None => "the default --out",
    }
}

/// Where the JSON goes (`name` in a folder), and whether it is written.
#[derive(Debug)]
struct Destination {
    /// The JSON file; its plot is beside it, `.svg`.
    json: PathBuf,
    /// False when the default place already holds the file: it is kept, and nothing is written.
    write: bool,
}

/// The destination of `--out` (a folder, or a `.json` file in the older spelling), or by
/// default `name` in `default_dir` unless a file of that name is already there.
fn destination(out: Option<&Path>, default_dir: &Path, name: &str) -> Destination {
    match out {
        Some(path) if path.extension().is_some_and(|e| e == "json") => Destination {
            json: path.to_path_buf(),
            write: true,
        },
        Some(dir) => Destination {
            json: dir.join(name),
            write: true,
        },
        None => {
            let json = default_dir.join(name);
            let write = !json.exists();
            Destination { json, write }
        }
    }
}

/// Makes the folder of `json` if it is missing.
fn make_parent(json: &Path) -> Result<(), Failure> {
    match json.parent() {
        Some(dir) if dir.exists() && !dir.is_dir() => Err(Failure::bad_input(format!(
            "--out {}: not a folder; give a folder (made if missing), or a file name ending in .json",
            dir.display()
        ))),
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .with_context(|| format!("--out {}: cannot make the folder", dir.display()))
            .map_err(Failure::from),
        _ => Ok(()),
    }
}

/// The last line of the printed table: what was written, or what was kept.
fn written_line(dest: &Destination, plot: Option<&Path>) -> String {
    match (dest.write, plot) {
        (true, Some(plot)) => format!("wrote {} and {}", dest.json.display(), plot.display()),
        (true, None) => format!("wrote {}", dest.json.display()),
        (false, _) => format!(
            "kept the existing {} (nothing written): give --out DIR to write elsewhere, or --out {} to replace it",
            dest.json.display(),
            dest.json.parent().unwrap_or(Path::new(".")).display()
        ),
    }
}

/// The printed table of a validation: a line per level, then what was written.
fn validation_table(
    champion: &Path,
    trials: u64,
    threads: usize,
    seconds: f64,
    v: &ares_validate::Validation,
    dest: &Destination,
    plot: &Path,
) -> String {
    let mut table = format!(
        "{}: {} fresh trials per level, {threads} threads, {seconds:.2} s\n{:<28} {:>8} {:>8} {:>19} {:>7} {:>7} {:>9} {:>8} {:>9}\n",
        champion.display(),
        trials,
        "level",
        "mean",
        "std",
        "95% CI",
        "min",
        "max",
        "collided",
        "success",
        "complete"
    );
    for l in &v.levels {
        let m = &l.summary;
        let label = if l.matched {
            format!("{} (matched)", l.label)
        } else {
            l.label.clone()
        };
        let _ = writeln!(
            table,
            "{label:<28} {:>8.4} {:>8.4} [{:>7.4}, {:>7.4}] {:>7.4} {:>7.4} {:>8.1}% {:>8.3} {:>8.1}%",
            m.mean,
            m.std,
            m.ci95[0],
            m.ci95[1],
            m.min,
            m.max,
            100.0 * m.collision_rate,
            m.success,
            100.0 * m.complete
        );
    }
    let _ = writeln!(table, "{}", written_line(dest, Some(plot)));
    table
}

/// The printed table of a reality-gap matrix: rows evolved with, columns tested with.
fn matrix_table(m: &ares_validate::RealityGapMatrix, trials: u64, dest: &Destination) -> String {
    let mut table = format!(
        "mean fitness over {} fresh trials (collision rate); rows: evolved with, columns: tested with\n{:<20}",
        trials, ""
    );
    for r in &m.runs {
        let _ = write!(table, " {:>18}", r.label);
    }
    table.push('\n');
    for (r, row) in m.runs.iter().zip(&m.cells) {
        let _ = write!(table, "{:<20}", r.label);
        for c in row {
            let _ = write!(
                table,
                " {:>9.4} ({:>5.1}%)",
                c.mean,
                100.0 * c.collision_rate
            );
        }
        table.push('\n');
    }
    let _ = writeln!(table, "{}", written_line(dest, None));
    table
}

/// The printed table of a group matrix: rows evolved at, columns tested at.
fn group_matrix_table(
    m: &ares_validate::GroupMatrix,
    trials: u64,
    trials_seed: u64,
    dest: &Destination,
    plot: &Path,
) -> String {
    let mut table = format!(
        "median fresh-trial fitness of each group's champions over {} trials (seed {trials_seed}) [95% interval of the median], A12 against the column's diagonal and its {} p; rows: evolved at, columns: tested at\n{:<14}",
        trials,
        crate::compare::correction_label(m.correction),
        ""
    );
    for g in &m.groups {
        let _ = write!(table, " {:>38}", g.label);
    }
    table.push('\n');
    for (g, row) in m.groups.iter().zip(&m.cells) {
        let _ = write!(table, "{:<14}", g.label);
        for c in row {
            let _ = write!(
                table,
                " {:>7.4} [{:.3}, {:.3}] {:>5.2} p {:.3}",
                c.spread.median,
                c.median_interval.low,
                c.median_interval.high,
                c.a12_vs_diagonal,
                c.p_corrected
            );
        }
        table.push('\n');
    }
    let _ = writeln!(table, "{}", written_line(dest, Some(plot)));
    table
}

/// The groups of `--matrix` over replicates folders: each folder's champions, labelled by
/// its name.
fn matrix_groups(targets: &[PathBuf]) -> Result<Vec<ares_validate::MatrixGroup>, Failure> {
    let mut groups = Vec::new();
    for target in targets {
        let label = target.file_name().map_or_else(
            || target.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let champions = crate::compare::item_folders(&label, &target.display().to_string())?
            .iter()
            .map(|run| load_champion(run))
            .collect::<Result<Vec<_>, _>>()
            .map_err(Failure::bad_input)?;
        groups.push(ares_validate::MatrixGroup { label, champions });
    }
    Ok(groups)
}

/// The runs of `--matrix`: each champion, labelled by its run folder's name.
fn matrix_runs(
    targets: &[PathBuf],
) -> Result<Vec<(String, ares_validate::LoadedChampion)>, Failure> {
    targets
        .iter()
        .map(|t| {
            let label = t.file_name().map_or_else(
                || t.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            load_champion(t).map(|l| (label, l))
        })
        .collect::<Result<Vec<_>, _>>()
        .map_err(Failure::bad_input)
}

/// Runs `ares validate` (on every rank of an MPI job: rank 0 alone writes and prints).
pub fn run(args: &ValidateArgs, cluster: &Cluster) -> Result<(), Failure> {
    check_trials(args.trials)?;
    let threads = crate::threads(args.threads)?;
    let evaluator = cluster.evaluator(threads)?;
    let quiet = args.quiet || !cluster.is_coordinator();
    if args.matrix {
        return matrix(args, cluster, &evaluator, quiet);
    }
    if args.targets.len() != 1 {
        return Err(Failure::bad_input(format!(
            "{} champions given: validate one, or give --matrix for several runs",
            args.targets.len()
        )));
    }
    let target = &args.targets[0];
    let loaded = load_champion(target).map_err(Failure::bad_input)?;
    let evolved = loaded.experiment.config().noise;
    let grid = match &args.noise {
        Some(text) => parse_grid(text, &evolved).map_err(Failure::bad_input)?,
        None => default_grid(&evolved),
    };
    let dest = destination(
        args.out.as_deref(),
        loaded.path.parent().unwrap_or(Path::new(".")),
        crate::run_folder::VALIDATION_FILE,
    );
    let out = dest.json.clone();
    let plot = out.with_extension("svg");
    if cluster.is_coordinator() && dest.write {
        make_parent(&out)?;
        check_outputs(out_flag(args), &out, Some(&plot), [loaded.path.as_path()])?;
    }
    cluster.agree(&evaluator, "the champion and the trials", || {
        format!(
            "{:?}",
            (&loaded.champion, &grid, args.trials, args.trials_seed)
        )
    })?;
    let bar = progress(args.trials * grid.len() as u64, quiet);
    let clock = Instant::now();
    let v = validate(
        &loaded,
        &grid,
        args.trials,
        args.trials_seed,
        &evaluator,
        &|| bar.inc(1),
    )
    .map_err(Failure::bad_input)?;
    let archive =
        crate::archive::remeasure_run(&loaded, args.trials, args.trials_seed, &evaluator)?;
    bar.finish_and_clear();
    if !cluster.is_coordinator() {
        return Ok(());
    }
    let seconds = clock.elapsed().as_secs_f64();
    if dest.write {
        let text = serde_json::to_string_pretty(&v).context("encoding the validation")?;
        write_all(&[
            (out.clone(), text + "\n"),
            (plot.clone(), crate::plot::validation_svg(&v)?),
        ])?;
    }
    let table = validation_table(
        &loaded.path,
        args.trials,
        threads,
        seconds,
        &v,
        &dest,
        &plot,
    );
    let mut table = table;
    if let Some(a) = &archive {
        let folder = out.parent().unwrap_or(Path::new("."));
        table.push_str(&crate::archive::report_remeasured(a, folder, dest.write)?);
    }
    write_stdout(&table)
}

fn matrix(
    args: &ValidateArgs,
    cluster: &Cluster,
    evaluator: &Engine,
    quiet: bool,
) -> Result<(), Failure> {
    if args.noise.is_some() {
        return Err(Failure::bad_input(
            "--noise does not apply to --matrix: its levels are the runs' own evolved noise",
        ));
    }
    if args.targets.len() < 2 {
        return Err(Failure::bad_input(format!(
            "--matrix needs at least 2 runs evolved at different noise levels; {} given",
            args.targets.len()
        )));
    }
    if args
        .targets
        .iter()
        .any(|t| crate::run_folder::is_replicates(t))
    {
        return group_matrix(args, cluster, evaluator, quiet);
    }
    let runs = matrix_runs(&args.targets)?;
    let dest = destination(
        args.out.as_deref(),
        args.targets[0].parent().unwrap_or(Path::new(".")),
        "matrix.json",
    );
    let out = dest.json.clone();
    if cluster.is_coordinator() && dest.write {
        make_parent(&out)?;
        let champions = runs.iter().map(|(_, l)| l.path.as_path());
        check_outputs(out_flag(args), &out, None, champions)?;
    }
    cluster.agree(evaluator, "the champions and the trials", || {
        let champions: Vec<_> = runs.iter().map(|(l, c)| (l, &c.champion)).collect();
        format!("{:?}", (champions, args.trials, args.trials_seed))
    })?;
    let n = runs.len() as u64;
    let bar = progress(args.trials * n * n, quiet);
    let m = reality_gap_matrix(&runs, args.trials, args.trials_seed, evaluator, &|| {
        bar.inc(1)
    })
    .map_err(Failure::bad_input)?;
    bar.finish_and_clear();
    if !cluster.is_coordinator() {
        return Ok(());
    }
    if dest.write {
        let text = serde_json::to_string_pretty(&m).context("encoding the matrix")?;
        write(&out, &(text + "\n"))?;
    }
    let table = matrix_table(&m, args.trials, &dest);
    write_stdout(&table)
}

/// `--matrix` over replicates folders: each folder's champions are one group, tested at every
/// group's evolved level on common trials.
fn group_matrix(
    args: &ValidateArgs,
    cluster: &Cluster,
    evaluator: &Engine,
    quiet: bool,
) -> Result<(), Failure> {
    let groups = matrix_groups(&args.targets)?;
    let dest = destination(
        args.out.as_deref(),
        args.targets[0].parent().unwrap_or(Path::new(".")),
        "matrix.json",
    );
    let out = dest.json.clone();
    let plot = out.with_extension("svg");
    if cluster.is_coordinator() && dest.write {
        make_parent(&out)?;
        let champions = groups
            .iter()
            .flat_map(|g| g.champions.iter().map(|c| c.path.as_path()));
        check_outputs(out_flag(args), &out, Some(&plot), champions)?;
    }
    cluster.agree(evaluator, "the champions and the trials", || {
        let champions: Vec<_> = groups
            .iter()
            .map(|g| {
                (
                    &g.label,
                    g.champions.iter().map(|c| &c.champion).collect::<Vec<_>>(),
                )
            })
            .collect();
        format!("{:?}", (champions, args.trials, args.trials_seed))
    })?;
    let champions: u64 = groups.iter().map(|g| g.champions.len() as u64).sum();
    let n = groups.len() as u64;
    let bar = progress(args.trials * champions * n, quiet);
    let trials_seed = args
        .trials_seed
        .unwrap_or(ares_validate::comparison::DEFAULT_TRIALS_SEED);
    let mut m =
        ares_validate::group_matrix(&groups, args.trials, trials_seed, evaluator, &|| bar.inc(1))
            .map_err(Failure::bad_input)?;
    m.correct(ares_validate::Correction::parse(&args.correction).unwrap_or_default());
    bar.finish_and_clear();
    if !cluster.is_coordinator() {
        return Ok(());
    }
    if dest.write {
        let text = serde_json::to_string_pretty(&m).context("encoding the matrix")?;
        write_all(&[
            (plot.clone(), crate::matrix_plot::group_matrix_svg(&m)?),
            (out.clone(), text + "\n"),
        ])?;
    }
    let table = group_matrix_table(&m, args.trials, trials_seed, &dest, &plot);
    write_stdout(&table)
}
