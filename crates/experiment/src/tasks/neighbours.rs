//! Which robots of a team lie near each other: the swarm tasks ask it every step, so it goes
//! through a grid of the team (each robot meets the robots of the 3 x 3 cells around it), not
//! through every pair.

use ares_sim::neighbour_grid::NeighbourGrid;
use ares_sim::{Disc, Vec2, World};

/// The robots' bodies as of the last [`Neighbours::update`], sorted into a grid.
#[derive(Clone, Debug)]
pub struct Neighbours {
    grid: NeighbourGrid,
    discs: Vec<Disc>,
    reach: f64,
}

impl Neighbours {
    /// For `robots` robots in the box from `low` to `high` (robots outside it are still found,
    /// only more slowly), asked for the robots whose centres lie within `reach` (m) of one's.
    pub fn new(low: Vec2, high: Vec2, reach: f64, robots: usize) -> Self {
        Self {
            grid: NeighbourGrid::new(low, high, reach, robots),
            discs: vec![Disc::default(); robots],
            reach,
        }
    }

    /// Takes the robots' bodies where they are now (one world per robot, as many as made for).
    pub fn update(&mut self, robots: &[World]) {
        for (d, w) in self.discs.iter_mut().zip(robots) {
            *d = w.body_disc();
        }
        self.grid.rebuild(&self.discs);
    }

    /// The robots' bodies as last updated.
    pub fn discs(&self) -> &[Disc] {
        &self.discs
    }

    /// The other robots whose centres lie within the reach of robot `i`'s, with the distance
    /// between the centres (m).
    pub fn near(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let me = self.discs[i].centre;
        let reach_sq = self.reach * self.reach;
        self.grid.around(me).filter_map(move |j| {
            let j = j as usize;
            let d2 = (self.discs[j].centre - me).norm_sq();
            (j != i && d2 <= reach_sq).then(|| (j, d2.sqrt()))
        })
    }
}

/// Worlds of robots of body radius `radius` standing at `centres`, heading along +x, in an
/// open arena with no sensors (for the swarm tasks' tests).
#[cfg(test)]
pub(crate) fn worlds_at(centres: &[(f64, f64)], radius: f64) -> Vec<World> {
    use ares_sim::{Arena, PhysicsProfile, Pose, RngKey, RobotConfig, WorldConfig};
    let mut robot = RobotConfig {
        ir_sensors: Vec::new(),
        ..RobotConfig::default()
    };
    robot.body.radius = radius;
    let open = Arena::new(Vec::new(), Vec::new());
    let config = WorldConfig::new(0.01, PhysicsProfile::Textbook, false, open, robot)
        .expect("a checked world");
    centres
        .iter()
        .map(|&(x, y)| {
            let mut w = World::new(&config, &RngKey::default());
            w.reset(Pose { x, y, heading: 0.0 }, &RngKey::default());
            w
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_lists_every_other_robot_within_reach_with_its_distance() {
        let worlds = worlds_at(&[(0.0, 0.0), (0.3, 0.4), (1.0, 0.0), (-0.6, 0.0)], 0.1);
        let mut n = Neighbours::new(Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0), 0.6, 4);
        n.update(&worlds);
        let mut near: Vec<(usize, f64)> = n.near(0).collect();
        near.sort_by_key(|&(j, _)| j);
        assert_eq!(near.len(), 2, "{near:?}");
        assert_eq!(near[0].0, 1);
        assert!((near[0].1 - 0.5).abs() < 1e-12);
        assert_eq!(near[1].0, 3);
        assert!((near[1].1 - 0.6).abs() < 1e-12);
        assert_eq!(n.near(2).count(), 0);
    }
}
