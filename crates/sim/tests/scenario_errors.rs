//! Scenario files with bad input are refused with `ScenarioError::Invalid`, whose message names
//! the file, the line where the offending key is written, the key and what is allowed there; and
//! the issue's example scenario is accepted, runs as written, and takes ARSim's value for every
//! key it omits.

use ares_sim::brains::BrainConfig;
use ares_sim::geometry::Vec2;
use ares_sim::{MotionRecord, PhysicsProfile, Scenario, ScenarioError, run};
use std::path::Path;

const FILE: &str = "bad-scenario.toml";

/// The 1-based number of the (first) line of `src` containing `needle`.
fn line_of(src: &str, needle: &str) -> usize {
    src.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("`{needle}` not in the scenario"))
        + 1
}

/// Checks that `src` is refused as invalid at the line containing `at_line`, for `key`, with a
/// message containing every one of `allowed`; returns the message.
fn refused(src: &str, at_line: &str, key: &str, allowed: &[&str]) -> String {
    let err = Scenario::from_toml(src, Path::new(FILE)).expect_err("scenario accepted");
    let shown = err.to_string();
    eprintln!("{shown}");
    let ScenarioError::Invalid {
        file,
        line,
        key: err_key,
        message,
        ..
    } = &err
    else {
        panic!("not ScenarioError::Invalid: {err:?}");
    };
    assert_eq!(file, Path::new(FILE));
    assert_eq!(err_key, key, "{shown}");
    let expected_line = line_of(src, at_line);
    assert_eq!(*line, Some(expected_line), "{shown}");
    assert!(
        shown.starts_with(&format!("{FILE}:{expected_line}:")),
        "{shown}"
    );
    assert!(shown.contains(&format!("`{key}`")), "{shown}");
    for a in allowed {
        assert!(message.contains(a), "`{a}` missing from: {shown}");
    }
    shown
}

#[test]
fn unknown_top_level_key() {
    let src = "steps = 10\nspeed = 3.0\ndt = 0.01\n";
    refused(
        src,
        "speed",
        "speed",
        &["unknown field `speed`", "`steps`", "`dt`"],
    );
}

#[test]
fn unknown_nested_key() {
    let src = "steps = 10\n[robot]\nx = 0.0\n[[robot.ir_sensors]]\nangle = 0.5\ncolour = \"red\"\n";
    refused(
        src,
        "colour",
        "robot.ir_sensors[0].colour",
        &["unknown field `colour`", "`rays`", "`opening`"],
    );
    let src = "[robot.body]\nmass = 3.0\nweight = 3.0\n";
    refused(
        src,
        "weight",
        "robot.body.weight",
        &["unknown field `weight`", "`mass`"],
    );
}

#[test]
fn wrong_type() {
    let src = "steps = 10\ndt = \"fast\"\n";
    refused(src, "dt =", "dt", &["string", "f64"]);
    let src = "steps = 1.5\n";
    refused(src, "steps", "steps", &["float", "u64"]);
}

#[test]
fn polygon_of_fewer_than_three_points() {
    let src = "[arena]\npolygons = [\n  [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]],\n  [[3.0, 3.0], [4.0, 4.0]],\n]\n";
    refused(
        src,
        "[[3.0, 3.0]",
        "arena.polygons[1]",
        &["2 point(s)", "at least 3"],
    );
}

#[test]
fn non_finite_numbers() {
    for value in ["nan", "inf", "-inf", "+nan"] {
        let src = format!("steps = 10\ndt = {value}\n");
        refused(&src, "dt =", "dt", &["finite numbers > 0 and <= 1"]);
    }
    let src = "[robot]\nx = nan\n";
    refused(src, "x = nan", "robot.x", &["finite number"]);
    let src = "[arena]\npolygons = [[[0.0, 0.0], [inf, 0.0], [1.0, 1.0]]]\n";
    refused(src, "polygons", "arena.polygons[0][1]", &["finite number"]);
}

