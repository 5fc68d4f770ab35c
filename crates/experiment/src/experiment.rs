//! A checked experiment: the world, the network and the task, ready to evaluate genomes.

use crate::config::{ExperimentConfig, NoiseConfig};
use crate::error::ExperimentError;
use crate::task::{Combine, TaskKind};
use crate::tasks::exploration_grid::{Grid, MAX_GRID_TESTS, exploration_grid};
use crate::tasks::{Exploration, Homing, ObstacleAvoidance, Scorer, TrialOutcome, WallFollowing};
use ares_brain::{Network, NetworkSpec};
use ares_evo::{ChampionPolicy, EvalContext, EvalPurpose, Evaluator, FitnessFunction};
use ares_rng::{Purpose, RngKey};
use ares_sim::scenario::polygon::check_coordinate;
use ares_sim::scenario::quote::{number, text};
use ares_sim::scenario::{Problem, ScenarioConfig, locate_problem, parse_toml, read_text};
use ares_sim::{Arena, Brain, MotionRecord, Pose, Vec2, World, WorldConfig};
use rand::RngExt;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// Most attempts at drawing one start pose before the start region counts as full.
pub(crate) const START_ATTEMPTS: usize = 10_000;

/// A checked experiment. It is the fitness function of its genetic algorithm.
#[derive(Debug)]
pub struct Experiment {
    pub(crate) config: ExperimentConfig,
    pub(crate) world: WorldConfig,
    spec: NetworkSpec,
    /// Start region after defaults: x range, y range, heading range.
    pub(crate) region: [[f64; 2]; 3],
    /// Exploration grid (a single cell for the other tasks).
    grid: Grid,
    /// The start poses of a team whose draw failed (those of trial 0 of generation 0, drawn
    /// when the experiment was checked); empty for a lone robot.
    pub(crate) team_fallback: Vec<Pose>,
    pub(crate) robot_steps: AtomicU64,
}

fn problem(key: &str, message: String) -> Problem {
    Problem {
        key: key.into(),
        message,
        fallback: None,
    }
}

impl Experiment {
    /// Reads and checks an experiment file.
    pub fn load(path: &Path) -> Result<Self, ExperimentError> {
        let src = read_text(path).map_err(|e| match e {
            ares_sim::ScenarioError::Read { file, source } => {
                ExperimentError::Read { file, source }
            }
            other => other.into(),
        })?;
        Self::from_toml(&src, path)
    }

    /// Parses and checks experiment text; `file` names it in errors.
    pub fn from_toml(src: &str, file: &Path) -> Result<Self, ExperimentError> {
        let config: ExperimentConfig = parse_toml(src, file)?;
        Self::from_config(config).map_err(|p| locate_problem(src, file, p).into())
    }

