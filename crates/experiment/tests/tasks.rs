//! The four tasks' fitness functions, checked against their documented formulas.
//!
//! Each test runs a trial through [`Experiment::run_trial`] with a [`MotionRecord`] and
//! recomputes the fitness independently from the recorded states (speed, turn rate, position,
//! readings), or runs the same world by hand, then compares. Brains are feedforward networks
//! without hidden neurons: with `output_activation = "linear"` the output biases are the motor
//! signals, so `[1, 1]` drives straight at full voltage and `[-1, 1]` spins on the spot.

use ares_experiment::{Combine, Experiment, TrialOutcome};
use ares_sim::brains::ConstantBrain;
use ares_sim::{MotionRecord, RngKey, World};
use std::path::Path;

/// Builds an experiment from TOML, panicking with the error message if it is refused.
fn experiment(toml: &str) -> Experiment {
    Experiment::from_toml(toml, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// The network of a robot without sensors whose outputs are fixed at `signals`: zero weights
/// (there are none without inputs) and the signals as output biases.
fn constant_network(experiment: &Experiment, signals: [f64; 2]) -> ares_brain::Network {
    let spec = experiment.spec();
    let mut genome = vec![0.0; spec.genome_len()];
    let n = genome.len();
    genome[n - 2] = signals[0];
    genome[n - 1] = signals[1];
    spec.decode(&genome).expect("a valid genome")
}

/// Runs trial `trial` of generation 0 with `signals` as constant motor signals, recording it.
fn recorded_trial(
    experiment: &Experiment,
    signals: [f64; 2],
    trial: u64,
) -> (TrialOutcome, MotionRecord) {
    let key = experiment.trial_key(0, trial);
    let mut network = constant_network(experiment, signals);
    let steps = experiment.config().simulation.steps as usize;
    let mut record = MotionRecord::new(&experiment.world(&key), steps + 1);
    let outcome = experiment.run_trial(&mut network, &key, Some(&mut record));
    (outcome, record)
}

/// The values of column `name` after each step (row 0, the start, is never scored).
fn stepped(record: &MotionRecord, name: &str) -> Vec<f64> {
    let mut column = record
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"));
    column.remove(0);
    column
}

/// The speed and turning terms S and D of the tasks' module documentation.
fn speed_and_turning(v: f64, phidot: f64, radius: f64, v_max: f64) -> (f64, f64) {
    let (vl, vr) = (v - radius * phidot, v + radius * phidot);
    (
        ((vl + vr) / (2.0 * v_max)).clamp(0.0, 1.0),
        ((vl - vr).abs() / (2.0 * v_max)).clamp(0.0, 1.0),
    )
}

fn max_speed(experiment: &Experiment) -> f64 {
    experiment
        .config()
        .task
        .max_speed
        .expect("max_speed is resolved")
}

fn assert_close(actual: f64, expected: f64, tolerance: f64) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{actual} differs from the expected {expected} by more than {tolerance}"
    );
}

/// An arena whose only polygons are two small triangles 100 m away, a robot without sensors,
/// and start poses near the origin.
const OPEN_FIELD: &str = r#"
name = "open-field"
[simulation]
steps = 200
[arena]
polygons = [
    [[100.0, 100.0], [101.0, 100.0], [101.0, 101.0]],
    [[-100.0, -100.0], [-101.0, -100.0], [-101.0, -101.0]],
]
[robot]
ir_sensors = []
[brain]
output_activation = "linear"
[task]
kind = "obstacle-avoidance"
trials = 3
[task.start]
x = [-1.0, 1.0]
y = [-1.0, 1.0]
"#;

