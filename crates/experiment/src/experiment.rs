//! A checked experiment: the world, the network and the task, ready to evaluate genomes.

use crate::config::{ExperimentConfig, NoiseConfig};
use crate::descriptor::Describer;
use crate::error::ExperimentError;
use crate::task::{Combine, Task, TaskRegistry};
use crate::tasks::TrialOutcome;
use ares_brain::{CheckedSpec, Network, NetworkSpec};
use ares_evo::{ChampionPolicy, Evaluator};
use ares_rng::RngKey;
use ares_sim::scenario::{Problem, locate_problem, parse_toml, read_text};
use ares_sim::{Pose, WorldConfig};
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Most attempts at drawing one start pose before the start region counts as full.
pub(crate) const START_ATTEMPTS: usize = 10_000;

/// A checked experiment. It is the fitness function of its optimiser.
#[derive(Debug)]
pub struct Experiment {
    pub(crate) config: ExperimentConfig,
    pub(crate) world: WorldConfig,
    /// The checked network spec, which decodes genomes without checking again.
    pub(crate) spec: CheckedSpec,
    /// Start region after defaults: x range, y range, heading range.
    pub(crate) region: [[f64; 2]; 3],
    /// The checked task, with its derived data (shared by the experiment's noise variants).
    pub(crate) task: Arc<dyn Task>,
    /// Whether the task scores the team as a whole.
    pub(crate) team_task: bool,
    /// The behaviour descriptor each trial reports, if any.
    pub(crate) describer: Option<Describer>,
    /// The start poses of a team whose draw failed (those of trial 0 of generation 0, drawn
    /// when the experiment was checked); empty for a lone robot.
    pub(crate) team_fallback: Vec<Pose>,
    pub(crate) robot_steps: AtomicU64,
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
        Self::from_toml_with(src, file, &TaskRegistry::builtin())
    }

    /// [`Experiment::from_toml`] with the task kinds of `tasks` (e.g. ares's own and one of
    /// the caller's, added with [`TaskRegistry::with`]).
    pub fn from_toml_with(
        src: &str,
        file: &Path,
        tasks: &TaskRegistry,
    ) -> Result<Self, ExperimentError> {
        let config: ExperimentConfig = parse_toml(src, file)?;
        Self::from_config_with(config, tasks).map_err(|p| locate_problem(src, file, p).into())
    }

    /// Checks a configuration (e.g. one embedded in a champion file) and fills in every default.
    pub fn from_config(config: ExperimentConfig) -> Result<Self, Problem> {
        Self::from_config_with(config, &TaskRegistry::builtin())
    }

    /// [`Experiment::from_config`] with the task kinds of `tasks`.
    pub fn from_config_with(
        config: ExperimentConfig,
        tasks: &TaskRegistry,
    ) -> Result<Self, Problem> {
        let checked = crate::experiment_check::check(&config, tasks)?;
        let mut experiment = Self {
            config: checked.resolved,
            world: checked.world,
            spec: checked.spec,
            region: checked.region,
            task: Arc::from(checked.task),
            team_task: checked.team_task,
            describer: checked.describer,
            team_fallback: Vec::new(),
            robot_steps: AtomicU64::new(0),
        };
        experiment.check_starts()?;
        experiment.check_team_starts()?;
        Ok(experiment)
    }

    /// This experiment with the noise levels `noise` (a validation level), sharing its
    /// derived data: the task (with its grid), the top speed and the checked start region.
    pub fn with_noise(&self, noise: &NoiseConfig) -> Result<Self, Problem> {
        let mut config = self.config.clone();
        config.noise = *noise;
        let (world, robot, _) = crate::experiment_check::noisy_world(&config)?;
        config.robot = robot;
        config.noise = NoiseConfig::of(&config.robot, noise);
        Ok(Self {
            config,
            world,
            spec: self.spec.clone(),
            region: self.region,
            task: Arc::clone(&self.task),
            team_task: self.team_task,
            describer: self.describer,
            team_fallback: self.team_fallback.clone(),
            robot_steps: AtomicU64::new(0),
        })
    }

    /// The configuration with every default filled in.
    pub fn config(&self) -> &ExperimentConfig {
        &self.config
    }

    /// The network architecture (with its input count).
    pub fn spec(&self) -> &NetworkSpec {
        self.spec.spec()
    }

    /// The network spec checked, to decode genomes without checking it again.
    pub fn checked_spec(&self) -> &CheckedSpec {
        &self.spec
    }

    /// The checked task (shared by [`Experiment::with_noise`]'s variants).
    pub fn task(&self) -> &Arc<dyn Task> {
        &self.task
    }

    /// The behaviour descriptor each trial reports (`task.descriptor`), if any.
    pub fn describer(&self) -> Option<&Describer> {
        self.describer.as_ref()
    }

    /// What each trial's world is built from.
    pub fn world_config(&self) -> &WorldConfig {
        &self.world
    }

    /// Robot-steps simulated by this experiment so far, over all threads.
    pub fn robot_steps(&self) -> u64 {
        self.robot_steps.load(Ordering::Relaxed)
    }

    pub(crate) fn count_robot_steps(&self, steps: u64) {
        self.robot_steps.fetch_add(steps, Ordering::Relaxed);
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

    /// Whether the executor measures the champion when a session ends
    /// ([`ares_evo::Executor::measure_champion`]): when `task.measure_trials` is above 0.
    pub fn measure_champion(&self) -> bool {
        self.config.task.measure_trials > 0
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
        self.combine_values(outcomes.iter().map(|o| o.fitness), outcomes.len())
    }

    /// Combines trial fitnesses, in order, as the task says (mean or min).
    pub fn combine_fitness(&self, fitness: &[f64]) -> f64 {
        self.combine_values(fitness.iter().copied(), fitness.len())
    }

    /// Combines the `n` values of `values`, in order: their mean, or their least.
    fn combine_values(&self, values: impl Iterator<Item = f64>, n: usize) -> f64 {
        match self.config.task.combine {
            Combine::Mean => values.sum::<f64>() / n.max(1) as f64,
            Combine::Min => values.fold(f64::INFINITY, f64::min),
        }
    }

    /// The version of the experiment's shape that [`Experiment::fingerprint`] hashes: a
    /// checkpoint written under another is refused with a message saying so.
    pub const FINGERPRINT_VERSION: &'static str = "v2";

    /// A short, stable hash of the experiment, ignoring the generation count (which a resumed
    /// run may raise): a checkpoint of another experiment has another fingerprint. It starts
    /// with [`Experiment::FINGERPRINT_VERSION`] and a dash.
    pub fn fingerprint(&self) -> String {
        let mut c = self.config.clone();
        c.optimizer.set_generations(0);
        let text = serde_json::to_string(&c).unwrap_or_default();
        let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
            (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        });
        format!("{}-{hash:016x}", Self::FINGERPRINT_VERSION)
    }
}
