//! The checks that turn an experiment file's configuration into a checked experiment, one
//! small step per part (name, noise, world, brain, optimiser, trials, start region, team,
//! task), each refusal naming its key and what is allowed.

use crate::config::{ExperimentConfig, NoiseConfig};
use crate::descriptor::Describer;
use crate::task::{Task, TaskConfig, TaskContext, TaskRegistry};
use ares_brain::CheckedSpec;
use ares_evo::DescriptorSpace;
use ares_sim::scenario::polygon::check_coordinate;
use ares_sim::scenario::quote::{number, text};
use ares_sim::scenario::{ArenaConfig, Problem, ScenarioConfig};
use ares_sim::{RobotConfig, WorldConfig};

/// What the checks give: the parts of a checked experiment.
pub(crate) struct Checked {
    /// The configuration with every default filled in.
    pub resolved: ExperimentConfig,
    pub world: WorldConfig,
    pub spec: CheckedSpec,
    pub region: [[f64; 2]; 3],
    pub task: Box<dyn Task>,
    pub team_task: bool,
    pub describer: Option<Describer>,
}

/// Every check, in order, and the resolved configuration.
pub(crate) fn check(c: &ExperimentConfig, tasks: &TaskRegistry) -> Result<Checked, Problem> {
    check_name(&c.name)?;
    tasks.entry(&c.task)?;
    let (world, robot, arena) = noisy_world(c)?;
    let spec = check_brain(c, &world)?;
    check_trials(&c.task)?;
    let region = check_start_region(&c.task, &world)?;
    crate::team_check::check_team(c)?;
    let max_speed = c.task.max_speed.unwrap_or_else(|| world.top_speed());
    let (task, team_task) = check_task(c, tasks, &world, max_speed)?;
    let describer = check_descriptor(c, &world, max_speed)?;
    check_optimizer(c, &spec, describer.as_ref())?;

    let mut resolved = c.clone();
    resolved.arena = arena;
    resolved.robot = robot;
    resolved.noise = NoiseConfig::of(&resolved.robot, &c.noise);
    resolved.brain = spec.spec().clone();
    resolved.task.start.x = Some(region[0]);
    resolved.task.start.y = Some(region[1]);
    resolved.task.max_speed = Some(max_speed);
    resolved.task.own = task.keys();
    Ok(Checked {
        resolved,
        world,
        spec,
        region,
        task,
        team_task,
        describer,
    })
}

/// The behaviour descriptor, if the task reports one (a lone robot's, for now).
fn check_descriptor(
    c: &ExperimentConfig,
    world: &WorldConfig,
    max_speed: f64,
) -> Result<Option<Describer>, Problem> {
    let Some(kind) = c.task.descriptor else {
        return Ok(None);
    };
    if c.team.size > 1 {
        return Err(problem(
            "task.descriptor",
            format!(
                "{} describes one robot, and this experiment has a team of {}: remove \
                 task.descriptor or set [team] size = 1",
                kind.name(),
                c.team.size
            ),
        ));
    }
    let bounds = world.arena.bounds();
    let samples = c.task.descriptor_samples;
    Describer::new(kind, samples, bounds, max_speed, c.simulation.steps).map(Some)
}

fn problem(key: &str, message: String) -> Problem {
    Problem::new(key, message)
}

/// Letters, digits, '-', '_' and '.', but not only dots: "." and ".." would put the run
/// folder outside `output` or over it.
fn check_name(name: &str) -> Result<(), Problem> {
    let allowed = |ch: char| ch.is_ascii_alphanumeric() || "-_.".contains(ch);
    if name.is_empty() || name.chars().all(|ch| ch == '.') || !name.chars().all(allowed) {
        return Err(problem(
            "name",
            format!(
                "{:?} is not allowed: give a non-empty name of letters, digits, '-', '_' and '.', not only dots",
                text(name)
            ),
        ));
    }
    let count = name.chars().count();
    if count > MAX_NAME_CHARS {
        return Err(problem(
            "name",
            format!(
                "{:?} has {count} characters; at most {MAX_NAME_CHARS} are allowed (the run \
                 folder is named after it, and a file name holds at most 255 bytes)",
                text(name)
            ),
        ));
    }
    Ok(())
}

/// The longest experiment name: its run folder `<name>-<n>` and the temporary files beside it
/// stay far within the 255 bytes a file name may have.
pub const MAX_NAME_CHARS: usize = 128;

fn check_noise(noise: &NoiseConfig) -> Result<(), Problem> {
    for name in NoiseConfig::SOURCES {
        if let Some(v) = noise.get(name)
            && !(v.is_finite() && (0.0..=10.0).contains(&v))
        {
            return Err(problem(
                &format!("noise.{name}"),
                format!(
                    "{} is out of range: allowed are numbers from 0 to 10",
                    number(v)
                ),
            ));
        }
    }
    Ok(())
}

/// The checked world of the experiment's noise, and its robot (with that noise) and arena
/// with every default filled in.
pub(crate) fn noisy_world(
    c: &ExperimentConfig,
) -> Result<(WorldConfig, RobotConfig, ArenaConfig), Problem> {
    check_noise(&c.noise)?;
    let mut robot = c.robot.clone();
    c.noise.apply(&mut robot);
    let scenario = ScenarioConfig {
        steps: c.simulation.steps,
        dt: c.simulation.dt,
        physics: c.simulation.physics,
        seed: c.seed,
        stop_on_collision: c.simulation.stop_on_collision,
        arena: c.arena.clone(),
        robot,
        timing: Default::default(),
        ..ScenarioConfig::default()
    };
    let world = scenario.check_world().map_err(|mut p| {
        if p.key == "steps" || p.key == "dt" {
            p.key = format!("simulation.{}", p.key);
        }
        if let Some(f) = p.fallback.as_mut().filter(|f| *f == "steps" || *f == "dt") {
            *f = format!("simulation.{f}");
        }
        p
    })?;
    let resolved = scenario.resolved();
    Ok((world, resolved.robot, resolved.arena))
}

