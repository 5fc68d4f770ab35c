//! `ares replay`: one trial of a champion, with its full trace (every robot's, for a team:
//! see [`crate::replay_team`]).

use crate::Failure;
use crate::io_paths::IoPaths;
use crate::output::write_stdout;
use crate::staging::Staging;
use crate::trace::{TraceOutputs, TraceSink, check_output_path};
use anyhow::Context;
use ares_experiment::TrialOutcome;
use ares_sim::export::json::RECORD_SLOT;
use ares_sim::record::RowSink;
use ares_sim::{MotionRecord, RngKey, World};
use ares_validate::{LoadedChampion, TrialSet, load_champion, replay_in};
use clap::Args;
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `ares replay`.
#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// A run folder, or a champion file.
    target: PathBuf,
    /// Which trial (0-based): of the champion's evaluation, or with --trials-seed of that
    /// validation's fresh trials.
    #[arg(long, default_value_t = 0)]
    trial: u64,
    /// Run fresh trial --trial of `ares validate --trials-seed K` (at the noise the champion
    /// was evolved with) instead of one the evaluation used.
    #[arg(long, value_name = "K", conflicts_with = "seed")]
    trials_seed: Option<u64>,
    /// The older fresh-trial flag, kept for scripts: a fresh trial of another set than
    /// validate's (prefer --trials-seed).
    #[arg(long, hide = true)]
    seed: Option<u64>,
    /// Replay elite N of the run's archive (`archive.json`, 0-based) instead of its champion:
    /// --trial i is then trial i of that elite's evaluation.
    #[arg(long, value_name = "N")]
    elite: Option<usize>,
    /// Write a self-contained HTML page here that animates the trial (open it in a browser).
    #[arg(long, value_name = "FILE")]
    html: Option<PathBuf>,
    /// Write a self-contained HTML page here of the run's archive: its heat map beside the
    /// arena, where clicking an elite plays its trial --trial (of its evaluation, or of
    /// --trials-seed K's fresh set).
    #[arg(long, value_name = "FILE", conflicts_with_all = ["elite", "html", "seed"])]
    archive_html: Option<PathBuf>,
    /// Outputs.
    #[command(flatten)]
    outputs: TraceOutputs,
}

/// What a replayed trial gave; its record went to the outputs as it was made.
struct Played {
    trial: u64,
    fresh_seed: Option<u64>,
    outcome: TrialOutcome,
    recorded: Option<TrialOutcome>,
    /// The world at the trial's end (each robot's, for a team).
    robots: Vec<World>,
}

impl ReplayArgs {
    /// The set of trials `--trial` counts in.
    fn set(&self) -> TrialSet {
        match (self.trials_seed, self.seed) {
            (Some(k), _) => TrialSet::Validation(k),
            (None, Some(k)) => TrialSet::Replay(k),
            (None, None) => TrialSet::Evaluation,
        }
    }

    /// The seed of the fresh trial, if one is asked for.
    fn fresh_seed(&self) -> Option<u64> {
        self.set().seed()
    }
}

/// The key of the trial `args` asks for: one of the champion's evaluation, or a fresh one.
fn trial_key(loaded: &LoadedChampion, args: &ReplayArgs) -> Result<RngKey, Failure> {
    ares_validate::trial_key(loaded, args.trial, args.set()).map_err(Failure::bad_input)
}

/// What the champion's evaluation recorded for the trial `args` asks for (none for a fresh one).
fn recorded(loaded: &LoadedChampion, args: &ReplayArgs) -> Option<TrialOutcome> {
    args.fresh_seed()
        .is_none()
        .then(|| loaded.champion.trials.get(args.trial as usize).copied())
        .flatten()
}

