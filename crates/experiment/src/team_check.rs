//! The checks of `[team]` and of the swarm tasks' keys, each refusal naming its key, and the
//! swarm tasks' defaults (which depend on the robot).

use crate::config::ExperimentConfig;
use crate::task::{TaskConfig, TaskKind};
use ares_sim::WorldConfig;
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

/// Refuses a team size or spacing out of range, a swarm task for a lone robot, and a swarm
/// task's key out of range. (Whether the start region holds the team is checked by drawing,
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
    let t = &c.task;
    if t.kind.is_swarm() && size < 2 {
        return Err(Problem {
            fallback: Some("task".into()),
            ..problem(
                "task.kind",
                format!(
                    "the {} task scores a team, and this experiment has one robot: set [team] \
                     size = 2 or more",
                    t.kind.name()
                ),
            )
        });
    }
    if let Some(g) = t.cluster_gap
        && !(g.is_finite() && (0.0..=1e6).contains(&g))
    {
        return Err(problem(
            "task.cluster_gap",
            format!(
                "{} is out of range: allowed are finite numbers from 0 to 1e6 (m)",
                number(g)
            ),
        ));
    }
    if let Some(g) = t.target_gap
        && !(g.is_finite() && g > 0.0 && g <= 1e6)
    {
        return Err(problem(
            "task.target_gap",
            format!(
                "{} is out of range: allowed are finite numbers above 0 and at most 1e6 (m)",
                number(g)
            ),
        ));
    }
    Ok(())
}

/// Fills in the swarm task's own key (only that task's, so that other experiments serialise
/// as before): aggregation's `cluster_gap`, one body diameter; dispersion's `target_gap`, the
/// longest IR range (the distance at which robots stop seeing each other), or two body
/// diameters without IR sensors.
pub(crate) fn resolve_swarm_keys(task: &mut TaskConfig, world: &WorldConfig) {
    let diameter = 2.0 * world.robot.body.radius;
    match task.kind {
        TaskKind::Aggregation => {
            task.cluster_gap.get_or_insert(diameter);
        }
        TaskKind::Dispersion => {
            let ir = world
                .robot
                .ir_sensors
                .iter()
                .map(|s| s.range)
                .fold(0.0, f64::max);
            task.target_gap
                .get_or_insert(if ir > 0.0 { ir } else { 2.0 * diameter });
        }
        _ => {}
    }
}
