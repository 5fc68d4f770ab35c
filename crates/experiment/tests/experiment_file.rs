//! The experiment file: what `Experiment::from_toml` refuses (each error naming the file, the
//! line and the key), the resolved configuration with every default filled in, and the four
//! experiment files shipped in `experiments/`.

use ares_experiment::{Combine, Experiment, ExperimentError};
use ares_sim::{ArenaPreset, ScenarioError};
use std::path::{Path, PathBuf};

/// The file name errors must carry.
const FILE: &str = "bad.toml";

/// The 1-based line of the first line of `src` containing `needle`.
fn line_of(src: &str, needle: &str) -> usize {
    src.lines()
        .position(|l| l.contains(needle))
        .unwrap_or_else(|| panic!("{needle:?} is not in the source"))
        + 1
}

/// Refuses `src` and returns the error's key, line and whole message, after checking that it
/// is an [`ExperimentError::Invalid`] naming the file, a line and the key.
fn refused(src: &str) -> (String, usize, String) {
    let err = match Experiment::from_toml(src, Path::new(FILE)) {
        Ok(_) => panic!("accepted:\n{src}"),
        Err(e) => e,
    };
    let text = err.to_string();
    match err {
        ExperimentError::Invalid(ScenarioError::Invalid {
            file, line, key, ..
        }) => {
            assert_eq!(file, PathBuf::from(FILE), "{text}");
            let line = line.unwrap_or_else(|| panic!("no line in {text:?}"));
            assert!(
                text.starts_with(&format!("{FILE}:{line}:")),
                "{text:?} should start with the file and line"
            );
            assert!(
                text.contains(&format!("key `{key}`")),
                "{text:?} should name the key"
            );
            (key, line, text)
        }
        other => panic!("expected an invalid-file error, got {other:?}"),
    }
}

/// Checks that `src` is refused with `key` reported at the line containing `needle`, and
/// returns the message.
fn refused_at(src: &str, key: &str, needle: &str) -> String {
    let (k, line, text) = refused(src);
    assert_eq!(k, key, "{text}");
    assert_eq!(line, line_of(src, needle), "{text}");
    text
}

#[test]
fn unknown_keys_are_refused() {
    refused_at("nme = \"x\"\n", "nme", "nme");
    let src = "name = \"x\"\n[task]\ntrials = 2\ntrails = 3\n";
    let text = refused_at(src, "task.trails", "trails = 3");
    assert!(text.contains("unknown field"), "{text}");
    refused_at(
        "name = \"x\"\n[simulation]\nstep = 10\n",
        "simulation.step",
        "step = 10",
    );
    refused_at(
        "name = \"x\"\n[noise]\nsonar = 0.1\n",
        "noise.sonar",
        "sonar",
    );
}

#[test]
fn zero_trials_are_refused() {
    let src = "name = \"x\"\n[task]\nkind = \"obstacle-avoidance\"\ntrials = 0\n";
    let text = refused_at(src, "task.trials", "trials = 0");
    assert!(text.contains("from 1 to 1000"), "{text}");
    refused_at(
        "name = \"x\"\n[task]\ntrials = 1001\n",
        "task.trials",
        "trials",
    );
}

#[test]
fn brain_inputs_must_match_the_sensors() {
    // The default robot has ARSim's two IR sensors.
    let src = "name = \"x\"\n[brain]\nhidden = [2]\ninputs = 7\n";
    let text = refused_at(src, "brain.inputs", "inputs = 7");
    assert!(text.contains("ir1, ir2"), "{text}");
    // The matching count is accepted.
    let ok = Experiment::from_toml("name = \"x\"\n[brain]\ninputs = 2\n", Path::new(FILE));
    assert_eq!(ok.unwrap().spec().inputs, 2);
}

#[test]
fn a_zero_time_step_is_refused() {
    let src = "name = \"x\"\n[simulation]\nsteps = 10\ndt = 0\n";
    refused_at(src, "simulation.dt", "dt = 0");
    refused_at(
        "name = \"x\"\n[simulation]\nsteps = 0\n",
        "simulation.steps",
        "steps = 0",
    );
}