/// Replays the trial as [`ares_validate::replay`] does (the same key, world and network), but
/// with its record streaming to `outputs` (if any is asked for) instead of held in memory.
fn replay_streaming(
    loaded: &LoadedChampion,
    args: &ReplayArgs,
    staging: &mut Staging,
) -> Result<(Played, Option<TraceSink>), Failure> {
    let experiment = &loaded.experiment;
    let champion = &loaded.champion;
    let key = trial_key(loaded, args)?;
    let mut network = champion.network.clone();
    let mut world = experiment.world(&key);
    let mut record = None;
    if args.outputs.any() {
        let r = MotionRecord::with_brain(&world, 1, network.neuron_names());
        let sink = TraceSink::open(&args.outputs, staging, &world, r.columns())?;
        record = Some(r.streaming_to(Box::new(sink)));
    }
    let outcome = experiment.run_trial_in(&mut world, &mut network, &key, record.as_mut());
    let sink = match record {
        Some(r) => Some(
            *r.into_sink::<TraceSink>()
                .context("the motion record lost its outputs")?,
        ),
        None => None,
    };
    let played = Played {
        trial: args.trial,
        fresh_seed: args.fresh_seed(),
        outcome,
        recorded: recorded(loaded, args),
        robots: vec![world],
    };
    Ok((played, sink))
}

/// Replays the trial with its record in memory, for the viewer page, and sends the record's
/// rows to `outputs` afterwards. Returns the page too.
fn replay_for_viewer(
    loaded: &LoadedChampion,
    args: &ReplayArgs,
    staging: &mut Staging,
) -> Result<(Played, Option<TraceSink>, String), Failure> {
    let r = replay_in(loaded, args.trial, args.set()).map_err(Failure::bad_input)?;
    let html = crate::viewer::replay_html(&r, &loaded.experiment.config().name)?;
    let mut sink = None;
    if args.outputs.any() {
        let mut s = TraceSink::open(&args.outputs, staging, &r.world, r.record.columns())?;
        r.record.rows().for_each(|row| s.row(row));
        sink = Some(s);
    }
    let played = Played {
        trial: r.trial,
        fresh_seed: r.fresh_seed,
        outcome: r.outcome,
        recorded: r.recorded,
        robots: vec![r.world],
    };
    Ok((played, sink, html))
}

/// The champion `args` names (an archive's elite with `--elite`), with the outputs checked
/// against it and each other.
fn load_target(args: &ReplayArgs) -> Result<LoadedChampion, Failure> {
    let mut loaded = load_champion(&args.target).map_err(Failure::bad_input)?;
    if let Some(n) = args.elite {
        let dir = loaded.path.parent().unwrap_or(Path::new(".")).to_path_buf();
        loaded = crate::archive::elite_as_champion(loaded, &dir, n)?;
    }
    args.outputs.check()?;
    let mut paths = IoPaths::new();
    paths.input("the champion file", &loaded.path);
    args.outputs.declare(&mut paths);
    if let Some(html) = &args.html {
        check_output_path(html)?;
        paths.output("--html", html);
    }
    paths.check()?;
    Ok(loaded)
}

/// A replayed trial, its trace sink, and the viewer page with its path if `--html` asks.
type Replayed<'a> = (Played, Option<TraceSink>, Option<(&'a PathBuf, String)>);

/// Replays the trial `args` asks for: a team's, or a lone robot's (streamed, or kept whole
/// for the viewer).
fn play<'a>(
    loaded: &LoadedChampion,
    args: &'a ReplayArgs,
    staging: &mut Staging,
) -> Result<Replayed<'a>, Failure> {
    Ok(if loaded.experiment.team_size() > 1 {
        let key = trial_key(loaded, args)?;
        let recorded = recorded(loaded, args);
        let caption = (args.trial, args.fresh_seed(), recorded);
        let t = crate::replay_team::replay_team(
            loaded,
            &key,
            caption,
            &args.outputs,
            args.html.is_some(),
            staging,
        )?;
        let played = Played {
            trial: args.trial,
            fresh_seed: args.fresh_seed(),
            outcome: t.outcome,
            recorded,
            robots: t.robots,
        };
        (played, t.sink, args.html.as_ref().zip(t.html))
    } else {
        match &args.html {
            Some(path) => {
                let (played, sink, html) = replay_for_viewer(loaded, args, staging)?;
                (played, sink, Some((path, html)))
            }
            None => {
                let (played, sink) = replay_streaming(loaded, args, staging)?;
                (played, sink, None)
            }
        }
    })
}