    /// Checks a configuration (e.g. one embedded in a champion file) and fills in every default.
    pub fn from_config(config: ExperimentConfig) -> Result<Self, Problem> {
        let c = &config;
        // Letters, digits, '-', '_' and '.', but not only dots: "." and ".." would put the run
        // folder outside `output` or over it.
        if c.name.is_empty()
            || c.name.chars().all(|ch| ch == '.')
            || !c
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
        {
            return Err(problem(
                "name",
                format!(
                    "{:?} is not allowed: give a non-empty name of letters, digits, '-', '_' and '.', not only dots",
                    text(&c.name)
                ),
            ));
        }
        for name in NoiseConfig::SOURCES {
            if let Some(v) = c.noise.get(name)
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
        let resolved_scenario = scenario.resolved();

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
                    inputs.join(", ")
                ),
            ));
        }
        spec.check().map_err(|e| match e {
            ares_brain::BrainError::Invalid { key, message } => problem(&key, message),
            other => problem("brain", other.to_string()),
        })?;
        c.optimizer.check(spec.genome_len()).map_err(|e| match e {
            ares_evo::EvoError::InvalidParameter {
                key,
                value,
                allowed,
            } => problem(key, format!("{} is not allowed: {allowed}", text(&value))),
            other => problem("optimizer", other.to_string()),
        })?;

        let t = &c.task;
        if t.selection_trials > 1000 {
            return Err(problem(
                "task.selection_trials",
                format!(
                    "{} is out of range: allowed are whole numbers from 0 to 1000",
                    t.selection_trials
                ),
            ));
        }
        if t.measure_trials > 10_000 {
            return Err(problem(
                "task.measure_trials",
                format!(
                    "{} is out of range: allowed are whole numbers from 0 to 10000",
                    t.measure_trials
                ),
            ));
        }
        if !(1..=100).contains(&t.selection_candidates) {
            return Err(problem(
                "task.selection_candidates",
                format!(
                    "{} is out of range: allowed are whole numbers from 1 to 100",
                    t.selection_candidates
                ),
            ));
        }
        if !(1..=1000).contains(&t.trials) {
            return Err(problem(
                "task.trials",
                format!(
                    "{} is out of range: allowed are whole numbers from 1 to 1000",
                    t.trials
                ),
            ));
        }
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
        let ir_count = world.robot.ir_sensors.len();
        crate::team_check::check_team(c)?;
        match t.kind {
            TaskKind::ObstacleAvoidance => {}
            TaskKind::Homing => {
                let lights = world.arena.lights().len();
                if t.light >= lights {
                    return Err(problem(
                        "task.light",
                        format!(
                            "light {} does not exist: the arena has {lights} light(s) (arena.lights); homing needs one",
                            t.light
                        ),
                    ));
                }
                if !(t.success_radius.is_finite() && t.success_radius > 0.0) {
                    return Err(problem(
                        "task.success_radius",
                        format!(
                            "{} is out of range: allowed are finite numbers > 0",
                            t.success_radius
                        ),
                    ));
                }
            }
            TaskKind::Exploration => {
                let cells =
                    ((hi.x - lo.x) / t.cell_size).ceil() * ((hi.y - lo.y) / t.cell_size).ceil();
                let fits = t.cell_size.is_finite()
                    && t.cell_size > 0.0
                    && cells.is_finite()
                    && cells <= 1e7;
                if !fits {
                    return Err(problem(
                        "task.cell_size",
                        format!(
                            "{} is out of range: allowed are sizes > 0 giving at most 10 000 000 cells over the arena",
                            t.cell_size
                        ),
                    ));
                }
            }
            TaskKind::WallFollowing => {
                if !(1..=ir_count).contains(&t.sensor) {
                    return Err(problem(
                        "task.sensor",
                        format!(
                            "{} is out of range: allowed are IR sensor numbers from 1 to {ir_count}",
                            t.sensor
                        ),
                    ));
                }
                if !(0.0..=1.0).contains(&t.target) {
                    return Err(problem(
                        "task.target",
                        format!(
                            "{} is out of range: allowed are readings from 0 to 1",
                            t.target
                        ),
                    ));
                }
            }
            TaskKind::Aggregation | TaskKind::Dispersion => {}
        }

        let grid = if t.kind == TaskKind::Exploration {
            exploration_grid(&world.arena, t.cell_size, world.robot.body.radius).ok_or_else(|| {
                problem(
                    "task.cell_size",
                    format!(
                        "{} m is too fine for this arena: finding the reachable cells among its {} edges \
                         would take more than {MAX_GRID_TESTS} cell-edge tests; give a larger cell_size \
                         or an arena of fewer vertices",
                        number(t.cell_size),
                        world.arena.edges().len()
                    ),
                )
            })?
        } else {
            Grid {
                origin: (0.0, 0.0),
                columns: 1,
                rows: 1,
                reachable: 1,
            }
        };
        let mut resolved = config.clone();
        resolved.robot = resolved_scenario.robot;
        resolved.arena = resolved_scenario.arena;
        resolved.noise = NoiseConfig::of(&resolved.robot, &c.noise);
        resolved.brain = spec.clone();
        resolved.task.start.x = Some(x);
        resolved.task.start.y = Some(y);
        resolved.task.max_speed = Some(t.max_speed.unwrap_or_else(|| top_speed(&world)));
        crate::team_check::resolve_swarm_keys(&mut resolved.task, &world);
        let mut experiment = Self {
            config: resolved,
            world,
            spec,
            region: [x, y, t.start.heading],
            grid,
            team_fallback: Vec::new(),
            robot_steps: AtomicU64::new(0),
        };
        for trial in 0..20 {
            if experiment
                .try_start_pose(&experiment.trial_key(0, trial))
                .is_none()
            {
                return Err(Problem {
                    fallback: Some("arena".into()),
                    ..problem(
                        "task.start",
                        "no free start pose found in the start region: widen task.start.x / task.start.y or lower task.start.clearance".into(),
                    )
                });
            }
        }
        experiment.check_team_starts()?;
        Ok(experiment)
    }

    /// The configuration with every default filled in.
    pub fn config(&self) -> &ExperimentConfig {
        &self.config
    }

    /// The network architecture (with its input count).
    pub fn spec(&self) -> &NetworkSpec {
        &self.spec
    }

    /// What each trial's world is built from.
    pub fn world_config(&self) -> &WorldConfig {
        &self.world
    }

    /// Robot-steps simulated by this experiment so far, over all threads.
    pub fn robot_steps(&self) -> u64 {
        self.robot_steps.load(Ordering::Relaxed)
    }

    /// The random-stream key of trial `trial` of generation `generation`. Every individual of a
    /// generation meets the same start poses and noise draws (common random numbers), so they
    /// are compared on equal terms; the individual index is not part of the key.
    pub fn trial_key(&self, generation: u64, trial: u64) -> RngKey {
        RngKey {
            seed: self.config.seed,
            generation,
            individual: 0,
            trial,
            robot: 0,
        }
    }

    fn try_start_pose(&self, key: &RngKey) -> Option<Pose> {
        let mut rng = key.stream(Purpose::StartPose);
        let arena = &self.world.arena;
        let need = self.start_clearance();
        self.draw_pose(&mut rng, START_ATTEMPTS, |p| arena.clearance(p) >= need)
    }

    /// How far a robot's centre must start from every edge: a body radius and the clearance.
    pub(crate) fn start_clearance(&self) -> f64 {
        self.world.robot.body.radius + self.config.task.start.clearance
    }

    /// Draws poses from `rng` in the start region until one lies where `free` allows (clear of
    /// the walls, and of whatever else the caller asks) and outside every polygon, in at most
    /// `attempts` draws.
    pub(crate) fn draw_pose(
        &self,
        rng: &mut rand_chacha::ChaCha8Rng,
        attempts: usize,
        free: impl Fn(Vec2) -> bool,
    ) -> Option<Pose> {
        let [x, y, h] = self.region;
        let arena = &self.world.arena;
        let draw = |rng: &mut rand_chacha::ChaCha8Rng, r: [f64; 2]| {
            r[0] + (r[1] - r[0]) * rng.random::<f64>()
        };
        for _ in 0..attempts {
            let p = Vec2::new(draw(rng, x), draw(rng, y));
            let heading = draw(rng, h);
            if free(p) && arena.polygon_containing(p).is_none() {
                return Some(Pose {
                    x: p.x,
                    y: p.y,
                    heading,
                });
            }
        }
        None
    }

    /// The start pose of the trial with this key.
    pub fn start_pose(&self, key: &RngKey) -> Pose {
        // The check found free poses; should a draw still fail, start at the region's centre.
        self.try_start_pose(key).unwrap_or_else(|| {
            let [x, y, _] = self.region;
            Pose {
                x: (x[0] + x[1]) / 2.0,
                y: (y[0] + y[1]) / 2.0,
                heading: 0.0,
            }
        })
    }

    pub(crate) fn scorer(&self, start: Pose) -> Scorer {
        let t = &self.config.task;
        let max_speed = t.max_speed.unwrap_or(1.0);
        match t.kind {
            TaskKind::ObstacleAvoidance => Scorer::ObstacleAvoidance(ObstacleAvoidance::new(
                max_speed,
                self.world.robot.ir_sensors.len(),
            )),
            TaskKind::Homing => {
                let l = self.world.arena.lights()[t.light];
                Scorer::Homing(Homing::new(
                    Vec2::new(l.x, l.y),
                    Vec2::new(start.x, start.y),
                    t.success_radius,
                ))
            }
            TaskKind::Exploration => {
                let g = self.grid;
                Scorer::Exploration(Exploration::new(
                    g.origin,
                    t.cell_size,
                    g.columns,
                    g.rows,
                    g.reachable,
                ))
            }
            TaskKind::WallFollowing => {
                Scorer::WallFollowing(WallFollowing::new(max_speed, t.sensor - 1, t.target))
            }
            // A swarm task scores the team as a whole (see `team_trial`); a lone robot never
            // runs one (the check refuses it), and would score as an obstacle avoider.
            TaskKind::Aggregation | TaskKind::Dispersion => Scorer::ObstacleAvoidance(
                ObstacleAvoidance::new(max_speed, self.world.robot.ir_sensors.len()),
            ),
        }
    }

    /// Runs one trial of `brain` with the start pose and noise draws of `key`, recording it if
    /// asked. The world stops after a collision if the experiment says so.
    ///
    /// For a team (`team.size` > 1), every robot runs its own copy of `brain` (see
    /// [`Experiment::run_team_trial_in`]) and `record`, if given, gets robot 0's rows.
    pub fn run_trial<B: Brain + Clone>(
        &self,
        brain: &mut B,
        key: &RngKey,
        record: Option<&mut MotionRecord>,
    ) -> TrialOutcome {
        if self.team_size() > 1 {
            let mut brains = vec![brain.clone(); self.team_size()];
            let records = record.map(std::slice::from_mut);
            let outcome = self.run_team_trial_in(&mut self.swarm(key), &mut brains, key, records);
            *brain = brains.swap_remove(0);
            return outcome;
        }
        self.run_trial_in(&mut self.world(key), brain, key, record)
    }

    /// [`Experiment::run_trial`] of a lone robot in a given world (made by
    /// [`Experiment::world`]), which is left at the trial's end, e.g. for drawing. A team's
    /// trials run in a [`ares_sim::Swarm`] instead: see [`Experiment::run_team_trial_in`].
    pub fn run_trial_in(
        &self,
        world: &mut World,
        brain: &mut dyn Brain,
        key: &RngKey,
        mut record: Option<&mut MotionRecord>,
    ) -> TrialOutcome {
        let start = self.start_pose(key);
        world.reset(start, key);
        brain.reset(key);
        let mut scorer = self.scorer(start);
        if let Some(r) = record.as_deref_mut() {
            r.push_with_brain(world, brain.activations());
        }
        let full = self.config.simulation.steps;
        let mut collided = false;
        for _ in 0..full {
            let outcome = world.step(brain);
            collided |= outcome.collided;
            scorer.observe(world);
            if let Some(r) = record.as_deref_mut() {
                r.push_with_brain(world, brain.activations());
            }
            if outcome.terminated {
                break;
            }
        }
        self.robot_steps.fetch_add(world.steps(), Ordering::Relaxed);
        scorer.finish(full, world.steps(), collided, self.config.task.collision)
    }

    /// The world of the trial with this key (its columns match [`Experiment::run_trial`]'s
    /// rows): the experiment's, with the trial's perturbations of the robot's constants
    /// (`noise.ir_gain`, `noise.motor_gain`) drawn from the key's own stream.
    pub fn world(&self, key: &RngKey) -> World {
        World::new(&self.trial_world_config(key), key)
    }

    /// What the world of the trial with this key is built from: the experiment's, with the
    /// trial's perturbations (one draw for the whole team, whose robots share their hardware).
    pub fn trial_world_config(&self, key: &RngKey) -> std::borrow::Cow<'_, WorldConfig> {
        let noise = &self.config.noise;
        if !noise.perturbs() {
            return std::borrow::Cow::Borrowed(&self.world);
        }
        let mut config = self.world.clone();
        let mut rng = key.stream(Purpose::Perturbation);
        let mut draw = |sd: Option<f64>| -> f64 {
            let e: f64 = rand_distr::Distribution::sample(&rand_distr::StandardNormal, &mut rng);
            e * sd.unwrap_or(0.0)
        };
        for sensor in &mut config.robot.ir_sensors {
            let g = (1.0 + draw(noise.ir_gain)).max(0.0);
            sensor.a *= g;
            sensor.b *= g;
        }
        config.robot.motors.torque_constant *= (1.0 + draw(noise.motor_gain)).max(0.05);
        std::borrow::Cow::Owned(config)
    }

    /// Evaluates a network on the trials of generation `generation`: each trial's outcome, and
    /// the combined fitness.
    pub fn evaluate_network(
        &self,
        network: &mut Network,
        generation: u64,
    ) -> (f64, Vec<TrialOutcome>) {
        let outcomes: Vec<TrialOutcome> = (0..self.config.task.trials)
            .map(|t| self.run_trial(network, &self.trial_key(generation, t), None))
            .collect();
        (self.combine(&outcomes), outcomes)
    }

    /// The generation number of the selection set's trial keys: no evolution reaches it, so its
    /// start poses and noise draws are never those of an evaluation.
    pub const SELECTION_GENERATION: u64 = u64::MAX;

    /// The fitness of a network on the fixed selection set (`task.selection_trials` trials),
    /// combined as the task says, on `evaluator`'s workers.
    pub fn selection_fitness(&self, network: &Network, evaluator: &impl Evaluator) -> f64 {
        self.combine(&self.run_trials(network, &self.selection_keys(), evaluator, &|| {}))
    }

    /// The generation number of the trials a final champion is re-measured on: neither
    /// evolution, the selection set, validation nor replay uses it.
    pub const MEASURE_GENERATION: u64 = u64::MAX - 3;

    /// The fitness of a network on `task.measure_trials` fresh trials (combined as the task
    /// says), on `evaluator`'s workers: an unbiased figure for a champion chosen on other
    /// trials. None when the experiment measures none.
    pub fn measured_fitness(&self, network: &Network, evaluator: &impl Evaluator) -> Option<f64> {
        let n = self.config.task.measure_trials;
        let keys: Vec<RngKey> = (0..n)
            .map(|t| self.trial_key(Self::MEASURE_GENERATION, t))
            .collect();
        (n > 0).then(|| self.combine(&self.run_trials(network, &keys, evaluator, &|| {})))
    }

    /// The keys of the selection set's trials.
    pub fn selection_keys(&self) -> Vec<RngKey> {
        (0..self.config.task.selection_trials)
            .map(|t| self.trial_key(Self::SELECTION_GENERATION, t))
            .collect()
    }

    /// How the run's champion is chosen: re-tested on the selection set when there is one
    /// (`task.selection_candidates` of each generation's best), else the best evaluation.
    pub fn champion_policy(&self) -> ChampionPolicy {
        let t = &self.config.task;
        if t.selection_trials > 0 {
            ChampionPolicy::Retest {
                candidates: t.selection_candidates,
            }
        } else {
            ChampionPolicy::BestEvaluation
        }
    }

    /// Runs one trial of `network` per key, in order, on `evaluator`'s workers (each trial
    /// gets its own copy of the network, reset at its start, so the outcomes are those of
    /// running them one after another). `done` is called after each trial.
    pub fn run_trials(
        &self,
        network: &Network,
        keys: &[RngKey],
        evaluator: &impl Evaluator,
        done: &(dyn Fn() + Sync),
    ) -> Vec<TrialOutcome> {
        evaluator.map(keys, &|_, key| {
            let outcome = self.run_trial(&mut network.clone(), key, None);
            done();
            outcome
        })
    }

    /// Combines trial fitnesses as the task says (mean or min).
    pub fn combine(&self, outcomes: &[TrialOutcome]) -> f64 {
        let fits = outcomes.iter().map(|o| o.fitness);
        match self.config.task.combine {
            Combine::Mean => fits.sum::<f64>() / outcomes.len().max(1) as f64,
            Combine::Min => fits.fold(f64::INFINITY, f64::min),
        }
    }

    /// A short, stable hash of the experiment, ignoring the generation count (which a resumed
    /// run may raise): a checkpoint of another experiment has another fingerprint.
    pub fn fingerprint(&self) -> String {
        let mut c = self.config.clone();
        c.optimizer.set_generations(0);
        let text = serde_json::to_string(&c).unwrap_or_default();
        let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
        format!("{hash:016x}")
    }
}

