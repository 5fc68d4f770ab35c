//! Ray casting against the edges near the robot, shared by the IR sensors and the laser.

use crate::geometry::{Disc, Edge, Vec2};

/// The distance along the ray from `origin` in unit direction `dir` to the nearest of the
/// `near` edges (those the world found within the sensors' reach), or infinity if it meets none.
#[inline]
pub fn nearest_hit(origin: Vec2, dir: Vec2, near: &[Edge]) -> f64 {
    let mut best = f64::INFINITY;
    for edge in near {
        if let Some(t) = edge.cast_ray(origin, dir)
            && t < best
        {
            best = t;
        }
    }
    best
}

/// [`nearest_hit`] with the other robots' bodies as obstacles too.
#[inline]
pub fn nearest_hit_with_robots(origin: Vec2, dir: Vec2, near: &[Edge], robots: &[Disc]) -> f64 {
    let mut best = nearest_hit(origin, dir, near);
    for disc in robots {
        if let Some(t) = disc.cast_ray(origin, dir)
            && t < best
        {
            best = t;
        }
    }
    best
}

/// Rotates a body-frame vector into the world frame, given the heading's cosine and sine.
#[inline]
pub fn rotate(v: Vec2, cos_h: f64, sin_h: f64) -> Vec2 {
    Vec2::new(v.x * cos_h - v.y * sin_h, v.x * sin_h + v.y * cos_h)
}

/// The angles of `rays` rays spread evenly over `opening` radians about `centre` (eqs. 1.48,
/// 1.49); a single ray points at the centre.
pub fn fan(centre: f64, opening: f64, rays: u32) -> impl Iterator<Item = f64> {
    let step = if rays > 1 {
        opening / f64::from(rays - 1)
    } else {
        0.0
    };
    let first = if rays > 1 { -opening / 2.0 } else { 0.0 };
    (0..rays).map(move |i| centre + first + f64::from(i) * step)
}