#[test]
fn obstacle_avoidance_straight_run_scores_mean_speed_over_top_speed() {
    let e = experiment(OPEN_FIELD);
    assert_eq!(e.spec().inputs, 0);
    let v_max = max_speed(&e);
    assert!(v_max > 0.0);
    let full = e.config().simulation.steps;
    let mut fitnesses = Vec::new();
    for trial in 0..3 {
        let (outcome, record) = recorded_trial(&e, [1.0, 1.0], trial);
        assert_eq!(outcome.steps, full);
        assert!(!outcome.collided);
        assert_eq!(outcome.success, 1.0, "a full trial without a collision");
        let v = stepped(&record, "V");
        let phidot = stepped(&record, "phidot");
        assert_eq!(v.len() as u64, full);
        assert!(
            phidot.iter().all(|&p| p == 0.0),
            "equal signals: no turning"
        );
        let expected = v.iter().map(|&v| (v / v_max).clamp(0.0, 1.0)).sum::<f64>() / full as f64;
        assert_close(outcome.fitness, expected, 1e-9);
        // Starting from rest the robot needs a while to reach its top speed.
        assert!(expected > 0.5 && expected < 1.0, "{expected}");
        fitnesses.push(outcome.fitness);
    }
    // Without sensors or noise the speed profile does not depend on the start pose.
    assert!(
        fitnesses.iter().all(|&f| f == fitnesses[0]),
        "{fitnesses:?}"
    );
    let mut network = constant_network(&e, [1.0, 1.0]);
    let (combined, outcomes) = e.evaluate_network(&mut network, 0);
    assert_eq!(outcomes.len(), 3);
    assert_close(combined, fitnesses[0], 1e-15);
}

#[test]
fn obstacle_avoidance_matches_a_world_run_by_hand() {
    // The same trial, stepped here with a constant brain instead of the network.
    let e = experiment(OPEN_FIELD);
    let v_max = max_speed(&e);
    let radius = e.world_config().robot.body.radius;
    let key = e.trial_key(0, 1);
    let mut world = World::new(e.world_config(), &key);
    world.reset(e.start_pose(&key), &key);
    let mut brain = ConstantBrain([1.0, 1.0]);
    let full = e.config().simulation.steps;
    let mut total = 0.0;
    for _ in 0..full {
        world.step(&mut brain);
        let st = world.state();
        let (s, d) = speed_and_turning(st.v, st.phidot, radius, v_max);
        total += s * (1.0 - d.sqrt());
    }
    let (outcome, _) = recorded_trial(&e, [1.0, 1.0], 1);
    assert_close(outcome.fitness, total / full as f64, 1e-9);
}

#[test]
fn obstacle_avoidance_spinning_on_the_spot_scores_zero() {
    let e = experiment(OPEN_FIELD);
    let (outcome, record) = recorded_trial(&e, [-1.0, 1.0], 0);
    assert!(stepped(&record, "V").iter().all(|&v| v == 0.0));
    assert!(stepped(&record, "phidot").iter().any(|&p| p != 0.0));
    assert_eq!(outcome.fitness, 0.0);
    assert_eq!(
        outcome.success, 1.0,
        "it ran to the end without touching anything"
    );
}

#[test]
fn obstacle_avoidance_standing_still_scores_zero() {
    let e = experiment(OPEN_FIELD);
    let (outcome, _) = recorded_trial(&e, [0.0, 0.0], 0);
    assert_eq!(outcome.fitness, 0.0);
}

#[test]
fn obstacle_avoidance_counts_ir_and_a_collision_ends_the_trial() {
    // Straight at the east wall of ARSim's arena with ARSim's two IR sensors.
    let src = r#"
        name = "into-the-wall"
        [simulation]
        steps = 200
        [brain]
        output_activation = "linear"
        [task]
        trials = 1
        collision = "forfeit-rest"
        [task.start]
        x = [0.5, 0.5]
        y = [0.0, 0.0]
        heading = [0.0, 0.0]
        "#;
    let e = experiment(src);
    let v_max = max_speed(&e);
    let radius = e.world_config().robot.body.radius;
    let full = e.config().simulation.steps;
    let (outcome, record) = recorded_trial(&e, [1.0, 1.0], 0);
    // By default a trial with a collision scores nothing at all.
    let zero = experiment(&src.replace("collision = \"forfeit-rest\"", ""));
    let (scored, _) = recorded_trial(&zero, [1.0, 1.0], 0);
    assert_eq!((scored.collided, scored.fitness), (true, 0.0));
    assert!(outcome.collided);
    assert!(outcome.steps < full, "the collision ends the trial");
    assert_eq!(outcome.success, 0.0);
    let v = stepped(&record, "V");
    let phidot = stepped(&record, "phidot");
    let ir1 = stepped(&record, "ir1");
    let ir2 = stepped(&record, "ir2");
    assert_eq!(v.len() as u64, outcome.steps);
    assert!(ir1.iter().any(|&r| r > 0.0), "the wall is seen");
    let total: f64 = (0..v.len())
        .map(|k| {
            let (s, d) = speed_and_turning(v[k], phidot[k], radius, v_max);
            let i = ir1[k].max(ir2[k]).clamp(0.0, 1.0);
            s * (1.0 - d.sqrt()) * (1.0 - i)
        })
        .sum();
    // Divided by the full length: the steps not run score nothing.
    assert_close(outcome.fitness, total / full as f64, 1e-9);
}

