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
