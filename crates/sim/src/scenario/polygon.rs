//! The geometry of an arena polygon as written: finite, bounded coordinates, at least three
//! distinct vertices, an area, and no edge crossing or touching another (a simple polygon), so
//! that inside, outside and the distance to a wall mean what they say.

use super::check::Problem;
use super::quote::number;

/// The largest |x| or |y| of a vertex, a light or a start (m): far beyond any arena, and small
/// enough that every distance, area and picture range computed from them is finite.
pub const MAX_COORDINATE: f64 = 1e6;

/// The most vertices of one polygon: its simplicity check compares edge pairs.
pub const MAX_POLYGON_VERTICES: usize = 10_000;

/// The most vertices of all polygons of an arena together: every sensor ray and every
/// exploration cell is tested against the edges.
pub const MAX_ARENA_VERTICES: usize = 100_000;

/// The least area of a polygon (m^2); smaller ones are lines or points, not obstacles.
const MIN_AREA: f64 = 1e-9;

fn problem(key: &str, message: String) -> Problem {
    Problem {
        key: key.to_string(),
        message,
        fallback: None,
    }
}

/// Checks one coordinate (m) written at `key`.
pub fn check_coordinate(key: &str, v: f64) -> Result<(), Problem> {
    if v.is_finite() && v.abs() <= MAX_COORDINATE {
        Ok(())
    } else {
        Err(problem(
            key,
            format!(
                "{} is out of range: allowed are finite numbers from -{m:e} to {m:e} (m)",
                number(v),
                m = MAX_COORDINATE
            ),
        ))
    }
}

/// Checks the polygons of an arena: each one alone, and their vertex count together.
pub fn check_polygons(polygons: &[Vec<[f64; 2]>]) -> Result<(), Problem> {
    let mut total = 0usize;
    for (i, poly) in polygons.iter().enumerate() {
        check_polygon(&format!("arena.polygons[{i}]"), poly)?;
        total += poly.len();
        if total > MAX_ARENA_VERTICES {
            return Err(problem(
                &format!("arena.polygons[{i}]"),
                format!(
                    "the polygons have more than {MAX_ARENA_VERTICES} vertices together: \
                     allowed are at most {MAX_ARENA_VERTICES}"
                ),
            ));
        }
    }
    Ok(())
}

/// Each vertex of the polygon `key`: finite, and a coordinate within bounds.
fn check_vertices(key: &str, poly: &[[f64; 2]]) -> Result<(), Problem> {
    for (j, p) in poly.iter().enumerate() {
        let key = format!("{key}[{j}]");
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(problem(
                &key,
                format!(
                    "[{}, {}] is not allowed: give a finite number for x and y",
                    number(p[0]),
                    number(p[1])
                ),
            ));
        }
        check_coordinate(&key, p[0])?;
        check_coordinate(&key, p[1])?;
    }
    Ok(())
}

/// No two consecutive vertices of the polygon `key` the same, and at least 3 distinct.
fn check_distinct(key: &str, poly: &[[f64; 2]]) -> Result<(), Problem> {
    let n = poly.len();
    if let Some(j) = (0..n).find(|&j| poly[j] == poly[(j + 1) % n]) {
        return Err(problem(
            key,
            format!(
                "vertices {j} and {} are the same point: give each vertex once (the last joins the first by itself)",
                (j + 1) % n
            ),
        ));
    }
    let mut distinct: Vec<(u64, u64)> = poly
        .iter()
        .map(|p| (p[0].to_bits(), p[1].to_bits()))
        .collect();
    distinct.sort_unstable();
    distinct.dedup();
    if distinct.len() < 3 {
        return Err(problem(
            key,
            format!(
                "a polygon of {} distinct point(s) is not allowed: give at least 3 distinct vertices",
                distinct.len()
            ),
        ));
    }
    Ok(())
}