#[test]
fn time_step_must_be_positive() {
    // An integer 0 is read as the float 0 and refused by range, like the others.
    for (value, shown) in [("0.0", "0"), ("0", "0"), ("-0.01", "-0.01"), ("2.0", "2")] {
        let src = format!("steps = 10\ndt = {value}\n");
        refused(
            &src,
            "dt =",
            "dt",
            &[
                shown,
                "is out of range",
                "allowed are finite numbers > 0 and <= 1",
            ],
        );
    }
    // dt = 1 s itself is allowed, for a body whose drag step it keeps stable.
    let src = "steps = 10\ndt = 1.0\n[robot.body]\nalpha = 1.0\nbeta = 0.1\n";
    assert!(Scenario::from_toml(src, Path::new(FILE)).is_ok());
}

#[test]
fn a_time_step_for_which_the_euler_step_grows_is_refused() {
    // ARSim's body: V is multiplied by 1 - 15 dt / 3 each step, which grows in size beyond
    // dt = 0.4 s (at dt = 1, by -4: too slowly to overflow within a 500-step probe, but a
    // long trial gives NaN).
    let src = "steps = 5000\ndt = 1.0\n";
    refused(
        src,
        "dt =",
        "dt",
        &["dt = 1 s is not allowed", "by -4", "dt <= 0.4 s"],
    );
    assert!(Scenario::from_toml("steps = 5000\ndt = 0.4\n", Path::new(FILE)).is_ok());
    // The turn has its own limit: 2 inertia / beta = 0.4 s here, below the speed's 6 s.
    let turn = "steps = 10\ndt = 0.5\n[robot.body]\nalpha = 1.0\nbeta = 1.0\ninertia = 0.2\n";
    refused(
        turn,
        "dt =",
        "dt",
        &[
            "robot.body.beta / robot.body.inertia = 5 per s",
            "dt <= 0.4 s",
        ],
    );
}

#[test]
fn steps_out_of_range() {
    refused("steps = 0\n", "steps", "steps", &["from 1 to 10000000"]);
    refused(
        "steps = 10000001\n",
        "steps",
        "steps",
        &["from 1 to 10000000"],
    );
    assert!(Scenario::from_toml("steps = 10000000\n", Path::new(FILE)).is_ok());
}

#[test]
fn negative_radius() {
    let src = "[robot.body]\nmass = 3.0\nradius = -0.2\n";
    refused(
        src,
        "radius",
        "robot.body.radius",
        &["-0.2", "finite numbers > 0"],
    );
    let src = "[robot]\nbody = { radius = -0.2 }\n";
    refused(src, "body", "robot.body.radius", &["finite numbers > 0"]);
}

#[test]
fn too_few_rays() {
    let src = "[[robot.ir_sensors]]\nangle = 0.5\n[[robot.ir_sensors]]\nangle = -0.5\nrays = 0\n";
    refused(
        src,
        "rays",
        "robot.ir_sensors[1].rays",
        &["0 is out of range", "from 1 to 1000"],
    );
}

#[test]
fn brain_weights_must_match_the_sensors() {
    let src = "[[robot.ir_sensors]]\nangle = 0.5\n[[robot.ir_sensors]]\nangle = -0.5\n\
               [brain]\nkind = \"linear\"\nbias = [0.5, 0.5]\nweights = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]\n";
    refused(
        src,
        "weights",
        "brain.weights",
        &["[3, 3]", "2 rows", "of 2 weights each", "ir1, ir2"],
    );
    let src = "[brain]\nkind = \"linear\"\nweights = [[0.0, 0.0]]\n";
    refused(src, "weights", "brain.weights", &["2 rows"]);
}

#[test]
fn robot_starting_on_an_edge() {
    // 0.1 m from the east wall's inner face at x = 1.8, with a body radius of 0.2 m.
    let src = "steps = 10\n[robot]\nx = 1.7\ny = 0.0\n";
    refused(
        src,
        "x = 1.7",
        "robot.x",
        &["overlapping an edge", "0.1000", "radius 0.2"],
    );
}