/// ARSim's arena with a light at `light`, a robot without sensors starting at (-1, 0) facing +x.
fn homing(light: (f64, f64)) -> Experiment {
    experiment(&format!(
        r#"
        name = "homing"
        [simulation]
        steps = 200
        [arena]
        preset = "arsim-default"
        lights = [{{ x = {}, y = {} }}]
        [robot]
        ir_sensors = []
        [brain]
        output_activation = "linear"
        [task]
        kind = "homing"
        trials = 1
        success_radius = 0.2
        [task.start]
        x = [-1.0, -1.0]
        y = [0.0, 0.0]
        heading = [0.0, 0.0]
        "#,
        light.0, light.1
    ))
}

/// The mean over the trial's full length of max(0, 1 - d / d0), from the record.
fn homing_expected(record: &MotionRecord, light: (f64, f64), full: u64) -> (f64, f64) {
    let x = record.column("x").unwrap();
    let y = record.column("y").unwrap();
    let d = |k: usize| ((x[k] - light.0).powi(2) + (y[k] - light.1).powi(2)).sqrt();
    let d0 = d(0);
    let closest = (1..x.len()).map(d).fold(f64::INFINITY, f64::min);
    let total: f64 = (1..x.len()).map(|k| (1.0 - d(k) / d0).max(0.0)).sum();
    (total / full as f64, closest)
}

#[test]
fn homing_straight_through_the_light_succeeds() {
    let light = (0.0, 0.0);
    let e = homing(light);
    let full = e.config().simulation.steps;
    let (outcome, record) = recorded_trial(&e, [1.0, 1.0], 0);
    assert_eq!(outcome.steps, full);
    let (expected, closest) = homing_expected(&record, light, full);
    assert!(closest <= 0.2, "it passes the light: {closest}");
    assert_close(outcome.fitness, expected, 1e-9);
    assert!(expected > 0.3, "{expected}");
    assert_eq!(outcome.success, 1.0);
}

#[test]
fn homing_short_of_the_light_fails_but_scores_its_approach() {
    // The light is 2.5 m away; the robot covers about 1.5 m in 200 steps.
    let light = (1.5, 0.0);
    let e = homing(light);
    let full = e.config().simulation.steps;
    let (outcome, record) = recorded_trial(&e, [1.0, 1.0], 0);
    let (expected, closest) = homing_expected(&record, light, full);
    assert!(closest > 0.2, "{closest}");
    assert_close(outcome.fitness, expected, 1e-9);
    assert!(expected > 0.0);
    assert_eq!(outcome.success, 0.0);
}

#[test]
fn homing_standing_still_or_backing_away_scores_zero() {
    let e = homing((0.0, 0.0));
    for signals in [[0.0, 0.0], [-1.0, -1.0]] {
        let (outcome, _) = recorded_trial(&e, signals, 0);
        assert_eq!(outcome.fitness, 0.0, "{signals:?}");
        assert_eq!(outcome.success, 0.0, "{signals:?}");
    }
}

/// A walled box whose free interior is [0, 4] x [0, 2] (walls 0.5 m thick), 0.25 m cells.
///
/// The grid spans the bounding box [-0.5, 4.5] x [-0.5, 2.5]: 20 x 12 cells. A cell is
/// reachable if its centre is free and at least the body radius (0.2 m) from every edge: the
/// centres at 0.125 m from a wall are not, so 14 columns (x = 0.375 .. 3.625) by 6 rows
/// (y = 0.375 .. 1.625) are: 84 cells.
const BOX: &str = r#"
name = "box"
[simulation]
steps = 200
[arena]
polygons = [
    [[-0.5, -0.5], [0.0, -0.5], [0.0, 2.5], [-0.5, 2.5]],
    [[4.0, -0.5], [4.5, -0.5], [4.5, 2.5], [4.0, 2.5]],
    [[0.0, -0.5], [4.0, -0.5], [4.0, 0.0], [0.0, 0.0]],
    [[0.0, 2.0], [4.0, 2.0], [4.0, 2.5], [0.0, 2.5]],
]
[robot]
ir_sensors = []
[brain]
output_activation = "linear"
[task]
kind = "exploration"
trials = 2
cell_size = 0.25
[task.start]
x = [0.3, 0.3]
y = [1.1, 1.1]
heading = [0.0, 0.0]
"#;

