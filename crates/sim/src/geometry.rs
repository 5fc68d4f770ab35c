//! Plane geometry of the arena: points, edges, ray casts and distances.
//!
//! Edges are stored as a start point and a direction vector (end minus start), precomputed once,
//! so that the hot loops of a world step touch only contiguous numbers.

use serde::{Deserialize, Serialize};

/// A point or vector in the plane, in metres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec2 {
    /// x coordinate (m).
    pub x: f64,
    /// y coordinate (m).
    pub y: f64,
}

impl Vec2 {
    /// A vector from its two coordinates.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Self { x, y }
    }

    /// The unit vector at `angle` radians anticlockwise from +x.
    #[inline]
    pub fn from_angle(angle: f64) -> Self {
        let (s, c) = crate::math::sin_cos(angle);
        Self { x: c, y: s }
    }

    /// Scalar product.
    #[inline]
    pub fn dot(self, other: Self) -> f64 {
        self.x * other.x + self.y * other.y
    }

    /// The z component of the cross product.
    #[inline]
    pub fn cross(self, other: Self) -> f64 {
        self.x * other.y - self.y * other.x
    }

    /// Squared length.
    #[inline]
    pub fn norm_sq(self) -> f64 {
        self.dot(self)
    }
}

impl std::ops::Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}

impl std::ops::Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}

impl std::ops::Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}

/// A robot's pose: position and heading.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// x (m).
    pub x: f64,
    /// y (m).
    pub y: f64,
    /// Heading phi (rad), anticlockwise from +x.
    pub heading: f64,
}

/// A robot's body as the other robots' sensors and bodies meet it: a disc.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Disc {
    /// Centre (m).
    pub centre: Vec2,
    /// Radius (m).
    pub radius: f64,
}

impl Disc {
    /// Distance along the ray from `origin` in the unit direction `dir` to the disc's rim, if
    /// the ray meets it ahead; 0 if `origin` lies inside the disc.
    #[inline]
    pub fn cast_ray(&self, origin: Vec2, dir: Vec2) -> Option<f64> {
        let w = origin - self.centre;
        let b = w.dot(dir);
        let c = w.norm_sq() - self.radius * self.radius;
        if c <= 0.0 {
            return Some(0.0);
        }
        if b >= 0.0 {
            return None; // outside and heading away
        }
        let disc = b * b - c;
        (disc >= 0.0).then(|| -b - disc.sqrt())
    }

    /// Whether two discs overlap (touching rims do not).
    #[inline]
    pub fn overlaps(&self, other: &Disc) -> bool {
        let reach = self.radius + other.radius;
        (self.centre - other.centre).norm_sq() < reach * reach
    }
}

/// One straight wall segment of an arena polygon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Edge {
    /// First end point (m).
    pub start: Vec2,
    /// Second end point minus the first (m).
    pub dir: Vec2,
    /// 1 / |dir|^2, precomputed for the closest-point projection.
    pub inv_len_sq: f64,
}

impl Edge {
    /// The edge from `a` to `b`. A zero-length edge is kept (it acts as a point).
    pub fn new(a: Vec2, b: Vec2) -> Self {
        let dir = b - a;
        let len_sq = dir.norm_sq();
        let inv_len_sq = if len_sq > 0.0 { 1.0 / len_sq } else { 0.0 };
        Self {
            start: a,
            dir,
            inv_len_sq,
        }
    }

    /// The second end point.
    #[inline]
    pub fn end(&self) -> Vec2 {
        self.start + self.dir
    }

    /// The point of the edge closest to `p`.
    #[inline]
    pub fn closest_point(&self, p: Vec2) -> Vec2 {
        let t = ((p - self.start).dot(self.dir) * self.inv_len_sq).clamp(0.0, 1.0);
        self.start + self.dir * t
    }

    /// Squared distance from `p` to the nearest point of the edge.
    #[inline]
    pub fn distance_sq(&self, p: Vec2) -> f64 {
        (p - self.closest_point(p)).norm_sq()
    }