/// The JSON trace's document around its record.
fn trace_document(
    loaded: &LoadedChampion,
    args: &ReplayArgs,
    r: &Played,
) -> Result<String, Failure> {
    let doc = json!({
        "ares_version": env!("CARGO_PKG_VERSION"),
        "champion": loaded.path.display().to_string(),
        "trial": r.trial,
        "fresh_seed": r.fresh_seed,
        "trial_set": match args.set() {
            TrialSet::Evaluation => "evaluation",
            TrialSet::Validation(_) => "validation",
            TrialSet::Replay(_) => "replay",
        },
        "outcome": r.outcome,
        "recorded": r.recorded,
        "record": RECORD_SLOT,
    });
    let text = serde_json::to_string_pretty(&doc).context("encoding the JSON output")?;
    Ok(text + "\n")
}

/// The summary printed when nothing went to standard output: which trial, its outcome, and
/// whether it matches the recorded one.
fn summary(loaded: &LoadedChampion, args: &ReplayArgs, r: &Played) -> String {
    let o = &r.outcome;
    let which = match args.set() {
        TrialSet::Validation(seed) => {
            format!("validation trial {} (trials seed {seed})", r.trial)
        }
        TrialSet::Replay(seed) => format!("fresh trial {} (seed {seed})", r.trial),
        TrialSet::Evaluation => format!(
            "trial {} of the evaluation in generation {}",
            r.trial, loaded.champion.generation
        ),
    };
    let recorded = match r.recorded {
        Some(rec) => format!(
            "; recorded fitness {} ({})",
            rec.fitness,
            if rec.fitness.to_bits() == o.fitness.to_bits() {
                "identical"
            } else {
                "DIFFERENT"
            }
        ),
        None => String::new(),
    };
    let which = match r.robots.len() {
        1 => which,
        n => format!("{which}, a team of {n} robots"),
    };
    format!(
        "{}: {which}\nfitness {} (success {:.3}, {} steps, {}){recorded}\n",
        loaded.path.display(),
        o.fitness,
        o.success,
        o.steps,
        if o.collided {
            "collided"
        } else {
            "no collision"
        }
    )
}

/// Writes the archive page `--archive-html` asks for.
fn archive_page(args: &ReplayArgs, page: &Path) -> Result<(), Failure> {
    if args.outputs.any() {
        return Err(Failure::bad_input(
            "--archive-html writes the page alone: give the trace outputs to a replay of one elite (--elite N)",
        ));
    }
    let mut loaded = load_champion(&args.target).map_err(Failure::bad_input)?;
    let dir = loaded.path.parent().unwrap_or(Path::new(".")).to_path_buf();
    let mut paths = IoPaths::new();
    paths.input("the champion file", &loaded.path);
    paths.input("the archive", &dir.join(crate::archive::ARCHIVE_FILE));
    if page != Path::new("-") {
        check_output_path(page)?;
        paths.output("--archive-html", page);
    }
    paths.check()?;
    let archive = crate::archive::read_archive(&dir)?;
    let html = crate::archive_page::archive_html(&mut loaded, &archive, args.trial, args.set())?;
    if page == Path::new("-") {
        return write_stdout(&html);
    }
    let mut staging = Staging::new();
    staging
        .create(page)?
        .write_all(html.as_bytes())
        .with_context(|| format!("{}: cannot write the file", page.display()))?;
    staging.commit()?;
    write_stdout(&format!(
        "archive page {}: {} elites, each playing {}\n",
        page.display(),
        archive.elites.len(),
        match args.set() {
            TrialSet::Validation(k) => format!("validation trial {} (trials seed {k})", args.trial),
            _ => format!("trial {} of its evaluation", args.trial),
        }
    ))
}

/// Runs `ares replay`.
pub fn run(args: &ReplayArgs) -> Result<(), Failure> {
    if let Some(page) = &args.archive_html {
        return archive_page(args, page);
    }
    let loaded = load_target(args)?;
    let mut staging = Staging::new();
    let (r, sink, html) = play(&loaded, args, &mut staging)?;
    let mut to_stdout = false;
    if let Some(sink) = sink {
        to_stdout = sink.finish(&r.robots, &mut staging, || {
            trace_document(&loaded, args, &r)
        })?;
    }
    if let Some((path, html)) = html {
        if path == Path::new("-") {
            write_stdout(&html)?;
            to_stdout = true;
        } else {
            staging
                .create(path)?
                .write_all(html.as_bytes())
                .with_context(|| format!("{}: cannot write the file", path.display()))?;
        }
    }
    staging.commit()?;
    if !to_stdout {
        write_stdout(&summary(&loaded, args, &r))?;
    }
    Ok(())
}