const BOX_REACHABLE: f64 = 84.0;

#[test]
fn exploration_reachable_cells_are_counted_as_documented() {
    // Recount the reachable cells from the arena itself.
    let e = experiment(BOX);
    let arena = &e.world_config().arena;
    let radius = e.world_config().robot.body.radius;
    let mut reachable = 0;
    for row in 0..12 {
        for column in 0..20 {
            let p = ares_sim::Vec2::new(
                -0.5 + (column as f64 + 0.5) * 0.25,
                -0.5 + (row as f64 + 0.5) * 0.25,
            );
            if arena.polygon_containing(p).is_none() && arena.clearance(p) >= radius {
                reachable += 1;
            }
        }
    }
    assert_eq!(reachable as f64, BOX_REACHABLE);
}

#[test]
fn exploration_standing_still_visits_exactly_one_cell() {
    let e = experiment(BOX);
    let (outcome, _) = recorded_trial(&e, [0.0, 0.0], 0);
    assert_close(outcome.fitness, 1.0 / BOX_REACHABLE, 1e-15);
    assert_eq!(outcome.success, outcome.fitness, "success is the coverage");
}

#[test]
fn exploration_coverage_is_distinct_cells_over_reachable_cells() {
    let e = experiment(BOX);
    let (outcome, record) = recorded_trial(&e, [1.0, 1.0], 0);
    let x = stepped(&record, "x");
    let y = stepped(&record, "y");
    let mut cells: Vec<(i64, i64)> = x
        .iter()
        .zip(&y)
        .map(|(&x, &y)| {
            (
                ((x + 0.5) / 0.25).floor() as i64,
                ((y + 0.5) / 0.25).floor() as i64,
            )
        })
        .collect();
    cells.sort_unstable();
    cells.dedup();
    // Along y = 1.1 (row 6) from x = 0.3 (column 3) to about x = 1.8 (column 9).
    assert_eq!(cells, (3..=9).map(|c| (c, 6)).collect::<Vec<_>>());
    assert_close(outcome.fitness, cells.len() as f64 / BOX_REACHABLE, 1e-12);
    assert_close(outcome.success, cells.len() as f64 / BOX_REACHABLE, 1e-12);
}

/// ARSim's arena, a robot with a forward and a right-hand IR sensor, starting 0.4 m (rim to
/// wall) above the south wall, facing east: the right-hand sensor watches the wall.
fn wall_following(target: f64) -> Experiment {
    experiment(&format!(
        r#"
        name = "wall-following"
        [simulation]
        steps = 200
        [robot]
        [[robot.ir_sensors]]
        angle = 0.0
        [[robot.ir_sensors]]
        angle = -1.5708
        [brain]
        output_activation = "linear"
        [task]
        kind = "wall-following"
        trials = 1
        sensor = 2
        target = {target}
        [task.start]
        x = [-1.0, -1.0]
        y = [-1.2, -1.2]
        heading = [0.0, 0.0]
        "#
    ))
}

#[test]
fn wall_following_term_is_speed_times_closeness_to_target() {
    // The readings stay near 0.27; both targets keep the term positive, and at 0.3 the scale
    // min(target, 1 - target) = 0.3 differs from max(target, 1 - target) = 0.7.
    for target in [0.3, 0.2] {
        let e = wall_following(target);
        let v_max = max_speed(&e);
        let radius = e.world_config().robot.body.radius;
        let full = e.config().simulation.steps;
        let (outcome, record) = recorded_trial(&e, [1.0, 1.0], 0);
        assert_eq!(outcome.steps, full);
        let v = stepped(&record, "V");
        let phidot = stepped(&record, "phidot");
        let s = stepped(&record, "ir2");
        assert!(s.iter().all(|&r| r > 0.2 && r < 0.35), "{s:?}");
        let scale = target.min(1.0 - target);
        let total: f64 = (0..v.len())
            .map(|k| {
                let (speed, _) = speed_and_turning(v[k], phidot[k], radius, v_max);
                speed * (1.0 - (s[k] - target).abs() / scale).max(0.0)
            })
            .sum();
        assert_close(outcome.fitness, total / full as f64, 1e-9);
        assert!(outcome.fitness > 0.0, "target {target}");
        let on_target = s.iter().filter(|&&r| (r - target).abs() <= 0.1).count();
        assert_close(outcome.success, on_target as f64 / full as f64, 1e-15);
    }
}

