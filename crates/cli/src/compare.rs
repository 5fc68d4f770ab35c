//! `ares compare`: groups of runs (for example one per optimiser) on common fresh trials, with
//! medians and quartiles, Mann-Whitney U tests, Vargha-Delaney A12 effect sizes and pictures.

use crate::Failure;
use crate::io_paths::IoPaths;
use crate::output::write_stdout;
use crate::plot::read_curve;
use crate::run_folder::{
    CHAMPION_FILE, FITNESS_FILE, REPLICATES_FILE, RUN_FILE, ReadError, Replicates, RunRecord,
    is_replicates,
};
use crate::staging::write_all;
use crate::validate::progress;
use anyhow::Context;
use ares_evo::GenerationStats;
use ares_validate::Correction;
use ares_validate::comparison::{COMPUTE_TOLERANCE, DEFAULT_TRIALS_SEED, GroupInput, RunInput};
use ares_validate::quantiles::Spread;
use ares_validate::{Comparison, LoadedChampion, compare, load_champion};
use clap::Args;
use std::collections::BTreeSet;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The file names written into the output folder.
pub const COMPARE_FILE: &str = "compare.json";
/// The fitness curves of the groups against evaluations.
pub const CURVES_FILE: &str = "compare-curves.svg";
/// The box plot of the groups' fresh-trial fitness.
pub const BOX_FILE: &str = "compare-box.svg";

/// Arguments of `ares compare`.
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// A group: NAME=SPEC, NAME of letters, digits, '.', '_' or '-', SPEC a replicates folder
    /// (its seed-* runs, in seed order), a run folder, or several of these separated by
    /// commas. Repeat it for each group.
    #[arg(long = "group", value_name = "NAME=SPEC")]
    groups: Vec<String>,
    /// A reference champion (a champion file or a run folder, e.g. a hand-written controller)
    /// tested on the same trials.
    #[arg(long, value_name = "CHAMPION_OR_RUN")]
    baseline: Option<PathBuf>,
    /// Fresh trials per champion, each at the noise it was evolved with.
    #[arg(long, default_value_t = 100)]
    trials: u64,
    /// The seed of the fresh trials (start poses and noise draws), the same for every
    /// champion of every group.
    #[arg(long, value_name = "K", default_value_t = DEFAULT_TRIALS_SEED)]
    trials_seed: u64,
    /// The folder for compare.json, compare-curves.svg and compare-box.svg (made if missing).
    #[arg(short, long, value_name = "DIR", default_value = "compare")]
    out: PathBuf,
    /// Threads (default: all cores). Results do not depend on it.
    #[arg(short = 'j', long)]
    threads: Option<usize>,
    /// A run has solved the task when a generation's best fitness reaches this (e.g. 1 for
    /// the deceptive maze's reach-goal): the groups' solved counts are compared by Fisher's
    /// exact test, their evaluations to solve (unsolved runs at their budget) by Mann-Whitney
    /// and A12.
    #[arg(long, value_name = "FITNESS")]
    solved_at: Option<f64>,
    /// How the p values are corrected for the number of comparisons: Holm's step-down
    /// (family-wise error) or Benjamini-Hochberg (false discovery rate).
    #[arg(long, value_name = "METHOD", default_value = "holm", value_parser = ares_validate::Correction::NAMES)]
    correction: String,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// A group's name and spec from `NAME=SPEC`.
fn parse_group(text: &str) -> Result<(String, String), Failure> {
    let (name, spec) = text.split_once('=').ok_or_else(|| {
        Failure::bad_input(format!(
            "--group {text:?}: write NAME=SPEC, e.g. ga=results/ga (a replicates folder, a run folder or run folders separated by commas)"
        ))
    })?;
    let allowed = |c: char| c.is_ascii_alphanumeric() || "._-".contains(c);
    if name.is_empty() || !name.chars().all(allowed) {
        return Err(Failure::bad_input(format!(
            "--group {text:?}: the name {name:?} is not allowed: use letters, digits, '.', '_' and '-'"
        )));
    }
    if spec.trim().is_empty() {
        return Err(Failure::bad_input(format!(
            "--group {text:?}: no folder after '='"
        )));
    }
    Ok((name.to_string(), spec.to_string()))
}

