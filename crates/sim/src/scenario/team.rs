//! The `[team]` table: several robots in one arena, each with its own start pose.
//!
//! Every robot of a team has the `[robot]` table's hardware and its own brain built from
//! `[brain]`; only the start poses differ. Without a `[team]` table a scenario has one robot,
//! started at `[robot]`'s x, y and heading. With one, those three keys may not be written:
//! two places for the same start pose would leave a reader guessing which one counts.

use super::check::Problem;
use super::polygon::check_coordinate;
use super::quote::number;
use crate::geometry::{Disc, Pose, Vec2};
use crate::swarm::MAX_TEAM;
use crate::world::WorldConfig;
use serde::{Deserialize, Serialize};

/// The `[team]` table as written.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TeamConfig {
    /// Each robot's start pose, `[x, y, heading]` (m, m, rad anticlockwise from +x), robot 0
    /// first; 1 to [`MAX_TEAM`] poses. Default none (refused: a team needs a robot).
    pub poses: Vec<[f64; 3]>,
}

fn problem(key: String, message: String) -> Problem {
    Problem {
        key,
        message,
        fallback: None,
    }
}

impl TeamConfig {
    /// The start poses, robot 0 first.
    pub fn starts(&self) -> Vec<Pose> {
        self.poses
            .iter()
            .map(|&[x, y, heading]| Pose { x, y, heading })
            .collect()
    }

    /// Refuses a team that is empty or too large, a pose that is not finite or out of range,
    /// a robot that starts touching an edge or inside a polygon of `world`'s arena, and two
    /// robots whose bodies overlap at the start.
    pub fn check(&self, world: &WorldConfig) -> Result<(), Problem> {
        let n = self.poses.len();
        if !(1..=MAX_TEAM).contains(&n) {
            return Err(problem(
                "team.poses".into(),
                format!(
                    "a team of {n} robots is not allowed: give from 1 to {MAX_TEAM} start poses [x, y, heading]"
                ),
            ));
        }
        let radius = world.robot.body.radius;
        for (i, &[x, y, heading]) in self.poses.iter().enumerate() {
            check_coordinate(&format!("team.poses[{i}][0]"), x)?;
            check_coordinate(&format!("team.poses[{i}][1]"), y)?;
            if !heading.is_finite() {
                return Err(problem(
                    format!("team.poses[{i}][2]"),
                    format!(
                        "{} is not allowed: give a finite heading (rad)",
                        number(heading)
                    ),
                ));
            }
            let at = Vec2::new(x, y);
            let clearance = world.arena.clearance(at);
            if clearance < radius {
                return Err(problem(
                    format!("team.poses[{i}]"),
                    format!(
                        "robot {i} starts overlapping an edge: its centre ({x}, {y}) is {clearance:.4} m from the nearest edge, \
                         less than its radius {radius} m; start it where it is clear of every wall"
                    ),
                ));
            }
            if let Some(p) = world.arena.polygon_containing(at) {
                return Err(problem(
                    format!("team.poses[{i}]"),
                    format!(
                        "robot {i} starts inside arena polygon {p} at ({x}, {y}); start it in free space"
                    ),
                ));
            }
        }
        if let Some((a, b)) = first_overlap(&self.poses, radius) {
            let [xa, ya, _] = self.poses[a];
            let [xb, yb, _] = self.poses[b];
            let gap = ((xb - xa).powi(2) + (yb - ya).powi(2)).sqrt();
            return Err(problem(
                format!("team.poses[{b}]"),
                format!(
                    "robots {a} and {b} start with overlapping bodies: their centres ({xa}, {ya}) and ({xb}, {yb}) are \
                     {gap:.4} m apart, less than two radii ({} m); move one of them",
                    2.0 * radius
                ),
            ));
        }
        Ok(())
    }
}

/// The overlapping pair `(a, b)`, `a < b`, with the smallest `b` (then the smallest `a`), if
/// any two discs of `radius` at `poses` overlap. Sorted by x and swept, so that a team of
/// thousands is checked in about n log n, not n^2, comparisons.
fn first_overlap(poses: &[[f64; 3]], radius: f64) -> Option<(usize, usize)> {
    let disc = |i: usize| Disc {
        centre: Vec2::new(poses[i][0], poses[i][1]),
        radius,
    };
    let mut order: Vec<usize> = (0..poses.len()).collect();
    order.sort_by(|&i, &j| poses[i][0].total_cmp(&poses[j][0]));
    let mut best: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if poses[j][0] - poses[i][0] >= 2.0 * radius {
                break;
            }
            if disc(i).overlaps(&disc(j)) {
                let pair = (i.min(j), i.max(j));
                let better = best.is_none_or(|(a, b)| (pair.1, pair.0) < (b, a));
                if better {
                    best = Some(pair);
                }
            }
        }
    }
    best
}

