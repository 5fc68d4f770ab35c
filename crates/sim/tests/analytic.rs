//! Analytic checks of the simulator against numbers worked out by hand from ARSIM.md and the
//! chapter's equations: the terminal speed and spin rates of constant signals (solved here from
//! the motor equations as fixed points), static friction, heading wrap, the odometer's one-step
//! lag and its drift under noise, an IR reading at a known distance (eqs. 1.50 to 1.52), sensor
//! update periods, and what a collision does to a run.

use ares_sim::brains::ConstantBrain;
use ares_sim::geometry::Vec2;
use ares_sim::{MotionRecord, RunSummary, Scenario, World, run};
use std::f64::consts::PI;
use std::path::Path;

/// A polygon far away from everything, so that the arena has no obstacle in the robot's way.
const FAR_ARENA: &str = "[arena]\npolygons = [[[100.0, 100.0], [101.0, 100.0], [101.0, 101.0]]]\n";

fn scenario(toml: &str) -> Scenario {
    Scenario::from_toml(toml, Path::new("analytic.toml"))
        .unwrap_or_else(|e| panic!("scenario refused: {e}\n{toml}"))
}

/// Runs a scenario to its end with a record of every step.
fn simulate(toml: &str) -> (MotionRecord, RunSummary, World) {
    let s = scenario(toml);
    let mut world = s.world();
    let mut brain = s.brain();
    let steps = s.config.steps;
    let mut record = MotionRecord::new(&world, steps as usize + 1);
    let summary = run(&mut world, &mut brain, steps, Some(&mut record));
    (record, summary, world)
}

fn col(record: &MotionRecord, name: &str) -> Vec<f64> {
    record
        .column(name)
        .unwrap_or_else(|| panic!("no column {name} in {:?}", record.columns()))
}

fn constant(physics: &str, steps: u64, signals: [f64; 2], extra: &str) -> String {
    format!(
        "physics = \"{physics}\"\nsteps = {steps}\n{extra}\n[brain]\nkind = \"constant\"\nsignals = [{}, {}]\n",
        signals[0], signals[1]
    )
}

// ARSim's default robot and motors (ARSIM.md), written out independently of the library.
const MASS: f64 = 3.0;
const INERTIA: f64 = 0.2;
const BODY_R: f64 = 0.2;
const WHEEL_R: f64 = 0.1;
const ALPHA: f64 = 15.0;
const BETA: f64 = 0.78;
const A: f64 = 1.0 / WHEEL_R;
const B: f64 = BODY_R / WHEEL_R;
const U_MAX: f64 = 12.0;
const C_T: f64 = 0.0333;
const C_E: f64 = 0.0333;
const R_A: f64 = 0.62;
const C_C: f64 = 0.008;
const C_V: f64 = 0.02;
const GEAR: f64 = 2.0;

/// The wheel torque of ARSim's motor for a moving wheel (ARSIM.md, "Motor torque").
fn moving_wheel_torque(signal: f64, wheel_speed: f64) -> f64 {
    let u = signal * U_MAX;
    let shaft = GEAR * wheel_speed;
    let tau = C_T * (u - C_E * shaft) / R_A - wheel_speed.signum() * C_C - C_V * shaft;
    (GEAR * tau).clamp(-1.0, 1.0)
}

/// The root of a decreasing function on [lo, hi] by bisection.
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) > 0.0 && f(hi) < 0.0, "no sign change on [{lo}, {hi}]");
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn terminal_speed_matches_the_motor_fixed_point() {
    // Steady state of eq. 1.40: alpha V = A (tauL + tauR), both wheels turning at V / r.
    let expected = bisect(
        |v| A * 2.0 * moving_wheel_torque(0.5, v / WHEEL_R) - ALPHA * v,
        1e-9,
        10.0,
    );
    assert!((expected - 0.387604).abs() < 1e-6, "fixed point {expected}");

    let (record, summary, world) = simulate(&constant("arsim-1.1.9", 3000, [0.5, 0.5], FAR_ARENA));
    assert_eq!(summary.steps, 3000);
    assert!(!summary.collided);
    let v = world.state().v;
    assert!((v - 0.387604).abs() < 1e-6, "V = {v}");
    assert!(
        (v - expected).abs() < 1e-9,
        "V = {v}, fixed point {expected}"
    );
    // Settled: the last hundred rows no longer change, the robot goes straight along +x.
    let speeds = col(&record, "V");
    assert!(speeds[2900..].iter().all(|s| (s - v).abs() < 1e-12));
    assert!(col(&record, "phidot").iter().all(|&p| p == 0.0));
    assert!(col(&record, "y").iter().all(|&y| y == 0.0));
    // The speed rises monotonically from rest towards the terminal speed.
    assert!(speeds.windows(2).all(|w| w[1] >= w[0]));
    assert!(speeds[10] < 0.9 * v, "V after 10 steps {}", speeds[10]);
}