/// The run folders of one item of a group's spec: a replicates folder's `seed-*` runs in seed
/// order, or the run folder itself.
pub(crate) fn item_folders(name: &str, item: &str) -> Result<Vec<PathBuf>, Failure> {
    let dir = PathBuf::from(item);
    if !dir.is_dir() {
        return Err(Failure::bad_input(format!(
            "group {name}: {}: not a folder; give a replicates folder, a run folder or several separated by commas",
            dir.display()
        )));
    }
    if !is_replicates(&dir) {
        return Ok(vec![dir]);
    }
    let r = Replicates::read(&dir).map_err(|e| {
        let what = match e {
            ReadError::Io(_) => "cannot read it",
            ReadError::Json(_) => "not an ares replicates file",
        };
        let summary = dir.join(REPLICATES_FILE);
        Failure::bad_input(format!("group {name}: {}: {what}: {e}", summary.display()))
    })?;
    Ok(r.folders(&dir))
}

/// The run folders of a group's spec: replicates folders and run folders separated by commas.
fn run_folders(name: &str, spec: &str) -> Result<Vec<PathBuf>, Failure> {
    let mut folders = Vec::new();
    for item in spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        folders.extend(item_folders(name, item)?);
    }
    if folders.is_empty() {
        return Err(Failure::bad_input(format!(
            "group {name}: {spec:?} names no run folder"
        )));
    }
    Ok(folders)
}

/// A run folder's champion, run record and fitness curve.
fn load_run(name: &str, folder: &Path) -> Result<(RunInput, Vec<GenerationStats>), Failure> {
    let bad = |message: String| Failure::bad_input(format!("group {name}: {message}"));
    let champion_path = folder.join(CHAMPION_FILE);
    if !champion_path.is_file() {
        return Err(bad(format!(
            "{}: no champion: the run has not evaluated a generation yet, or this is not a run folder",
            champion_path.display()
        )));
    }
    let champion = load_champion(folder).map_err(|e| bad(e.to_string()))?;
    let record_path = folder.join(RUN_FILE);
    let record = RunRecord::read(folder).map_err(|e| {
        let what = match e {
            ReadError::Io(_) => "cannot read it",
            ReadError::Json(_) => "not a run record",
        };
        bad(format!("{}: {what}: {e}", record_path.display()))
    })?;
    let curve = read_curve(folder).map_err(|e| bad(e.to_string()))?;
    let run = RunInput {
        folder: folder.display().to_string(),
        champion,
        generations: record.generations,
        evaluations: record.evaluations,
        robot_steps: record.robot_steps,
    };
    Ok((run, curve))
}

/// Every group of the arguments, loaded, with its runs' fitness curves.
type Loaded = Vec<(GroupInput, Vec<Vec<GenerationStats>>)>;

fn load_groups(args: &CompareArgs) -> Result<Loaded, Failure> {
    let mut names = BTreeSet::new();
    let mut groups = Vec::new();
    for text in &args.groups {
        let (name, spec) = parse_group(text)?;
        if !names.insert(name.clone()) {
            return Err(Failure::bad_input(format!(
                "--group {text:?}: the name {name} is given twice; give each group its own name"
            )));
        }
        let mut runs = Vec::new();
        let mut curves = Vec::new();
        for folder in run_folders(&name, &spec)? {
            let (run, curve) = load_run(&name, &folder)?;
            runs.push(run);
            curves.push(curve);
        }
        groups.push((GroupInput { name, spec, runs }, curves));
    }
    Ok(groups)
}

