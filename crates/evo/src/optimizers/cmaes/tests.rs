//! Unit tests of [`CmaEs`]: the first updates against the tutorial's formulas written out
//! long-hand, bounds, determinism, restarts and robustness.

use super::*;

/// Runs ask/evaluate/tell, maximising `fitness`, for `generations` generations from `state`
/// starting at generation `first`; returns the state and the best fitness seen.
fn run(
    cmaes: &CmaEs,
    fitness: impl Fn(&[f64]) -> f64,
    mut state: CmaesState,
    first: u64,
    generations: u64,
    mut on_ask: impl FnMut(&CmaesState, &[Vec<f64>]),
) -> (CmaesState, f64) {
    let mut best = f64::MIN;
    for g in first..first + generations {
        let genomes = cmaes.ask(&state, g);
        on_ask(&state, &genomes);
        let f: Vec<f64> = genomes.iter().map(|x| fitness(x)).collect();
        best = f.iter().copied().fold(best, f64::max);
        state = cmaes.tell(state, g, &genomes, &f);
    }
    (state, best)
}

fn neg_sphere(x: &[f64]) -> f64 {
    -x.iter().map(|x| x * x).sum::<f64>()
}

/// A function to maximise.
type Objective = fn(&[f64]) -> f64;

fn corner(x: &[f64]) -> f64 {
    x[0] + x[1] - x[2]
}

fn neg_rastrigin(x: &[f64]) -> f64 {
    -(10.0 * x.len() as f64
        + x.iter()
            .map(|x| x * x - 10.0 * (2.0 * std::f64::consts::PI * x).cos())
            .sum::<f64>())
}

/// One generation of CMA-ES for n = 2 and lambda = 6, computed long-hand from the tutorial's
/// formulas out of the asked genomes alone; `c_inv_sqrt` is `C^(-1/2)` of the old `C`.
struct HandUpdate {
    mean: [f64; 2],
    sigma: f64,
    path_sigma: [f64; 2],
    path_c: [f64; 2],
    covariance: [[f64; 2]; 2],
}

/// `M^(-1/2)` of a symmetric positive definite 2 x 2 matrix: `sqrt(M) = (M + s I) / t` with
/// `s = sqrt(det M)` and `t = sqrt(tr M + 2 s)`, inverted by the 2 x 2 formula.
fn inverse_sqrt(m: [[f64; 2]; 2]) -> [[f64; 2]; 2] {
    let s = (m[0][0] * m[1][1] - m[0][1] * m[1][0]).sqrt();
    let t = (m[0][0] + m[1][1] + 2.0 * s).sqrt();
    let r = [
        [(m[0][0] + s) / t, m[0][1] / t],
        [m[1][0] / t, (m[1][1] + s) / t],
    ];
    let det = r[0][0] * r[1][1] - r[0][1] * r[1][0];
    [
        [r[1][1] / det, -r[0][1] / det],
        [-r[1][0] / det, r[0][0] / det],
    ]
}

