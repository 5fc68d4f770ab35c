use super::*;
use crate::optimizers::test_loop::run;

fn sphere(genome: &[f64]) -> f64 {
    -genome.iter().map(|x| x * x).sum::<f64>()
}

fn es(params: OpenAiEsParams, bounds: Vec<(f64, f64)>, seed: u64) -> OpenAiEs {
    OpenAiEs::new(params, bounds, seed).unwrap()
}

fn uniform() -> OpenAiEsParams {
    OpenAiEsParams {
        init: Init::Uniform,
        ..OpenAiEsParams::default()
    }
}

#[test]
fn centred_ranks_by_hand() {
    // Ascending: 1 (index 1), 2 (index 2), 3 (index 0), 5 (index 3); ranks 0..3 over 3.
    let ranks = centred_ranks(&[3.0, 1.0, 2.0, 5.0]);
    assert_eq!(ranks, [2.0 / 3.0 - 0.5, -0.5, 1.0 / 3.0 - 0.5, 0.5]);
    for (r, expected) in ranks.iter().zip([1.0 / 6.0, -0.5, -1.0 / 6.0, 0.5]) {
        assert!((r - expected).abs() < 1e-15, "{ranks:?}");
    }
    // Ties rank in index order; f64::MIN (a non-finite fitness) ranks lowest.
    assert_eq!(centred_ranks(&[7.0, 7.0]), [-0.5, 0.5]);
    assert_eq!(centred_ranks(&[0.0, f64::MIN, -1.0]), [0.5, -0.5, 0.0]);
}

#[test]
fn first_update_by_hand() {
    let params = OpenAiEsParams {
        population: 4,
        ..uniform()
    };
    let opt = es(params.clone(), vec![(-5.0, 5.0); 2], 9);
    let state = OpenAiEsState {
        centre: vec![1.0, -2.0],
        mean_gradient: vec![0.0; 2],
        mean_squared_gradient: vec![0.0; 2],
        steps: 0,
    };
    let genomes = opt.ask(&state, 0);
    let (e0, e1) = (opt.perturbation(0, 0), opt.perturbation(0, 1));
    for i in 0..2 {
        assert_eq!(genomes[0][i], state.centre[i] + 0.02 * e0[i]);
        assert_eq!(genomes[1][i], state.centre[i] - 0.02 * e0[i]);
        assert_eq!(genomes[3][i], state.centre[i] - 0.02 * e1[i]);
    }
    // Ranks [1/6, -1/2, -1/6, 1/2]: pair weights 2/3 and -2/3, over a population of 4.
    let next = opt.tell(state.clone(), 0, &genomes, &[3.0, 1.0, 2.0, 5.0]);
    let a = 0.01 * (1.0 - 0.999_f64).sqrt() / (1.0 - 0.9);
    for i in 0..2 {
        let g = (e0[i] - e1[i]) / 6.0;
        let loss = -g + 0.005 * state.centre[i];
        let (m, v) = (0.1 * loss, 0.001 * loss * loss);
        let centre = state.centre[i] - a * m / (v.sqrt() + 1e-8);
        assert!((next.mean_gradient[i] - m).abs() < 1e-12, "{next:?}");
        assert!(
            (next.mean_squared_gradient[i] - v).abs() < 1e-12,
            "{next:?}"
        );
        assert!((next.centre[i] - centre).abs() < 1e-12, "{next:?} {centre}");
        // A first Adam step moves each gene by the learning rate.
        assert!(((next.centre[i] - state.centre[i]).abs() - 0.01).abs() < 1e-6);
    }
    assert_eq!(next.steps, 1);
}

#[test]
fn ask_is_pure_and_mirrored() {
    let opt = es(uniform(), vec![(-1.0, 1.0); 5], 3);
    let state = opt.init();
    let genomes = opt.ask(&state, 4);
    assert_eq!(genomes.len(), 40);
    assert_eq!(genomes, opt.ask(&state, 4));
    assert_ne!(genomes, opt.ask(&state, 5));
    for pair in genomes.chunks(2) {
        for ((plus, minus), centre) in pair[0].iter().zip(&pair[1]).zip(&state.centre) {
            assert!(((plus + minus) / 2.0 - centre).abs() < 1e-12);
        }
    }
    assert_eq!(opt.kind(), "openai-es");
}

#[test]
fn genomes_and_centre_stay_within_bounds() {
    let bounds = vec![(-0.01, 0.01), (0.0, 1.0), (2.0, 2.0), (-3.0, 3.0)];
    let params = OpenAiEsParams {
        sigma: 0.5,
        learning_rate: 0.5,
        population: 6,
        ..uniform()
    };
    let opt = es(params, bounds.clone(), 5);
    let mut state = opt.init();
    // Pushes every gene up: the centre runs into the upper bounds and stays there.
    let fitness = |g: &[f64]| g.iter().sum::<f64>();
    for generation in 0..40 {
        let genomes = opt.ask(&state, generation);
        for genome in &genomes {
            for (x, &(lo, hi)) in genome.iter().zip(&bounds) {
                assert!((lo..=hi).contains(x), "{genome:?}");
            }
        }
        let scores: Vec<f64> = genomes.iter().map(|g| fitness(g)).collect();
        state = opt.tell(state, generation, &genomes, &scores);
        opt.check_state(&state).unwrap();
    }
    assert_eq!(state.centre, [0.01, 1.0, 2.0, 3.0]);
}