#[test]
fn homing_needs_a_light() {
    // `light` is not written: the error points at the task table.
    let src = "name = \"x\"\n[task]\nkind = \"homing\"\n";
    let text = refused_at(src, "task.light", "[task]");
    assert!(text.contains("0 light(s)"), "{text}");
    // Light 1 of an arena with one light.
    let src = "name = \"x\"\n[arena]\nlights = [{ x = 1.0, y = 1.0 }]\n[task]\nkind = \"homing\"\nlight = 1\n";
    refused_at(src, "task.light", "light = 1");
    let src = "name = \"x\"\n[arena]\nlights = [{ x = 1.0, y = 1.0 }]\n[task]\nkind = \"homing\"\nsuccess_radius = 0.0\n";
    refused_at(src, "task.success_radius", "success_radius");
}

#[test]
fn wall_following_needs_an_existing_sensor_and_a_target_reading() {
    let src = "name = \"x\"\n[task]\nkind = \"wall-following\"\nsensor = 9\n";
    let text = refused_at(src, "task.sensor", "sensor = 9");
    assert!(text.contains("from 1 to 2"), "{text}");
    let src = "name = \"x\"\n[task]\nkind = \"wall-following\"\nsensor = 0\n";
    refused_at(src, "task.sensor", "sensor = 0");
    let src = "name = \"x\"\n[task]\nkind = \"wall-following\"\ntarget = 1.5\n";
    refused_at(src, "task.target", "target");
    // Keys of another task are refused: written there, they would do nothing.
    let src = "name = \"x\"\n[task]\nkind = \"obstacle-avoidance\"\nsensor = 9\ntarget = 7.0\n";
    let text = refused_at(src, "task.sensor", "sensor = 9");
    assert!(text.contains("wall-following"), "{text}");
}

#[test]
fn exploration_cells_must_be_positive() {
    let src = "name = \"x\"\n[task]\nkind = \"exploration\"\ncell_size = 0.0\n";
    refused_at(src, "task.cell_size", "cell_size");
}

#[test]
fn a_start_region_without_free_space_is_refused() {
    // Inside the square obstacle at [-0.9, -0.7] x [0.7, 0.9] of ARSim's arena.
    let src =
        "name = \"x\"\n[task]\ntrials = 1\n[task.start]\nx = [-0.85, -0.75]\ny = [0.75, 0.85]\n";
    let text = refused_at(src, "task.start", "[task.start]");
    assert!(text.contains("no free start pose"), "{text}");
    // A clearance no pose of the arena has.
    let src = "name = \"x\"\n[task.start]\nclearance = 5.0\n";
    refused_at(src, "task.start", "[task.start]");
}

#[test]
fn malformed_start_regions_are_refused() {
    let src = "name = \"x\"\n[task.start]\nx = [1.0, -1.0]\n";
    refused_at(src, "task.start.x", "x = ");
    let src = "name = \"x\"\n[task.start]\nclearance = -0.1\n";
    refused_at(src, "task.start.clearance", "clearance");
    let src = "name = \"x\"\n[task]\nmax_speed = 0.0\n";
    refused_at(src, "task.max_speed", "max_speed");
}

#[test]
fn names_must_be_plain() {
    let text = refused_at("name = \"a/b\"\n", "name", "name");
    assert!(text.contains("\"a/b\""), "{text}");
    refused_at("seed = 3\nname = \"\"\n", "name", "name");
    refused_at("name = \"..\\\\x\"\n", "name", "name");
    // Only dots would put the run folder over `output` or outside it.
    for dots in ["..", "."] {
        let text = refused_at(&format!("name = \"{dots}\"\n"), "name", "name");
        assert!(text.contains("not only dots"), "{text}");
    }
    assert!(Experiment::from_toml("name = \"v1.2\"\n", Path::new("x.toml")).is_ok());
}