#[test]
fn wall_following_far_from_any_wall_scores_zero() {
    // Full speed through the open field with one IR sensor that never sees anything: the
    // reading 0 is |0 - target| = min(target, 1 - target) from the target for target <= 0.5.
    let e = experiment(
        &OPEN_FIELD
            .replace("ir_sensors = []", "ir_sensors = [{ angle = -1.5708 }]")
            .replace("\"obstacle-avoidance\"", "\"wall-following\"\nsensor = 1"),
    );
    assert_eq!(e.config().task.own["target"].as_float(), Some(0.3));
    let (outcome, record) = recorded_trial(&e, [1.0, 1.0], 0);
    assert!(stepped(&record, "ir1").iter().all(|&r| r == 0.0));
    assert!(stepped(&record, "V").iter().all(|&v| v >= 0.0));
    assert_eq!(outcome.fitness, 0.0);
    assert_eq!(outcome.success, 0.0);
}

#[test]
fn wall_following_standing_still_scores_zero() {
    let e = wall_following(0.3);
    let (outcome, record) = recorded_trial(&e, [0.0, 0.0], 0);
    assert_eq!(outcome.fitness, 0.0);
    // The reading is on target all along, so success (unlike fitness) is not 0.
    let s = stepped(&record, "ir2");
    let on_target = s.iter().filter(|&&r| (r - 0.3).abs() <= 0.1).count();
    assert_close(outcome.success, on_target as f64 / s.len() as f64, 1e-15);
}

/// ARSim's arena and sensors, four random start poses; `combine` as given.
fn combined(combine: &str) -> Experiment {
    experiment(&format!(
        r#"
        name = "combine"
        seed = 5
        [simulation]
        steps = 200
        [brain]
        output_activation = "linear"
        [task]
        trials = 4
        combine = "{combine}"
        "#
    ))
}

#[test]
fn combine_mean_and_min_over_trials() {
    let mean = combined("mean");
    let min = combined("min");
    assert_eq!(mean.config().task.combine, Combine::Mean);
    assert_eq!(min.config().task.combine, Combine::Min);
    let mut network = constant_network(&mean, [1.0, 1.0]);
    let (f_mean, trials_mean) = mean.evaluate_network(&mut network, 0);
    let (f_min, trials_min) = min.evaluate_network(&mut network, 0);
    assert_eq!(
        trials_mean, trials_min,
        "combining does not change the trials"
    );
    let fits: Vec<f64> = trials_mean.iter().map(|o| o.fitness).collect();
    assert_eq!(fits.len(), 4);
    assert!(
        fits.iter().any(|&f| f != fits[0]),
        "the trials should differ: {fits:?}"
    );
    assert_close(f_mean, fits.iter().sum::<f64>() / 4.0, 1e-15);
    assert_eq!(f_min, fits.iter().copied().fold(f64::INFINITY, f64::min));
    assert!(f_min < f_mean);
    // combine() on its own agrees.
    assert_eq!(mean.combine(&trials_mean), f_mean);
    assert_eq!(min.combine(&trials_min), f_min);
}

#[test]
fn evaluate_network_runs_the_generations_trial_keys() {
    let e = combined("mean");
    let mut network = constant_network(&e, [1.0, 0.5]);
    let (_, trials) = e.evaluate_network(&mut network, 7);
    for (t, outcome) in trials.iter().enumerate() {
        let key = e.trial_key(7, t as u64);
        assert_eq!(*outcome, e.run_trial(&mut network, &key, None), "trial {t}");
    }
    // The same key outside the experiment gives the same start.
    let key = RngKey {
        seed: 5,
        generation: 7,
        individual: 0,
        trial: 2,
        robot: 0,
    };
    assert_eq!(e.trial_key(7, 2), key);
}
