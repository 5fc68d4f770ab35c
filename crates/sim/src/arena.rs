//! The arena: closed polygons (chapter section 1.5.2) and optional light sources.

use crate::edge_grid::EdgeGrid;
use crate::geometry::{Edge, Vec2, point_in_polygon};
use serde::{Deserialize, Serialize};
use std::sync::{Arc, Mutex, OnceLock};

/// A point light (or IR beacon) seen by the light sensors, eq. 1.1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// x position (m).
    pub x: f64,
    /// y position (m).
    pub y: f64,
    /// Intensity V0 of eq. 1.1 (reading units times m^2); default 1.
    #[serde(default = "one")]
    pub intensity: f64,
}

fn one() -> f64 {
    1.0
}

/// The named arenas that ship with ares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ArenaPreset {
    /// ARSim's TestRunRobot arena: four walls around [-1.8, 1.8]^2 and two square obstacles.
    ArsimDefault,
    /// A 1 m x 1 m e-puck arena (corner at the origin), walled by four 0.1 m thick boxes, with
    /// two boxes inside.
    Epuck,
    /// Lehman and Stanley's (2011) deceptive "hard maze", at 1 maze unit = 0.025 m (ARSim's
    /// body radius, 0.2 m, is the paper's agent radius of 8 units) with y flipped to grow
    /// upwards: the boundary spans 0.125 to 5.0 m on both axes. Each wall segment is a box
    /// 0.02 m thick centred on it, 0.01 m longer at each end so that walls meeting at a point
    /// close. The start is (0.9, 0.525) heading 0, the goal (0.775, 4.625).
    DeceptiveMaze,
}

/// The deceptive maze's walls as segments x1 y1 x2 y2 in the paper's units, y down (the
/// first four are the boundary), as published with the public reimplementations.
const MAZE_WALLS: [[f64; 4]; 11] = [
    [5.0, 5.0, 5.0, 200.0],
    [5.0, 200.0, 200.0, 200.0],
    [200.0, 200.0, 200.0, 5.0],
    [200.0, 5.0, 5.0, 5.0],
    [5.0, 49.0, 57.0, 53.0],
    [56.0, 54.0, 56.0, 157.0],
    [57.0, 106.0, 158.0, 162.0],
    [77.0, 200.0, 108.0, 164.0],
    [5.0, 80.0, 33.0, 121.0],
    [200.0, 146.0, 87.0, 91.0],
    [56.0, 55.0, 133.0, 30.0],
];

/// A maze point in metres from the paper's units (y down).
pub fn maze_point(x: f64, y: f64) -> Vec2 {
    Vec2::new(0.025 * x, 0.025 * (205.0 - y))
}

/// The box around the segment from `a` to `b`: `half` either side, `extra` beyond each end.
fn segment_box(a: Vec2, b: Vec2, half: f64, extra: f64) -> Vec<Vec2> {
    let d = b - a;
    let u = d * (1.0 / d.norm_sq().sqrt());
    let n = Vec2::new(-u.y, u.x) * half;
    let (a, b) = (a - u * extra, b + u * extra);
    vec![a + n, b + n, b - n, a - n]
}

impl ArenaPreset {
    /// The preset's polygons, each a list of vertices (the last joins the first).
    pub fn polygons(self) -> Vec<Vec<Vec2>> {
        let p = |pts: &[(f64, f64)]| pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        match self {
            ArenaPreset::ArsimDefault => vec![
                p(&[(-0.9, 0.9), (-0.9, 0.7), (-0.7, 0.7), (-0.7, 0.9)]),
                p(&[(-2.0, -2.0), (-1.8, -2.0), (-1.8, 2.0), (-2.0, 2.0)]),
                p(&[(-1.8, -2.0), (1.8, -2.0), (1.8, -1.8), (-1.8, -1.8)]),
                p(&[(2.0, -2.0), (1.8, -2.0), (1.8, 2.0), (2.0, 2.0)]),
                p(&[(-1.8, 2.0), (1.8, 2.0), (1.8, 1.8), (-1.8, 1.8)]),
                p(&[(0.9, -0.9), (0.9, -0.7), (0.7, -0.7), (0.7, -0.9)]),
            ],
            ArenaPreset::Epuck => vec![
                rectangle(-0.1, -0.1, 0.0, 1.1),
                rectangle(1.0, -0.1, 1.1, 1.1),
                rectangle(0.0, -0.1, 1.0, 0.0),
                rectangle(0.0, 1.0, 1.0, 1.1),
                rectangle(0.2, 0.6, 0.4, 0.7),
                rectangle(0.65, 0.225, 0.75, 0.475),
            ],
            ArenaPreset::DeceptiveMaze => MAZE_WALLS
                .iter()
                .map(|&[x1, y1, x2, y2]| {
                    segment_box(maze_point(x1, y1), maze_point(x2, y2), 0.01, 0.01)
                })
                .collect(),
        }
    }
}

/// The axis-aligned rectangle [x0, x1] x [y0, y1] as a polygon.
pub fn rectangle(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
    vec![
        Vec2::new(x0, y0),
        Vec2::new(x1, y0),
        Vec2::new(x1, y1),
        Vec2::new(x0, y1),
    ]
}