#[test]
fn robot_starting_inside_a_polygon() {
    // A 1 m square obstacle around the robot, 0.5 m from it on every side.
    let src = "steps = 10\n[arena]\npreset = \"arsim-default\"\n\
               polygons = [[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]]\n\
               [robot]\nx = 0.5\ny = 0.5\n";
    refused(
        src,
        "x = 0.5",
        "robot.x",
        &["inside arena polygon 6", "free space"],
    );
}

#[test]
fn unknown_physics_profile() {
    let src = "steps = 10\nphysics = \"newtonian\"\n";
    refused(
        src,
        "physics",
        "physics",
        &["newtonian", "textbook", "arsim-1.1.9"],
    );
}

#[test]
fn unknown_brain_kind() {
    let src = "steps = 10\n[brain]\nkind = \"neural\"\n";
    refused(
        src,
        "kind",
        "brain.kind",
        &["neural", "linear", "random-walk", "constant"],
    );
}

fn four_ir(read_time: f64, timing_table: &str) -> String {
    let mut src = String::from("steps = 10\ndt = 0.01\n");
    for angle in [0.3, -0.3, 1.2, -1.2] {
        src += &format!(
            "[[robot.ir_sensors]]\nangle = {angle}\ntiming = {{ read_time = {read_time} }}\n"
        );
    }
    src + timing_table
}

#[test]
fn timing_over_budget_is_refused_unless_accepted() {
    // Four reads of 3 ms each take 12 ms in a 10 ms step.
    let src = four_ir(0.003, "[timing]\nbrain = 0.0\n");
    let shown = refused(
        &src,
        "[timing]",
        "timing",
        &[
            "ir1 read 0.003 s",
            "ir2 read 0.003 s",
            "ir3 read 0.003 s",
            "ir4 read 0.003 s",
            "0.012000 s",
            "dt = 0.01 s",
            "accept_unrealistic = true",
        ],
    );
    assert!(
        !shown.contains("brain 0"),
        "zero-length events are not listed: {shown}"
    );
    // The brain's time counts too, and is named.
    let src = four_ir(0.002, "[timing]\nbrain = 0.003\n");
    refused(&src, "[timing]", "timing", &["brain 0.003 s", "0.011000 s"]);
    // Within the budget, or accepted explicitly, the scenario runs.
    assert!(Scenario::from_toml(&four_ir(0.0025, ""), Path::new(FILE)).is_ok());
    let accepted = four_ir(0.003, "[timing]\naccept_unrealistic = true\n");
    let s = Scenario::from_toml(&accepted, Path::new(FILE)).expect("accepted");
    assert!(s.config.timing.accept_unrealistic);
    // Spreading the reads over two steps brings each step within the budget.
    let mut spread = String::from("steps = 10\n");
    for (i, angle) in [0.3, -0.3, 1.2, -1.2].into_iter().enumerate() {
        spread += &format!(
            "[[robot.ir_sensors]]\nangle = {angle}\ntiming = {{ read_time = 0.003, period = 0.02, phase = {} }}\n",
            0.01 * (i % 2) as f64
        );
    }
    assert!(
        Scenario::from_toml(&spread, Path::new(FILE)).is_ok(),
        "{spread}"
    );
}

#[test]
fn timing_over_budget_without_a_timing_table_still_names_the_events() {
    let src = four_ir(0.003, "");
    let err = Scenario::from_toml(&src, Path::new(FILE)).expect_err("accepted");
    let shown = err.to_string();
    let ScenarioError::Invalid {
        key, message, line, ..
    } = &err
    else {
        panic!("{err:?}");
    };
    // Without a [timing] table the error points at the first sensor's read time.
    assert_eq!(key, "robot.ir_sensors[0].timing.read_time");
    let expected_line = src.lines().position(|l| l.contains("read_time")).unwrap() + 1;
    assert_eq!(*line, Some(expected_line), "{shown}");
    assert!(shown.starts_with(FILE), "{shown}");
    for i in 1..=4 {
        assert!(message.contains(&format!("ir{i} read 0.003 s")), "{shown}");
    }
    assert!(message.contains("accept_unrealistic"), "{shown}");
}