/// Refuses outputs (`paths`, in the `--out` folder) that are a file the groups' runs or the
/// baseline are read from.
fn check_outputs(
    groups: &[GroupInput],
    baseline: Option<&LoadedChampion>,
    paths: &[PathBuf],
) -> Result<(), Failure> {
    let mut io = IoPaths::new();
    for g in groups {
        for item in g.spec.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            io.input("a replicates file", &Path::new(item).join(REPLICATES_FILE));
        }
        for run in &g.runs {
            let folder = Path::new(&run.folder);
            io.input("a champion file", &run.champion.path)
                .input("a run record", &folder.join(RUN_FILE))
                .input("a fitness curve", &folder.join(FITNESS_FILE));
        }
    }
    if let Some(b) = baseline {
        io.input("the baseline's champion file", &b.path);
    }
    for path in paths {
        io.output("--out", path);
    }
    io.check()
}

/// Refuses fewer than 2 things to compare, and an `--out` that is a file.
fn check_args(args: &CompareArgs) -> Result<(), Failure> {
    let things = args.groups.len() + usize::from(args.baseline.is_some());
    if things < 2 {
        return Err(Failure::bad_input(format!(
            "{} --group and {} --baseline: give at least 2 groups, or 1 group and a baseline",
            args.groups.len(),
            usize::from(args.baseline.is_some())
        )));
    }
    if args.out.exists() && !args.out.is_dir() {
        return Err(Failure::bad_input(format!(
            "--out {}: is a file; give a folder (made if missing)",
            args.out.display()
        )));
    }
    Ok(())
}

/// Writes the comparison `c` and its pictures to `paths` (comparison, curves, box plot) in
/// the folder `out` (made if missing), all or nothing.
fn write_outputs(
    out: &Path,
    paths: &[PathBuf; 3],
    c: &Comparison,
    named_curves: &[(String, Vec<Vec<GenerationStats>>)],
) -> Result<(), Failure> {
    let curves_svg = crate::compare_plot::curves_svg(named_curves)?;
    let box_svg = crate::compare_plot::box_svg(c)?;
    let text = serde_json::to_string_pretty(c).context("encoding the comparison")?;
    std::fs::create_dir_all(out)
        .with_context(|| format!("{}: cannot create the folder", out.display()))?;
    write_all(&[
        (paths[1].clone(), curves_svg),
        (paths[2].clone(), box_svg),
        (paths[0].clone(), text + "\n"),
    ])
}

/// Runs `ares compare` (on every rank of an MPI job: rank 0 alone writes and prints).
pub fn run(args: &CompareArgs, cluster: &crate::Cluster) -> Result<(), Failure> {
    crate::validate::check_trials(args.trials)?;
    let threads = crate::threads(args.threads)?;
    check_args(args)?;
    let loaded = load_groups(args)?;
    let baseline: Option<LoadedChampion> = match &args.baseline {
        Some(path) => {
            Some(load_champion(path).map_err(|e| Failure::bad_input(format!("--baseline: {e}")))?)
        }
        None => None,
    };
    let evaluator = cluster.evaluator(threads)?;
    let (groups, curves): (Vec<GroupInput>, Vec<_>) = loaded.into_iter().unzip();
    let paths = [COMPARE_FILE, CURVES_FILE, BOX_FILE].map(|f| args.out.join(f));
    if cluster.is_coordinator() {
        check_outputs(&groups, baseline.as_ref(), &paths)?;
    }
    cluster.agree(&evaluator, "the groups' champions and the trials", || {
        let runs: Vec<_> = groups.iter().map(|g| (&g.name, &g.runs)).collect();
        let baseline = baseline.as_ref().map(|b| &b.champion);
        format!("{:?}", (runs, baseline, args.trials, args.trials_seed))
    })?;
    let champions =
        groups.iter().map(|g| g.runs.len()).sum::<usize>() + usize::from(baseline.is_some());
    let quiet = args.quiet || !cluster.is_coordinator();
    let bar = progress(args.trials * champions as u64, quiet);
    let clock = Instant::now();
    let mut c = compare(
        &groups,
        baseline.as_ref(),
        args.trials,
        args.trials_seed,
        &evaluator,
        &|| bar.inc(1),
    )
    .map_err(Failure::bad_input)?;
    bar.finish_and_clear();
    if !cluster.is_coordinator() {
        return Ok(());
    }
    let seconds = clock.elapsed().as_secs_f64();
    let named_curves: Vec<(String, Vec<Vec<GenerationStats>>)> =
        groups.iter().map(|g| g.name.clone()).zip(curves).collect();
    let search = ares_validate::search::search_report(&named_curves, args.solved_at);
    let qd = search.groups.iter().all(|g| g.qd_score.is_some());
    if args.solved_at.is_some() || qd {
        c.search = Some(search);
    }
    c.correct(Correction::parse(&args.correction).unwrap_or_default());
    write_outputs(&args.out, &paths, &c, &named_curves)?;
    let mut table = table(&c, threads, seconds);
    if let Some(search) = &c.search {
        table.push_str(&crate::compare_search::table(search, c.correction));
    }
    let _ = writeln!(
        table,
        "wrote {}, {} and {}",
        paths[0].display(),
        paths[1].display(),
        paths[2].display()
    );
    write_stdout(&table)
}