impl Experiment {
    /// The key of trial `trial` of the evaluation `ctx`: its generation's trials, or the
    /// selection set's.
    fn evaluation_key(&self, ctx: &EvalContext, trial: u64) -> RngKey {
        match ctx.purpose {
            EvalPurpose::Evaluation => self.trial_key(ctx.generation, trial),
            EvalPurpose::Selection => self.trial_key(Self::SELECTION_GENERATION, trial),
        }
    }
}

impl FitnessFunction for Experiment {
    fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64 {
        let values: Vec<f64> = (0..self.parts(ctx))
            .map(|t| self.evaluate_part(genome, ctx, t))
            .collect();
        self.combine_parts(ctx, &values)
    }

    /// An evaluation's parts are its trials (`task.trials`, or `task.selection_trials` for a
    /// re-test), so that the evaluator spreads trials, not whole evaluations.
    fn parts(&self, ctx: &EvalContext) -> u64 {
        match ctx.purpose {
            EvalPurpose::Evaluation => self.config.task.trials,
            EvalPurpose::Selection => self.config.task.selection_trials,
        }
        .max(1)
    }

    fn evaluate_part(&self, genome: &[f64], ctx: &EvalContext, part: u64) -> f64 {
        match self.spec.decode(genome) {
            Ok(mut network) => {
                self.run_trial(&mut network, &self.evaluation_key(ctx, part), None)
                    .fitness
            }
            Err(_) => f64::NAN,
        }
    }