#[allow(clippy::too_many_arguments)]
fn hand_update(
    genomes: &[Vec<f64>],
    fitness: &[f64],
    lo: f64,
    width: f64,
    old: &HandUpdate,
    g: u64,
) -> HandUpdate {
    let n = 2.0_f64;
    // Weights for lambda = 6, mu = 3: w'_i = ln(3.5) - ln(i), normalised to sum 1.
    let w1 = 3.5f64.ln();
    let w2 = 3.5f64.ln() - 2f64.ln();
    let w3 = 3.5f64.ln() - 3f64.ln();
    let sum = w1 + w2 + w3;
    let w = [w1 / sum, w2 / sum, w3 / sum];
    let mu_eff = 1.0 / (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    let c_sigma = (mu_eff + 2.0) / (n + mu_eff + 5.0);
    let d_sigma = 1.0 + 2.0 * f64::max(0.0, ((mu_eff - 1.0) / (n + 1.0)).sqrt() - 1.0) + c_sigma;
    let c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n);
    let c_1 = 2.0 / ((n + 1.3) * (n + 1.3) + mu_eff);
    let c_mu = f64::min(
        1.0 - c_1,
        2.0 * (0.25 + mu_eff + 1.0 / mu_eff - 2.0) / ((n + 2.0) * (n + 2.0) + mu_eff),
    );
    let chi_n = n.sqrt() * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));

    // Rank: highest fitness first.
    let mut order: Vec<usize> = (0..6).collect();
    order.sort_by(|&a, &b| fitness[b].partial_cmp(&fitness[a]).unwrap());
    // Steps y = (u - m) / sigma of the three best, u the normalised genome (all genomes lie
    // in the identity region of the bound transform).
    let y: Vec<[f64; 2]> = order[..3]
        .iter()
        .map(|&k| {
            let u = [(genomes[k][0] - lo) / width, (genomes[k][1] - lo) / width];
            [
                (u[0] - old.mean[0]) / old.sigma,
                (u[1] - old.mean[1]) / old.sigma,
            ]
        })
        .collect();
    let y_w = [
        w[0] * y[0][0] + w[1] * y[1][0] + w[2] * y[2][0],
        w[0] * y[0][1] + w[1] * y[1][1] + w[2] * y[2][1],
    ];
    let mean = [
        old.mean[0] + old.sigma * y_w[0],
        old.mean[1] + old.sigma * y_w[1],
    ];
    let ci = inverse_sqrt(old.covariance);
    let white = [
        ci[0][0] * y_w[0] + ci[0][1] * y_w[1],
        ci[1][0] * y_w[0] + ci[1][1] * y_w[1],
    ];
    let gain = (c_sigma * (2.0 - c_sigma) * mu_eff).sqrt();
    let path_sigma = [
        (1.0 - c_sigma) * old.path_sigma[0] + gain * white[0],
        (1.0 - c_sigma) * old.path_sigma[1] + gain * white[1],
    ];
    let norm = (path_sigma[0].powi(2) + path_sigma[1].powi(2)).sqrt();
    let h_sigma = if norm / (1.0 - (1.0 - c_sigma).powi(2 * (g as i32 + 1))).sqrt()
        < (1.4 + 2.0 / (n + 1.0)) * chi_n
    {
        1.0
    } else {
        0.0
    };
    let gain_c = h_sigma * (c_c * (2.0 - c_c) * mu_eff).sqrt();
    let path_c = [
        (1.0 - c_c) * old.path_c[0] + gain_c * y_w[0],
        (1.0 - c_c) * old.path_c[1] + gain_c * y_w[1],
    ];
    let delta_h = (1.0 - h_sigma) * c_c * (2.0 - c_c);
    let mut covariance = [[0.0; 2]; 2];
    for i in 0..2 {
        for j in 0..2 {
            covariance[i][j] = (1.0 + c_1 * delta_h - c_1 - c_mu) * old.covariance[i][j]
                + c_1 * path_c[i] * path_c[j]
                + c_mu
                    * (w[0] * y[0][i] * y[0][j]
                        + w[1] * y[1][i] * y[1][j]
                        + w[2] * y[2][i] * y[2][j]);
        }
    }
    let sigma = old.sigma * ((c_sigma / d_sigma) * (norm / chi_n - 1.0)).exp();
    HandUpdate {
        mean,
        sigma,
        path_sigma,
        path_c,
        covariance,
    }
}

fn close(a: f64, b: f64, what: &str) {
    assert!(
        (a - b).abs() <= 1e-12 * b.abs().max(1.0),
        "{what}: {a} vs {b}"
    );
}

