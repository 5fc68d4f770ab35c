//! Which sensors may see which edge: each sensor that declares a sight disc (a disc in the body
//! frame holding every point where an edge can change its reading, see
//! [`crate::sensors::SensorKind::sight`]) gets one bit, and the world's survey marks each edge
//! within reach with the bits of the sensors whose disc it meets. A sensor then casts only
//! against its own edges, and one that sees none skips its geometry altogether.
//!
//! The test is the distance from the disc's centre to the edge, in the body frame, with the
//! disc widened by a margin far above rounding: an edge that is left out can only give hits
//! beyond the sensor's range, so no reading changes.

use crate::geometry::{BodyEdge, Disc, Vec2};

/// The bit of the sensors beyond the first 63 that declare a sight: they share it, and it is set
/// for every edge, so they see every edge within reach as if there were no sight discs.
const SHARED: u32 = 63;

/// The sight discs of a robot's sensors, laid out for the survey's loop.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sights {
    centres: Vec<Vec2>,
    radii_sq: Vec<f64>,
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
        if self.centres.len() < SHARED as usize {
            self.centres.push(disc.centre);
            self.radii_sq.push(disc.radius * disc.radius);
            1 << (self.centres.len() - 1)
        } else {
            self.shared = true;
            1 << SHARED
        }
    }

    /// The bits of the sensors that may see `edge`.
    #[inline]
    pub fn mask(&self, edge: &BodyEdge) -> u64 {
        let mut mask = if self.shared { 1 << SHARED } else { 0 };
        for (k, (&c, &r_sq)) in self.centres.iter().zip(&self.radii_sq).enumerate() {
            // The line first (cheap), then the segment.
            let across = edge.normal.dot(c) - edge.offset;
            if across * across <= r_sq && edge.edge.distance_sq(c) <= r_sq {
                mask |= 1 << k;
            }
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
        // segment's does not.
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