/// The wheel torque of ARSim's motor from rest: static friction c_C is overcome or holds.
fn wheel_torque_from_rest(signal: f64) -> f64 {
    let tau = C_T * signal * U_MAX / R_A;
    let tau = if C_C > tau.abs() {
        0.0
    } else {
        tau - tau.signum() * C_C
    };
    (GEAR * tau).clamp(-1.0, 1.0)
}

#[test]
fn first_step_from_rest_follows_the_equations_of_motion() {
    let dt = 0.01;
    // Eq. 1.40 from V = 0: V' = A (tauL + tauR) / M dt; then X' = X + V' dt.
    let (record, _, _) = simulate(&constant("arsim-1.1.9", 1, [0.5, 0.3], ""));
    let (tl, tr) = (wheel_torque_from_rest(0.5), wheel_torque_from_rest(0.3));
    assert!((tl - 0.628_516_129_032_258_2).abs() < 1e-15, "{tl}");
    let v = A * (tl + tr) / MASS * dt;
    let phidot = B * (tr - tl) / INERTIA * dt;
    assert!((col(&record, "tauL")[1] - tl).abs() < 1e-15);
    assert!((col(&record, "tauR")[1] - tr).abs() < 1e-15);
    assert!(
        (col(&record, "V")[1] - v).abs() < 1e-15,
        "V {}",
        col(&record, "V")[1]
    );
    assert!((col(&record, "phidot")[1] - phidot).abs() < 1e-15);
    let heading = phidot * dt;
    assert!((col(&record, "heading")[1] - heading).abs() < 1e-15);
    assert!((col(&record, "x")[1] - (-0.2 + v * heading.cos() * dt)).abs() < 1e-15);
    assert!((col(&record, "y")[1] - v * heading.sin() * dt).abs() < 1e-15);
    // The spin of ref_spin.csv, row 1: phidot = 0.074141935483870963.
    let (record, _, _) = simulate(&constant("arsim-1.1.9", 1, [-0.3, 0.3], ""));
    let spin = B * 2.0 * wheel_torque_from_rest(0.3) / INERTIA * dt;
    assert!((spin - 0.074_141_935_483_870_96).abs() < 1e-15, "{spin}");
    assert!((col(&record, "phidot")[1] - spin).abs() < 1e-15);
}

fn spin_rate_fixed_point(k: f64) -> f64 {
    // Steady state of eq. 1.41: beta phidot = B (tauR - tauL) = 2 B tauR, with the right wheel
    // at (k R phidot) / r (k = 0.5 in ARSim 1.1.9, 1 in the chapter).
    bisect(
        |p| 2.0 * B * moving_wheel_torque(0.3, k * BODY_R * p / WHEEL_R) - BETA * p,
        1e-9,
        100.0,
    )
}

fn check_spin(physics: &str, k: f64, expected: f64) {
    let derived = spin_rate_fixed_point(k);
    assert!(
        (derived - expected).abs() < 1e-4,
        "{physics}: fixed point {derived}"
    );
    let (record, summary, world) = simulate(&constant(physics, 1000, [-0.3, 0.3], ""));
    assert_eq!(summary.steps, 1000, "{physics}");
    let phidot = world.state().phidot;
    assert!(
        (phidot - expected).abs() < 1e-4,
        "{physics}: phidot {phidot}"
    );
    assert!(
        (phidot - derived).abs() < 1e-9,
        "{physics}: phidot {phidot} vs {derived}"
    );
    assert!(
        col(&record, "V").iter().all(|v| v.abs() < 1e-15),
        "{physics}: V moved"
    );
    assert!(col(&record, "x").iter().all(|&x| x == -0.2));
    assert!(col(&record, "y").iter().all(|&y| y == 0.0));
}

