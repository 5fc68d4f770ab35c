//! A team's start poses: robot 0 drawn exactly as a lone robot's start pose, each further
//! robot drawn by rejection from the same stream, in the start region, clear of the walls and
//! at least `team.spacing` (rim to rim) from every robot placed before it.
//!
//! A start region too small for its team is refused when the experiment is loaded, twice over:
//! by a density bound (the robots' bodies, each with half the spacing around it, may fill at
//! most [`MAX_FILL`] of the region, well below the 0.547 at which placing discs at random
//! jams) and by drawing the teams of the first trials of generation 0 and of the selection set,
//! which must all succeed. Should a later draw still fail (a region mostly covered by
//! obstacles), the trial starts from the team of trial 0 of generation 0, which the check drew:
//! deterministic, clear, and the same on every thread.

use crate::experiment::Experiment;
use ares_rng::{Purpose, RngKey};
use ares_sim::scenario::Problem;
use ares_sim::scenario::quote::number;
use ares_sim::{Pose, Vec2};
use std::collections::HashMap;

/// The most of a start region a team's bodies (each with half the spacing around it) may fill.
pub const MAX_FILL: f64 = 0.4;

/// Attempts at placing each robot after the first (the first has a lone robot's).
pub const TEAM_ATTEMPTS: usize = 1000;

/// How many trials of generation 0 and of the selection set the check draws the team of.
pub const CHECKED_TRIALS: u64 = 20;

/// The robots placed so far, in a grid of cells as wide as two robots' least centre distance.
struct Placed {
    cell: f64,
    least_sq: f64,
    cells: HashMap<(i64, i64), Vec<Vec2>>,
}

impl Placed {
    fn new(least: f64) -> Self {
        Self {
            cell: least.max(1e-9),
            least_sq: least * least,
            cells: HashMap::new(),
        }
    }

    fn cell_of(&self, p: Vec2) -> (i64, i64) {
        // `as` saturates, and saturated cells hold every far point: none is missed.
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    /// Whether `p` is at least the least distance from every robot placed.
    fn clear(&self, p: Vec2) -> bool {
        let (cx, cy) = self.cell_of(p);
        (-1..=1).all(|dx| {
            (-1..=1).all(|dy| {
                let at = (cx.saturating_add(dx), cy.saturating_add(dy));
                self.cells
                    .get(&at)
                    .is_none_or(|v| v.iter().all(|&q| (q - p).norm_sq() >= self.least_sq))
            })
        })
    }

    fn add(&mut self, p: Vec2) {
        let at = self.cell_of(p);
        self.cells.entry(at).or_default().push(p);
    }
}

impl Experiment {
    /// Robots per trial (`team.size`; 1 for a lone robot).
    pub fn team_size(&self) -> usize {
        self.config.team.size
    }

    /// The least free space between two robots' bodies at the start (m): `team.spacing`, or
    /// `task.start.clearance` by default.
    pub fn team_spacing(&self) -> f64 {
        let c = &self.config;
        c.team.spacing.unwrap_or(c.task.start.clearance)
    }

    /// The start poses of the team of the trial with this key, robot 0 first (for a lone robot,
    /// [`Experiment::start_pose`] alone).
    pub fn team_start_poses(&self, key: &RngKey) -> Vec<Pose> {
        if self.team_size() == 1 {
            return vec![self.start_pose(key)];
        }
        self.try_team_start_poses(key)
            .unwrap_or_else(|| self.team_fallback.clone())
    }

    /// The team's start poses, or None if some robot found no free pose.
    pub(crate) fn try_team_start_poses(&self, key: &RngKey) -> Option<Vec<Pose>> {
        let n = self.team_size();
        let mut rng = key.stream(Purpose::StartPose);
        let radius = self.world.robot.body.radius;
        let mut placed = Placed::new(2.0 * radius + self.team_spacing());
        let mut poses = Vec::with_capacity(n);
        let arena = &self.world.arena;
        let need = self.start_clearance();
        let first = self.draw_pose(&mut rng, crate::experiment::START_ATTEMPTS, |p| {
            arena.clearance(p) >= need
        })?;
        placed.add(Vec2::new(first.x, first.y));
        poses.push(first);
        // The further robots meet only the edges near them (the same test as robot 0's: every
        // edge within `need` is listed, so the nearest is whenever it matters), so that a large
        // team in a many-edge arena costs what its robots' neighbourhoods cost.
        let near = arena.near_grid(need);
        let edges = arena.edges();
        let clear_of_walls = |p: Vec2| {
            let d2 = near
                .near(p)
                .iter()
                .map(|&e| edges[e as usize].distance_sq(p))
                .fold(f64::INFINITY, f64::min);
            d2.sqrt() >= need
        };
        for _ in 1..n {
            let pose = self.draw_pose(&mut rng, TEAM_ATTEMPTS, |p| {
                placed.clear(p) && clear_of_walls(p)
            })?;
            placed.add(Vec2::new(pose.x, pose.y));
            poses.push(pose);
        }
        Some(poses)
    }