    /// Combines the trials' fitness as the task says (mean or min), in order: exactly
    /// [`Experiment::combine`] of the outcomes.
    fn combine_parts(&self, _ctx: &EvalContext, values: &[f64]) -> f64 {
        match self.config.task.combine {
            Combine::Mean => values.iter().sum::<f64>() / values.len().max(1) as f64,
            Combine::Min => values.iter().copied().fold(f64::INFINITY, f64::min),
        }
    }
}

/// The robot's top speed: its terminal speed with both signals at 1, in open space.
///
/// Measured without motor noise, so that experiments that differ only in their noise share
/// one yardstick of speed (a noisy top speed would normalise their fitness differently).
fn top_speed(world: &WorldConfig) -> f64 {
    let mut motors = world.robot.motors;
    motors.torque_noise = 0.0;
    let open = WorldConfig {
        arena: Arena::new(Vec::new(), Vec::new()),
        robot: ares_sim::RobotConfig {
            ir_sensors: Vec::new(),
            light_sensors: Vec::new(),
            laser: None,
            bumpers: Vec::new(),
            motors,
            ..world.robot.clone()
        },
        ..world.clone()
    };
    let mut w = World::new(&open, &RngKey::default());
    let mut full = ares_sim::brains::ConstantBrain([1.0, 1.0]);
    let steps = (20.0 / open.dt).ceil().min(1e6) as u64;
    for _ in 0..steps {
        w.step(&mut full);
    }
    let v = w.state().v;
    if v.is_finite() && v > 0.0 { v } else { 1.0 }
}
