//! A task written outside the crate plugs in through the public seam, is checked with located
//! errors like ares's own, and evolves.

use ares_evo::{AnyOptimizer, Executor, SerialEvaluator};
use ares_experiment::task::own_keys;
use ares_experiment::task::{Score, Task, TaskContext, TaskEntry, TaskKindConfig, TrialScorer};
use ares_experiment::{Experiment, ExperimentError, TaskRegistry};
use ares_sim::scenario::Problem;
use ares_sim::{Pose, World};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// `kind = "go-east"`: score the distance travelled along +x, up to `reach` metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
struct GoEastConfig {
    reach: f64,
}

impl Default for GoEastConfig {
    fn default() -> Self {
        Self { reach: 1.0 }
    }
}

impl TaskKindConfig for GoEastConfig {
    const KIND: &'static str = "go-east";
    const KEYS: &'static [&'static str] = &["reach"];

    fn check(self, _context: &TaskContext<'_>) -> Result<Box<dyn Task>, Problem> {
        if !(self.reach.is_finite() && self.reach > 0.0) {
            return Err(Problem::new("task.reach", "must be above 0 (m)"));
        }
        Ok(Box::new(GoEast(self)))
    }
}

#[derive(Debug)]
struct GoEast(GoEastConfig);

impl Task for GoEast {
    fn kind(&self) -> &'static str {
        GoEastConfig::KIND
    }

    fn keys(&self) -> toml::Table {
        own_keys(&self.0)
    }

    fn scorer(&self, start: Pose) -> Box<dyn TrialScorer> {
        Box::new(EastScorer {
            start_x: start.x,
            reach: self.0.reach,
            last: 0.0,
        })
    }
}

struct EastScorer {
    start_x: f64,
    reach: f64,
    last: f64,
}

impl TrialScorer for EastScorer {
    fn observe(&mut self, world: &World) {
        self.last = ((world.state().pose.x - self.start_x) / self.reach).clamp(0.0, 1.0);
    }

    fn finish(&self, full_steps: u64, _steps: u64, _collided: bool) -> Score {
        // The fitness is total / full_steps: the final progress, in [0, 1].
        Score {
            total: self.last * full_steps as f64,
            success: if self.last >= 1.0 { 1.0 } else { 0.0 },
        }
    }
}

const FILE: &str = "go-east.toml";

fn source(task: &str) -> String {
    format!(
        "name = \"go-east\"\nseed = 4\n[simulation]\nsteps = 150\n\
         [task]\n{task}\ntrials = 2\nselection_trials = 0\nmeasure_trials = 0\n\
         [task.start]\nx = [0.0, 0.0]\ny = [0.0, 0.0]\nheading = [-0.3, 0.3]\n\
         [optimizer]\nkind = \"ga\"\npopulation = 12\ngenerations = 6\n"
    )
}

fn tasks() -> TaskRegistry {
    TaskRegistry::builtin().with(TaskEntry::of::<GoEastConfig>())
}

fn load(src: &str) -> Result<Experiment, ExperimentError> {
    Experiment::from_toml_with(src, Path::new(FILE), &tasks())
}

#[test]
fn a_task_from_outside_the_crate_evolves() {
    let e = load(&source("kind = \"go-east\"\nreach = 0.5")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(e.task().kind(), "go-east");
    assert_eq!(e.config().task.own["reach"].as_float(), Some(0.5));
    let c = e.config();
    let optimizer = AnyOptimizer::new(&c.optimizer, e.spec().bounds(), c.seed).unwrap();
    let executor = Executor::new(&optimizer, &e, &SerialEvaluator, c.seed);
    let state = executor
        .run(executor.initial_state(), c.optimizer.budget(), &mut [])
        .unwrap();
    let history = &state.progress.history;
    assert_eq!(history.len(), 6);
    let best = state.progress.best.as_ref().unwrap();
    // Driving east at all scores; the best of 72 evaluations drives well east.
    assert!(best.fitness > 0.2, "{}", best.fitness);
    assert!(history.last().unwrap().best >= history[0].best);
}

#[test]
fn its_keys_are_checked_and_located_like_ares_own() {
    let err = load(&source("kind = \"go-east\"\nreach = -1.0"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("go-east.toml:7") && err.contains("`task.reach`"),
        "{err}"
    );
    // A key of another kind, and a key of none, are refused with the allowed keys.
    let err = load(&source("kind = \"go-east\"\nlight = 0"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("`task.light`") && err.contains("homing"),
        "{err}"
    );
    let err = load(&source("kind = \"go-east\"\nreech = 1.0"))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("go-east.toml:7") && err.contains("reach"),
        "{err}"
    );
    // A value of the wrong type is refused at its key.
    let err = load(&source("kind = \"go-east\"\nreach = \"far\""))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("go-east.toml:7") && err.contains("`task.reach`"),
        "{err}"
    );
    // Without the registration, the kind is unknown and ares's kinds are listed.
    let err = Experiment::from_toml(&source("kind = \"go-east\""), Path::new(FILE))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("go-east.toml:6") && err.contains("obstacle-avoidance"),
        "{err}"
    );
}
