//! The Vargha-Delaney A12 effect size and its conventional magnitudes (Vargha and Delaney
//! 2000): the probability that a value drawn from the first sample exceeds one drawn from the
//! second, ties counting one half. 0.5 means no effect; A12 = U / (n1 n2) for the Mann-Whitney
//! U of the first sample.

use serde::{Deserialize, Serialize};

/// How large an A12 is, the same above and below 0.5.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Magnitude {
    /// Within (0.44, 0.56).
    Negligible,
    /// Within (0.36, 0.64) and not negligible.
    Small,
    /// Within (0.29, 0.71) and not small.
    Medium,
    /// 0.71 or more, or 0.29 or less.
    Large,
}

impl Magnitude {
    /// The magnitude of the effect size `a12`: with d = max(a12, 1 - a12), negligible below
    /// 0.56, small below 0.64, medium below 0.71, large otherwise.
    pub fn of(a12: f64) -> Self {
        let d = a12.max(1.0 - a12);
        if d < 0.56 {
            Magnitude::Negligible
        } else if d < 0.64 {
            Magnitude::Small
        } else if d < 0.71 {
            Magnitude::Medium
        } else {
            Magnitude::Large
        }
    }
}

impl std::fmt::Display for Magnitude {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Magnitude::Negligible => "negligible",
            Magnitude::Small => "small",
            Magnitude::Medium => "medium",
            Magnitude::Large => "large",
        })
    }
}

/// A12 of `x` against `y`: P(X > Y) + 0.5 P(X = Y) over all pairs. None if either sample is
/// empty or holds NaN.
pub fn a12(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.is_empty() || y.is_empty() || x.iter().chain(y).any(|v| v.is_nan()) {
        return None;
    }
    // Twice the count of wins plus the ties, over twice the pairs: exact halves.
    let mut score: u64 = 0;
    for a in x {
        for b in y {
            score += match a.partial_cmp(b) {
                Some(std::cmp::Ordering::Greater) => 2,
                Some(std::cmp::Ordering::Equal) => 1,
                _ => 0,
            };
        }
    }
    Some(score as f64 / (2 * x.len() * y.len()) as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mann_whitney::mann_whitney_u;

    #[test]
    fn a12_by_hand() {
        assert_eq!(a12(&[1.0, 2.0, 3.0], &[4.0, 5.0]), Some(0.0));
        assert_eq!(a12(&[4.0, 5.0], &[1.0, 2.0, 3.0]), Some(1.0));
        // Pairs: (1,1) tie, (1,3) loss, (2,1) win, (2,3) loss: (1 + 0.5) / 4.
        assert_eq!(a12(&[1.0, 2.0], &[1.0, 3.0]), Some(0.375));
        assert_eq!(a12(&[2.0, 2.0], &[2.0]), Some(0.5));
        assert_eq!(a12(&[], &[1.0]), None);
        assert_eq!(a12(&[f64::NAN], &[1.0]), None);
    }

    #[test]
    fn a12_is_u_over_the_pairs() {
        let x = [1.0, 2.0, 2.0, 3.0, 3.0, 3.0, 4.0, 5.0, 9.0, 10.0];
        let y = [2.0, 3.0, 4.0, 4.0, 5.0, 6.0, 6.0, 7.0, 8.0, 8.0, 11.0];
        let u = mann_whitney_u(&x, &y).unwrap().u;
        assert_eq!(a12(&x, &y), Some(u / 110.0));
        assert_eq!(a12(&x, &y), Some(0.3));
    }

    #[test]
    fn magnitudes_are_symmetric() {
        assert_eq!(Magnitude::of(0.5), Magnitude::Negligible);
        assert_eq!(Magnitude::of(0.55), Magnitude::Negligible);
        assert_eq!(Magnitude::of(0.6), Magnitude::Small);
        assert_eq!(Magnitude::of(0.4), Magnitude::Small);
        assert_eq!(Magnitude::of(0.7), Magnitude::Medium);
        assert_eq!(Magnitude::of(0.3), Magnitude::Medium);
        assert_eq!(Magnitude::of(0.71), Magnitude::Large);
        assert_eq!(Magnitude::of(0.0), Magnitude::Large);
        assert_eq!(Magnitude::of(1.0), Magnitude::Large);
    }
}
