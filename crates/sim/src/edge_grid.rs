//! A uniform grid over an arena's edges, so that a step looks only at the edges near the robot.
//!
//! Each cell lists, in ascending order, every edge that comes within `reach` of some point of
//! the cell (a superset: the test is the distance from the cell's centre, widened by the cell's
//! half-diagonal). A query at a point returns its cell's list, so the robot's survey and sensors
//! cost what the edges around it cost, however many edges lie beyond. With `reach` 0 the lists
//! hold the edges that touch each cell, and [`EdgeGrid::any_along`] walks the cells a segment
//! crosses (light occlusion, long rays).
//!
//! Built once per arena and reach (see [`crate::arena::Arena::near_grid`]), in time and memory
//! proportional to the cells the edges' neighbourhoods cover; arenas too large or too odd to
//! grid (non-finite extent) fall back to one cell holding every edge.

use crate::geometry::{Edge, Vec2};

/// Cells per unit of reach along a side: smaller cells give shorter lists and more cells.
const CELLS_PER_REACH: f64 = 2.0;
/// At most this many cells, whatever the arena (memory stays bounded).
const MAX_CELLS: usize = 1 << 20;
/// At least this many cells may be used, however few edges there are.
const MIN_CELL_BUDGET: usize = 1024;
/// Cells allowed per edge beyond [`MIN_CELL_BUDGET`].
const CELLS_PER_EDGE: usize = 16;
/// Slack on the half-diagonal, so that rounding in the cell lookup never loses an edge.
const SLACK: f64 = 1e-6;

/// A uniform grid of cells, each listing the edges within reach of it.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeGrid {
    origin: Vec2,
    cell: f64,
    inv_cell: f64,
    cols: usize,
    rows: usize,
    /// Cell `i` lists `items[starts[i]..starts[i + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
    reach: f64,
    longest: usize,
}

impl EdgeGrid {
    /// The grid over `edges` for queries that need every edge within `reach` (>= 0) of a point.
    /// With `reach` 0 the cell size comes from the edges' density instead.
    pub fn new(edges: &[Edge], reach: f64) -> Self {
        let reach = if reach.is_finite() {
            reach.max(0.0)
        } else {
            0.0
        };
        let bounds = edges.iter().fold(None, |acc: Option<(Vec2, Vec2)>, e| {
            let (a, b) = (e.start, e.end());
            let lo = Vec2::new(a.x.min(b.x), a.y.min(b.y));
            let hi = Vec2::new(a.x.max(b.x), a.y.max(b.y));
            Some(match acc {
                None => (lo, hi),
                Some((l, h)) => (
                    Vec2::new(l.x.min(lo.x), l.y.min(lo.y)),
                    Vec2::new(h.x.max(hi.x), h.y.max(hi.y)),
                ),
            })
        });
        let budget = (MIN_CELL_BUDGET + CELLS_PER_EDGE * edges.len()).min(MAX_CELLS);
        let Some((lo, hi)) = bounds else {
            return Self::single(edges, reach);
        };
        // Room for the reach and one cell of margin all round.
        let (w, h) = (hi.x - lo.x, hi.y - lo.y);
        let wanted = if reach > 0.0 {
            reach / CELLS_PER_REACH
        } else {
            ((w.max(1e-9) * h.max(1e-9)) / (4 * edges.len().max(1)) as f64).sqrt()
        };
        let mut cell = wanted;
        let fits = |cell: f64| {
            let cols = ((w + 2.0 * reach) / cell).ceil() + 2.0;
            let rows = ((h + 2.0 * reach) / cell).ceil() + 2.0;
            cols * rows <= budget as f64
        };
        while cell.is_finite() && cell > 0.0 && !fits(cell) {
            cell *= 1.5;
        }
        if !(cell.is_finite() && cell > 0.0 && w.is_finite() && h.is_finite()) {
            return Self::single(edges, reach);
        }
        let cols = (((w + 2.0 * reach) / cell).ceil() as usize + 2).max(1);
        let rows = (((h + 2.0 * reach) / cell).ceil() as usize + 2).max(1);
        let origin = Vec2::new(lo.x - reach - cell, lo.y - reach - cell);
        let mut grid = Self {
            origin,
            cell,
            inv_cell: 1.0 / cell,
            cols,
            rows,
            starts: Vec::new(),
            items: Vec::new(),
            reach,
            longest: 0,
        };
        grid.fill(edges);
        grid
    }

    /// One cell holding every edge, whatever the query point: what a grid falls back to, and
    /// the brute-force reference it is tested against.
    pub fn everywhere(edges: &[Edge]) -> Self {
        Self::single(edges, f64::INFINITY)
    }

