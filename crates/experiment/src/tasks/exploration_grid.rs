//! The exploration task's grid and its reachable cells (centre in free space, at least a body
//! radius from every edge), found row by row: each row is tested only against the edges that
//! reach within a radius of it, and its inside test only against the edges that cross it. The
//! cells found are exactly those of testing every cell against every edge; the work is bounded
//! by [`MAX_GRID_TESTS`], so a fine grid over a many-vertex arena is refused, not waited for.

use ares_sim::geometry::Edge;
use ares_sim::{Arena, Vec2};

/// The most cell-edge tests the grid may take (about a second in an optimised build).
pub const MAX_GRID_TESTS: u64 = 200_000_000;

/// The most cells of a grid.
pub const MAX_CELLS: usize = 10_000_000;

/// What a sweep shows of each row: its y, the edges near it, and the sides that cross it (by
/// polygon) with where they cross; false stops the sweep.
type RowVisit<'a> = dyn FnMut(f64, &[usize], &[(usize, f64)]) -> bool + 'a;

/// A grid of square cells over the arena's bounding box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The corner of cell (0, 0) (m).
    pub origin: (f64, f64),
    /// Cells along x.
    pub columns: usize,
    /// Cells along y.
    pub rows: usize,
    /// Cells whose centre can be reached (at least 1).
    pub reachable: usize,
}

/// The grid of `cell` squares over `arena` for a robot of `radius`, or None if finding its
/// reachable cells would take more than [`MAX_GRID_TESTS`] tests.
pub fn exploration_grid(arena: &Arena, cell: f64, radius: f64) -> Option<Grid> {
    let whole = |origin| Grid {
        origin,
        columns: 1,
        rows: 1,
        reachable: 1,
    };
    let Some((lo, hi)) = arena.bounds() else {
        return Some(whole((0.0, 0.0)));
    };
    if !(cell.is_finite() && cell > 0.0) {
        return Some(whole((lo.x, lo.y)));
    }
    let columns = (((hi.x - lo.x) / cell).ceil() as usize).clamp(1, MAX_CELLS);
    let rows = (((hi.y - lo.y) / cell).ceil() as usize).clamp(1, MAX_CELLS / columns.max(1));

    let rows_sweep = RowSweep::new(arena, lo.y, cell, rows, radius);
    let sweep = |visit: &mut RowVisit| rows_sweep.sweep(visit);
    // The cost first, so that a grid too costly is refused before any of its work is done.
    let mut tests: u64 = 0;
    let affordable = sweep(&mut |_, near, crossings| {
        tests += (columns as u64 + 1) * (near.len() + crossings.len()) as u64;
        tests <= MAX_GRID_TESTS
    });
    if !affordable {
        return None;
    }
    let mut reachable = 0;
    sweep(&mut |y, near, crossings| {
        for c in 0..columns {
            let p = Vec2::new(lo.x + (c as f64 + 0.5) * cell, y);
            if !inside_any(crossings, p.x) && clear(arena, near, p, radius) {
                reachable += 1;
            }
        }
        true
    });
    Some(Grid {
        origin: (lo.x, lo.y),
        columns,
        rows,
        reachable: reachable.max(1),
    })
}

/// The rows of a grid, swept in order of y, with the edges and polygon sides each row meets.
struct RowSweep<'a> {
    /// The arena's edges.
    edges: &'a [Edge],
    /// The edges, in order of their lowest point.
    near_order: Vec<usize>,
    /// Polygon sides (polygon, start, end), as the inside test walks them.
    sides: Vec<(usize, Vec2, Vec2)>,
    /// The sides, in order of their lowest point.
    side_order: Vec<usize>,
    /// How far from a row an edge is near it (m).
    margin: f64,
    /// The grid's lowest y (m).
    lo_y: f64,
    /// The cell side (m).
    cell: f64,
    /// Rows of the grid.
    rows: usize,
}

impl<'a> RowSweep<'a> {
    fn new(arena: &'a Arena, lo_y: f64, cell: f64, rows: usize, radius: f64) -> Self {
        // Edges that may come within `radius` of a row, swept in order of their lowest point; a
        // margin of a cell keeps rounding from ever leaving out an edge that matters.
        let edges = arena.edges();
        let mut near_order: Vec<usize> = (0..edges.len()).collect();
        near_order.sort_by(|&i, &j| y_range(&edges[i]).0.total_cmp(&y_range(&edges[j]).0));
        let margin = radius + cell;
        // Polygon sides, as the inside test walks them, swept the same way.
        let sides: Vec<(usize, Vec2, Vec2)> = arena
            .polygons()
            .iter()
            .enumerate()
            .flat_map(|(k, poly)| {
                (0..poly.len()).map(move |i| (k, poly[i], poly[(i + 1) % poly.len()]))
            })
            .collect();
        let mut side_order: Vec<usize> = (0..sides.len()).collect();
        side_order.sort_by(|&i, &j| {
            let low = |s: usize| sides[s].1.y.min(sides[s].2.y);
            low(i).total_cmp(&low(j))
        });
        Self {
            edges,
            near_order,
            sides,
            side_order,
            margin,
            lo_y,
            cell,
            rows,
        }
    }

