//! Keys written where they do nothing: an `[optimizer]` table holds the keys of every operator
//! of its kind, so a key of an operator not chosen (a parameter left over) would be silently
//! ignored. It is refused instead, from the file as written (defaults fill every key once
//! read). A `[task]` key of another kind is refused by [`crate::task::TaskRegistry::entry`].

use crate::config::ExperimentConfig;
use ares_evo::OptimizerConfig;
use ares_evo::optimizers::cmaes::Restarts;
use ares_evo::{MutationKind, Selection};
use ares_sim::scenario::{Problem, Written, check_lengths};

/// An experiment file is checked for arrays longer than read and for keys of an operator not
/// chosen.
impl Written for ExperimentConfig {
    fn check_written(&self, src: &str) -> Result<(), Problem> {
        check_lengths(src, self)?;
        check_own_keys(src, self)
    }
}

/// Refuses a key of `src` that belongs to an optimiser operator other than the one `config`
/// (read from `src`) chose.
pub fn check_own_keys(src: &str, config: &ExperimentConfig) -> Result<(), Problem> {
    let Ok(written) = src.parse::<toml::Table>() else {
        return Ok(());
    };
    let table = |name: &str| written.get(name).and_then(|v| v.as_table());
    let Some(optimizer) = table("optimizer") else {
        return Ok(());
    };
    let operators: Vec<(&str, &str, &str, bool)> = match &config.optimizer {
        OptimizerConfig::Ga(p) => {
            let tournament = p.selection == Selection::Tournament;
            let creep = p.mutation != MutationKind::Redraw;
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