#[test]
fn period_must_be_a_multiple_of_dt() {
    let src = "dt = 0.01\n[[robot.ir_sensors]]\nangle = 0.0\ntiming = { period = 0.015 }\n";
    refused(
        src,
        "timing",
        "robot.ir_sensors[0].timing.period",
        &["0.015 s", "whole multiple of dt = 0.01 s"],
    );
    let src = "dt = 0.01\n[robot.odometer]\ntiming = { period = 0.02, phase = 0.02 }\n";
    refused(
        src,
        "timing",
        "robot.odometer.timing.phase",
        &["below the period"],
    );
    let ok = "dt = 0.01\n[[robot.ir_sensors]]\nangle = 0.0\ntiming = { period = 0.03 }\n";
    assert!(Scenario::from_toml(ok, Path::new(FILE)).is_ok());
}

const EXAMPLE: &str = r#"steps = 1000
dt = 0.01
physics = "arsim-1.1.9"
seed = 1
[arena]
preset = "arsim-default"
[robot]
x = -0.2
y = 0.0
heading = 0.0
[[robot.ir_sensors]]
angle = 0.7854
[[robot.ir_sensors]]
angle = -0.7854
[robot.odometer]
noise = 0.0
[brain]
kind = "linear"
bias = [0.5, 0.3]
weights = [[0.0, 0.0], [0.0, 0.0]]
"#;

#[test]
fn the_example_scenario_runs_as_written() {
    let s = Scenario::from_toml(EXAMPLE, Path::new("example.toml")).expect("example refused");
    let c = &s.config;
    assert_eq!((c.steps, c.dt, c.seed), (1000, 0.01, 1));
    assert_eq!(c.physics, PhysicsProfile::Arsim119);
    assert!(c.stop_on_collision);
    let mut world = s.world();
    let mut brain = s.brain();
    assert_eq!(world.input_names(), ["ir1", "ir2"]);
    let mut record = MotionRecord::new(&world, 1001);
    let summary = run(&mut world, &mut brain, c.steps, Some(&mut record));
    // The reference run ref_const_b: 1000 steps without collision, settling at V = 0.308110,
    // phidot = -0.456854 (ARSIM.md).
    assert_eq!(summary.steps, 1000);
    assert!(!summary.collided);
    assert_eq!(record.len(), 1001);
    let st = world.state();
    assert!((st.v - 0.308110).abs() < 1e-6, "V = {}", st.v);
    assert!(
        (st.phidot + 0.456854).abs() < 1e-6,
        "phidot = {}",
        st.phidot
    );
    assert!(
        record.column("sigL").unwrap()[1..]
            .iter()
            .all(|&s| s == 0.5)
    );
    assert!(
        record.column("sigR").unwrap()[1..]
            .iter()
            .all(|&s| s == 0.3)
    );
}

