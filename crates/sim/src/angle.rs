//! Heading arithmetic.

use std::f64::consts::PI;

/// Wraps an angle once into [-pi, pi], as ARSim does: 2 pi is subtracted above pi and added
/// below -pi. One step of a robot never turns by more than 2 pi, so once is enough there.
#[inline]
pub fn wrap_once(angle: f64) -> f64 {
    if angle > PI {
        angle - 2.0 * PI
    } else if angle < -PI {
        angle + 2.0 * PI
    } else {
        angle
    }
}

/// Wraps any finite angle into [-pi, pi], however many turns away it is.
pub fn wrap(angle: f64) -> f64 {
    let wrapped = wrap_once(angle);
    if (-PI..=PI).contains(&wrapped) {
        wrapped
    } else {
        let turns = (angle / (2.0 * PI)).round();
        wrap_once(angle - turns * 2.0 * PI)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_once_moves_by_one_turn() {
        assert_eq!(wrap_once(3.2), 3.2 - 2.0 * PI);
        assert_eq!(wrap_once(-3.2), -3.2 + 2.0 * PI);
        assert_eq!(wrap_once(1.0), 1.0);
        assert_eq!(wrap_once(PI), PI);
    }

    #[test]
    fn wrap_handles_many_turns() {
        let a = wrap(1.0 + 20.0 * PI);
        assert!((a - 1.0).abs() < 1e-12, "{a}");
        let b = wrap(-1.0 - 14.0 * PI);
        assert!((b + 1.0).abs() < 1e-12, "{b}");
    }
}