    /// Distance along the ray from `origin` in the unit direction `dir` to this edge, if the
    /// ray meets it at a distance >= 0 (end points included).
    #[inline]
    pub fn cast_ray(&self, origin: Vec2, dir: Vec2) -> Option<f64> {
        let w = self.start - origin;
        self.cast_ray_from(w, w.cross(self.dir), dir)
    }

    /// [`Edge::cast_ray`] given what depends only on the edge and the origin, which rays from
    /// one origin share: `w` = start - origin and `tn` = w x (end - start).
    #[inline]
    pub fn cast_ray_from(&self, w: Vec2, tn: f64, dir: Vec2) -> Option<f64> {
        let denom = dir.cross(self.dir);
        if denom == 0.0 {
            return None;
        }
        let sn = w.cross(dir);
        // Most rays miss, and signs tell that without the two divisions: t = tn / denom is
        // negative when tn's sign differs from denom's, and s = sn / denom lies outside [0, 1]
        // when sn's does or |sn| exceeds |denom| by more than rounding could hide. (Flipping
        // signs is exact; only quotients that would underflow to -0 are judged differently.)
        let flip = 1f64.copysign(denom);
        let (tn_s, sn_s, denom_s) = (tn * flip, sn * flip, denom * flip);
        if tn_s < 0.0 || sn_s < 0.0 || sn_s > denom_s * (1.0 + 1e-12) {
            return None;
        }
        let t = tn / denom;
        // s = sn / denom is in [0, 1] whenever 0 <= sn_s <= |denom|: so it is in reals, and
        // rounding, monotonic, cannot carry a quotient past 0 or 1. Only the narrow band
        // above |denom| (and NaN) needs the quotient itself.
        let on_edge = sn_s <= denom_s || (0.0..=1.0).contains(&(sn / denom));
        (t >= 0.0 && on_edge).then_some(t)
    }

    /// Whether the closed segment from `a` to `b` crosses this edge.
    pub fn blocks_segment(&self, a: Vec2, b: Vec2) -> bool {
        let d = b - a;
        let len_sq = d.norm_sq();
        if len_sq == 0.0 {
            return false;
        }
        let denom = d.cross(self.dir);
        if denom == 0.0 {
            return false;
        }
        let w = self.start - a;
        let t = w.cross(self.dir) / denom;
        let s = w.cross(d) / denom;
        (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&s)
    }
}

/// Whether `p` lies inside the closed polygon `vertices` (even-odd rule).
pub fn point_in_polygon(p: Vec2, vertices: &[Vec2]) -> bool {
    let mut inside = false;
    let n = vertices.len();
    for i in 0..n {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        if (a.y > p.y) != (b.y > p.y) {
            let x_cross = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if p.x < x_cross {
                inside = !inside;
            }
        }
    }
    inside
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ray_hits_wall_at_known_distance() {
        let wall = Edge::new(Vec2::new(1.0, -1.0), Vec2::new(1.0, 1.0));
        let d = wall.cast_ray(Vec2::new(0.25, 0.0), Vec2::new(1.0, 0.0));
        assert_eq!(d, Some(0.75));
        assert_eq!(
            wall.cast_ray(Vec2::new(0.25, 0.0), Vec2::new(-1.0, 0.0)),
            None
        );
        let diag = Vec2::from_angle(std::f64::consts::FRAC_PI_4);
        let d = wall.cast_ray(Vec2::new(0.0, 0.0), diag).unwrap();
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn distance_to_edge_uses_end_points_beyond_the_segment() {
        let e = Edge::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0));
        assert_eq!(e.distance_sq(Vec2::new(0.5, 2.0)), 4.0);
        assert_eq!(e.distance_sq(Vec2::new(4.0, 4.0)), 25.0);
    }

    #[test]
    fn point_in_square() {
        let sq = [
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ];
        assert!(point_in_polygon(Vec2::new(0.5, 0.5), &sq));
        assert!(!point_in_polygon(Vec2::new(1.5, 0.5), &sq));
    }
}