#[test]
fn negative_noise_is_refused() {
    let src = "name = \"x\"\n[noise]\nodometer = 0.0\nir = -1\n";
    // `ir = -1` is an integer in TOML, read as the number -1 and refused as out of range.
    let text = refused_at(src, "noise.ir", "ir = -1");
    assert!(text.contains("-1 is out of range"), "{text}");
    let src = "name = \"x\"\n[noise]\nmotor = -0.5\n";
    let text = refused_at(src, "noise.motor", "motor");
    assert!(text.contains("from 0 to 10"), "{text}");
    let src = "name = \"x\"\n[noise]\nmotor_gain = 11.0\n";
    let text = refused_at(src, "noise.motor_gain", "motor_gain");
    assert!(text.contains("11 is out of range"), "{text}");
}

#[test]
fn a_population_of_one_is_refused() {
    let src = "name = \"x\"\n[optimizer]\nkind = \"ga\"\ngenerations = 3\npopulation = 1\n";
    let (_, _, text) = refused(src);
    assert!(text.contains("optimizer.population"), "{text}");
    assert!(text.contains("at least 2"), "{text}");
}

#[test]
fn a_population_of_one_is_reported_at_its_key_and_line() {
    let src = "name = \"x\"\n[optimizer]\nkind = \"ga\"\ngenerations = 3\npopulation = 1\n";
    refused_at(src, "optimizer.population", "population = 1");
}

#[test]
fn brain_errors_are_reported_at_their_key_and_line() {
    let src = "name = \"x\"\n[brain]\nkind = \"feedforward\"\nhidden = [3, 0]\n";
    let text = refused_at(src, "brain.hidden", "hidden = [3, 0]");
    assert!(!text.contains("key `brain`"), "{text}");
}

#[test]
fn brain_errors_name_the_key() {
    let src = "name = \"x\"\n[brain]\nkind = \"feedforward\"\nhidden = [3, 0]\n";
    let (_, _, text) = refused(src);
    assert!(text.contains("brain.hidden"), "{text}");
}

#[test]
fn a_missing_file_is_a_read_error_naming_it() {
    let path = Path::new("/nonexistent/ares/experiment.toml");
    let err = Experiment::load(path).unwrap_err();
    assert!(matches!(err, ExperimentError::Read { .. }), "{err:?}");
    assert!(
        err.to_string()
            .contains("/nonexistent/ares/experiment.toml"),
        "{err}"
    );
}

#[test]
fn the_resolved_configuration_has_every_default_filled_in() {
    let e = Experiment::from_toml("name = \"defaults\"\n", Path::new("defaults.toml")).unwrap();
    let c = e.config();
    assert_eq!(c.name, "defaults");
    assert_eq!(c.seed, 1);
    assert_eq!(c.simulation.steps, 1000);
    assert_eq!(c.simulation.dt, 0.01);
    assert_eq!(c.output, "results");
    // Noise levels as numbers, those of the default robot.
    let n = c.noise;
    for source in ["ir", "odometer", "compass", "motor"] {
        let level = n.get(source);
        let level = level.unwrap_or_else(|| panic!("noise.{source} is not filled in"));
        assert!(
            level.is_finite() && level >= 0.0,
            "noise.{source} = {level}"
        );
    }
    assert_eq!(n.get("ir"), Some(c.robot.ir_sensors[0].noise));
    assert_eq!(n.get("odometer"), Some(c.robot.odometer.noise));
    assert_eq!(n.get("motor"), Some(c.robot.motors.torque_noise));
    // The brain's inputs from ARSim's two IR sensors.
    assert_eq!(c.brain.inputs, 2);
    assert_eq!(e.spec(), &c.brain);
    // The task.
    assert_eq!(c.task.kind, "obstacle-avoidance");
    assert_eq!(c.task.trials, 3);
    assert_eq!(c.task.combine, Combine::Mean);
    let v_max = c.task.max_speed.expect("max_speed");
    assert!(v_max.is_finite() && v_max > 0.0, "{v_max}");
    // The start region is the arena's bounding box, [-2, 2] in x and y.
    assert_eq!(c.task.start.x, Some([-2.0, 2.0]));
    assert_eq!(c.task.start.y, Some([-2.0, 2.0]));
    assert_eq!(
        c.task.start.heading,
        [-std::f64::consts::PI, std::f64::consts::PI]
    );
    assert_eq!(c.task.start.clearance, 0.05);
    // The default arena is written out, and the sensors' update periods too.
    assert_eq!(c.arena.preset, Some(ArenaPreset::ArsimDefault));
    assert!(
        c.robot
            .ir_sensors
            .iter()
            .all(|s| s.timing.period == Some(0.01))
    );
}

