//! Keys written where they do nothing: the flat `[task]` table holds the keys of every task,
//! and the GA's `[optimizer]` table those of every operator, so a key of another task or of an
//! operator not chosen (a typo of `kind`, or a parameter left over) would be silently ignored.
//! They are refused instead, from the file as written (defaults fill every key once read).

use crate::config::ExperimentConfig;
use crate::task::TaskKind;
use ares_evo::OptimizerConfig;
use ares_evo::optimizers::cmaes::Restarts;
use ares_evo::{MutationKind, Selection};
use ares_sim::scenario::{Problem, Written, check_lengths};

/// An experiment file is checked for arrays longer than read and for keys of another task or
/// operator.
impl Written for ExperimentConfig {
    fn check_written(&self, src: &str) -> Result<(), Problem> {
        check_lengths(src, self)?;
        check_own_keys(src, self)
    }
}

/// The `[task]` keys that only one task reads.
const TASK_KEYS: [(&str, TaskKind); 7] = [
    ("light", TaskKind::Homing),
    ("success_radius", TaskKind::Homing),
    ("cell_size", TaskKind::Exploration),
    ("sensor", TaskKind::WallFollowing),
    ("target", TaskKind::WallFollowing),
    ("cluster_gap", TaskKind::Aggregation),
    ("target_gap", TaskKind::Dispersion),
];

/// Refuses a key of `src` that belongs to a task or a GA operator other than the one
/// `config` (read from `src`) chose.
pub fn check_own_keys(src: &str, config: &ExperimentConfig) -> Result<(), Problem> {
    let Ok(written) = src.parse::<toml::Table>() else {
        return Ok(());
    };
    let table = |name: &str| written.get(name).and_then(|v| v.as_table());
    if let Some(task) = table("task") {
        let kind = config.task.kind;
        for (key, owner) in TASK_KEYS {
            if owner != kind && task.contains_key(key) {
                return Err(Problem {
                    key: format!("task.{key}"),
                    message: format!(
                        "`{key}` belongs to the {} task, and this experiment's task is {}: remove it, \
                         or set task.kind = \"{}\"",
                        owner.name(),
                        kind.name(),
                        owner.name()
                    ),
                    fallback: None,
                });
            }
        }
    }
    let Some(optimizer) = table("optimizer") else {
        return Ok(());
    };
    let operators: Vec<(&str, &str, &str, bool)> = match &config.optimizer {
        OptimizerConfig::Ga(p) => {
            let tournament = p.selection == Selection::Tournament;
            let creep = p.mutation == MutationKind::Creep;
            vec![
                ("tournament_size", "selection", "tournament", tournament),
                (
                    "tournament_probability",
                    "selection",
                    "tournament",
                    tournament,
                ),
                ("creep_width", "mutation", "creep", creep),
            ]
        }
        OptimizerConfig::Cmaes(p) | OptimizerConfig::SepCmaes(p) => {
            let ipop = p.restarts == Restarts::Ipop;
            vec![
                ("max_restarts", "restarts", "ipop", ipop),
                ("population_factor", "restarts", "ipop", ipop),
            ]
        }
        OptimizerConfig::OpenaiEs(_) => Vec::new(),
        // The quality-diversity kinds and novelty search: none checked here yet.
        _ => Vec::new(),
    };
    for (key, operator, needs, used) in operators {
        if !used && optimizer.contains_key(key) {
            return Err(Problem {
                key: format!("optimizer.{key}"),
                message: format!(
                    "`{key}` is a parameter of {operator} = \"{needs}\", and this optimizer's \
                     {operator} is another: remove it, or set {operator} = \"{needs}\""
                ),
                fallback: None,
            });
        }
    }
    Ok(())
}