/// A checked arena: its polygons, all their edges as one flat array, its lights, and the grids
/// over its edges that worlds look them up in (built on first use, shared by clones).
#[derive(Clone, Debug)]
pub struct Arena {
    polygons: Vec<Vec<Vec2>>,
    edges: Vec<Edge>,
    lights: Vec<Light>,
    grids: Arc<GridCache>,
}

impl PartialEq for Arena {
    /// Arenas are equal when their polygons and lights are: the grids follow from the edges.
    fn eq(&self, other: &Self) -> bool {
        self.polygons == other.polygons && self.edges == other.edges && self.lights == other.lights
    }
}

/// The grids built so far over one arena's edges: one per reach, and the touch grid.
#[derive(Debug, Default)]
struct GridCache {
    near: Mutex<Vec<(u64, Arc<EdgeGrid>)>>,
    touch: OnceLock<EdgeGrid>,
}

impl Arena {
    /// An arena from closed polygons (each of at least 3 vertices; the closing edge is implied)
    /// and lights. Callers validate the input; see [`crate::scenario`].
    pub fn new(polygons: Vec<Vec<Vec2>>, lights: Vec<Light>) -> Self {
        let edges = polygons
            .iter()
            .flat_map(|poly| {
                (0..poly.len()).map(move |i| Edge::new(poly[i], poly[(i + 1) % poly.len()]))
            })
            .collect();
        Self {
            polygons,
            edges,
            lights,
            grids: Arc::default(),
        }
    }

    /// The grid listing, around any point, the edges within `reach` of it: built once per arena
    /// and reach, then shared by every world (and every thread) that asks for it.
    pub fn near_grid(&self, reach: f64) -> Arc<EdgeGrid> {
        let mut cache = self
            .grids
            .near
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Some((_, grid)) = cache.iter().find(|(r, _)| *r == reach.to_bits()) {
            return Arc::clone(grid);
        }
        let grid = Arc::new(EdgeGrid::new(&self.edges, reach));
        cache.push((reach.to_bits(), Arc::clone(&grid)));
        grid
    }

    /// The grid listing the edges that touch each cell, for walks along segments (light
    /// occlusion). Built on first use.
    pub fn touch_grid(&self) -> &EdgeGrid {
        self.grids
            .touch
            .get_or_init(|| EdgeGrid::new(&self.edges, 0.0))
    }

    /// A preset arena without lights.
    pub fn preset(preset: ArenaPreset) -> Self {
        Self::new(preset.polygons(), Vec::new())
    }

    /// The polygons, as given.
    pub fn polygons(&self) -> &[Vec<Vec2>] {
        &self.polygons
    }

    /// Every edge of every polygon, closing edges included, polygon by polygon.
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The light sources.
    pub fn lights(&self) -> &[Light] {
        &self.lights
    }

    /// The distance from `p` to the nearest edge (infinite in an arena without edges).
    pub fn clearance(&self, p: Vec2) -> f64 {
        self.edges
            .iter()
            .map(|e| e.distance_sq(p))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }

    /// The index of a polygon that contains `p`, if any.
    pub fn polygon_containing(&self, p: Vec2) -> Option<usize> {
        self.polygons
            .iter()
            .position(|poly| point_in_polygon(p, poly))
    }

    /// The bounding box (min, max) of all polygons and lights, or None if the arena is empty.
    pub fn bounds(&self) -> Option<(Vec2, Vec2)> {
        let points = self
            .polygons
            .iter()
            .flatten()
            .copied()
            .chain(self.lights.iter().map(|l| Vec2::new(l.x, l.y)));
        points.fold(None, |acc, p| {
            let (lo, hi) = acc.unwrap_or((p, p));
            Some((
                Vec2::new(lo.x.min(p.x), lo.y.min(p.y)),
                Vec2::new(hi.x.max(p.x), hi.y.max(p.y)),
            ))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arsim_default_has_six_squares_of_four_edges() {
        let arena = Arena::preset(ArenaPreset::ArsimDefault);
        assert_eq!(arena.polygons().len(), 6);
        assert_eq!(arena.edges().len(), 24);
        // The start pose of TestRunRobot is 0.2 m from nothing: its clearance is large.
        let c = arena.clearance(Vec2::new(-0.2, 0.0));
        assert!(
            (c - (0.5f64.powi(2) + 0.7f64.powi(2)).sqrt()).abs() < 1e-12,
            "{c}"
        );
        assert_eq!(arena.polygon_containing(Vec2::new(-0.8, 0.8)), Some(0));
        assert_eq!(arena.polygon_containing(Vec2::new(0.0, 0.0)), None);
    }

    #[test]
    fn epuck_interior_is_free() {
        let arena = Arena::preset(ArenaPreset::Epuck);
        assert_eq!(arena.edges().len(), 24);
        assert_eq!(arena.polygon_containing(Vec2::new(0.5, 0.5)), None);
        assert_eq!(arena.polygon_containing(Vec2::new(0.3, 0.65)), Some(4));
        assert!((arena.clearance(Vec2::new(0.1, 0.1)) - 0.1).abs() < 1e-12);
    }
}