#[test]
fn spin_rate_arsim() {
    check_spin("arsim-1.1.9", 0.5, 1.3139);
}

#[test]
fn spin_rate_textbook() {
    check_spin("textbook", 1.0, 1.0038);
}

#[test]
fn spin_rates_of_the_two_profiles_differ_as_documented() {
    // The reference value of ARSim 1.1.9 is 1.3138552 (ARSIM.md).
    let (_, _, world) = simulate(&constant("arsim-1.1.9", 1000, [-0.3, 0.3], ""));
    assert!((world.state().phidot - 1.3138552).abs() < 1e-6);
    // Turning the other way gives the opposite rate.
    let (_, _, world) = simulate(&constant("arsim-1.1.9", 1000, [0.3, -0.3], ""));
    assert!((world.state().phidot + 1.3138552).abs() < 1e-6);
}

#[test]
fn static_friction_holds_a_weak_signal() {
    for physics in ["arsim-1.1.9", "textbook"] {
        for signals in [
            [0.012, 0.012],
            [-0.012, -0.012],
            [0.012, -0.012],
            [0.012, 0.0],
        ] {
            let (record, _, world) = simulate(&constant(physics, 100, signals, ""));
            let st = world.state();
            assert_eq!(
                (st.pose.x, st.pose.y, st.pose.heading),
                (-0.2, 0.0, 0.0),
                "{physics} {signals:?}"
            );
            assert_eq!((st.v, st.phidot), (0.0, 0.0));
            assert!(col(&record, "tauL").iter().all(|&t| t == 0.0));
            assert!(col(&record, "tauR").iter().all(|&t| t == 0.0));
        }
        // c_t U / R_a = 0.0333 * 0.15 / 0.62 = 0.0080565 > c_C = 0.008: it moves.
        let (_, _, world) = simulate(&constant(physics, 100, [0.0125, 0.0125], ""));
        let st = world.state();
        assert!(st.pose.x > -0.2 + 1e-6, "{physics}: x = {}", st.pose.x);
        assert!(st.v > 0.0);
        assert_eq!(st.pose.heading, 0.0);
        let (_, _, world) = simulate(&constant(physics, 100, [-0.0125, 0.0125], ""));
        assert!(world.state().pose.heading > 1e-6, "{physics}: no turn");
    }
}

#[test]
fn heading_stays_wrapped_while_spinning() {
    for physics in ["arsim-1.1.9", "textbook"] {
        let (record, _, _) = simulate(&constant(physics, 3000, [-0.3, 0.3], ""));
        let heading = col(&record, "heading");
        assert!(heading.iter().all(|h| (-PI..=PI).contains(h)), "{physics}");
        let wraps: Vec<usize> = heading
            .windows(2)
            .enumerate()
            .filter(|(_, w)| w[1] - w[0] < -PI)
            .map(|(i, _)| i + 1)
            .collect();
        // Every wrap is a jump of 2 pi less one step's turn.
        for &k in &wraps {
            let jump = heading[k] - heading[k - 1];
            assert!(
                (jump + 2.0 * PI).abs() < 0.05,
                "{physics}: jump {jump} at {k}"
            );
        }
        // About one wrap per 2 pi / phidot seconds: 30 s at 1.31 or 1.00 rad/s.
        assert!(wraps.len() >= 4, "{physics}: wraps at {wraps:?}");
        // All other steps turn forwards by less than a tenth of a radian.
        for (i, w) in heading.windows(2).enumerate() {
            if !wraps.contains(&(i + 1)) {
                assert!(
                    (0.0..0.1).contains(&(w[1] - w[0])),
                    "{physics} step {}",
                    i + 1
                );
            }
        }
    }
    let (record, _, _) = simulate(&constant("arsim-1.1.9", 300, [-0.3, 0.3], ""));
    let heading = col(&record, "heading");
    let first = heading.windows(2).position(|w| w[1] < w[0]).map(|i| i + 1);
    assert_eq!(first, Some(256));
    assert!(heading[255] > 0.0 && heading[256] < 0.0);
    assert!(heading[255] > PI - 0.02 && heading[256] < -PI + 0.02);
}