#[test]
fn the_resolved_configuration_checks_again_to_itself() {
    let src = r#"
        name = "again"
        seed = 9
        [simulation]
        steps = 50
        [noise]
        ir = 0.05
        [brain]
        hidden = [3]
        [task]
        kind = "wall-following"
        sensor = 1
        "#;
    let e = Experiment::from_toml(src, Path::new("again.toml")).unwrap();
    let again = Experiment::from_config(e.config().clone()).expect("the resolved config checks");
    assert_eq!(again.config(), e.config());
    assert_eq!(again.fingerprint(), e.fingerprint());
    // The given IR noise reaches every IR sensor.
    assert_eq!(e.config().noise.get("ir"), Some(0.05));
    assert!(
        e.world_config()
            .robot
            .ir_sensors
            .iter()
            .all(|s| s.noise == 0.05)
    );
    // And the experiment evaluates the same either way.
    let genome: Vec<f64> = (0..e.spec().genome_len())
        .map(|i| (i % 5) as f64 * 0.3 - 0.6)
        .collect();
    let fit = |x: &Experiment| {
        let mut n = x.spec().decode(&genome).unwrap();
        x.evaluate_network(&mut n, 1).0
    };
    assert_eq!(fit(&e).to_bits(), fit(&again).to_bits());
}

#[test]
fn the_fingerprint_ignores_generations_only() {
    let base = "name = \"fp\"\n[optimizer]\nkind = \"ga\"\ngenerations = 5\n";
    let fp = |src: &str| {
        Experiment::from_toml(src, Path::new(FILE))
            .unwrap()
            .fingerprint()
    };
    assert_eq!(
        fp(base),
        fp(&base.replace("generations = 5", "generations = 50"))
    );
    assert_ne!(fp(base), fp(&format!("seed = 2\n{base}")));
    // The version of the experiment's shape, a dash and 16 hex digits.
    let version = format!("{}-", Experiment::FINGERPRINT_VERSION);
    assert!(fp(base).starts_with(&version), "{}", fp(base));
    assert_eq!(fp(base).len(), version.len() + 16);
}

fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments")
        .join(format!("{name}.toml"))
}

#[test]
fn the_shipped_experiments_load_and_check() {
    for name in [
        "obstacle-avoidance",
        "homing",
        "exploration",
        "wall-following",
    ] {
        let e = Experiment::load(&shipped(name)).unwrap_or_else(|err| panic!("{err}"));
        let c = e.config();
        assert_eq!(c.name, name);
        assert_eq!(c.task.kind, name);
        assert_eq!(e.spec().inputs, e.world_config().robot.input_names().len());
        assert!(c.task.max_speed.is_some_and(|v| v > 0.0), "{name}");
        c.optimizer.check(0).unwrap();
        // Their resolved configurations check again.
        Experiment::from_config(c.clone()).unwrap_or_else(|p| panic!("{name}: {p:?}"));
    }
}