/// How printed tables name a corrected p value.
pub(crate) fn correction_label(c: Correction) -> &'static str {
    match c {
        Correction::Holm => "Holm",
        Correction::BenjaminiHochberg => "BH",
    }
}

fn spread(s: &Spread, percent: bool) -> String {
    let k = if percent { 100.0 } else { 1.0 };
    format!("{:.4} [{:.4}, {:.4}]", k * s.median, k * s.q1, k * s.q3)
}

/// The printed summary: groups, pairwise tests, the baseline.
fn table(c: &Comparison, threads: usize, seconds: f64) -> String {
    let mut t = format!(
        "{} fresh trials per champion at its evolved noise, trials seed {}, {threads} threads, {seconds:.2} s\n{:<16} {:>3}  {:<28} {:<28} {:<28} {:<28} {}\n",
        c.trials,
        c.trials_seed,
        "group",
        "n",
        "fitness median [IQR]",
        "collided % median [IQR]",
        "success median [IQR]",
        "complete % median [IQR]",
        "robot-steps median"
    );
    for g in &c.groups {
        let _ = writeln!(
            t,
            "{:<16} {:>3}  {:<28} {:<28} {:<28} {:<28} {:.4e}",
            g.name,
            g.n,
            spread(&g.fitness, false),
            spread(&g.collision_rate, true),
            spread(&g.success, false),
            spread(&g.complete, true),
            g.robot_steps.median
        );
    }
    if c.compute_difference > COMPUTE_TOLERANCE {
        let _ = writeln!(
            t,
            "warning: the groups' median robot-steps differ by {:.1}%: equal evaluations were not equal compute",
            100.0 * c.compute_difference
        );
    }
    let corrected = correction_label(c.correction);
    for p in &c.pairs {
        let _ = writeln!(
            t,
            "{} vs {}: U = {}, p = {:.4} ({}), {corrected} p = {:.4}, A12 = {:.3} [{:.3}, {:.3}] ({})",
            p.a,
            p.b,
            p.u,
            p.p,
            p.method,
            p.p_corrected,
            p.a12,
            p.a12_interval[0],
            p.a12_interval[1],
            p.magnitude
        );
    }
    if let Some(b) = &c.baseline {
        let _ = writeln!(
            t,
            "baseline {}: mean fitness {:.4}, collided {:.1}%, success {:.3}",
            b.champion,
            b.fresh.mean,
            100.0 * b.fresh.collision_rate,
            b.fresh.success
        );
        for g in &b.groups {
            let _ = writeln!(
                t,
                "{} vs baseline: {} of {} runs beat it, median difference {:+.4}, sign test p = {:.4}, {} p = {:.4}",
                g.group,
                g.beat,
                g.n,
                g.median_difference,
                g.p,
                correction_label(c.correction),
                g.p_corrected
            );
        }
    }
    t
}
