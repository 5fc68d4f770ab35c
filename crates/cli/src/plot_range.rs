//! Axis ranges that plotters can draw: finite, of a width it can place key points on, whatever
//! the numbers (a fitness of 1e300, an arena point at 1.7e308 would give an infinite range, on
//! which plotters' key points never end).

use std::ops::Range;

/// The largest |value| an axis reaches; values beyond are drawn at its edge.
pub const MAX_AXIS: f64 = 1e12;

/// The range from `lo` to `hi` widened by `pad` of its width (at least `min_pad`, and enough
/// to stay apart at their magnitude), within [-[`MAX_AXIS`], [`MAX_AXIS`]]; 0..1 when there is
/// no finite value to show.
pub fn axis(lo: f64, hi: f64, pad: f64, min_pad: f64) -> Range<f64> {
    let clamp = |v: f64| v.clamp(-MAX_AXIS, MAX_AXIS);
    if !(lo.is_finite() || hi.is_finite()) || lo.is_nan() || hi.is_nan() || lo > hi {
        return 0.0..1.0;
    }
    let (lo, hi) = (clamp(lo), clamp(hi));
    let scale = lo.abs().max(hi.abs());
    let pad = ((hi - lo) * pad).max(min_pad).max(scale * 1e-9);
    (lo - pad)..(hi + pad)
}

/// `v` within the axis limits, for points drawn on an [`axis`] range.
pub fn bounded(v: f64) -> f64 {
    if v.is_nan() {
        0.0
    } else {
        v.clamp(-MAX_AXIS, MAX_AXIS)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_is_finite_and_wide() {
        for (lo, hi) in [
            (-1.7e308, 1.7e308),
            (f64::NEG_INFINITY, f64::INFINITY),
            (f64::NAN, 1.0),
            (1e300, 1e300),
            (0.0, 0.0),
            (2.0, 1.0),
        ] {
            let r = axis(lo, hi, 0.05, 1e-3);
            assert!(
                r.start.is_finite() && r.end.is_finite() && r.start < r.end,
                "{r:?}"
            );
        }
        assert_eq!(axis(0.0, 1.0, 0.0, 0.5), -0.5..1.5);
    }
}