/// The first two updates of a 2-D run, lambda 6, on a shifted quadratic, against the
/// long-hand computation (the second one with a non-identity covariance).
#[test]
fn first_updates_match_the_tutorial_long_hand() {
    let (lo, hi) = (-5.0, 5.0);
    let params = CmaesParams {
        population: Some(6),
        sigma: 0.01,
        ..CmaesParams::default()
    };
    let cmaes = CmaEs::new(params, vec![(lo, hi); 2], 3).unwrap();
    let f = |x: &[f64]| -(x[0] - 1.0).powi(2) - 3.0 * (x[1] + 0.5).powi(2) - x[0] * x[1];
    let mut state = cmaes.init();
    assert!(
        state.mean.iter().all(|m| (0.2..0.8).contains(m)),
        "pick a seed whose mean keeps the samples in the identity region: {:?}",
        state.mean
    );
    let mut hand = HandUpdate {
        mean: [state.mean[0], state.mean[1]],
        sigma: 0.01,
        path_sigma: [0.0; 2],
        path_c: [0.0; 2],
        covariance: [[1.0, 0.0], [0.0, 1.0]],
    };
    for g in 0..2 {
        let genomes = cmaes.ask(&state, g);
        assert_eq!(genomes.len(), 6);
        let fitness: Vec<f64> = genomes.iter().map(|x| f(x)).collect();
        hand = hand_update(&genomes, &fitness, lo, hi - lo, &hand, g);
        state = cmaes.tell(state, g, &genomes, &fitness);
        for i in 0..2 {
            close(state.mean[i], hand.mean[i], "mean");
            close(state.path_sigma[i], hand.path_sigma[i], "p_sigma");
            close(state.path_c[i], hand.path_c[i], "p_c");
            for j in 0..2 {
                close(state.covariance[i * 2 + j], hand.covariance[i][j], "C");
            }
        }
        close(state.sigma, hand.sigma, "sigma");
    }
    assert_ne!(hand.covariance[0][1], 0.0);
    assert_eq!(state.generations, 2);
    assert_eq!(state.evaluations, 12);
    assert_eq!(state.generations_since_restart, 2);
}

/// The separable update keeps a diagonal covariance with the scaled learning rates: the
/// first update from C = I, computed long-hand.
#[test]
fn separable_first_update_is_diagonal_with_scaled_rates() {
    let params = CmaesParams {
        population: Some(6),
        sigma: 0.01,
        ..CmaesParams::default()
    };
    let cmaes = CmaEs::separable(params, vec![(-5.0, 5.0); 2], 3).unwrap();
    let state = cmaes.init();
    let genomes = cmaes.ask(&state, 0);
    let fitness: Vec<f64> = genomes.iter().map(|x| neg_sphere(x)).collect();
    let old = HandUpdate {
        mean: [state.mean[0], state.mean[1]],
        sigma: 0.01,
        path_sigma: [0.0; 2],
        path_c: [0.0; 2],
        covariance: [[1.0, 0.0], [0.0, 1.0]],
    };
    let full = hand_update(&genomes, &fitness, -5.0, 10.0, &old, 0);
    let told = cmaes.tell(state, 0, &genomes, &fitness);
    assert_eq!(told.covariance.len(), 2);
    assert!(told.basis.is_empty());
    close(told.mean[0], full.mean[0], "mean");
    close(told.sigma, full.sigma, "sigma");
    // C_ii = 1 - c1 - cmu + c1 p_c,i^2 + cmu sum w y_i^2 with c1, cmu scaled by (2 + 2) / 3:
    // recover the unscaled rank terms from the full update to check the scaling.
    let st = Strategy::new(2, 6, false);
    for i in 0..2 {
        let rank_terms = full.covariance[i][i] - (1.0 - st.c_1 - st.c_mu);
        let rank_one = st.c_1 * full.path_c[i].powi(2);
        let rank_mu = rank_terms - rank_one;
        let f = 4.0 / 3.0;
        let expected = 1.0 - f * st.c_1 - f * st.c_mu + f * rank_one + f * rank_mu;
        close(told.covariance[i], expected, "sep C_ii");
        close(told.scales[i], expected.sqrt(), "sep D_i");
    }
}