    fn single(edges: &[Edge], reach: f64) -> Self {
        Self {
            origin: Vec2::default(),
            cell: f64::INFINITY,
            inv_cell: 0.0,
            cols: 1,
            rows: 1,
            starts: vec![0, edges.len() as u32],
            items: (0..edges.len() as u32).collect(),
            reach,
            longest: edges.len(),
        }
    }

    /// Lists every edge in the cells its neighbourhood covers: first counted, then placed, so
    /// the lists are contiguous and in ascending edge order.
    fn fill(&mut self, edges: &[Edge]) {
        let cells = self.cols * self.rows;
        let mut counts = vec![0u32; cells + 1];
        for e in edges {
            self.for_each_cell_near(e, |c| counts[c] += 1);
        }
        let mut starts = Vec::with_capacity(cells + 1);
        let mut total = 0u32;
        let mut longest = 0;
        for &n in &counts[..cells] {
            starts.push(total);
            total += n;
            longest = longest.max(n as usize);
        }
        starts.push(total);
        let mut next = starts.clone();
        let mut items = vec![0u32; total as usize];
        for (i, e) in edges.iter().enumerate() {
            self.for_each_cell_near(e, |c| {
                items[next[c] as usize] = i as u32;
                next[c] += 1;
            });
        }
        self.starts = starts;
        self.items = items;
        self.longest = longest;
    }

    /// Calls `f` with every cell that comes within reach of `edge`: row by row, the columns the
    /// part of the edge inside the row's widened band can reach, each checked by the distance
    /// from the cell's centre.
    fn for_each_cell_near(&self, edge: &Edge, mut f: impl FnMut(usize)) {
        let margin = self.reach + self.cell * (0.5 * std::f64::consts::SQRT_2 + SLACK);
        let (a, b) = (edge.start, edge.end());
        let row_of = |y: f64| ((y - self.origin.y) * self.inv_cell).floor();
        let col_of = |x: f64| ((x - self.origin.x) * self.inv_cell).floor();
        let last_row = (self.rows - 1) as f64;
        let last_col = (self.cols - 1) as f64;
        let r0 = row_of(a.y.min(b.y) - margin).clamp(0.0, last_row) as usize;
        let r1 = row_of(a.y.max(b.y) + margin).clamp(0.0, last_row) as usize;
        for r in r0..=r1 {
            let band_lo = self.origin.y + r as f64 * self.cell - margin;
            let band_hi = band_lo + self.cell + 2.0 * margin;
            // The part of the edge with y in the band, as a parameter range.
            let (mut t0, mut t1) = (0.0f64, 1.0f64);
            if edge.dir.y != 0.0 {
                let ta = (band_lo - a.y) / edge.dir.y;
                let tb = (band_hi - a.y) / edge.dir.y;
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            } else if a.y < band_lo || a.y > band_hi {
                continue;
            }
            if t0 > t1 {
                continue;
            }
            let (xa, xb) = (a.x + edge.dir.x * t0, a.x + edge.dir.x * t1);
            let c0 = col_of(xa.min(xb) - margin).clamp(0.0, last_col) as usize;
            let c1 = col_of(xa.max(xb) + margin).clamp(0.0, last_col) as usize;
            let cy = self.origin.y + (r as f64 + 0.5) * self.cell;
            for c in c0..=c1 {
                let cx = self.origin.x + (c as f64 + 0.5) * self.cell;
                if edge.distance_sq(Vec2::new(cx, cy)) <= margin * margin {
                    f(r * self.cols + c);
                }
            }
        }
    }

    /// The cell holding `p`, if it lies in the grid.
    #[inline]
    fn cell_index(&self, p: Vec2) -> Option<usize> {
        if self.cols == 1 && self.rows == 1 {
            return Some(0);
        }
        let fx = (p.x - self.origin.x) * self.inv_cell;
        let fy = (p.y - self.origin.y) * self.inv_cell;
        if !(fx >= 0.0 && fy >= 0.0 && fx < self.cols as f64 && fy < self.rows as f64) {
            return None;
        }
        Some(fy as usize * self.cols + fx as usize)
    }

    #[inline]
    fn list(&self, cell: usize) -> &[u32] {
        let (s, e) = (self.starts[cell] as usize, self.starts[cell + 1] as usize);
        &self.items[s..e]
    }

    /// The indices (ascending) of a superset of the edges within `reach` of `p`. Empty outside
    /// the grid, where no edge is within reach.
    #[inline]
    pub fn near(&self, p: Vec2) -> &[u32] {
        match self.cell_index(p) {
            Some(c) => self.list(c),
            None => &[],
        }
    }

    /// The length of the longest cell list (a buffer of this size holds any query's edges).
    pub fn longest_list(&self) -> usize {
        self.longest
    }

