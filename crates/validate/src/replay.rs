//! `ares replay`: one trial of a champion, exactly as its evaluation ran it, or a fresh one.

use crate::champion::LoadedChampion;
use crate::error::ValidateError;
use crate::keys::{replay_key, validation_key};
use ares_experiment::TrialOutcome;
use ares_sim::{MotionRecord, World};

/// A replayed trial with its full trace.
#[derive(Debug)]
pub struct Replay {
    /// The trial index.
    pub trial: u64,
    /// The seed of the fresh trial, or None for the champion's own evaluation.
    pub fresh_seed: Option<u64>,
    /// What the trial gave now.
    pub outcome: TrialOutcome,
    /// What the champion's evaluation recorded for this trial (not for fresh trials).
    pub recorded: Option<TrialOutcome>,
    /// Every step: pose, readings, neuron activations, signals, torques, odometer, collisions
    /// (robot 0's, for a team).
    pub record: MotionRecord,
    /// The world at the trial's end (robot 0's, for a team).
    pub world: World,
    /// The other robots of a team (1, 2, ...), each at the trial's end with its trace; empty
    /// for a lone robot.
    pub others: Vec<(World, MotionRecord)>,
}

/// Which set of trials a replayed trial index counts in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrialSet {
    /// The trials of the champion's own evaluation.
    Evaluation,
    /// The fresh trials `ares validate --trials-seed K` draws, this being K: trial i is trial
    /// i of that validation, at the noise the champion was evolved with.
    Validation(u64),
    /// The fresh trials of the older `ares replay --seed K`, this being K.
    Replay(u64),
}

impl TrialSet {
    /// The seed of a fresh set; None for the evaluation's.
    pub fn seed(self) -> Option<u64> {
        match self {
            TrialSet::Evaluation => None,
            TrialSet::Validation(seed) | TrialSet::Replay(seed) => Some(seed),
        }
    }
}

/// The key of trial `trial` of `set` for this champion, refusing an index beyond the
/// evaluation's trials.
pub fn trial_key(
    loaded: &LoadedChampion,
    trial: u64,
    set: TrialSet,
) -> Result<ares_rng::RngKey, ValidateError> {
    let experiment = &loaded.experiment;
    let trials = experiment.config().task.trials;
    match set {
        TrialSet::Validation(seed) => Ok(validation_key(seed, trial)),
        TrialSet::Replay(seed) => Ok(replay_key(seed, trial)),
        TrialSet::Evaluation if trial < trials => {
            Ok(experiment.trial_key(loaded.champion.generation, trial))
        }
        TrialSet::Evaluation => Err(ValidateError::BadRequest(format!(
            "--trial {trial}: the champion's evaluation had {trials} trials, numbered 0 to {}; give one of them, or --trials-seed K for trial {trial} of `ares validate --trials-seed K`",
            trials - 1
        ))),
    }
}

/// Replays trial `trial` of the champion's evaluation (with the start pose and noise draws it
/// used), or, with `fresh_seed`, a fresh trial drawn from that seed (the set of
/// [`TrialSet::Replay`]).
pub fn replay(
    loaded: &LoadedChampion,
    trial: u64,
    fresh_seed: Option<u64>,
) -> Result<Replay, ValidateError> {
    let set = fresh_seed.map_or(TrialSet::Evaluation, TrialSet::Replay);
    replay_in(loaded, trial, set)
}

/// Replays trial `trial` of `set`.
pub fn replay_in(
    loaded: &LoadedChampion,
    trial: u64,
    set: TrialSet,
) -> Result<Replay, ValidateError> {
    let experiment = &loaded.experiment;
    let champion = &loaded.champion;
    let fresh_seed = set.seed();
    let key = trial_key(loaded, trial, set)?;
    let mut network = champion.network.clone();
    let steps = experiment.config().simulation.steps as usize;
    let names = network.neuron_names();
    let (outcome, record, world, others) = if experiment.team_size() > 1 {
        // A team's trial, every robot traced (its outcome is the team's).
        let mut swarm = experiment.swarm(&key);
        let mut brains = vec![network; experiment.team_size()];
        let mut records: Vec<MotionRecord> = swarm
            .robots()
            .iter()
            .map(|w| MotionRecord::with_brain(w, steps + 1, names.clone()))
            .collect();
        let outcome =
            experiment.run_team_trial_in(&mut swarm, &mut brains, &key, Some(&mut records));
        let mut team = swarm.robots().iter().cloned().zip(records);
        let (world, record) = team.next().expect("a team has a robot");
        (outcome, record, world, team.collect())
    } else {
        let mut world = experiment.world(&key);
        let mut record = MotionRecord::with_brain(&world, steps + 1, names);
        let outcome = experiment.run_trial_in(&mut world, &mut network, &key, Some(&mut record));
        (outcome, record, world, Vec::new())
    };
    Ok(Replay {
        trial,
        fresh_seed,
        outcome,
        recorded: fresh_seed
            .is_none()
            .then(|| champion.trials.get(trial as usize).copied())
            .flatten(),
        record,
        world,
        others,
    })
}