#[test]
fn ask_is_pure_and_within_bounds_even_with_the_optimum_outside() {
    // Maximise x0 + x1 - x2: optimum at the corner (hi, hi, lo) of a lopsided box, and the
    // sphere on a box that excludes its optimum.
    let bounds = vec![(2.0, 3.0), (-1e-3, 1e-3), (-100.0, 50.0)];
    for separable in [false, true] {
        let params = CmaesParams::default();
        let cmaes = CmaEs::build(params, bounds.clone(), 9, separable).unwrap();
        let state = cmaes.init();
        assert_eq!(cmaes.ask(&state, 4), cmaes.ask(&state, 4));
        assert_ne!(cmaes.ask(&state, 4), cmaes.ask(&state, 5));
        // Each function with its best value inside the box: corner 3 + 1e-3 + 100; the
        // sphere's constrained optimum is (2, 0, 0), f = -4.
        let cases: [(Objective, f64); 2] = [(corner, 103.001), (neg_sphere, -4.0)];
        for (f, optimum) in cases {
            let mut asked = 0;
            let (end, best) = run(&cmaes, f, cmaes.init(), 0, 300, |_, genomes| {
                for x in genomes {
                    asked += 1;
                    for (v, (lo, hi)) in x.iter().zip(&bounds) {
                        assert!((lo..=hi).contains(&v), "{v} outside ({lo}, {hi})");
                    }
                }
            });
            assert!(asked >= 300 * 6);
            cmaes.check_state(&end).unwrap();
            assert!(
                best <= optimum && best > optimum - 1e-6,
                "{best} vs {optimum}"
            );
        }
    }
}

#[test]
fn a_serde_round_trip_mid_run_continues_bit_for_bit() {
    for separable in [false, true] {
        let params = CmaesParams::default();
        let cmaes = CmaEs::build(params, vec![(-5.12, 5.12); 6], 17, separable).unwrap();
        let (straight, _) = run(&cmaes, neg_rastrigin, cmaes.init(), 0, 30, |_, _| {});
        let (half, _) = run(&cmaes, neg_rastrigin, cmaes.init(), 0, 15, |_, _| {});
        let json = serde_json::to_string(&half).unwrap();
        let back: CmaesState = serde_json::from_str(&json).unwrap();
        assert_eq!(back, half);
        cmaes.check_state(&back).unwrap();
        let (resumed, _) = run(&cmaes, neg_rastrigin, back, 15, 15, |_, _| {});
        assert_eq!(resumed, straight);
        assert_eq!(
            serde_json::to_string(&resumed).unwrap(),
            serde_json::to_string(&straight).unwrap()
        );
    }
}

#[test]
fn ipop_restarts_on_rastrigin_double_the_population() {
    let params = CmaesParams {
        max_restarts: 3,
        ..CmaesParams::default()
    };
    let cmaes = CmaEs::new(params, vec![(-5.12, 5.12); 4], 5).unwrap();
    let mut lambdas = vec![];
    let mut restarts = vec![];
    let (end, _) = run(
        &cmaes,
        neg_rastrigin,
        cmaes.init(),
        0,
        3000,
        |s, genomes| {
            assert_eq!(genomes.len(), s.population);
            if lambdas.last() != Some(&s.population) {
                lambdas.push(s.population);
                restarts.push(s.restart);
            }
        },
    );
    // n = 4: lambda_0 = 4 + floor(3 ln 4) = 8.
    assert_eq!(lambdas, [8, 16, 32, 64]);
    assert_eq!(restarts, [0, 1, 2, 3]);
    assert_eq!(end.restart, 3);
    assert!(end.last_termination.is_some());
    cmaes.check_state(&end).unwrap();
}