#[test]
fn odometer_lags_the_true_pose_by_one_step() {
    // A curved run (signals 0.5, 0.3) as in ARSim's reference, noise-free, in open space.
    let extra = format!("{FAR_ARENA}[robot.odometer]\nnoise = 0.0\n");
    for physics in ["arsim-1.1.9", "textbook"] {
        let (record, summary, _) = simulate(&constant(physics, 1000, [0.5, 0.3], &extra));
        assert_eq!(summary.steps, 1000);
        let (x, y, h) = (
            col(&record, "x"),
            col(&record, "y"),
            col(&record, "heading"),
        );
        let (ox, oy, oh) = (
            col(&record, "odo_x"),
            col(&record, "odo_y"),
            col(&record, "odo_heading"),
        );
        assert_eq!((ox[0], oy[0], oh[0]), (x[0], y[0], h[0]));
        for k in 1..record.len() {
            assert!((ox[k] - x[k - 1]).abs() < 1e-12, "{physics} x at {k}");
            assert!((oy[k] - y[k - 1]).abs() < 1e-12, "{physics} y at {k}");
            assert!((oh[k] - h[k - 1]).abs() < 1e-12, "{physics} heading at {k}");
        }
        // And the lag is real: the estimate is not the pose of the same row.
        assert!((ox[500] - x[500]).abs() > 1e-4);
    }
}

/// Position error of the odometer estimate in row k against the true pose of row k - 1
/// (the pose it integrates up to).
fn odometer_errors(record: &MotionRecord) -> Vec<f64> {
    let (x, y) = (col(record, "x"), col(record, "y"));
    let (ox, oy) = (col(record, "odo_x"), col(record, "odo_y"));
    (1..record.len())
        .map(|k| ((ox[k] - x[k - 1]).powi(2) + (oy[k] - y[k - 1]).powi(2)).sqrt())
        .collect()
}

#[test]
fn odometer_noise_makes_the_estimate_drift() {
    let noisy = |seed: u64| {
        let extra = format!("seed = {seed}\n{FAR_ARENA}[robot.odometer]\nnoise = 0.001\n");
        simulate(&constant("arsim-1.1.9", 1000, [0.5, 0.5], &extra)).0
    };
    let a = noisy(1);
    assert_eq!(a.len(), 1001);
    let err = odometer_errors(&a);
    // err[k - 1] is the error in row k.
    let last = err[999];
    assert!(last > 1e-3, "error after 1000 steps {last}");
    let mean = |s: &[f64]| s.iter().sum::<f64>() / s.len() as f64;
    let early = mean(&err[0..100]);
    let late = mean(&err[899..1000]);
    assert!(late > early, "late {late} <= early {early}");
    assert!(late > 3.0 * early, "late {late} vs early {early}");
    // The heading estimate drifts too, while the true heading stays 0.
    assert!(col(&a, "heading").iter().all(|&h| h == 0.0));
    assert!(col(&a, "odo_heading")[1000].abs() > 1e-4);

    // Same seed, same record; another seed, another estimate but the same true path.
    assert_eq!(a, noisy(1));
    let b = noisy(2);
    assert_ne!(a, b);
    assert_eq!(col(&a, "x"), col(&b, "x"));
    assert_ne!(col(&a, "odo_x"), col(&b, "odo_x"));
}

/// rho_i of eq. 1.50 for a wall at perpendicular distance d0 ahead of the sensor.
fn rho(kappa: f64, d0: f64) -> f64 {
    let (a, b, range) = (0.03, 0.1, 1.0);
    let d = d0 / kappa.cos();
    if d < range {
        (kappa.cos() * (a / (d * d) + b)).min(1.0)
    } else {
        0.0
    }
}