/// Checks the polygon written at `key`.
pub fn check_polygon(key: &str, poly: &[[f64; 2]]) -> Result<(), Problem> {
    if poly.len() < 3 {
        return Err(problem(
            key,
            format!(
                "a polygon of {} point(s) is not allowed: give at least 3 [x, y] vertices",
                poly.len()
            ),
        ));
    }
    check_vertices(key, poly)?;
    if poly.len() > MAX_POLYGON_VERTICES {
        return Err(problem(
            key,
            format!(
                "a polygon of {} vertices is not allowed: give at most {MAX_POLYGON_VERTICES}",
                poly.len()
            ),
        ));
    }
    check_distinct(key, poly)?;
    let n = poly.len();
    let area = area(poly);
    let (lo, hi) = bounds(poly);
    let diagonal_sq = (hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2);
    let flat = area < MIN_AREA.max(1e-12 * diagonal_sq);
    let on_a_line = poly
        .iter()
        .all(|&p| orient(poly[0], poly[1], p).abs() <= 1e-12 * diagonal_sq);
    if let Some((a, b)) = crossing(poly).filter(|_| !(flat && on_a_line)) {
        return Err(problem(
            key,
            format!(
                "edges {a}-{} and {b}-{} cross or touch: a polygon must be simple (its edges meet only where one ends and the next begins)",
                (a + 1) % n,
                (b + 1) % n
            ),
        ));
    }
    if flat {
        return Err(problem(
            key,
            format!(
                "a polygon of area {} m^2 is not allowed: give a polygon that encloses an area",
                number(area)
            ),
        ));
    }
    Ok(())
}

/// The absolute area enclosed (shoelace formula).
fn area(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let twice: f64 = (0..n)
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum();
    (twice / 2.0).abs()
}

fn bounds(poly: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    poly.iter().fold((poly[0], poly[0]), |(lo, hi), p| {
        (
            [lo[0].min(p[0]), lo[1].min(p[1])],
            [hi[0].max(p[0]), hi[1].max(p[1])],
        )
    })
}

/// (b - a) x (c - a): > 0 if a, b, c turn left, 0 if they lie on a line.
fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Whether `p`, on the line through `a` and `b`, lies within their box.
fn within_box(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> bool {
    p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Whether the closed segments ab and cd share a point.
fn segments_meet(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    (d1 == 0.0 && within_box(c, d, a))
        || (d2 == 0.0 && within_box(c, d, b))
        || (d3 == 0.0 && within_box(a, b, c))
        || (d4 == 0.0 && within_box(a, b, d))
}

/// The first pair of edges (by their first vertex) that cross or touch other than where one
/// ends and the next begins, if any. Edges are swept in order of their left end, so only pairs
/// whose x ranges overlap are compared.
fn crossing(poly: &[[f64; 2]]) -> Option<(usize, usize)> {
    let n = poly.len();
    let edge = |i: usize| (poly[i], poly[(i + 1) % n]);
    // An edge that folds back onto the previous one overlaps it beyond their shared vertex.
    for i in 0..n {
        let (a, b) = edge(i);
        let c = poly[(i + 2) % n];
        let back = (a[0] - b[0]) * (c[0] - b[0]) + (a[1] - b[1]) * (c[1] - b[1]);
        if orient(a, b, c) == 0.0 && back > 0.0 {
            return Some((i, (i + 1) % n));
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    let left = |i: usize| poly[i][0].min(poly[(i + 1) % n][0]);
    let right = |i: usize| poly[i][0].max(poly[(i + 1) % n][0]);
    order.sort_by(|&i, &j| left(i).total_cmp(&left(j)));
    let mut found: Option<(usize, usize)> = None;
    for (k, &i) in order.iter().enumerate() {
        let (a, b) = edge(i);
        let (ylo, yhi) = (a[1].min(b[1]), a[1].max(b[1]));
        for &j in &order[k + 1..] {
            if left(j) > right(i) {
                break;
            }
            let adjacent = (i + 1) % n == j || (j + 1) % n == i;
            if adjacent {
                continue;
            }
            let (c, d) = edge(j);
            if c[1].max(d[1]) < ylo || c[1].min(d[1]) > yhi {
                continue;
            }
            if segments_meet(a, b, c, d) {
                let pair = (i.min(j), i.max(j));
                if found.is_none_or(|f| pair < f) {
                    found = Some(pair);
                }
            }
        }
    }
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(poly: &[[f64; 2]]) -> bool {
        check_polygon("p", poly).is_ok()
    }

    #[test]
    fn simple_polygons_pass() {
        assert!(ok(&[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]));
        assert!(ok(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]));
        // A concave L.
        assert!(ok(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [0.0, 2.0]
        ]));
    }

    #[test]
    fn bad_polygons_are_refused() {
        // A bow tie.
        assert!(!ok(&[[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]]));
        // Collinear: no area.
        assert!(!ok(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]));
        // One point three times.
        assert!(!ok(&[[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]]));
        // Two distinct points.
        assert!(!ok(&[[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [1.0, 0.0]]));
        // A vertex touching a non-adjacent edge.
        assert!(!ok(&[
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [1.0, 0.0],
            [0.0, 2.0]
        ]));
        // Huge coordinates.
        assert!(!ok(&[[-1.7e308, 0.0], [1.7e308, 0.0], [0.0, 1.7e308]]));
    }
}
