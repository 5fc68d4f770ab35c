//! Compute accounting: the executor's cost of a robot task is the robot-steps simulated
//! (evaluations, selection re-tests and the champion's measurement), and `[optimizer]
//! robot_steps` stops a run at the generation that reaches it.

use std::path::Path;

use ares_evo::{
    AnyOptimizer, Budget, Executor, GenerationReport, Observer, ParallelEvaluator, Progress,
    SerialEvaluator,
};
use ares_experiment::Experiment;

const STEPS: u64 = 120;
const TRIALS: u64 = 3;
const SELECTION_TRIALS: u64 = 5;
const MEASURE_TRIALS: u64 = 7;

/// A run whose trials never end early (`stop_on_collision = false`), so that a count from the
/// executor's own counters gives its robot-steps exactly.
fn experiment(optimizer: &str) -> Experiment {
    let src = format!(
        r#"
name = "compute"
seed = 5
[simulation]
steps = {STEPS}
stop_on_collision = false
[noise]
ir = 0.03
[brain]
hidden = [2]
[task]
trials = {TRIALS}
selection_trials = {SELECTION_TRIALS}
measure_trials = {MEASURE_TRIALS}
[optimizer]
{optimizer}
"#
    );
    Experiment::from_toml(&src, Path::new("compute.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// Records, after every generation, the executor's progress.
#[derive(Default)]
struct Ledger {
    generations: Vec<Progress>,
}

impl Observer for Ledger {
    fn generation(
        &mut self,
        progress: &Progress,
        _report: &GenerationReport<'_>,
    ) -> Result<(), ares_evo::EvoError> {
        self.generations.push(progress.clone());
        Ok(())
    }
}

/// The robot-steps a progress stands for, counted from its evaluations and re-tests.
fn counted(p: &Progress) -> u64 {
    STEPS * (p.evaluations * TRIALS + p.retests * SELECTION_TRIALS)
}

fn run(e: &Experiment, threads: usize, budget: Budget) -> (Progress, Ledger) {
    let c = e.config();
    let optimizer = AnyOptimizer::new(&c.optimizer, e.spec().bounds(), c.seed).unwrap();
    let evaluator = ParallelEvaluator::new(threads).unwrap();
    let run = Executor::new(&optimizer, e, &evaluator, c.seed)
        .champion_policy(e.champion_policy())
        .measure_champion(true);
    let mut ledger = Ledger::default();
    let done = run
        .run(run.initial_state(), budget, &mut [&mut ledger])
        .unwrap();
    (done.progress, ledger)
}

#[test]
fn the_cost_is_every_robot_step_simulated_retests_and_measurement_included() {
    for kind in [
        "kind = \"ga\"\npopulation = 6\ngenerations = 4",
        "kind = \"cmaes\"\npopulation = 6\ngenerations = 4",
    ] {
        let e = experiment(kind);
        let budget = e.config().optimizer.budget();
        let (done, ledger) = run(&e, 2, budget);
        assert_eq!(ledger.generations.len(), 4);
        for p in &ledger.generations {
            assert!(p.retests > 0, "{kind}: the champion is re-tested");
            assert_eq!(p.cost, counted(p), "{kind}, generation {}", p.generation);
        }
        assert_eq!(done.cost, counted(&done) + STEPS * MEASURE_TRIALS, "{kind}");
        assert_eq!(done.cost, e.robot_steps(), "{kind}: one process");
    }
}

#[test]
fn a_robot_step_budget_stops_at_the_generation_that_reaches_it() {
    let e = experiment("kind = \"ga\"\npopulation = 6\ngenerations = 1000\nrobot_steps = 20000");
    let budget = e.config().optimizer.budget();
    assert_eq!(budget.cost, 20_000);
    let (done, ledger) = run(&e, 1, budget);
    let costs: Vec<u64> = ledger.generations.iter().map(|p| p.cost).collect();
    let last = *costs.last().unwrap();
    assert!(last >= 20_000, "{costs:?}");
    assert!(costs[costs.len() - 2] < 20_000, "{costs:?}");
    // Each generation: 6 evaluations of 3 trials, and at most 6 re-tests of 5 trials.
    assert!(costs.len() >= 20_000 / (STEPS * (6 * TRIALS + 6 * SELECTION_TRIALS)) as usize);
    let (again, _) = run(&e, 3, budget);
    let key = |p: &Progress| {
        (
            p.generation,
            p.evaluations,
            p.retests,
            p.cost,
            p.champion.clone(),
        )
    };
    assert_eq!(key(&again), key(&done), "the same run for any thread count");
    let serial = {
        let c = e.config();
        let optimizer = AnyOptimizer::new(&c.optimizer, e.spec().bounds(), c.seed).unwrap();
        let run = Executor::new(&optimizer, &e, &SerialEvaluator, c.seed)
            .champion_policy(e.champion_policy())
            .measure_champion(true);
        run.run(run.initial_state(), budget, &mut []).unwrap()
    };
    assert_eq!(serial.progress.generation, done.generation);
}
