//! The reach-goal task (Lehman and Stanley's maze): the end distance to the goal, scored
//! against the arena's diagonal; reaching the goal scores 1.

use ares_experiment::Experiment;
use ares_sim::brains::ConstantBrain;
use std::path::Path;

fn maze(extra: &str, start: [f64; 3]) -> Experiment {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/deceptive-maze-ga.toml");
    let src = std::fs::read_to_string(&path).unwrap();
    let [x, y, h] = start;
    let src = src
        .replace("x = [0.9, 0.9]", &format!("x = [{x}, {x}]"))
        .replace("y = [0.525, 0.525]", &format!("y = [{y}, {y}]"))
        .replace("heading = [0.0, 0.0]", &format!("heading = [{h}, {h}]"))
        .replace(
            "kind = \"reach-goal\"",
            &format!("kind = \"reach-goal\"\n{extra}"),
        );
    Experiment::from_toml(&src, &path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn standing_still_scores_the_start_distance_against_the_diagonal() {
    let e = maze("", [0.9, 0.525, 0.0]);
    let own = &e.config().task.own;
    let diagonal = own["reference_distance"].as_float().unwrap();
    // The diagonal of the arena's bounding box, about 4.9 m wide and high.
    let (lo, hi) = e.world_config().arena.bounds().unwrap();
    assert_eq!(diagonal, (hi - lo).norm_sq().sqrt());
    assert!((diagonal - 2f64.sqrt() * 4.9).abs() < 0.03, "{diagonal}");
    assert_eq!(own["goal"].as_array().unwrap().len(), 2, "the radar's goal");
    let o = e.run_trial(&mut ConstantBrain([0.0, 0.0]), &e.trial_key(0, 0), None);
    let d = ((0.9f64 - 0.775).powi(2) + (0.525f64 - 4.625).powi(2)).sqrt();
    assert!((o.fitness - (1.0 - d / diagonal)).abs() < 1e-12, "{o:?}");
    assert_eq!(o.success, 0.0);
}

#[test]
fn coming_within_the_radius_reaches_the_goal_for_good() {
    // Start 0.3 m east of the goal facing it, drive through it and on into the open.
    let e = maze("", [1.075, 4.625, std::f64::consts::PI]);
    let o = e.run_trial(&mut ConstantBrain([0.8, 0.8]), &e.trial_key(0, 0), None);
    assert_eq!((o.fitness, o.success), (1.0, 1.0), "{o:?}");
    // A smaller radius the robot passes beside: not reached.
    let e = maze(
        "success_radius = 0.01\ngoal = [0.775, 4.4]",
        [1.075, 4.625, std::f64::consts::PI],
    );
    let o = e.run_trial(&mut ConstantBrain([0.8, 0.8]), &e.trial_key(0, 0), None);
    assert!(o.success == 0.0 && o.fitness < 1.0, "{o:?}");
}

#[test]
fn a_goal_is_needed_and_checked() {
    let path = Path::new("m.toml");
    let src = "name = \"m\"\n[task]\nkind = \"reach-goal\"\n";
    let e = Experiment::from_toml(src, path).unwrap_err().to_string();
    assert!(e.contains("task.goal") && e.contains("goal radar"), "{e}");
    let src = "name = \"m\"\n[task]\nkind = \"reach-goal\"\ngoal = [0.0, nan]\n";
    let e = Experiment::from_toml(src, path).unwrap_err().to_string();
    assert!(e.contains("m.toml:4") && e.contains("task.goal[1]"), "{e}");
    let src =
        "name = \"m\"\n[task]\nkind = \"reach-goal\"\ngoal = [0.0, 0.0]\nsuccess_radius = 0\n";
    let e = Experiment::from_toml(src, path).unwrap_err().to_string();
    assert!(e.contains("m.toml:5") && e.contains("above 0"), "{e}");
}
