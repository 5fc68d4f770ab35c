//! Quantiles, the median and the interquartile range of a sample, computed as numpy's
//! `numpy.quantile(values, q)` does by default (method "linear").

use serde::{Deserialize, Serialize};

/// The `q`-quantile (0 <= q <= 1) of `values` by linear interpolation between the order
/// statistics (numpy's default): with the values sorted, h = (n - 1) q and the result lies
/// between the values at floor(h) and floor(h) + 1. None for an empty sample or one holding
/// NaN.
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() || values.iter().any(|v| v.is_nan()) || !(0.0..=1.0).contains(&q) {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let h = (sorted.len() - 1) as f64 * q;
    let below = h.floor();
    let i = below as usize;
    let (a, b) = (sorted[i], sorted[(i + 1).min(sorted.len() - 1)]);
    let t = h - below;
    // numpy's _lerp: from the nearer end, so that t = 1 gives b exactly.
    let diff = b - a;
    Some(if t >= 0.5 {
        b - diff * (1.0 - t)
    } else {
        a + diff * t
    })
}

/// The median and the quartiles of a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// The median (the 0.5-quantile).
    pub median: f64,
    /// The first quartile (the 0.25-quantile).
    pub q1: f64,
    /// The third quartile (the 0.75-quantile).
    pub q3: f64,
}

impl Spread {
    /// The spread of `values` (see [`quantile`]); None for an empty sample or one holding NaN.
    pub fn of(values: &[f64]) -> Option<Self> {
        Some(Self {
            median: quantile(values, 0.5)?,
            q1: quantile(values, 0.25)?,
            q3: quantile(values, 0.75)?,
        })
    }

    /// The interquartile range, q3 - q1.
    pub fn iqr(&self) -> f64 {
        self.q3 - self.q1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        // numpy.quantile([3, 1, 4, 1, 5], [0.25, 0.5, 0.75]) == [1, 3, 4]
        let s = Spread::of(&[3.0, 1.0, 4.0, 1.0, 5.0]).unwrap();
        assert_eq!((s.q1, s.median, s.q3), (1.0, 3.0, 4.0));
        // numpy.quantile([1, 2, 3, 4], [0.25, 0.5, 0.75]) == [1.75, 2.5, 3.25]
        let s = Spread::of(&[4.0, 2.0, 1.0, 3.0]).unwrap();
        assert_eq!((s.q1, s.median, s.q3), (1.75, 2.5, 3.25));
        assert_eq!(s.iqr(), 1.5);
        assert_eq!(quantile(&[7.0], 0.25), Some(7.0));
        assert_eq!(quantile(&[1.0, 2.0], 1.0), Some(2.0));
        assert_eq!(quantile(&[1.0, 2.0], 0.0), Some(1.0));
    }

    #[test]
    fn empty_or_nan_samples_have_no_quantile() {
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(quantile(&[1.0, f64::NAN], 0.5), None);
        assert_eq!(quantile(&[1.0], 1.5), None);
    }
}
