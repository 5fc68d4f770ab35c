//! [`Executor`]: runs an optimiser against a fitness function, generation by generation.

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::{
    Champion, ChampionPolicy, Checkpoint, EvalContext, EvalPurpose, Evaluator, EvoError,
    FitnessFunction, GenerationReport, GenerationStats, Observer, Optimizer,
};

/// The executor's own account of a run, the same for every optimiser.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Generations completed (the next generation to evaluate has this index).
    pub generation: u64,
    /// Fitness evaluations so far (selection re-tests not included).
    pub evaluations: u64,
    /// Evaluations whose fitness came out NaN or infinite (scored as `f64::MIN`).
    pub non_finite: u64,
    /// Re-tests of champion candidates on the selection trials so far.
    #[serde(default)]
    pub retests: u64,
    /// The fitness function's [`cost`](FitnessFunction::cost) of the run so far, over every
    /// process: evaluations, re-tests and the champion's measurements (robot-steps for a robot
    /// task).
    #[serde(default)]
    pub cost: u64,
    /// Statistics of every completed generation, in order. Not part of a [`Checkpoint`]: it
    /// grows with the run, so it lives in the fitness log (see [`FitnessCurveWriter`]), which
    /// [`restore_history`] reads back on a resume.
    ///
    /// [`FitnessCurveWriter`]: crate::FitnessCurveWriter
    /// [`restore_history`]: crate::restore_history
    #[serde(skip)]
    pub history: Vec<GenerationStats>,
    /// The best single evaluation so far (often a lucky one).
    pub best: Option<Champion>,
    /// The run's champion, by the executor's [`ChampionPolicy`].
    pub champion: Option<Champion>,
}

/// Everything a run holds between generations: the optimiser's state and the executor's
/// progress. Serialisable: a [`Checkpoint`] stores it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunState<S> {
    /// The optimiser's state.
    pub optimizer: S,
    /// The executor's progress.
    pub progress: Progress,
}

impl<S> RunState<S> {
    /// A run before its first generation.
    pub fn new(optimizer: S) -> Self {
        Self {
            optimizer,
            progress: Progress::default(),
        }
    }
}

/// When a run stops: after `generations` generations, or after the generation in which the
/// evaluations reach `evaluations`, or the one in which the cost reaches `cost` (0: no such
/// budget), whichever comes first.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Budget {
    /// Generations in all.
    pub generations: u64,
    /// Evaluations in all (0: unlimited). A generation is never cut short, so a run may end
    /// a little past it.
    pub evaluations: u64,
    /// [`FitnessFunction::cost`] in all, re-tests included (0: unlimited): a budget of equal
    /// compute between optimisers that re-test differently. Checked after each generation,
    /// like `evaluations`.
    #[serde(default)]
    pub cost: u64,
}

impl Budget {
    /// Whether a run that has made `progress` is done.
    pub fn is_spent(&self, progress: &Progress) -> bool {
        progress.generation >= self.generations
            || (self.evaluations > 0 && progress.evaluations >= self.evaluations)
            || (self.cost > 0 && progress.cost >= self.cost)
    }
}

/// Keeps [`Progress::cost`] current: the cost of the sessions before plus what every process
/// has spent on evaluations since this session started.
struct CostMeter {
    before: u64,
    spent_at_start: u64,
}

impl CostMeter {
    fn start<O: Optimizer, F: FitnessFunction + ?Sized, E: Evaluator>(
        executor: &Executor<'_, O, F, E>,
        progress: &Progress,
    ) -> Self {
        Self {
            before: progress.cost,
            spent_at_start: executor.spent.load(Ordering::Relaxed),
        }
    }

    /// Collective: every process calls it at the same point.
    fn update<O: Optimizer, F: FitnessFunction + ?Sized, E: Evaluator>(
        &self,
        executor: &Executor<'_, O, F, E>,
        progress: &mut Progress,
    ) {
        let mine = executor.spent.load(Ordering::Relaxed) - self.spent_at_start;
        progress.cost = self.before.saturating_add(executor.evaluator.total(mine));
    }
}

/// Where and how often the executor checkpoints.
#[derive(Clone, Debug)]
struct CheckpointPlan {
    path: PathBuf,
    fingerprint: String,
    every: u64,
}

/// Runs an [`Optimizer`] against a [`FitnessFunction`] on an [`Evaluator`], keeps the
/// champion in memory by its [`ChampionPolicy`], reports to [`Observer`]s and writes
/// [`Checkpoint`]s (argmin's executor is the model).
///
/// Each generation: the optimiser is asked for genomes; the evaluator scores them (in
/// parallel, collected in order; with their behaviour descriptors, through
/// [`Evaluator::evaluate_described`], when [`Optimizer::needs_descriptors`]); non-finite
/// fitness is counted and scored `f64::MIN`; the statistics are appended to the history
/// (with the optimiser's [`Optimizer::qd_stats`]); the best evaluation and the champion are updated
/// (re-testing candidates through the same evaluator, fitness only); the optimiser is told
/// ([`Optimizer::tell_described`] when it needs descriptors); observers are
/// called; a checkpoint is written. Everything but the evaluator's work is sequential, so a
/// run gives the same bits for any number of threads, and a run resumed from a checkpoint the
/// same bits as an uninterrupted one.
pub struct Executor<'a, O: Optimizer, F: FitnessFunction + ?Sized, E: Evaluator> {
    optimizer: &'a O,
    fitness: &'a F,
    evaluator: &'a E,
    seed: u64,
    policy: ChampionPolicy,
    checkpoint: Option<CheckpointPlan>,
    measure: bool,
    /// The fitness function's cost of this process's evaluations so far (observers that
    /// simulate, such as a champion writer replaying a trial, are not counted: every process
    /// must see the same budget).
    spent: AtomicU64,
}