    /// Refuses a team its start region cannot hold (see the module's documentation); on
    /// success, keeps the team of trial 0 of generation 0 as the fallback of failed draws.
    pub(crate) fn check_team_starts(&mut self) -> Result<(), Problem> {
        let n = self.team_size();
        if n == 1 {
            return Ok(());
        }
        let radius = self.world.robot.body.radius;
        let spacing = self.team_spacing();
        let own = radius + spacing / 2.0;
        let need = n as f64 * std::f64::consts::PI * own * own;
        let room = self.start_room(own);
        if need > MAX_FILL * room {
            return Err(team_problem(format!(
                "a team of {n} robots is too large for its start region: their bodies, each with \
                 half the spacing around it, cover {} m^2 (n pi (radius + spacing/2)^2), and drawn at \
                 random they may fill at most {}% of the {} m^2 the region offers; lower team.size \
                 or team.spacing, or widen task.start.x / task.start.y",
                number(need),
                MAX_FILL * 100.0,
                number(room)
            )));
        }
        let selection = self.config.task.selection_trials.min(CHECKED_TRIALS);
        let keys = (0..CHECKED_TRIALS)
            .map(|t| self.trial_key(0, t))
            .chain((0..selection).map(|t| self.trial_key(Self::SELECTION_GENERATION, t)))
            .collect::<Vec<_>>();
        for key in keys {
            let Some(poses) = self.try_team_start_poses(&key) else {
                let set = if key.generation == 0 {
                    "generation 0"
                } else {
                    "the selection set"
                };
                return Err(team_problem(format!(
                    "no free start poses for a team of {n} robots at least {} m apart in trial {} \
                     of {set}: the start region's free space (clear of walls and obstacles) is too \
                     small for the team; lower team.size or team.spacing, or widen task.start.x / \
                     task.start.y",
                    number(spacing),
                    key.trial
                )));
            };
            if self.team_fallback.is_empty() {
                self.team_fallback = poses;
            }
        }
        Ok(())
    }

    /// The area the start region offers bodies of radius `own` (m^2): the box robots' centres
    /// may lie in (the region within the arena's bounds, a body radius and the clearance in from
    /// them), widened by `own` all round.
    fn start_room(&self, own: f64) -> f64 {
        let [x, y, _] = self.region;
        let inset = self.world.robot.body.radius + self.config.task.start.clearance;
        let (mut x, mut y) = (x, y);
        if let Some((lo, hi)) = self.world.arena.bounds() {
            x = [x[0].max(lo.x + inset), x[1].min(hi.x - inset)];
            y = [y[0].max(lo.y + inset), y[1].min(hi.y - inset)];
        }
        let side = |r: [f64; 2]| (r[1] - r[0]).max(0.0) + 2.0 * own;
        side(x) * side(y)
    }
}

fn team_problem(message: String) -> Problem {
    Problem {
        key: "team.size".into(),
        message,
        fallback: Some("team".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    const TEAM: &str = "name = \"t\"\n[simulation]\nsteps = 10\n[task]\nselection_trials = 2\n\
                        [team]\nsize = 6\nspacing = 0.1\n";

    #[test]
    fn a_failed_draw_falls_back_to_the_team_of_the_first_trial() {
        let mut e = Experiment::from_toml(TEAM, Path::new("t.toml")).unwrap();
        let first = e.team_start_poses(&e.trial_key(0, 0));
        assert_eq!(e.team_fallback, first);
        let key = e.trial_key(4, 2);
        assert_ne!(e.team_start_poses(&key), first);
        // No second robot fits 100 m from the first in ARSim's 4 m arena: every draw fails,
        // and the trial starts from the checked team, whatever its key.
        e.config.team.spacing = Some(100.0);
        assert!(e.try_team_start_poses(&key).is_none());
        assert_eq!(e.team_start_poses(&key), first);
    }

    #[test]
    fn placed_robots_are_found_across_cells_and_far_from_the_origin() {
        let mut placed = Placed::new(0.5);
        placed.add(Vec2::new(1e6, 1e6));
        placed.add(Vec2::new(0.0, 0.0));
        assert!(!placed.clear(Vec2::new(0.49, 0.0)));
        assert!(!placed.clear(Vec2::new(-0.3, -0.3)));
        assert!(placed.clear(Vec2::new(0.36, 0.36)));
        assert!(!placed.clear(Vec2::new(1e6 + 0.2, 1e6 - 0.2)));
        assert!(placed.clear(Vec2::new(1e6 + 0.6, 1e6)));
    }
}