/// Refuses `[robot]`'s start keys written beside a `[team]` table (see the module's
/// documentation).
pub fn check_not_both(src: &str) -> Result<(), Problem> {
    let Ok(table) = src.parse::<toml::Table>() else {
        return Ok(());
    };
    if !table.contains_key("team") {
        return Ok(());
    }
    let Some(robot) = table.get("robot").and_then(toml::Value::as_table) else {
        return Ok(());
    };
    match ["x", "y", "heading"].into_iter().find(|k| robot.contains_key(*k)) {
        Some(k) => Err(problem(
            format!("robot.{k}"),
            "a start pose in [robot] is not allowed beside a [team] table: give every robot's start \
             in team.poses = [[x, y, heading], ...] and remove robot.x, robot.y and robot.heading"
                .into(),
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_overlap_is_found_by_its_later_robot() {
        let poses = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.5, 0.5, 0.0],
            [1.05, 0.0, 0.0],
            [0.05, 0.0, 0.0],
        ];
        assert_eq!(first_overlap(&poses, 0.1), Some((1, 3)));
        assert_eq!(first_overlap(&poses[..3], 0.1), None);
        // Rims that touch do not overlap.
        assert_eq!(
            first_overlap(&[[0.0, 0.0, 0.0], [0.25, 0.0, 1.0]], 0.125),
            None
        );
        assert_eq!(
            first_overlap(&[[0.0, 0.0, 0.0], [0.0, 0.2, 1.0]], 0.125),
            Some((0, 1))
        );
    }

    #[test]
    fn start_keys_beside_a_team_are_refused_and_alone_accepted() {
        let both = "[robot]\ny = 0.1\n[team]\nposes = [[0.0, 0.0, 0.0]]\n";
        assert_eq!(check_not_both(both).unwrap_err().key, "robot.y");
        assert!(check_not_both("[robot]\ny = 0.1\n").is_ok());
        assert!(check_not_both("[robot.body]\nradius = 0.1\n[team]\nposes = []\n").is_ok());
    }
}

#[cfg(test)]
mod scenario_tests {
    use crate::Scenario;
    use crate::error::ScenarioError;
    use std::path::Path;

    /// The line and key of the error the scenario `text` is refused with.
    fn refused(text: &str) -> (usize, String, String) {
        match Scenario::from_toml(text, Path::new("team.toml")) {
            Err(ScenarioError::Invalid {
                line: Some(line),
                key,
                message,
                ..
            }) => (line, key, message),
            other => panic!("not refused at a line: {other:?}"),
        }
    }

    const HEAD: &str = "steps = 10\n[team]\nposes = [\n  [0.0, 0.0, 0.0],\n";

    #[test]
    fn a_team_loads_with_each_start_pose() {
        let s = Scenario::from_toml(
            &format!("{HEAD}  [0.5, 0.0, 1.0],\n]\n"),
            Path::new("team.toml"),
        )
        .expect("checks");
        assert!(s.is_team());
        assert_eq!(s.team_size(), 2);
        let swarm = s.swarm();
        assert_eq!(swarm.robots()[1].state().pose.x, 0.5);
        assert_eq!(swarm.robots()[1].state().pose.heading, 1.0);
        assert_eq!(s.brains().len(), 2);
        let lone = Scenario::from_toml("steps = 10\n", Path::new("lone.toml")).expect("checks");
        assert_eq!((lone.is_team(), lone.team_size()), (false, 1));
    }

    #[test]
    fn bad_teams_are_refused_at_the_pose() {
        let (line, key, message) = refused(&format!("{HEAD}  [0.1, 0.05, 1.0],\n]\n"));
        assert_eq!((line, key.as_str()), (5, "team.poses[1]"));
        assert!(message.contains("robots 0 and 1"), "{message}");
        let (line, key, message) = refused(&format!("{HEAD}  [1.75, 0.0, 1.0],\n]\n"));
        assert_eq!((line, key.as_str()), (5, "team.poses[1]"));
        assert!(message.contains("overlapping an edge"), "{message}");
        let (line, key, message) = refused(&format!(
            "{HEAD}  [1.0, 1.0, 1.0],\n]\n[arena]\npolygons = [[[0.5, 0.5], [1.5, 0.5], [1.5, 1.5], [0.5, 1.5]]]\n"
        ));
        assert_eq!((line, key.as_str()), (5, "team.poses[1]"));
        assert!(message.contains("inside arena polygon"), "{message}");
        let (line, key, _) = refused(&format!("{HEAD}  [2e6, 0.0, 1.0],\n]\n"));
        assert_eq!((line, key.as_str()), (5, "team.poses[1][0]"));
        let (line, key, _) = refused(&format!("{HEAD}  [0.5, nan, 1.0],\n]\n"));
        assert_eq!((line, key.as_str()), (5, "team.poses[1][1]"));
        let (line, key, _) = refused(&format!("{HEAD}  [0.5, 0.0, inf],\n]\n"));
        assert_eq!((line, key.as_str()), (5, "team.poses[1][2]"));
        let (line, key, message) = refused("[team]\nposes = []\n");
        assert_eq!((line, key.as_str()), (2, "team.poses"));
        assert!(message.contains("from 1 to 10000"), "{message}");
        let (line, key, _) = refused("[robot]\nx = 0.5\n[team]\nposes = [[0.0, 0.0, 0.0]]\n");
        assert_eq!((line, key.as_str()), (2, "robot.x"));
    }
}