/// The brain's spec, its inputs those of the robot's sensors.
fn check_brain(c: &ExperimentConfig, world: &WorldConfig) -> Result<CheckedSpec, Problem> {
    let inputs = world.robot.input_names();
    let mut spec = c.brain.clone();
    if spec.inputs == 0 {
        spec.inputs = inputs.len();
    } else if spec.inputs != inputs.len() {
        return Err(problem(
            "brain.inputs",
            format!(
                "{} inputs do not match the robot, whose sensors give {} ({}); omit brain.inputs or make them agree",
                spec.inputs,
                inputs.len(),
                ares_rng::shown::cut_list(&inputs)
            ),
        ));
    }
    spec.checked().map_err(|e| match e {
        ares_brain::BrainError::Invalid { key, message } => problem(&key, message),
        other => problem("brain", other.to_string()),
    })
}

/// The optimiser's keys, and for the kinds that need one the task's behaviour descriptor.
fn check_optimizer(
    c: &ExperimentConfig,
    spec: &CheckedSpec,
    describer: Option<&Describer>,
) -> Result<(), Problem> {
    let space = describer.map_or_else(DescriptorSpace::default, |d| {
        DescriptorSpace::new(d.names(), d.bounds())
    });
    let checked = c.optimizer.check_described(spec.genome_len(), &space);
    checked.map_err(|e| match e {
        ares_evo::EvoError::InvalidParameter {
            key,
            value,
            allowed,
        } => Problem {
            // A descriptor the file does not name is wanted by the optimiser's kind.
            fallback: (key == "task.descriptor").then(|| "optimizer.kind".into()),
            ..problem(key, format!("{} is not allowed: {allowed}", text(&value)))
        },
        other => problem("optimizer", other.to_string()),
    })
}

/// A whole number of `key` within `range`.
fn count_in(key: &str, value: u64, range: std::ops::RangeInclusive<u64>) -> Result<(), Problem> {
    if range.contains(&value) {
        return Ok(());
    }
    Err(problem(
        key,
        format!(
            "{value} is out of range: allowed are whole numbers from {} to {}",
            range.start(),
            range.end()
        ),
    ))
}

/// The trial counts every task shares.
fn check_trials(t: &TaskConfig) -> Result<(), Problem> {
    count_in("task.selection_trials", t.selection_trials, 0..=1000)?;
    count_in("task.measure_trials", t.measure_trials, 0..=10_000)?;
    count_in(
        "task.selection_candidates",
        t.selection_candidates as u64,
        1..=100,
    )?;
    count_in("task.trials", t.trials, 1..=1000)
}

/// The start region's x, y and heading ranges (x and y default to the arena's bounds), its
/// clearance and the task's full speed.
fn check_start_region(t: &TaskConfig, world: &WorldConfig) -> Result<[[f64; 2]; 3], Problem> {
    let (lo, hi) = world.arena.bounds().unwrap_or_default();
    let x = t.start.x.unwrap_or([lo.x, hi.x]);
    let y = t.start.y.unwrap_or([lo.y, hi.y]);
    for (key, range) in [
        ("task.start.x", x),
        ("task.start.y", y),
        ("task.start.heading", t.start.heading),
    ] {
        if !(range[0].is_finite() && range[1].is_finite() && range[0] <= range[1]) {
            return Err(problem(
                key,
                format!(
                    "[{}, {}] is not allowed: give [low, high] with finite low <= high",
                    number(range[0]),
                    number(range[1])
                ),
            ));
        }
        if key != "task.start.heading" {
            range.iter().try_for_each(|&v| check_coordinate(key, v))?;
        } else if range.iter().any(|v| v.abs() > 1e6) {
            return Err(problem(
                key,
                "is out of range: allowed are headings from -1e6 to 1e6 (rad)".into(),
            ));
        }
    }
    if !(t.start.clearance.is_finite() && t.start.clearance >= 0.0) {
        return Err(problem(
            "task.start.clearance",
            format!(
                "{} is out of range: allowed are finite numbers >= 0",
                t.start.clearance
            ),
        ));
    }
    if let Some(v) = t.max_speed
        && !(v.is_finite() && v > 0.0)
    {
        return Err(problem(
            "task.max_speed",
            format!("{v} is out of range: allowed are finite numbers > 0"),
        ));
    }
    Ok([x, y, t.start.heading])
}

/// The checked task, and whether it scores the team as a whole (refused for a lone robot).
fn check_task(
    c: &ExperimentConfig,
    tasks: &TaskRegistry,
    world: &WorldConfig,
    max_speed: f64,
) -> Result<(Box<dyn Task>, bool), Problem> {
    let entry = tasks.entry(&c.task)?;
    if entry.team && c.team.size < 2 {
        return Err(Problem {
            fallback: Some("task".into()),
            ..problem(
                "task.kind",
                format!(
                    "the {} task scores a team, and this experiment has one robot: set [team] \
                     size = 2 or more",
                    entry.kind
                ),
            )
        });
    }
    let context = TaskContext {
        world,
        team_size: c.team.size,
        max_speed,
        steps: c.simulation.steps,
    };
    let (entry, task) = tasks.build(&c.task, &context)?;
    Ok((task, entry.team))
}
