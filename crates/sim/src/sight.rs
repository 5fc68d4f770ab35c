//! Which sensors may see which edge: each sensor that declares a sight disc (a disc in the body
//! frame holding every point where an edge can change its reading, see
//! [`crate::sensors::SensorKind::sight`]) gets one bit, and the world's survey marks each listed
//! edge with the bits of the sensors whose disc (widened by the survey's skin) it meets. A
//! sensor then casts only against its own edges, and one that sees none skips its geometry
//! altogether.
//!
//! The test, in the body frame, is whether the disc meets the edge's line and its shadow on
//! that line overlaps the edge: a superset of the discs the edge meets, and each disc is
//! widened by a margin far above rounding. An edge that is left out can only give hits beyond
//! the sensor's range, so no reading changes.

use crate::geometry::{Disc, Edge, Vec2};

/// An edge as the sight test needs it: its line in the robot's body frame (centre at the
/// origin, heading along +x) in normal form, and its extent along the line.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyEdge {
    /// Unit normal of the line: the line is the points p with `normal . p = offset`.
    pub normal: Vec2,
    /// See `normal`.
    pub offset: f64,
    /// Unit vector along the edge: the edge's points p have `from <= tangent . p <= to`.
    pub tangent: Vec2,
    /// See `tangent`.
    pub from: f64,
    /// See `tangent`.
    pub to: f64,
}

impl BodyEdge {
    /// `edge` (world frame) seen from a robot at `centre` whose heading has cosine `cos_h` and
    /// sine `sin_h`. A zero-length edge gets a zero normal and tangent, which every disc passes.
    #[inline]
    pub fn new(edge: &Edge, centre: Vec2, cos_h: f64, sin_h: f64) -> Self {
        let to_body = |v: Vec2| Vec2::new(v.x * cos_h + v.y * sin_h, v.y * cos_h - v.x * sin_h);
        let start = to_body(edge.start - centre);
        let dir = to_body(edge.dir);
        let inv_len = edge.inv_len_sq.sqrt();
        let tangent = dir * inv_len;
        let normal = Vec2::new(-tangent.y, tangent.x);
        let from = tangent.dot(start);
        Self {
            normal,
            offset: normal.dot(start),
            tangent,
            from,
            to: from + tangent.dot(dir),
        }
    }
}

/// The bit of the sensors beyond the first 63 that declare a sight: they share it, and it is set
/// for every edge, so they see every edge within reach as if there were no sight discs.
const SHARED: u32 = 63;

/// The sight discs of a robot's sensors, laid out for the survey's loop.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sights {
    /// The discs' centres and radii, side by side for the survey's loop.
    xs: Vec<f64>,
    ys: Vec<f64>,
    radii: Vec<f64>,
    /// Whether more sensors declared a sight than have bits of their own.
    shared: bool,
}

impl Sights {
    /// Gives the next sensor, with sight disc `disc` (body frame; None if it declares none),
    /// its bit; returns the bit (0 for a sensor without one, which sees every edge).
    pub fn add(&mut self, disc: Option<Disc>) -> u64 {
        let Some(disc) = disc else {
            return 0;
        };
        if self.xs.len() < SHARED as usize {
            self.xs.push(disc.centre.x);
            self.ys.push(disc.centre.y);
            self.radii.push(disc.radius);
            1 << (self.xs.len() - 1)
        } else {
            self.shared = true;
            1 << SHARED
        }
    }

    /// Whether no sensor has a bit.
    pub fn is_empty(&self) -> bool {
        self.xs.is_empty() && !self.shared
    }

    /// The bits of the sensors that may see `edge`.
    #[inline]
    pub fn mask(&self, edge: &BodyEdge) -> u64 {
        let (n, t) = (edge.normal, edge.tangent);
        let mut mask = if self.shared { 1 << SHARED } else { 0 };
        // No branches, so that the discs are tested side by side.
        for (k, ((&x, &y), &r)) in self.xs.iter().zip(&self.ys).zip(&self.radii).enumerate() {
            let across = n.x * x + n.y * y - edge.offset;
            let along = t.x * x + t.y * y;
            let meets =
                (across * across <= r * r) & (along >= edge.from - r) & (along <= edge.to + r);
            mask |= u64::from(meets) << k;
        }
        mask
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Edge;

    #[test]
    fn an_edge_is_marked_for_the_discs_it_meets() {
        let mut sights = Sights::default();
        let ahead = sights.add(Some(Disc {
            centre: Vec2::new(0.1, 0.0),
            radius: 0.05,
        }));
        let behind = sights.add(Some(Disc {
            centre: Vec2::new(-0.1, 0.0),
            radius: 0.05,
        }));
        assert_eq!(sights.add(None), 0);
        assert_eq!((ahead, behind), (1, 2));
        // A wall across x = 0.14 (robot at the origin facing +x): only the front disc meets it.
        let wall = Edge::new(Vec2::new(0.14, -1.0), Vec2::new(0.14, 1.0));
        let seen = |e: &Edge| sights.mask(&BodyEdge::new(e, Vec2::new(0.0, 0.0), 1.0, 0.0));
        assert_eq!(seen(&wall), ahead);
        // A short edge on the disc's line but beyond its end: the line test passes, the
        // shadow's does not.
        let short = Edge::new(Vec2::new(0.14, 0.2), Vec2::new(0.14, 0.3));
        assert_eq!(seen(&short), 0);
        // Turned by pi, the robot has the wall behind it.
        let turned = sights.mask(&BodyEdge::new(&wall, Vec2::new(0.0, 0.0), -1.0, 0.0));
        assert_eq!(turned, behind);
    }

    #[test]
    fn sensors_beyond_63_share_a_bit_that_sees_everything() {
        let mut sights = Sights::default();
        let far = Disc {
            centre: Vec2::new(100.0, 0.0),
            radius: 0.01,
        };
        let bits: Vec<u64> = (0..65).map(|_| sights.add(Some(far))).collect();
        assert_eq!(bits[62], 1 << 62);
        assert_eq!(bits[63], 1 << 63);
        assert_eq!(bits[64], 1 << 63);
        let wall = Edge::new(Vec2::new(0.14, -1.0), Vec2::new(0.14, 1.0));
        let mask = sights.mask(&BodyEdge::new(&wall, Vec2::new(0.0, 0.0), 1.0, 0.0));
        assert_eq!(mask, 1 << 63);
    }
}