/// Eq. 1.52 for 3 rays over an opening of 0.5 rad: kappa = -0.25, 0, 0.25 (eq. 1.51).
fn ir_by_hand(d0: f64) -> f64 {
    (rho(-0.25, d0) + rho(0.0, d0) + rho(0.25, d0)) / 3.0
}

/// The reading of a single forward IR sensor of a robot at the origin with `heading`, in front
/// of a thick wall whose near face is `d0` from the sensor (the sensor is on the rim, 0.2 m out).
fn ir_in_world(d0: f64, heading: f64) -> f64 {
    let near = 0.2 + d0;
    let (c, s) = (heading.cos(), heading.sin());
    // A wall 0.5 m thick and 10 m wide, perpendicular to the heading.
    let corners = [
        (near, -5.0),
        (near + 0.5, -5.0),
        (near + 0.5, 5.0),
        (near, 5.0),
    ];
    let poly: Vec<String> = corners
        .iter()
        .map(|&(u, v)| format!("[{:.17}, {:.17}]", u * c - v * s, u * s + v * c))
        .collect();
    let toml = format!(
        "physics = \"arsim-1.1.9\"\n[arena]\npolygons = [[{}]]\n[robot]\nx = 0.0\ny = 0.0\nheading = {heading:.17}\n\
         [[robot.ir_sensors]]\nangle = 0.0\nrays = 3\nopening = 0.5\n\
         [brain]\nkind = \"constant\"\nsignals = [0.0, 0.0]\n",
        poly.join(", ")
    );
    let s = scenario(&toml);
    let mut world = s.world();
    let mut brain = ConstantBrain([0.0, 0.0]);
    assert_eq!(
        world.readings(),
        &[0.0],
        "nothing read before the first step"
    );
    world.step(&mut brain);
    let first = world.readings()[0];
    world.step(&mut brain);
    assert_eq!(world.readings()[0], first, "the robot does not move");
    first
}

#[test]
fn ir_reading_against_a_wall_at_known_distance() {
    // By hand: kappa = 0: 0.03 / 0.25 + 0.1 = 0.22; kappa = +-0.25: d = 0.5 / cos 0.25 = 0.51603,
    // cos(0.25) (0.03 / 0.51603^2 + 0.1) = 0.96891 * 0.21266 = 0.20605; mean 0.21070.
    assert!((ir_by_hand(0.5) - 0.21070).abs() < 1e-5);
    let r = ir_in_world(0.5, 0.0);
    assert!((r - 0.21070).abs() < 1e-5, "{r}");
    assert!((r - ir_by_hand(0.5)).abs() < 1e-12, "{r}");
    // d0 = 0.25: 0.58 and 0.96891 (0.03 / 0.25802^2 + 0.1) = 0.53350; mean 0.54900.
    let r = ir_in_world(0.25, 0.0);
    assert!((r - 0.54900).abs() < 1e-5, "{r}");
    assert!((r - ir_by_hand(0.25)).abs() < 1e-12, "{r}");
    // Close to the wall every ray saturates at 1.
    assert_eq!(ir_in_world(0.15, 0.0), 1.0);
    // At 0.98 m the side rays (1.0114 m) are out of range: only 0.03 / 0.98^2 + 0.1 counts.
    let r = ir_in_world(0.98, 0.0);
    assert!(
        (r - (0.03 / 0.98f64.powi(2) + 0.1) / 3.0).abs() < 1e-12,
        "{r}"
    );
    // Beyond the range it reads 0.
    assert_eq!(ir_in_world(1.05, 0.0), 0.0);
    // The same geometry turned by the heading gives the same reading.
    for heading in [PI / 2.0, -2.0, 3.0] {
        let r = ir_in_world(0.5, heading);
        assert!((r - ir_by_hand(0.5)).abs() < 1e-9, "heading {heading}: {r}");
    }
}