    /// Whether `hit` holds for some edge listed in a cell the segment from `a` to `b` crosses
    /// (each edge may be offered more than once). Walks the cells in order from `a`.
    pub fn any_along(&self, a: Vec2, b: Vec2, mut hit: impl FnMut(u32) -> bool) -> bool {
        if self.cols == 1 && self.rows == 1 {
            return self.list(0).iter().any(|&i| hit(i));
        }
        // Clip the segment to the grid; outside it there are no edges.
        let d = b - a;
        let Some((t0, t1)) = self.clip(a, d) else {
            return false;
        };
        let last_col = self.cols as i64 - 1;
        let last_row = self.rows as i64 - 1;
        let (mut col, mut row) = self.cell_at(a + d * t0);
        let (end_col, end_row) = self.cell_at(a + d * t1);
        let step_col: i64 = if d.x > 0.0 { 1 } else { -1 };
        let step_row: i64 = if d.y > 0.0 { 1 } else { -1 };
        // Parameter t at which the walk crosses the next column and row boundary, and between
        // two crossings.
        let (mut next_x, dt_x) = self.crossings(col, step_col, self.origin.x, a.x, d.x);
        let (mut next_y, dt_y) = self.crossings(row, step_row, self.origin.y, a.y, d.y);
        // At most every column and row once: the walk ends even if rounding misses the end cell.
        for _ in 0..(self.cols + self.rows) {
            let cell = row as usize * self.cols + col as usize;
            if self.list(cell).iter().any(|&i| hit(i)) {
                return true;
            }
            if (col == end_col && row == end_row) || (next_x > t1 && next_y > t1) {
                return false;
            }
            if next_x < next_y {
                col += step_col;
                next_x += dt_x;
            } else {
                row += step_row;
                next_y += dt_y;
            }
            if col < 0 || row < 0 || col > last_col || row > last_row {
                return false;
            }
        }
        false
    }

    /// The part `t0..=t1` of the segment from `a` along `d` inside the grid, or None if it
    /// misses the grid (or is not finite).
    #[inline]
    fn clip(&self, a: Vec2, d: Vec2) -> Option<(f64, f64)> {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        let lo = self.origin;
        let hi = Vec2::new(
            lo.x + self.cols as f64 * self.cell,
            lo.y + self.rows as f64 * self.cell,
        );
        for (p, dp, l, h) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
            if dp == 0.0 {
                if p < l || p > h {
                    return None;
                }
            } else {
                let (ta, tb) = ((l - p) / dp, (h - p) / dp);
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
        }
        // (NaN from a non-finite segment fails this too.)
        if t0.partial_cmp(&t1).is_none_or(|o| o.is_gt()) {
            return None;
        }
        Some((t0, t1))
    }

    /// The (column, row) of the cell holding `p`, clamped to the grid.
    #[inline]
    fn cell_at(&self, p: Vec2) -> (i64, i64) {
        let lo = self.origin;
        let last_col = self.cols as i64 - 1;
        let last_row = self.rows as i64 - 1;
        (
            (((p.x - lo.x) * self.inv_cell).floor() as i64).clamp(0, last_col),
            (((p.y - lo.y) * self.inv_cell).floor() as i64).clamp(0, last_row),
        )
    }

    /// Along one axis, for a walk from `p` moving `dp` per unit t, in cell `i` stepping by
    /// `step`: the t at which it crosses the next cell boundary (the grid starting at
    /// `origin`), and the t between two crossings (infinite when it does not move).
    #[inline]
    fn crossings(&self, i: i64, step: i64, origin: f64, p: f64, dp: f64) -> (f64, f64) {
        if dp != 0.0 {
            let boundary = origin + (i + i64::from(step > 0)) as f64 * self.cell;
            ((boundary - p) / dp, self.cell / dp.abs())
        } else {
            (f64::INFINITY, f64::INFINITY)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::arena::{Arena, ArenaPreset};

    #[test]
    fn near_lists_every_edge_within_reach() {
        let arena = Arena::preset(ArenaPreset::ArsimDefault);
        let grid = EdgeGrid::new(arena.edges(), 0.3);
        for k in 0..2000 {
            let p = Vec2::new(
                -2.5 + 5.0 * ((k * 37) % 1000) as f64 / 1000.0,
                -2.5 + 5.0 * ((k * 91) % 997) as f64 / 997.0,
            );
            let listed = grid.near(p);
            for (i, e) in arena.edges().iter().enumerate() {
                if e.distance_sq(p) <= 0.09 {
                    assert!(listed.contains(&(i as u32)), "edge {i} missing at {p:?}");
                }
            }
        }
        assert!(grid.longest_list() < arena.edges().len());
    }
}