#[test]
fn init_uniform_and_zero() {
    let bounds = vec![(-1.0, 1.0); 200];
    let u = es(uniform(), bounds.clone(), 1).init();
    assert!(u.centre.iter().all(|x| (-1.0..=1.0).contains(x)));
    assert!(u.centre.iter().any(|x| x.abs() > 0.9));
    let z = es(OpenAiEsParams::default(), bounds, 1).init();
    let rms = (z.centre.iter().map(|x| x * x).sum::<f64>() / 200.0).sqrt();
    assert!((rms - ZERO_INIT_STD).abs() < 0.02, "{rms}");
    assert_eq!(z.steps, 0);
    assert_eq!(z.mean_gradient, vec![0.0; 200]);
    // Bounds that exclude 0 get the nearest bound.
    let shifted = es(OpenAiEsParams::default(), vec![(1.0, 2.0); 3], 1).init();
    assert_eq!(shifted.centre, [1.0; 3]);
    assert_eq!(
        z,
        es(OpenAiEsParams::default(), vec![(-1.0, 1.0); 200], 1).init()
    );
}

#[test]
fn climbs_a_20d_sphere() {
    // Measured: 200 generations (8,000 evaluations) take the centre from a uniform start in
    // [-1, 1]^20 (f 5.2 to 9.2) to f 0.9e-5 to 2.5e-5 on these seeds; the best sample, which
    // sigma keeps about 20 sigma^2 = 0.008 away on average, reaches 0.0018 to 0.0023.
    for seed in 1..=3 {
        let opt = es(uniform(), vec![(-1.0, 1.0); 20], seed);
        let start = opt.init();
        let (end, best) = run(&opt, start.clone(), 0..200, sphere);
        let (f0, f1) = (-sphere(&start.centre), -sphere(&end.centre));
        assert!(f0 > 2.0, "{f0}");
        assert!(f1 < 1e-3, "seed {seed}: f {f0} -> {f1}");
        assert!(-best < 0.01, "seed {seed}: best sample {}", -best);
    }
}

#[test]
fn resuming_from_json_gives_the_same_bits() {
    let opt = es(OpenAiEsParams::default(), vec![(-4.0, 4.0); 7], 11);
    let rastrigin = |g: &[f64]| {
        -g.iter()
            .map(|x| x * x - 10.0 * (std::f64::consts::TAU * x).cos() + 10.0)
            .sum::<f64>()
    };
    let (straight, _) = run(&opt, opt.init(), 0..30, rastrigin);
    let (half, _) = run(&opt, opt.init(), 0..15, rastrigin);
    let json = serde_json::to_string(&half).unwrap();
    let resumed: OpenAiEsState = serde_json::from_str(&json).unwrap();
    assert_eq!(resumed, half);
    opt.check_state(&resumed).unwrap();
    let (rest, _) = run(&opt, resumed, 15..30, rastrigin);
    assert_eq!(rest, straight);
    assert_eq!(rest.steps, 30);
    let bits = |s: &OpenAiEsState| s.centre.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&rest), bits(&straight));
}

#[test]
fn check_state_refuses_what_cannot_be_ours() {
    let opt = es(OpenAiEsParams::default(), vec![(-1.0, 1.0); 3], 2);
    let good = opt.init();
    opt.check_state(&good).unwrap();
    let refused = |state: OpenAiEsState, says: &str| {
        let e = opt.check_state(&state).unwrap_err();
        assert!(e.contains(says), "{e:?} should say {says:?}");
    };
    refused(
        OpenAiEsState {
            centre: vec![0.0; 4],
            ..good.clone()
        },
        "centre has 4 numbers, the genome 3 genes",
    );
    refused(
        OpenAiEsState {
            mean_gradient: vec![0.0; 2],
            ..good.clone()
        },
        "mean_gradient has 2",
    );
    refused(
        OpenAiEsState {
            mean_squared_gradient: vec![0.0, f64::NAN, 0.0],
            ..good.clone()
        },
        "mean_squared_gradient[1] = NaN",
    );
    refused(
        OpenAiEsState {
            mean_squared_gradient: vec![0.0, -1.0, 0.0],
            ..good.clone()
        },
        "negative",
    );
    refused(
        OpenAiEsState {
            centre: vec![0.0, 0.0, f64::INFINITY],
            ..good.clone()
        },
        "centre[2] = inf",
    );
    refused(
        OpenAiEsState {
            centre: vec![0.0, 1.5, 0.0],
            ..good
        },
        "outside the bounds",
    );
}

#[test]
fn new_refuses_bad_parameters_and_bounds() {
    let bad = OpenAiEsParams {
        population: 7,
        ..OpenAiEsParams::default()
    };
    let e = OpenAiEs::new(bad, vec![(0.0, 1.0)], 1)
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("optimizer.population = 7"), "{e}");
    let e = OpenAiEs::new(OpenAiEsParams::default(), vec![], 1).unwrap_err();
    assert!(e.to_string().contains("at least one gene"), "{e}");
    let e = OpenAiEs::new(OpenAiEsParams::default(), vec![(0.0, 1.0), (1.0, 0.0)], 1)
        .unwrap_err()
        .to_string();
    assert!(e.contains("gene 1"), "{e}");
}