/// Without restarts, a converged run, a constant fitness and fitness failures go on without
/// NaN or a collapsed or exploding step size.
#[test]
fn without_restarts_nothing_degenerates() {
    let params = CmaesParams {
        restarts: Restarts::None,
        ..CmaesParams::default()
    };
    for separable in [false, true] {
        let cmaes = CmaEs::build(params.clone(), vec![(-5.0, 5.0); 3], 2, separable).unwrap();
        let constant = |_: &[f64]| 1.0;
        let failing = |x: &[f64]| if x[0] > 0.0 { f64::MIN } else { -x[1].abs() };
        for f in [&neg_sphere as &dyn Fn(&[f64]) -> f64, &constant, &failing] {
            let (end, _) = run(&cmaes, f, cmaes.init(), 0, 2000, |_, _| {});
            cmaes.check_state(&end).unwrap();
            assert_eq!(end.restart, 0);
            assert_eq!(end.population, 7);
            assert!(
                end.sigma >= MIN_SIGMA && end.sigma <= 250.0,
                "{}",
                end.sigma
            );
        }
        let (end, best) = run(&cmaes, neg_sphere, cmaes.init(), 0, 2000, |_, _| {});
        assert!(best > -1e-20, "{best}");
        assert!(end.last_termination.is_some());
    }
}

/// A starting sigma so small that a thousand times it is below the floor (1e-300, allowed
/// by the checks) runs without the step-size clamp panicking (found by the fuzz test).
#[test]
fn a_tiny_starting_sigma_runs() {
    let params = CmaesParams {
        sigma: 1e-300,
        ..CmaesParams::default()
    };
    let cmaes = CmaEs::new(params, vec![(-5.0, 5.0); 3], 2).unwrap();
    let (end, _) = run(&cmaes, neg_sphere, cmaes.init(), 0, 50, |_, _| {});
    cmaes.check_state(&end).unwrap();
    assert!(end.sigma >= MIN_SIGMA, "{}", end.sigma);
}

#[test]
fn corrupt_states_are_refused_with_a_reason() {
    let cmaes = CmaEs::new(CmaesParams::default(), vec![(0.0, 1.0); 3], 1).unwrap();
    let good = cmaes.init();
    cmaes.check_state(&good).unwrap();
    let refused = |s: CmaesState, words: &str| {
        let e = cmaes.check_state(&s).expect_err("should be refused");
        assert!(e.contains(words), "{e:?} should say {words:?}");
    };
    let mut s = good.clone();
    s.mean.pop();
    refused(s, "mean has 2 entries, expected 3");
    let mut s = good.clone();
    s.covariance[4] = f64::NAN;
    refused(s, "covariance[4] = NaN is not finite");
    let mut s = good.clone();
    s.basis = vec![];
    refused(s, "basis has 0 entries, expected 9");
    let mut s = good.clone();
    s.sigma = 0.0;
    refused(s, "sigma");
    let mut s = good.clone();
    s.population = 12;
    refused(s, "restart 0 has population 7");
    let mut s = good.clone();
    s.restart = 10;
    refused(s, "at most 9 restarts");
    let mut s = good.clone();
    s.best = Some(Champion {
        genome: vec![0.5, 2.0, 0.5],
        fitness: 1.0,
        generation: 0,
        individual: 0,
        selection_fitness: None,
        measured_fitness: None,
    });
    refused(s, "gene 1 = 2 is outside");
    // A separable optimiser refuses a full state.
    let sep = CmaEs::separable(CmaesParams::default(), vec![(0.0, 1.0); 3], 1).unwrap();
    assert!(
        sep.check_state(&good)
            .unwrap_err()
            .contains("covariance has 9 entries")
    );
    assert_eq!(sep.kind(), "sep-cmaes");
    assert_eq!(cmaes.kind(), "cmaes");
}

#[test]
fn bad_bounds_and_parameters_are_refused() {
    let d = CmaesParams::default;
    assert!(matches!(
        CmaEs::new(d(), vec![], 1),
        Err(EvoError::InvalidBounds(_))
    ));
    for bad in [
        (1.0, 0.0),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
        (-f64::MAX, f64::MAX),
    ] {
        let e = CmaEs::separable(d(), vec![(0.0, 1.0), bad], 1).unwrap_err();
        assert!(e.to_string().starts_with("bounds of gene 1"), "{e}");
    }
    let e = CmaEs::new(CmaesParams { sigma: -1.0, ..d() }, vec![(0.0, 1.0)], 1).unwrap_err();
    assert!(e.to_string().starts_with("optimizer.sigma = -1"), "{e}");
}
