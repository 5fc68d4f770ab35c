//! A uniform grid over the robots of a team, rebuilt after every move, so that each robot
//! meets only the robots in the 3 x 3 cells around its own and not every other robot.
//!
//! Cells are at least as wide as the farthest any robot can matter to another (a sensor's
//! reach plus a body radius, or two radii for contact), so every robot that can matter lies in
//! those nine cells. Robots outside the grid's box are counted in its border cells: clamping
//! a cell index moves it by no more than it moves a neighbour's, so the rule still holds.

use crate::geometry::{Disc, Vec2};

/// The most cells the grid spans, whatever the box and the cell width (wider cells only mean
/// more candidates per query, never a missed one).
const MAX_CELLS: usize = 1 << 16;

/// The robots of a team sorted into cells.
#[derive(Clone, Debug)]
pub struct NeighbourGrid {
    origin: Vec2,
    inv_cell: f64,
    columns: usize,
    rows: usize,
    /// The cell of each robot.
    cell_of: Vec<u32>,
    /// `starts[c]..starts[c + 1]` indexes `members` for cell c.
    starts: Vec<u32>,
    /// Robot indices by cell, in robot order within a cell.
    members: Vec<u32>,
}

impl NeighbourGrid {
    /// A grid over the box from `low` to `high` with cells at least `cell` wide, for
    /// `robots` robots. Allocates here and never in [`NeighbourGrid::rebuild`].
    pub fn new(low: Vec2, high: Vec2, cell: f64, robots: usize) -> Self {
        let span = |a: f64, b: f64| {
            if (b - a).is_finite() {
                (b - a).max(0.0)
            } else {
                0.0
            }
        };
        let (w, h) = (span(low.x, high.x), span(low.y, high.y));
        let cell_limit = MAX_CELLS.min(robots.max(1) * 16).max(1) as f64;
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            1.0
        };
        // Widen the cells until the box needs no more than the limit.
        while ((w / cell).floor() + 1.0) * ((h / cell).floor() + 1.0) > cell_limit {
            cell *= 2.0;
        }
        let columns = (w / cell).floor() as usize + 1;
        let rows = (h / cell).floor() as usize + 1;
        let origin = if low.x.is_finite() && low.y.is_finite() {
            low
        } else {
            Vec2::default()
        };
        Self {
            origin,
            inv_cell: 1.0 / cell,
            columns,
            rows,
            cell_of: vec![0; robots],
            starts: vec![0; columns * rows + 1],
            members: vec![0; robots],
        }
    }

    /// Column and row of the cell holding `p` (clamped into the grid; not-a-number to 0).
    #[inline]
    fn cell(&self, p: Vec2) -> (usize, usize) {
        // `as` saturates: NaN gives 0, and the clamp takes the rest into the grid. Through
        // i32, the cast is one instruction and a check, where `as usize` costs a dozen (a
        // quarter of a query); the grid has at most 2^16 cells, so nothing is cut short.
        let clamped = |v: f64, n: usize| (v as i32).clamp(0, n as i32 - 1) as usize;
        let cx = clamped((p.x - self.origin.x) * self.inv_cell, self.columns);
        let cy = clamped((p.y - self.origin.y) * self.inv_cell, self.rows);
        (cx, cy)
    }

    /// Sorts `discs` (one per robot, as many as the grid was made for) into their cells.
    pub fn rebuild(&mut self, discs: &[Disc]) {
        debug_assert_eq!(discs.len(), self.cell_of.len());
        self.starts.fill(0);
        for (i, d) in discs.iter().enumerate() {
            let (cx, cy) = self.cell(d.centre);
            let c = cy * self.columns + cx;
            self.cell_of[i] = c as u32;
            self.starts[c + 1] += 1;
        }
        for c in 1..self.starts.len() {
            self.starts[c] += self.starts[c - 1];
        }
        // Counting sort, robots in order: `starts[c]` runs ahead while filling, then is put back.
        for (i, &c) in self.cell_of.iter().enumerate() {
            let at = &mut self.starts[c as usize];
            self.members[*at as usize] = i as u32;
            *at += 1;
        }
        for c in (1..self.starts.len()).rev() {
            self.starts[c] = self.starts[c - 1];
        }
        self.starts[0] = 0;
    }

    /// The robots in the 3 x 3 cells around `p`'s, as at most three runs of robot indices
    /// (each run in cell order, robot order within a cell).
    #[inline]
    pub fn around(&self, p: Vec2) -> impl Iterator<Item = u32> + '_ {
        self.around_runs(p).into_iter().flatten().copied()
    }

    /// [`NeighbourGrid::around`] as its runs, one per row of cells (those past the grid's edge
    /// empty): looping over each slice in turn is a tight loop, where the chained iterator
    /// costs a few instructions more per robot met.
    #[inline(always)] // a handful of loads: a call and its 48-byte result cost as much again
    pub fn around_runs(&self, p: Vec2) -> [&[u32]; 3] {
        let (cx, cy) = self.cell(p);
        let (x0, x1) = (cx.saturating_sub(1), (cx + 1).min(self.columns - 1));
        let (y0, y1) = (cy.saturating_sub(1), (cy + 1).min(self.rows - 1));
        let mut runs: [&[u32]; 3] = [&[]; 3];
        for (run, y) in runs.iter_mut().zip(y0..=y1) {
            let from = self.starts[y * self.columns + x0] as usize;
            let to = self.starts[y * self.columns + x1 + 1] as usize;
            *run = &self.members[from..to];
        }
        runs
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(x: f64, y: f64) -> Disc {
        Disc {
            centre: Vec2::new(x, y),
            radius: 0.05,
        }
    }

    #[test]
    fn every_robot_within_a_cell_width_is_around() {
        let mut g = NeighbourGrid::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 1.0), 0.2, 6);
        // The last two lie outside the box, and still meet the robots near them.
        let discs = [
            disc(0.1, 0.1),
            disc(0.29, 0.1),
            disc(0.9, 0.9),
            disc(0.5, 0.5),
            disc(1.1, 0.95),
            disc(-0.1, 0.1),
        ];
        g.rebuild(&discs);
        for (i, a) in discs.iter().enumerate() {
            let mut got: Vec<u32> = g.around(a.centre).filter(|&j| j as usize != i).collect();
            got.sort();
            for (j, b) in discs.iter().enumerate() {
                let close = (a.centre - b.centre).norm_sq() <= 0.2 * 0.2;
                if j != i && close {
                    assert!(got.contains(&(j as u32)), "{i} misses {j}: {got:?}");
                }
            }
        }
        let mut near_first: Vec<u32> = g.around(discs[0].centre).collect();
        near_first.sort();
        assert_eq!(near_first, [0, 1, 5]);
    }

    #[test]
    fn a_huge_box_gets_wider_cells_not_more_of_them() {
        let g = NeighbourGrid::new(Vec2::new(-1e6, -1e6), Vec2::new(1e6, 1e6), 0.1, 10);
        assert!(g.columns * g.rows <= 160, "{} x {}", g.columns, g.rows);
        let g = NeighbourGrid::new(
            Vec2::new(f64::NEG_INFINITY, 0.0),
            Vec2::new(f64::INFINITY, 0.0),
            0.1,
            10,
        );
        assert_eq!((g.columns, g.rows), (1, 1));
    }
}
