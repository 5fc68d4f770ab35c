//! [`Strategy`]: the constants of CMA-ES for a dimension and a population, with the defaults
//! of Hansen's tutorial "The CMA Evolution Strategy: A Tutorial" (arXiv 1604.00772, Table 1),
//! positive weights only.

/// Weights, learning rates and damping for `n` genes and population `lambda`.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Strategy {
    /// Number of parents, `floor(lambda / 2)`.
    pub mu: usize,
    /// Recombination weights of the `mu` best, decreasing, summing to 1.
    pub weights: Vec<f64>,
    /// Variance-effective selection mass, `1 / sum w_i^2`.
    pub mu_eff: f64,
    /// Learning rate of the step-size path.
    pub c_sigma: f64,
    /// Damping of the step-size update.
    pub d_sigma: f64,
    /// Learning rate of the covariance path.
    pub c_c: f64,
    /// Rank-one learning rate.
    pub c_1: f64,
    /// Rank-mu learning rate.
    pub c_mu: f64,
    /// `E||N(0, I)||`, approximated by `sqrt(n) (1 - 1 / (4n) + 1 / (21 n^2))`.
    pub chi_n: f64,
    /// Generations between two eigendecompositions of the full covariance:
    /// `max(1, floor(1 / (10 n (c_1 + c_mu))))`, which keeps their cost at O(n^2) per
    /// generation (the tutorial's footnote on the complexity).
    pub eigen_interval: u64,
}

/// Multiplier `alpha_cov` of the covariance learning rates.
const ALPHA_COV: f64 = 2.0;

impl Strategy {
    /// The constants for `n` genes and population `lambda` (at least 2). For separable
    /// CMA-ES (Ros and Hansen 2008) `c_1` and `c_mu` are multiplied by `(n + 2) / 3`, with
    /// `c_mu` kept at most `1 - c_1`.
    pub fn new(n: usize, lambda: usize, separable: bool) -> Self {
        let nf = n as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let total: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / total).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();

        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (nf + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = ALPHA_COV / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu_raw = ALPHA_COV * (0.25 + mu_eff + 1.0 / mu_eff - 2.0)
            / ((nf + 2.0).powi(2) + ALPHA_COV * mu_eff / 2.0);
        let factor = if separable { (nf + 2.0) / 3.0 } else { 1.0 };
        let c_1 = (c_1 * factor).min(1.0);
        let c_mu = (c_mu_raw * factor).min(1.0 - c_1);
        let chi_n = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let eigen_interval = (1.0 / (10.0 * nf * (c_1 + c_mu))).floor().max(1.0) as u64;
        Self {
            mu,
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
            eigen_interval,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The constants for n = 10, lambda = 10, against values computed long-hand.
    #[test]
    fn ten_genes_default_population() {
        let s = Strategy::new(10, 10, false);
        assert_eq!(s.mu, 5);
        let raw: Vec<f64> = (1..=5).map(|i| (5.5f64).ln() - (i as f64).ln()).collect();
        let sum: f64 = raw.iter().sum();
        for (w, r) in s.weights.iter().zip(&raw) {
            assert!((w - r / sum).abs() < 1e-15);
        }
        assert!((s.weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((s.mu_eff - 3.167_299_281_41).abs() < 1e-10, "{}", s.mu_eff);
        assert!((s.c_sigma - 5.167_299_281_41 / 18.167_299_281_41).abs() < 1e-9);
        assert_eq!(s.d_sigma, 1.0 + s.c_sigma);
        assert!((s.c_1 - 2.0 / (11.3f64.powi(2) + s.mu_eff)).abs() < 1e-15);
        assert!(s.c_1 + s.c_mu <= 1.0);
        assert!((s.chi_n - 3.084_726_565_17).abs() < 1e-10, "{}", s.chi_n);
        assert_eq!(s.eigen_interval, 1);
        let sep = Strategy::new(10, 10, true);
        assert!((sep.c_1 - s.c_1 * 4.0).abs() < 1e-15);
        assert!((sep.c_mu - s.c_mu * 4.0).abs() < 1e-15);
    }

    #[test]
    fn learning_rates_stay_valid_for_extreme_sizes() {
        for (n, lambda) in [(1, 2), (1, 4), (2, 10_000), (100, 4), (1000, 100_000)] {
            for separable in [false, true] {
                let s = Strategy::new(n, lambda, separable);
                assert!(s.mu >= 1);
                for v in [s.c_sigma, s.c_c, s.c_1, s.c_mu] {
                    assert!((0.0..=1.0).contains(&v), "{n} {lambda} {separable} {s:?}");
                }
                assert!(s.c_1 + s.c_mu <= 1.0 + 1e-15, "{s:?}");
                assert!(s.d_sigma >= 1.0 && s.chi_n > 0.0, "{s:?}");
            }
        }
    }
}
