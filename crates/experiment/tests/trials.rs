//! Trials: common random numbers, start poses, and the experiment as the GA's fitness function.
//!
//! Every individual of a generation meets the same start poses and noise draws (the trial key
//! has no individual in it); start poses are drawn in the start region, clear of the walls by
//! the clearance; and `FitnessFunction::evaluate` is `evaluate_network` on the decoded genome,
//! deterministic whatever the thread.

use ares_evo::{EvalContext, FitnessFunction};
use ares_experiment::Experiment;
use ares_sim::{Pose, Vec2};
use std::path::Path;

fn experiment(toml: &str) -> Experiment {
    Experiment::from_toml(toml, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// ARSim's arena (with its two inner obstacles inside the start region), IR noise, an Elman
/// network, and a start region narrower than the arena with a 0.1 m clearance.
const NOISY: &str = r#"
name = "noisy"
seed = 11
[simulation]
steps = 120
[noise]
ir = 0.05
motor = 0.01
[brain]
kind = "recurrent"
hidden = [3]
[task]
trials = 3
[task.start]
x = [-1.5, 1.2]
y = [-1.0, 1.5]
heading = [-1.0, 2.0]
clearance = 0.1
"#;

/// A genome with every gene different and within bounds.
fn genome(e: &Experiment, salt: u64) -> Vec<f64> {
    (0..e.spec().genome_len() as u64)
        .map(|i| ((i * 37 + salt * 101) % 23) as f64 / 11.0 - 1.0)
        .collect()
}

fn ctx(generation: u64, individual: u64) -> EvalContext {
    EvalContext::evaluation(11, generation, individual)
}

#[test]
fn trial_keys_leave_the_individual_out() {
    let e = experiment(NOISY);
    for g in [0, 1, 17] {
        for t in 0..3 {
            let key = e.trial_key(g, t);
            assert_eq!(key.seed, 11);
            assert_eq!(key.generation, g);
            assert_eq!(key.trial, t);
            assert_eq!(key.individual, 0);
        }
    }
}

#[test]
fn every_individual_of_a_generation_is_scored_on_the_same_trials() {
    let e = experiment(NOISY);
    let g = genome(&e, 1);
    let first = e.evaluate(&g, &ctx(4, 0));
    for individual in [1, 2, 59] {
        assert_eq!(
            e.evaluate(&g, &ctx(4, individual)).to_bits(),
            first.to_bits(),
            "individual {individual}"
        );
    }
}

#[test]
fn generations_and_trials_have_different_start_poses() {
    let e = experiment(NOISY);
    let pose = |g, t| e.start_pose(&e.trial_key(g, t));
    assert_eq!(pose(0, 0), pose(0, 0));
    assert_ne!(pose(0, 0), pose(1, 0));
    assert_ne!(pose(0, 0), pose(0, 1));
    assert_ne!(pose(3, 2), pose(4, 2));
    // Another seed, other poses.
    let other = experiment(&NOISY.replace("seed = 11", "seed = 12"));
    assert_ne!(pose(0, 0), other.start_pose(&other.trial_key(0, 0)));
}

fn assert_valid_start(e: &Experiment, pose: Pose) {
    let start = e.config().task.start;
    let [x0, x1] = start.x.unwrap();
    let [y0, y1] = start.y.unwrap();
    let [h0, h1] = start.heading;
    assert!((x0..=x1).contains(&pose.x), "{pose:?}");
    assert!((y0..=y1).contains(&pose.y), "{pose:?}");
    assert!((h0..=h1).contains(&pose.heading), "{pose:?}");
    let arena = &e.world_config().arena;
    let p = Vec2::new(pose.x, pose.y);
    let need = e.world_config().robot.body.radius + start.clearance;
    assert!(
        arena.clearance(p) >= need,
        "{pose:?} is too close to a wall"
    );
    assert_eq!(arena.polygon_containing(p), None, "{pose:?}");
}

#[test]
fn start_poses_lie_in_the_region_clear_of_the_walls() {
    let e = experiment(NOISY);
    let mut poses = Vec::new();
    for g in 0..25 {
        for t in 0..4 {
            let pose = e.start_pose(&e.trial_key(g, t));
            assert_valid_start(&e, pose);
            poses.push(pose);
        }
    }
    // They spread over the region rather than sticking to one spot.
    let xs: Vec<f64> = poses.iter().map(|p| p.x).collect();
    let spread =
        xs.iter().copied().fold(f64::MIN, f64::max) - xs.iter().copied().fold(f64::MAX, f64::min);
    assert!(spread > 1.0, "{spread}");
}

#[test]
fn a_trial_starts_at_its_start_pose() {
    let e = experiment(NOISY);
    let key = e.trial_key(2, 1);
    let pose = e.start_pose(&key);
    let mut network = e.spec().decode(&genome(&e, 2)).unwrap();
    let mut record = ares_sim::MotionRecord::new(&e.world(&key), 200);
    e.run_trial(&mut network, &key, Some(&mut record));
    let row = record.row(0).unwrap();
    let column = |name| row[record.column_index(name).unwrap()];
    assert_eq!(column("x"), pose.x);
    assert_eq!(column("y"), pose.y);
    assert_eq!(column("heading"), pose.heading);
}

#[test]
fn evaluate_is_evaluate_network_on_the_decoded_genome() {
    let e = experiment(NOISY);
    for (salt, generation) in [(1, 0), (2, 3), (3, 9)] {
        let g = genome(&e, salt);
        let mut network = e.spec().decode(&g).unwrap();
        let (expected, _) = e.evaluate_network(&mut network, generation);
        let actual = e.evaluate(&g, &ctx(generation, 5));
        assert_eq!(
            actual.to_bits(),
            expected.to_bits(),
            "generation {generation}"
        );
        assert!(actual.is_finite() && (0.0..=1.0).contains(&actual));
    }
}

#[test]
fn evaluation_is_deterministic_and_resets_the_network() {
    let e = experiment(NOISY);
    let g = genome(&e, 4);
    let once = e.evaluate(&g, &ctx(2, 0));
    assert_eq!(e.evaluate(&g, &ctx(2, 0)).to_bits(), once.to_bits());
    // Reusing one (recurrent) network: its state is cleared between trials and evaluations.
    let mut network = e.spec().decode(&g).unwrap();
    let (a, trials_a) = e.evaluate_network(&mut network, 2);
    let (b, trials_b) = e.evaluate_network(&mut network, 2);
    assert_eq!(a.to_bits(), once.to_bits());
    assert_eq!(a.to_bits(), b.to_bits());
    assert_eq!(trials_a, trials_b);
}

#[test]
fn evaluation_is_the_same_from_other_threads() {
    let e = experiment(NOISY);
    let genomes: Vec<Vec<f64>> = (0..4).map(|s| genome(&e, s)).collect();
    let here: Vec<u64> = genomes
        .iter()
        .map(|g| e.evaluate(g, &ctx(1, 0)).to_bits())
        .collect();
    let there: Vec<Vec<u64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|_| {
                scope.spawn(|| {
                    genomes
                        .iter()
                        .map(|g| e.evaluate(g, &ctx(1, 0)).to_bits())
                        .collect::<Vec<u64>>()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for results in there {
        assert_eq!(results, here);
    }
}

#[test]
fn robot_steps_count_every_simulated_step() {
    let e = experiment(NOISY);
    let before = e.robot_steps();
    let mut network = e.spec().decode(&genome(&e, 5)).unwrap();
    let (_, trials) = e.evaluate_network(&mut network, 0);
    let steps: u64 = trials.iter().map(|t| t.steps).sum();
    assert!(steps > 0);
    assert_eq!(e.robot_steps() - before, steps);
}

#[test]
fn noise_draws_follow_the_trial_key() {
    // With IR and motor noise, the same trial key gives the same trial bit for bit, and two
    // generations give different trials even from the same start pose.
    let e = experiment(
        r#"
        name = "fixed-start"
        seed = 3
        [simulation]
        steps = 120
        [noise]
        ir = 0.05
        motor = 0.01
        [brain]
        output_activation = "linear"
        [task]
        trials = 1
        [task.start]
        x = [-1.0, -1.0]
        y = [0.0, 0.0]
        heading = [0.5, 0.5]
        "#,
    );
    let mut g = vec![0.0; e.spec().genome_len()];
    let n = g.len();
    g[n - 2] = 0.8;
    g[n - 1] = 0.6;
    let mut network = e.spec().decode(&g).unwrap();
    let run = |network: &mut ares_brain::Network, generation| {
        let key = e.trial_key(generation, 0);
        let mut record = ares_sim::MotionRecord::new(&e.world(&key), 200);
        e.run_trial(network, &key, Some(&mut record));
        record
    };
    assert_eq!(
        e.start_pose(&e.trial_key(0, 0)),
        e.start_pose(&e.trial_key(1, 0))
    );
    let a = run(&mut network, 0);
    assert_eq!(a, run(&mut network, 0));
    assert_ne!(a, run(&mut network, 1), "other noise draws");
}