    /// The lowest and highest y of edge `i`.
    fn y_range(&self, i: usize) -> (f64, f64) {
        y_range(&self.edges[i])
    }

    /// Shows `visit` each row in turn; false if it stopped the sweep.
    fn sweep(&self, visit: &mut RowVisit) -> bool {
        let (near_order, sides, side_order) = (&self.near_order, &self.sides, &self.side_order);
        let margin = self.margin;
        let (mut next_near, mut next_side) = (0, 0);
        let mut near: Vec<usize> = Vec::new();
        let mut crossing: Vec<usize> = Vec::new();
        let mut crossings: Vec<(usize, f64)> = Vec::new();
        for r in 0..self.rows {
            let y = self.lo_y + (r as f64 + 0.5) * self.cell;
            while next_near < near_order.len()
                && self.y_range(near_order[next_near]).0 <= y + margin
            {
                near.push(near_order[next_near]);
                next_near += 1;
            }
            near.retain(|&i| self.y_range(i).1 >= y - margin);
            while next_side < side_order.len() && {
                let s = sides[side_order[next_side]];
                s.1.y.min(s.2.y) <= y
            } {
                crossing.push(side_order[next_side]);
                next_side += 1;
            }
            crossing.retain(|&s| sides[s].1.y.max(sides[s].2.y) >= y);
            // Where each side the row crosses meets it, computed as the even-odd test does.
            crossings.clear();
            crossings.extend(crossing.iter().filter_map(|&s| {
                let (k, a, b) = sides[s];
                ((a.y > y) != (b.y > y)).then(|| (k, a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y)))
            }));
            crossings.sort_by_key(|&(k, _)| k);
            if !visit(y, &near, &crossings) {
                return false;
            }
        }
        true
    }
}

/// The lowest and highest y of an edge.
fn y_range(e: &Edge) -> (f64, f64) {
    let (a, b) = (e.start.y, e.start.y + e.dir.y);
    (a.min(b), a.max(b))
}

/// Whether a point at `x` on the row lies inside a polygon: an odd number of its polygon's
/// crossings (grouped by polygon) lie to its right.
fn inside_any(crossings: &[(usize, f64)], x: f64) -> bool {
    crossings
        .chunk_by(|a, b| a.0 == b.0)
        .any(|sides| sides.iter().filter(|&&(_, at)| x < at).count() % 2 == 1)
}

/// Whether `p` is at least `radius` from every edge of `near` (the others are farther).
fn clear(arena: &Arena, near: &[usize], p: Vec2, radius: f64) -> bool {
    let edges = arena.edges();
    near.iter()
        .map(|&i| edges[i].distance_sq(p))
        .fold(f64::INFINITY, f64::min)
        .sqrt()
        >= radius
}

#[cfg(test)]
mod tests {
    use super::*;
    use ares_sim::ArenaPreset;
    use ares_sim::arena::rectangle;

    /// Every cell against every edge: the definition the sweep must match.
    fn brute(arena: &Arena, cell: f64, radius: f64) -> usize {
        let g = exploration_grid(arena, cell, radius).unwrap();
        let mut n = 0;
        for r in 0..g.rows {
            for c in 0..g.columns {
                let p = Vec2::new(
                    g.origin.0 + (c as f64 + 0.5) * cell,
                    g.origin.1 + (r as f64 + 0.5) * cell,
                );
                if arena.polygon_containing(p).is_none() && arena.clearance(p) >= radius {
                    n += 1;
                }
            }
        }
        n.max(1)
    }

    #[test]
    fn the_sweep_finds_the_cells_of_the_definition() {
        let mut polygons = ArenaPreset::ArsimDefault.polygons();
        polygons.push(vec![
            Vec2::new(0.1, 0.1),
            Vec2::new(0.9, 0.3),
            Vec2::new(0.4, 0.35),
            Vec2::new(0.2, 0.9),
        ]);
        polygons.push(rectangle(-1.3, -0.7, -0.2, 0.45));
        let arena = Arena::new(polygons, Vec::new());
        for (cell, radius) in [
            (0.2, 0.05),
            (0.3, 0.1),
            (0.07, 0.0),
            (0.013, 0.02),
            (1.0, 0.5),
        ] {
            let g = exploration_grid(&arena, cell, radius).unwrap();
            assert_eq!(g.reachable, brute(&arena, cell, radius), "cell {cell}");
        }
    }

    #[test]
    fn a_grid_too_costly_to_find_is_refused() {
        // A zigzag whose 4000 edges each cross every row of a grid of 4 million cells.
        let zigzag: Vec<Vec2> = (0..4000)
            .map(|i| Vec2::new(i as f64 * 0.001, if i % 2 == 0 { 0.0 } else { 4.0 }))
            .collect();
        let arena = Arena::new(vec![zigzag], Vec::new());
        assert!(exploration_grid(&arena, 0.002, 0.05).is_none());
        assert!(exploration_grid(&arena, 0.5, 0.05).is_some());
    }
}