#[test]
fn the_example_scenario_takes_arsims_defaults() {
    let s = Scenario::from_toml(EXAMPLE, Path::new("example.toml")).expect("example refused");
    let c = &s.config;
    let b = &c.robot.body;
    assert_eq!(
        (b.mass, b.inertia, b.radius, b.wheel_radius, b.alpha, b.beta),
        (3.0, 0.2, 0.2, 0.1, 15.0, 0.78)
    );
    assert_eq!((b.a(), b.b()), (10.0, 2.0));
    let m = &c.robot.motors;
    assert_eq!(
        (
            m.max_voltage,
            m.torque_constant,
            m.emf_constant,
            m.resistance
        ),
        (12.0, 0.0333, 0.0333, 0.62)
    );
    assert_eq!(
        (
            m.coulomb_friction,
            m.viscous_friction,
            m.gear_ratio,
            m.gear_efficiency,
            m.max_wheel_torque
        ),
        (0.008, 0.02, 2.0, 1.0, 1.0)
    );
    assert_eq!(m.torque_noise, 0.0);
    let ir = &c.robot.ir_sensors;
    assert_eq!(ir.len(), 2);
    // ARSim's own mounting angle, 0.7854 as written (not pi / 4).
    let arsim_angle: f64 = "0.7854".parse().unwrap();
    assert_eq!((ir[0].angle, ir[1].angle), (arsim_angle, -arsim_angle));
    for s in ir {
        assert_eq!(
            (s.rays, s.opening, s.range, s.a, s.b),
            (3, 0.5, 1.0, 0.03, 0.1)
        );
        assert_eq!(s.noise, 0.0);
        assert_eq!(
            (s.timing.period, s.timing.phase, s.timing.read_time),
            (Some(0.01), 0.0, 0.0),
            "the resolved period is written out: every step"
        );
    }
    assert!(c.robot.light_sensors.is_empty() && c.robot.bumpers.is_empty());
    assert!(c.robot.laser.is_none() && c.robot.compass.is_none());
    assert_eq!(c.robot.odometer.noise, 0.0);
    assert!(!c.robot.odometer.brain_input);
    assert_eq!((c.timing.brain, c.timing.motor_transfer), (0.0, 0.0));
    assert!(!c.timing.accept_unrealistic);
    // The arena of TestRunRobot, vertex for vertex (ARSIM.md).
    let expected: [&[(f64, f64)]; 6] = [
        &[(-0.9, 0.9), (-0.9, 0.7), (-0.7, 0.7), (-0.7, 0.9)],
        &[(-2.0, -2.0), (-1.8, -2.0), (-1.8, 2.0), (-2.0, 2.0)],
        &[(-1.8, -2.0), (1.8, -2.0), (1.8, -1.8), (-1.8, -1.8)],
        &[(2.0, -2.0), (1.8, -2.0), (1.8, 2.0), (2.0, 2.0)],
        &[(-1.8, 2.0), (1.8, 2.0), (1.8, 1.8), (-1.8, 1.8)],
        &[(0.9, -0.9), (0.9, -0.7), (0.7, -0.7), (0.7, -0.9)],
    ];
    let polygons = s.world.arena.polygons();
    assert_eq!(polygons.len(), 6);
    for (got, want) in polygons.iter().zip(expected) {
        let want: Vec<Vec2> = want.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        assert_eq!(got, &want);
    }
    assert_eq!(s.world.arena.edges().len(), 24);
}

#[test]
fn an_empty_scenario_is_arsims_test_run() {
    let s = Scenario::from_toml("", Path::new("empty.toml")).expect("empty refused");
    let c = &s.config;
    assert_eq!((c.steps, c.dt, c.seed), (1000, 0.01, 0));
    assert_eq!((c.robot.x, c.robot.y, c.robot.heading), (-0.2, 0.0, 0.0));
    assert_eq!(c.robot.ir_sensors.len(), 2);
    assert_eq!(s.world.arena.polygons().len(), 6);
    let BrainConfig::RandomWalk(w) = &c.brain else {
        panic!("default brain {:?}", c.brain);
    };
    assert_eq!(
        (
            w.forward,
            w.turn,
            w.turn_probability,
            w.stop_turn_probability
        ),
        (0.5, 0.7, 0.01, 0.03)
    );
}

#[test]
fn range_and_bearing_sectors_out_of_range() {
    for (sectors, shown) in [("0", "0 is out of range"), ("17", "17 is out of range")] {
        let src = format!("[robot.range_and_bearing]\nrange = 0.4\nsectors = {sectors}\n");
        refused(
            &src,
            "sectors",
            "robot.range_and_bearing.sectors",
            &[shown, "whole numbers from 1 to 16"],
        );
    }
}

#[test]
fn range_and_bearing_range_not_positive() {
    for range in ["0.0", "-0.5", "nan", "inf"] {
        let src = format!("[robot.range_and_bearing]\nsectors = 8\nrange = {range}\n");
        refused(
            &src,
            "range =",
            "robot.range_and_bearing.range",
            &["finite numbers > 0"],
        );
    }
}

#[test]
fn range_and_bearing_noise_negative() {
    let src = "[robot.range_and_bearing]\nnoise = -0.1\n";
    refused(
        src,
        "noise",
        "robot.range_and_bearing.noise",
        &["-0.1 is out of range", "finite numbers >= 0"],
    );
}