fn approach_wall(timing: &str) -> Vec<f64> {
    let toml = format!(
        "physics = \"arsim-1.1.9\"\nsteps = 6\n[arena]\npolygons = [[[0.7, -5.0], [1.2, -5.0], [1.2, 5.0], [0.7, 5.0]]]\n\
         [robot]\nx = 0.0\ny = 0.0\n[[robot.ir_sensors]]\nangle = 0.0\n{timing}\n\
         [brain]\nkind = \"constant\"\nsignals = [0.5, 0.5]\n"
    );
    let (record, summary, _) = simulate(&toml);
    assert_eq!(summary.steps, 6);
    col(&record, "ir1")
}

#[test]
fn ir_timing_holds_the_reading_between_updates() {
    let held = approach_wall("timing = { period = 0.02 }");
    assert_eq!(held[0], 0.0, "row 0 has no reading");
    assert!(
        (held[1] - ir_by_hand(0.5)).abs() < 1e-12,
        "row 1 is read at the start pose"
    );
    assert_eq!(held[1], held[2], "row 2 holds the reading of row 1");
    assert!(
        held[3] > held[2],
        "row 3 is a new, closer reading: {held:?}"
    );
    assert_eq!(held[3], held[4]);
    assert!(held[5] > held[4]);
    // Without a period every row is a new reading, and the updated rows agree.
    let every = approach_wall("");
    assert!(every[2] > every[1], "{every:?}");
    assert_eq!(every[1], held[1]);
    assert_eq!(every[3], held[3]);
    assert_eq!(every[5], held[5]);
}

#[test]
fn collision_ends_the_run_after_its_step() {
    // Straight ahead from (-0.2, 0) into the east wall at x = 1.8: contact when x > 1.6.
    let (record, summary, world) = simulate(&constant("arsim-1.1.9", 2000, [0.5, 0.5], ""));
    assert!(summary.collided && summary.terminated_by_collision);
    assert!(summary.steps < 2000);
    assert_eq!(record.len() as u64, summary.steps + 1);
    assert_eq!(world.steps(), summary.steps);
    let collided = col(&record, "collided");
    let x = col(&record, "x");
    let n = record.len();
    assert_eq!(collided[n - 1], 1.0);
    assert!(collided[..n - 1].iter().all(|&c| c == 0.0));
    assert!(
        x[n - 1] > 1.6 && x[n - 2] <= 1.6,
        "{} {}",
        x[n - 2],
        x[n - 1]
    );
    // Travel time: 1.8 m at about 0.3876 m/s.
    let expected_steps = 1.8 / 0.387604 / 0.01;
    assert!(
        (summary.steps as f64 - expected_steps).abs() < 15.0,
        "{}",
        summary.steps
    );
}

#[test]
fn without_stop_on_collision_the_robot_stays_out_of_the_wall() {
    let extra = "stop_on_collision = false\n";
    let (record, summary, world) = simulate(&constant("arsim-1.1.9", 2000, [0.5, 0.5], extra));
    assert_eq!(summary.steps, 2000);
    assert!(summary.collided && !summary.terminated_by_collision);
    assert_eq!(record.len(), 2001);
    let collided = col(&record, "collided");
    assert!(collided.iter().filter(|&&c| c == 1.0).count() > 100);
    let (x, y) = (col(&record, "x"), col(&record, "y"));
    let arena = world.arena();
    for k in 0..record.len() {
        let clearance = arena.clearance(Vec2::new(x[k], y[k]));
        assert!(
            clearance >= 0.2 - 1e-12,
            "row {k}: centre {clearance} m from the wall"
        );
        assert!(x[k] <= 1.6, "row {k}: x = {}", x[k]);
    }
    // Stopped at the wall: in every colliding row the speed and the wheel speeds are zero.
    let (v, vx) = (col(&record, "V"), col(&record, "vx"));
    let (om_l, om_r) = (col(&record, "omegaL"), col(&record, "omegaR"));
    for k in (0..record.len()).filter(|&k| collided[k] == 1.0) {
        assert_eq!(
            (v[k], vx[k], om_l[k], om_r[k]),
            (0.0, 0.0, 0.0, 0.0),
            "row {k}"
        );
    }
    // It ends pressed against the wall, within one step's travel.
    assert!(1.6 - x[2000] < 0.005, "x = {}", x[2000]);
}
