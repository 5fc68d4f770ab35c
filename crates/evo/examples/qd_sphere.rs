//! One run of an ares quality-diversity optimiser on pyribs's sphere benchmark with linear
//! projection descriptors (Fontaine et al. 2020, section 4; pyribs's `examples/sphere.py`),
//! for the side-by-side in `bench/qd-pyribs/`:
//!
//! ```text
//! cargo run --release -p ares-evo --example qd_sphere -- --kind map-elites --seed 1 \
//!     --dim 100 --iterations 1000
//! ```
//!
//! The problem is pyribs's: fitness `100 (f - worst) / (0 - worst)` with
//! `f = sum (x_i - 2.048)^2` and `worst = (-5.12 - 2.048)^2 dim`; descriptors the sums of the
//! first and the second half of the genes, each gene clipped as pyribs clips it (`5.12 / x`
//! beyond +-5.12); a 100 x 100 grid over `+-dim / 2 * 5.12`; QD-score offset 0. The
//! configurations are pyribs's: `map-elites` a Gaussian variation of sigma 0.5 and 540 genomes
//! per iteration (`map_elites`), `line-map-elites` iso+line-DD with 0.5 and 0.2
//! (`line_map_elites`), `cma-me` 15 emitters of 36 with sigma 0.5, the two-stage improvement
//! ranking, `mu` selection and restarts on no improvement (`cma_me_imp_mu`), all starting
//! from the genome 0 as pyribs's `x0 = 0` (`init = "zero"`; `--init uniform` starts uniform in
//! the bounds instead). What differs: ares's genomes are bounded (`--bound`, default 10.24,
//! twice the clipping range; pyribs's are not), and its sigmas are fractions of the genes'
//! width, so 0.5 becomes `0.5 / (2 bound)`.
//!
//! Prints one JSON line: `kind`, `seed`, `dim`, `iterations`, `evaluations`, `qd_score`,
//! `coverage`, `best`, `optimizer_seconds` (ask and tell only), `evaluation_seconds`, and
//! `overhead_us` (optimizer microseconds per evaluation).

use std::process::ExitCode;
use std::time::Instant;

use ares_evo::optimizers::map_elites::Init;
use ares_evo::{
    Cells, CmaMe, CmaMeParams, DescriptorSpace, MapElites, MapElitesParams, Optimizer, Variation,
};

const CLIP: f64 = 5.12;

/// Fitness and descriptor of one genome, as pyribs's `sphere`.
fn sphere(x: &[f64]) -> (f64, Vec<f64>) {
    let dim = x.len();
    let shift = 0.4 * CLIP;
    let worst = (-CLIP - shift).powi(2) * dim as f64;
    let raw: f64 = x.iter().map(|v| (v - shift) * (v - shift)).sum();
    let objective = (raw - worst) / (0.0 - worst) * 100.0;
    let clipped = |v: f64| {
        if (-CLIP..=CLIP).contains(&v) {
            v
        } else {
            CLIP / v
        }
    };
    let half = dim / 2;
    let a: f64 = x[..half].iter().map(|&v| clipped(v)).sum();
    let b: f64 = x[half..].iter().map(|&v| clipped(v)).sum();
    (objective, vec![a, b])
}

struct Args {
    kind: String,
    seed: u64,
    dim: usize,
    iterations: u64,
    bound: f64,
    init: Init,
}

fn parse() -> Result<Args, String> {
    let mut args = Args {
        kind: "map-elites".into(),
        seed: 1,
        dim: 100,
        iterations: 1000,
        bound: 10.24,
        init: Init::Zero,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let value = it.next().ok_or(format!("{flag} needs a value"))?;
        let bad = |e: &dyn std::fmt::Display| format!("{flag} {value}: {e}");
        match flag.as_str() {
            "--kind" => args.kind = value,
            "--seed" => args.seed = value.parse().map_err(|e| bad(&e))?,
            "--dim" => args.dim = value.parse().map_err(|e| bad(&e))?,
            "--iterations" => args.iterations = value.parse().map_err(|e| bad(&e))?,
            "--bound" => args.bound = value.parse().map_err(|e| bad(&e))?,
            "--init" => {
                args.init = match value.as_str() {
                    "zero" => Init::Zero,
                    "uniform" => Init::Uniform,
                    _ => return Err(format!("--init {value}: zero or uniform")),
                }
            }
            _ => return Err(format!("unknown flag {flag}")),
        }
    }
    if args.dim < 2 || !(args.bound.is_finite() && args.bound > 0.0) {
        return Err("--dim must be at least 2 and --bound above 0".into());
    }
    Ok(args)
}

fn run<O: Optimizer>(o: &O, iterations: u64) -> (u64, f64, f64, O::State) {
    let mut state = o.init();
    let (mut optimizer, mut evaluation) = (0.0, 0.0);
    let mut evaluations = 0;
    for generation in 0..iterations {
        let t = Instant::now();
        let genomes = o.ask(&state, generation);
        optimizer += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let (fitness, descriptors): (Vec<f64>, Vec<Vec<f64>>) =
            genomes.iter().map(|g| sphere(g)).unzip();
        evaluation += t.elapsed().as_secs_f64();
        evaluations += genomes.len() as u64;
        let t = Instant::now();
        state = o.tell_described(state, generation, &genomes, &fitness, &descriptors);
        optimizer += t.elapsed().as_secs_f64();
    }
    (evaluations, optimizer, evaluation, state)
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let max = args.dim as f64 / 2.0 * CLIP;
    let space = DescriptorSpace::new(vec!["a".into(), "b".into()], vec![(-max, max); 2]);
    let bounds = vec![(-args.bound, args.bound); args.dim];
    let sigma = 0.5 / (2.0 * args.bound);
    let map_elites = |variation| MapElitesParams {
        cells: Cells::Each(100),
        init: args.init,
        batch: 540,
        initial: 540,
        variation,
        sigma,
        iso_sigma: sigma,
        line_sigma: 0.2,
        ..MapElitesParams::default()
    };
    let result = match args.kind.as_str() {
        "map-elites" | "line-map-elites" => {
            let variation = if args.kind == "map-elites" {
                Variation::Gaussian
            } else {
                Variation::IsoLineDd
            };
            MapElites::new(map_elites(variation), bounds, space, args.seed).map(|o| {
                let (e, os, es, s) = run(&o, args.iterations);
                (e, os, es, o.archive(&s).unwrap())
            })
        }
        "cma-me" => {
            let params = CmaMeParams {
                cells: Cells::Each(100),
                init: args.init,
                emitters: 15,
                batch: 36,
                sigma,
                ..CmaMeParams::default()
            };
            CmaMe::new(params, bounds, space, args.seed).map(|o| {
                let (e, os, es, s) = run(&o, args.iterations);
                (e, os, es, o.archive(&s).unwrap())
            })
        }
        other => {
            eprintln!("error: --kind {other}: one of map-elites, line-map-elites, cma-me");
            return ExitCode::from(2);
        }
    };
    let (evaluations, optimizer, evaluation, view) = match result {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let line = serde_json::json!({
        "kind": args.kind,
        "seed": args.seed,
        "dim": args.dim,
        "iterations": args.iterations,
        "bound": args.bound,
        "init": format!("{:?}", args.init).to_lowercase(),
        "evaluations": evaluations,
        "qd_score": view.qd_score(0.0),
        "coverage": view.coverage(),
        "best": view.best().map(|e| e.fitness),
        "optimizer_seconds": optimizer,
        "evaluation_seconds": evaluation,
        "overhead_us": optimizer / evaluations as f64 * 1e6,
    });
    println!("{line}");
    ExitCode::SUCCESS
}