#[test]
fn the_shipped_experiments_score_a_motionless_robot_as_documented() {
    // Zero genomes: every output is 0 and the robot never moves. Short trials keep this quick.
    for name in [
        "obstacle-avoidance",
        "homing",
        "exploration",
        "wall-following",
    ] {
        let loaded = Experiment::load(&shipped(name)).unwrap();
        let mut config = loaded.config().clone();
        config.simulation.steps = 100;
        let e = Experiment::from_config(config).unwrap();
        let mut network = e.spec().decode(&vec![0.0; e.spec().genome_len()]).unwrap();
        let (fitness, trials) = e.evaluate_network(&mut network, 0);
        assert_eq!(trials.len() as u64, e.config().task.trials, "{name}");
        assert!(
            trials.iter().all(|t| t.steps == 100 && !t.collided),
            "{name}: {trials:?}"
        );
        if name == "exploration" {
            // One cell each: 1 / reachable cells, the same for every trial.
            assert!(fitness > 0.0 && fitness < 0.05, "{fitness}");
            assert!(trials.iter().all(|t| t.fitness == fitness), "{trials:?}");
        } else {
            assert_eq!(fitness, 0.0, "{name}");
        }
    }
}

#[test]
fn the_comparison_and_reality_gap_experiments_differ_only_where_they_say() {
    let load = |name: &str| {
        Experiment::load(&shipped(name))
            .unwrap_or_else(|err| panic!("{err}"))
            .config()
            .clone()
    };
    // obstacle-avoidance-{ga,cmaes,openai-es}: the same but for the optimiser (and name), at
    // equal compute; the main job is the CMA-ES one with 60 selection trials.
    let main = load("obstacle-avoidance");
    assert_eq!(main.task.selection_trials, 60);
    let kinds = ["ga", "cmaes", "openai-es"];
    for kind in kinds {
        let mut c = load(&format!("obstacle-avoidance-{kind}"));
        assert_eq!(c.optimizer.kind(), kind);
        let budget = c.optimizer.budget();
        assert_eq!(
            (budget.cost, budget.evaluations),
            (25_000_000, 0),
            "{kind}: equal robot-step budgets"
        );
        assert_eq!(c.task.selection_trials, 20, "{kind}");
        if kind == "cmaes" {
            assert_eq!(c.optimizer, main.optimizer);
        }
        c.name = main.name.clone();
        c.optimizer = main.optimizer.clone();
        c.task.selection_trials = main.task.selection_trials;
        assert_eq!(
            c, main,
            "{kind} differs from the main job beyond its optimiser and selection trials"
        );
    }
    // reality-gap/{zero,half,real,double}: the same but for the noise, which scales.
    let real = load("reality-gap/real");
    for (level, scale) in [("zero", 0.0), ("half", 0.5), ("double", 2.0)] {
        let mut c = load(&format!("reality-gap/{level}"));
        for source in ["ir", "motor", "ir_gain", "motor_gain"] {
            let (v, r) = (
                c.noise.get(source).unwrap(),
                real.noise.get(source).unwrap(),
            );
            assert!(
                (v - scale * r).abs() < 1e-12,
                "{level} {source}: {v} vs {r}"
            );
        }
        c.name = real.name.clone();
        c.description = real.description.clone();
        c.noise = real.noise;
        c.robot = real.robot.clone(); // the robot carries the resolved sensor noise
        assert_eq!(c, real, "{level} differs from real beyond its noise");
    }
    assert!(real.noise.perturbs());
}

#[test]
fn light_and_laser_noise_reach_their_sensors() {
    let src = r#"
        name = "lit"
        [noise]
        light = 0.03
        laser = 0.02
        [[robot.light_sensors]]
        angle = 0.5
        [[robot.light_sensors]]
        angle = -0.5
        [robot.laser]
        rays = 3
        [arena]
        preset = "arsim-default"
        lights = [{ x = 1.0, y = 0.0 }]
        "#;
    let e = Experiment::from_toml(src, Path::new("lit.toml")).unwrap();
    let robot = &e.world_config().robot;
    assert!(robot.light_sensors.iter().all(|s| s.noise == 0.03));
    assert_eq!(robot.laser.map(|l| l.noise), Some(0.02));
    assert_eq!(e.config().noise.get("light"), Some(0.03));
    assert_eq!(e.config().noise.get("laser"), Some(0.02));
    let src = src.replace("light = 0.03", "light = -1");
    refused_at(&src, "noise.light", "light = -1");
}