#[test]
fn range_and_bearing_unknown_key_and_bad_timing() {
    let src = "[robot.range_and_bearing]\nsector = 4\n";
    refused(
        src,
        "sector",
        "robot.range_and_bearing.sector",
        &["unknown field `sector`", "`sectors`", "`range`"],
    );
    let src = "dt = 0.01\n[robot.range_and_bearing]\ntiming = { period = 0.015 }\n";
    refused(
        src,
        "timing",
        "robot.range_and_bearing.timing.period",
        &["whole multiple of dt"],
    );
}

#[test]
fn range_and_bearing_inputs_come_last_before_the_odometer() {
    let src = "[robot.range_and_bearing]\nsectors = 3\n[robot.odometer]\nbrain_input = true\n";
    let s = Scenario::from_toml(src, Path::new(FILE)).expect("accepted");
    let names = s.config.robot.input_names();
    assert_eq!(
        names,
        [
            "ir1",
            "ir2",
            "rab1",
            "rab2",
            "rab3",
            "odo_x",
            "odo_y",
            "odo_heading"
        ]
    );
    let rab = s.config.robot.range_and_bearing.expect("fitted");
    assert_eq!((rab.sectors, rab.range, rab.noise), (3, 0.5, 0.0));
    assert_eq!(rab.timing.period, Some(0.01), "the period resolved to dt");
    // A lone robot sees no other: every sector reads 0.
    let mut world = s.world();
    let mut brain = s.brain();
    world.step(&mut *brain);
    assert_eq!(world.readings()[2..5], [0.0; 3]);
}

#[test]
fn goal_radar_needs_a_goal_and_a_positive_range() {
    let src = "[robot.goal_radar]\nrange = 1.0\n";
    refused(
        src,
        "[robot.goal_radar]",
        "robot.goal_radar",
        &["missing field `goal`"],
    );
    for range in ["0.0", "-1.0", "nan"] {
        let src = format!("[robot.goal_radar]\ngoal = [1.0, 0.5]\nrange = {range}\n");
        refused(
            &src,
            "range =",
            "robot.goal_radar.range",
            &["allowed are finite numbers > 0"],
        );
    }
    let src = "[robot.goal_radar]\ngoal = [1.0, 2e7]\n";
    refused(
        src,
        "goal =",
        "robot.goal_radar.goal[1]",
        &["allowed are finite numbers from"],
    );
    let src = "[robot.goal_radar]\ngoal = [1.0, 0.5]\nslices = 8\n";
    refused(
        src,
        "slices",
        "robot.goal_radar.slices",
        &["unknown field `slices`", "`goal`", "`range`", "`timing`"],
    );
    let src = "[robot.goal_radar]\ngoal = [1.0, 0.5, 3.0]\n";
    refused(
        src,
        "goal =",
        "robot.goal_radar.goal[2]",
        &["give exactly 2"],
    );
    let src = "[robot.goal_radar]\ngoal = [1.0, 0.5]\ntiming = { period = 0.015 }\n";
    refused(
        src,
        "timing =",
        "robot.goal_radar.timing.period",
        &["whole multiple of dt"],
    );
}

#[test]
fn laser_angles_must_be_finite_and_as_many_as_the_rays() {
    let src = "[robot.laser]\nrays = 3\nangles = [0.0, 1.0]\n";
    refused(
        src,
        "rays = 3",
        "robot.laser.rays",
        &["with `angles`, `rays` must be their count, 2"],
    );
    let src = "[robot.laser]\nrays = 2\nangles = []\n";
    refused(
        src,
        "angles",
        "robot.laser.angles",
        &["give 1 to 16 ray angles"],
    );
    let src = "[robot.laser]\nrays = 2\nangles = [0.0, inf]\n";
    refused(
        src,
        "angles",
        "robot.laser.angles[1]",
        &["give a finite number"],
    );
    let ok = "[robot.laser]\nrays = 2\nangles = [0.5, -0.5]\n";
    let s = Scenario::from_toml(ok, Path::new(FILE)).unwrap();
    assert_eq!(
        s.world.robot.laser.unwrap().angles.unwrap().as_slice(),
        [0.5, -0.5]
    );
}
