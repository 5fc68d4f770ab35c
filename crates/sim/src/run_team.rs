//! Running a team to the end, as [`crate::run()`] runs a lone robot: the same termination and
//! recording, with totals per robot and robot-robot contacts beside them.

use crate::brain::Brain;
use crate::geometry::Pose;
use crate::record::MotionRecord;
use crate::swarm::Swarm;

/// What one robot of a team did in a run.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RobotTotals {
    /// Path length of the robot's centre (m).
    pub distance: f64,
    /// Steps in which the robot collided (with an edge or another robot), up to its halt.
    pub collisions: u64,
}

/// How a team's run ended.
#[derive(Clone, Debug, PartialEq)]
pub struct TeamSummary {
    /// Steps taken.
    pub steps: u64,
    /// Whether the run ended early because every robot had halted (`stop_on_collision`).
    pub terminated_by_collision: bool,
    /// Robot-robot contacts: pairs of bodies touching after a step, summed over the steps.
    pub robot_contacts: u64,
    /// Per robot, in team order.
    pub robots: Vec<RobotTotals>,
}

impl TeamSummary {
    /// Path length summed over the robots (m).
    pub fn distance(&self) -> f64 {
        self.robots.iter().map(|r| r.distance).sum()
    }

    /// Collision steps summed over the robots.
    pub fn collisions(&self) -> u64 {
        self.robots.iter().map(|r| r.collisions).sum()
    }

    /// How many robots collided at least once.
    pub fn robots_collided(&self) -> usize {
        self.robots.iter().filter(|r| r.collisions > 0).count()
    }
}

/// Steps `swarm` with `brains` (one per robot) for at most `max_steps` steps, ending after the
/// step in which every robot has halted. With `records` (one per robot), each robot's row 0
/// (the state before the first step) and a row after every step are pushed to its record, the
/// robots in team order within a step: a record streaming into a shared sink sees the rows
/// step-major. Allocates nothing per step beyond what the records do.
///
/// # Panics
/// If `brains` or `records` does not hold one entry per robot.
pub fn run_team<B: Brain>(
    swarm: &mut Swarm,
    brains: &mut [B],
    max_steps: u64,
    mut records: Option<&mut [MotionRecord]>,
) -> TeamSummary {
    let n = swarm.len();
    if let Some(records) = records.as_deref_mut() {
        assert_eq!(records.len(), n, "one record per robot");
        push_all(swarm, records);
    }
    let mut summary = TeamSummary {
        steps: 0,
        terminated_by_collision: false,
        robot_contacts: 0,
        robots: vec![RobotTotals::default(); n],
    };
    // Each robot's pose before the step, and whether it had halted (allocated once).
    let mut before = vec![Pose::default(); n];
    let mut halted = vec![false; n];
    for _ in 0..max_steps {
        for (i, w) in swarm.robots().iter().enumerate() {
            before[i] = w.state().pose;
            halted[i] = swarm.halted(i);
        }
        let outcome = swarm.step(brains);
        summary.steps += 1;
        summary.robot_contacts += outcome.robot_contacts as u64;
        for (i, (t, w)) in summary.robots.iter_mut().zip(swarm.robots()).enumerate() {
            let (a, b) = (before[i], w.state().pose);
            t.distance += ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
            t.collisions += u64::from(!halted[i] && w.collided());
        }
        if let Some(records) = records.as_deref_mut() {
            push_all(swarm, records);
        }
        if outcome.terminated {
            summary.terminated_by_collision = true;
            break;
        }
    }
    summary
}

fn push_all(swarm: &Swarm, records: &mut [MotionRecord]) {
    for (record, world) in records.iter_mut().zip(swarm.robots()) {
        record.push(world);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Scenario, run};
    use std::path::Path;

    const LONE: &str = "steps = 3000\nseed = 4\nstop_on_collision = false\n[robot]\nx = 0.3\ny = -0.4\nheading = 2.0\n[brain]\nkind = \"random-walk\"\n";

    #[test]
    fn a_team_of_one_runs_and_records_exactly_as_a_lone_robot() {
        let lone = Scenario::from_toml(LONE, Path::new("lone.toml")).expect("checks");
        let mut world = lone.world();
        let mut record = MotionRecord::new(&world, 3001);
        let alone = run(&mut world, lone.brain().as_mut(), 3000, Some(&mut record));

        let team_text = LONE.replace(
            "x = 0.3\ny = -0.4\nheading = 2.0\n",
            "[team]\nposes = [[0.3, -0.4, 2.0]]\n",
        );
        let team = Scenario::from_toml(&team_text, Path::new("team.toml")).expect("checks");
        let mut swarm = team.swarm();
        let mut records = vec![MotionRecord::new(&swarm.robots()[0], 3001)];
        let together = run_team(&mut swarm, &mut team.brains(), 3000, Some(&mut records));
        assert_eq!(together.steps, alone.steps);
        assert_eq!(
            together.robots[0].distance.to_bits(),
            alone.distance.to_bits()
        );
        assert_eq!(together.robots[0].collisions > 0, alone.collided);
        assert!(alone.collided, "the walk meets a wall in 3000 steps");
        assert_eq!(records[0], record);
    }

    #[test]
    fn halted_robots_end_the_run_and_stop_counting() {
        // Two robots driving straight at each other, 1 m apart (centres), radius 0.2 m.
        let text = "steps = 1000\n[brain]\nkind = \"constant\"\nsignals = [0.5, 0.5]\n[team]\nposes = [[-0.5, 0.0, 0.0], [0.5, 0.0, 3.141592653589793]]\n";
        let s = Scenario::from_toml(text, Path::new("meet.toml")).expect("checks");
        let mut swarm = s.swarm();
        let summary = run_team(&mut swarm, &mut s.brains(), 1000, None);
        assert!(summary.terminated_by_collision);
        assert!(summary.steps < 1000, "{}", summary.steps);
        assert_eq!(summary.robot_contacts, 1, "one pair, in the last step");
        assert_eq!(summary.robots[0].collisions, 1);
        assert_eq!(summary.robots[1].collisions, 1);
        assert!((summary.distance() - 2.0 * summary.robots[0].distance).abs() < 1e-12);
    }
}
