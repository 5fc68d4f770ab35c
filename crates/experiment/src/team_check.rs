//! The checks of `[team]`, each refusal naming its key.

use crate::config::ExperimentConfig;
use ares_sim::scenario::quote::number;
use ares_sim::scenario::{MAX_STEPS, Problem};
use ares_sim::swarm::MAX_TEAM;

fn problem(key: &str, message: String) -> Problem {
    Problem {
        key: key.into(),
        message,
        fallback: None,
    }
}

/// Refuses a team size or spacing out of range. (Whether the start region holds the team is checked by drawing,
/// once the experiment is built: see `team_start`.)
pub(crate) fn check_team(c: &ExperimentConfig) -> Result<(), Problem> {
    let size = c.team.size;
    let steps = c.simulation.steps.max(1);
    // A team's trial costs what a lone robot's trial of size x steps steps would, and that is
    // bounded as `simulation.steps` is.
    let most = (MAX_STEPS / steps).min(MAX_TEAM as u64) as usize;
    if !(1..=most).contains(&size) {
        return Err(problem(
            "team.size",
            format!(
                "{size} is out of range: allowed are whole numbers from 1 to {most} (at most {MAX_TEAM} \
                 robots, and at most {MAX_STEPS} robot-steps per trial of {steps} steps)"
            ),
        ));
    }
    if let Some(s) = c.team.spacing
        && !(s.is_finite() && (0.0..=1e6).contains(&s))
    {
        return Err(problem(
            "team.spacing",
            format!(
                "{} is out of range: allowed are finite numbers from 0 to 1e6 (m)",
                number(s)
            ),
        ));
    }
    Ok(())
}