impl<'a, O: Optimizer, F: FitnessFunction + ?Sized, E: Evaluator> Executor<'a, O, F, E> {
    /// An executor of `optimizer` maximising `fitness` on `evaluator`, for a run with master
    /// seed `seed` (the fitness function's contexts carry it). The champion is the best
    /// evaluation until [`Executor::champion_policy`] says otherwise; no checkpoints until
    /// [`Executor::checkpoint_to`].
    pub fn new(optimizer: &'a O, fitness: &'a F, evaluator: &'a E, seed: u64) -> Self {
        Self {
            optimizer,
            fitness,
            evaluator,
            seed,
            policy: ChampionPolicy::BestEvaluation,
            checkpoint: None,
            measure: false,
            spent: AtomicU64::new(0),
        }
    }

    /// When a session ends, measures the champion once more through the evaluator, with
    /// [`EvalPurpose::Measurement`] (trials that chose nothing: an honest figure for a champion
    /// picked as the best of many noisy ones), into its `measured_fitness`. Every process of a
    /// distributed run takes part, as in every evaluation.
    pub fn measure_champion(mut self, measure: bool) -> Self {
        self.measure = measure;
        self
    }

    /// Picks the champion by `policy`.
    pub fn champion_policy(mut self, policy: ChampionPolicy) -> Self {
        self.policy = policy;
        self
    }

    /// Writes a checkpoint of experiment `fingerprint` to `path` (atomically) before the first
    /// generation of a new run, after every `every`-th generation (0: only at the end) and
    /// when the run ends.
    pub fn checkpoint_to(
        mut self,
        path: impl Into<PathBuf>,
        fingerprint: impl Into<String>,
        every: u64,
    ) -> Self {
        self.checkpoint = Some(CheckpointPlan {
            path: path.into(),
            fingerprint: fingerprint.into(),
            every,
        });
        self
    }

    /// The state of a new run.
    pub fn initial_state(&self) -> RunState<O::State> {
        RunState::new(self.optimizer.init())
    }

    /// Runs generations from `state` until `budget` is spent, and returns the state. A state
    /// whose budget is already spent is returned unchanged (after `start` and `finish`).
    ///
    /// # Errors
    ///
    /// [`EvoError::InvalidState`] if `state` does not belong to this optimiser, a failed
    /// checkpoint write, and the first observer error (which stops the run).
    pub fn run(
        &self,
        state: RunState<O::State>,
        budget: Budget,
        observers: &mut [&mut dyn Observer],
    ) -> Result<RunState<O::State>, EvoError> {
        let mut state = state;
        self.optimizer
            .check_state(&state.optimizer)
            .map_err(EvoError::InvalidState)?;
        for observer in observers.iter_mut() {
            observer.start(&state.progress, budget.generations)?;
        }
        if state.progress.generation == 0 && state.progress.evaluations == 0 {
            self.write_checkpoint(&state)?;
        }
        let cost = CostMeter::start(self, &state.progress);
        while !budget.is_spent(&state.progress) {
            let champion_changed;
            (state, champion_changed) = self.step(state);
            cost.update(self, &mut state.progress);
            let stats = state.progress.history.last().cloned().unwrap_or_else(|| {
                GenerationStats::from_fitness(state.progress.generation, &[], 0, 0, 0.0)
            });
            let report = GenerationReport {
                stats: &stats,
                champion_changed,
                kind: self.optimizer.kind(),
            };
            for observer in observers.iter_mut() {
                observer.generation(&state.progress, &report)?;
            }
            let every = self.checkpoint.as_ref().map_or(0, |c| c.every);
            if every > 0 && state.progress.generation.is_multiple_of(every) {
                self.write_checkpoint(&state)?;
            }
        }
        self.write_checkpoint(&state)?;
        if self.measure && state.progress.champion.is_some() {
            for observer in observers.iter_mut() {
                observer.measuring(&state.progress)?;
            }
        }
        self.measure(&mut state.progress);
        cost.update(self, &mut state.progress);
        for observer in observers.iter_mut() {
            observer.finish(&state.progress)?;
        }
        Ok(state)
    }

    /// Runs `evaluate` and adds the fitness function's cost of it to this process's account.
    fn spending<R>(&self, evaluate: impl FnOnce() -> R) -> R {
        let before = self.fitness.cost();
        let result = evaluate();
        let cost = self.fitness.cost().saturating_sub(before);
        self.spent.fetch_add(cost, Ordering::Relaxed);
        result
    }

