//! Corrections of p values for the many comparisons one report makes: Holm's step-down
//! correction (Holm 1979), which bounds the chance of any false claim among them (the
//! family-wise error), and Benjamini and Hochberg's step-up correction (1995), which bounds
//! the expected share of false claims (the false discovery rate). Both return adjusted p values
//! to hold against the same threshold as the raw ones, as statsmodels' `multipletests` does.

use serde::{Deserialize, Serialize};

/// How a report corrects its p values.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Correction {
    /// Holm's step-down correction (family-wise error).
    #[default]
    Holm,
    /// Benjamini and Hochberg's step-up correction (false discovery rate).
    BenjaminiHochberg,
}

impl Correction {
    /// The names `--correction` takes.
    pub const NAMES: [&'static str; 2] = ["holm", "bh"];

    /// The correction called `name` (one of [`Correction::NAMES`]).
    pub fn parse(name: &str) -> Option<Self> {
        match name {
            "holm" => Some(Correction::Holm),
            "bh" => Some(Correction::BenjaminiHochberg),
            _ => None,
        }
    }

    /// Its short name, as `--correction` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Correction::Holm => "holm",
            Correction::BenjaminiHochberg => "bh",
        }
    }

    /// The adjusted p values of `p`, in `p`'s order.
    pub fn adjust(self, p: &[f64]) -> Vec<f64> {
        match self {
            Correction::Holm => holm(p),
            Correction::BenjaminiHochberg => benjamini_hochberg(p),
        }
    }
}

/// The indices of `p` from the smallest value to the largest (ties in their given order).
fn ascending(p: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    order
}

/// Holm: the i-th smallest of m p values (from 0) times m - i, made non-decreasing in that
/// order and capped at 1.
pub fn holm(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 0.0;
    for (i, &k) in ascending(p).iter().enumerate() {
        running = running.max(((m - i) as f64 * p[k]).min(1.0));
        adjusted[k] = running;
    }
    adjusted
}

/// Benjamini-Hochberg: the i-th smallest of m p values (from 1) times m / i, made
/// non-increasing from the largest down and capped at 1.
pub fn benjamini_hochberg(p: &[f64]) -> Vec<f64> {
    let m = p.len();
    let mut adjusted = vec![0.0; m];
    let mut running: f64 = 1.0;
    for (i, &k) in ascending(p).iter().enumerate().rev() {
        running = running.min((m as f64 / (i + 1) as f64 * p[k]).min(1.0));
        adjusted[k] = running;
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference values from statsmodels 0.15 (`multipletests(p, method="holm")` and
    /// `method="fdr_bh"`) for the same p values.
    const P: [f64; 6] = [0.01, 0.04, 0.03, 0.005, 0.2, 0.04];
    const HOLM: [f64; 6] = [0.05, 0.12, 0.12, 0.03, 0.2, 0.12];
    const BH: [f64; 6] = [0.03, 0.048, 0.048, 0.03, 0.2, 0.048];

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn holm_and_bh_match_statsmodels() {
        assert!(close(&holm(&P), &HOLM), "{:?}", holm(&P));
        assert!(
            close(&benjamini_hochberg(&P), &BH),
            "{:?}",
            benjamini_hochberg(&P)
        );
    }

    #[test]
    fn one_test_is_left_alone_and_none_gives_none() {
        assert_eq!(holm(&[0.3]), vec![0.3]);
        assert_eq!(benjamini_hochberg(&[0.3]), vec![0.3]);
        assert!(holm(&[]).is_empty());
    }

    #[test]
    fn adjusted_values_are_capped_at_one_and_never_below_the_raw() {
        let p = [0.9, 0.5, 0.6];
        for c in [Correction::Holm, Correction::BenjaminiHochberg] {
            let a = c.adjust(&p);
            assert!(
                a.iter().zip(&p).all(|(a, p)| a >= p && *a <= 1.0),
                "{c:?}: {a:?}"
            );
            assert_eq!(Correction::parse(c.name()), Some(c));
        }
        assert_eq!(holm(&p), vec![1.0, 1.0, 1.0]);
    }
}