    /// The champion's measurement (see [`Executor::measure_champion`]).
    fn measure(&self, p: &mut Progress) {
        let Some(c) = p.champion.as_mut().filter(|_| self.measure) else {
            return;
        };
        let context = EvalContext {
            purpose: EvalPurpose::Measurement,
            ..EvalContext::evaluation(self.seed, c.generation, c.individual)
        };
        let fitness = self.spending(|| {
            self.evaluator
                .evaluate(self.fitness, std::slice::from_ref(&c.genome), &[context])
        });
        c.measured_fitness = fitness.first().copied();
    }

    /// One generation: the new state, and whether the champion changed.
    fn step(&self, state: RunState<O::State>) -> (RunState<O::State>, bool) {
        let RunState {
            optimizer: opt_state,
            progress: mut p,
        } = state;
        let started = Instant::now();
        let generation = p.generation;
        let genomes = self.optimizer.ask(&opt_state, generation);
        let contexts: Vec<EvalContext> = (0..genomes.len() as u64)
            .map(|i| EvalContext::evaluation(self.seed, generation, i))
            .collect();
        let described = self.optimizer.needs_descriptors();
        let (raw, descriptors) = self.spending(|| {
            if described {
                self.evaluator
                    .evaluate_described(self.fitness, &genomes, &contexts)
            } else {
                (
                    self.evaluator.evaluate(self.fitness, &genomes, &contexts),
                    Vec::new(),
                )
            }
        });
        let fitness: Vec<f64> = raw
            .iter()
            .map(|&f| if f.is_finite() { f } else { f64::MIN })
            .collect();
        let finite: Vec<f64> = raw.iter().copied().filter(|f| f.is_finite()).collect();
        let non_finite = (raw.len() - finite.len()) as u64;
        p.evaluations += raw.len() as u64;
        p.non_finite += non_finite;
        let ranking = ranking(&fitness);
        if let Some(&i) = ranking.first()
            && fitness[i] > f64::MIN
            && p.best.as_ref().is_none_or(|b| fitness[i] > b.fitness)
        {
            p.best = Some(Champion {
                genome: genomes[i].clone(),
                fitness: fitness[i],
                generation,
                individual: i as u64,
                selection_fitness: None,
                measured_fitness: None,
            });
        }
        let changed = self.update_champion(&mut p, generation, &genomes, &fitness, &ranking);
        let opt_state = if described {
            self.optimizer
                .tell_described(opt_state, generation, &genomes, &fitness, &descriptors)
        } else {
            self.optimizer
                .tell(opt_state, generation, &genomes, &fitness)
        };
        p.generation = generation + 1;
        let mut stats = GenerationStats::from_fitness(
            generation,
            &finite,
            non_finite,
            p.evaluations,
            started.elapsed().as_secs_f64(),
        );
        stats.qd = self.optimizer.qd_stats(&opt_state);
        p.history.push(stats);
        (
            RunState {
                optimizer: opt_state,
                progress: p,
            },
            changed,
        )
    }

    /// Applies the champion policy to a generation; whether the champion changed.
    fn update_champion(
        &self,
        p: &mut Progress,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        ranking: &[usize],
    ) -> bool {
        let candidates: Vec<usize> = match self.policy {
            ChampionPolicy::BestEvaluation => {
                let changed = p.best != p.champion;
                p.champion.clone_from(&p.best);
                return changed;
            }
            ChampionPolicy::Retest { candidates } => ranking
                .iter()
                .copied()
                .filter(|&i| fitness[i] > f64::MIN)
                .take(candidates.max(1))
                .collect(),
        };
        if candidates.is_empty() {
            return false;
        }
        let contexts: Vec<EvalContext> = candidates
            .iter()
            .map(|&i| EvalContext {
                purpose: EvalPurpose::Selection,
                ..EvalContext::evaluation(self.seed, generation, i as u64)
            })
            .collect();
        let chosen: Vec<Vec<f64>> = candidates.iter().map(|&i| genomes[i].clone()).collect();
        let scores = self.spending(|| self.evaluator.evaluate(self.fitness, &chosen, &contexts));
        p.retests += scores.len() as u64;
        let mut changed = false;
        for (k, &score) in scores.iter().enumerate() {
            if !score.is_finite() || p.champion.as_ref().is_some_and(|c| score <= c.score()) {
                continue;
            }
            let i = candidates[k];
            p.champion = Some(Champion {
                genome: chosen[k].clone(),
                fitness: fitness[i],
                generation,
                individual: i as u64,
                selection_fitness: Some(score),
                measured_fitness: None,
            });
            changed = true;
        }
        changed
    }

    fn write_checkpoint(&self, state: &RunState<O::State>) -> Result<(), EvoError> {
        let Some(plan) = &self.checkpoint else {
            return Ok(());
        };
        Checkpoint::save_state(
            &plan.path,
            &plan.fingerprint,
            self.optimizer,
            self.seed,
            state,
        )
    }
}

/// Indices from best to worst fitness, ties by lower index.
pub(crate) fn ranking(fitness: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..fitness.len()).collect();
    order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]).then(a.cmp(&b)));
    order
}
