//! Teams in evolution: a `[team]` of robots per trial, each running its own copy of the
//! network. A team of one is the lone robot to the bit; a team's start poses begin with the
//! lone robot's and keep their spacing; a lone robot's task scores the mean of each robot's
//! own score; the swarm tasks score what they say; bad teams are refused at their key and line.

use ares_evo::{EvalContext, FitnessFunction};
use ares_experiment::task::TrialScorer;
use ares_experiment::tasks::{self, ObstacleAvoidance};
use ares_experiment::{CollisionCost, Experiment, ExperimentError};
use ares_sim::brains::ConstantBrain;
use ares_sim::{MotionRecord, ScenarioError, World};
use std::path::Path;

fn experiment(toml: &str) -> Experiment {
    Experiment::from_toml(toml, Path::new("team.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// ARSim's arena (two inner obstacles in the start region), IR noise, an Elman network.
const LONE: &str = r#"
name = "lone"
seed = 11
[simulation]
steps = 60
stop_on_collision = false
[noise]
ir = 0.05
[brain]
kind = "recurrent"
hidden = [3]
[task]
trials = 3
selection_trials = 4
[task.start]
x = [-1.5, 1.5]
y = [-1.5, 1.5]
clearance = 0.1
"#;

fn team(size: usize, spacing: f64) -> String {
    format!("{LONE}[team]\nsize = {size}\nspacing = {spacing}\n")
}

/// A genome with every gene different and within bounds.
fn genome(e: &Experiment) -> Vec<f64> {
    (0..e.spec().genome_len() as u64)
        .map(|i| ((i * 37 + 101) % 23) as f64 / 11.0 - 1.0)
        .collect()
}

#[test]
fn a_team_of_one_is_the_lone_robot() {
    let lone = experiment(LONE);
    let one = experiment(&format!("{LONE}[team]\nsize = 1\n"));
    assert_eq!(one.fingerprint(), lone.fingerprint());
    let json = serde_json::to_string(lone.config()).unwrap();
    assert!(!json.contains("team"), "{json}");
    assert!(!json.contains("cluster_gap") && !json.contains("target_gap"));
    let mut a = lone.spec().decode(&genome(&lone)).unwrap();
    let mut b = a.clone();
    assert_eq!(
        lone.evaluate_network(&mut a, 3),
        one.evaluate_network(&mut b, 3)
    );
    assert_eq!(one.team_size(), 1);
    assert_eq!(one.swarm(&one.trial_key(0, 0)).len(), 1);
}

#[test]
fn team_start_poses_begin_with_the_lone_robots_and_keep_the_spacing() {
    let lone = experiment(LONE);
    let e = experiment(&team(8, 0.15));
    assert_eq!(e.team_size(), 8);
    assert_eq!(e.team_spacing(), 0.15);
    let radius = e.world_config().robot.body.radius;
    let arena = &e.world_config().arena;
    for g in [0, 5, Experiment::SELECTION_GENERATION] {
        for t in 0..10 {
            let key = e.trial_key(g, t);
            let poses = e.team_start_poses(&key);
            assert_eq!(poses.len(), 8);
            assert_eq!(poses[0], lone.start_pose(&key), "generation {g}, trial {t}");
            assert_eq!(poses, e.team_start_poses(&key), "the draw is repeatable");
            for (i, p) in poses.iter().enumerate() {
                assert!((-1.5..=1.5).contains(&p.x) && (-1.5..=1.5).contains(&p.y));
                let c = ares_sim::Vec2::new(p.x, p.y);
                assert!(arena.clearance(c) >= radius + 0.1, "{p:?}");
                assert!(arena.polygon_containing(c).is_none(), "{p:?}");
                for q in &poses[..i] {
                    let d = ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt();
                    assert!(d >= 2.0 * radius + 0.15, "{d} between {p:?} and {q:?}");
                }
            }
        }
    }
    // The spacing defaults to the clearance kept to the walls.
    let default = experiment(&format!("{LONE}[team]\nsize = 3\n"));
    assert_eq!(default.team_spacing(), 0.1);
}

#[test]
fn every_robot_runs_its_own_network_and_the_steps_count_per_robot() {
    let e = experiment(&team(4, 0.2));
    let key = e.trial_key(2, 1);
    let network = e.spec().decode(&genome(&e)).unwrap();
    let mut swarm = e.swarm(&key);
    let mut brains = vec![network.clone(); 4];
    let mut records: Vec<MotionRecord> = (0..4)
        .map(|i| MotionRecord::new(&swarm.robots()[i], 61))
        .collect();
    let before = e.robot_steps();
    let outcome = e.run_team_trial_in(&mut swarm, &mut brains, &key, Some(&mut records));
    assert_eq!(outcome.steps, 60, "no collision stops a robot here");
    assert_eq!(e.robot_steps() - before, 4 * 60);
    assert!((0.0..=1.0).contains(&outcome.fitness), "{outcome:?}");
    let starts = e.team_start_poses(&key);
    for (i, r) in records.iter().enumerate() {
        assert_eq!(r.len(), 61);
        let x = r.column_index("x").unwrap();
        let y = r.column_index("y").unwrap();
        assert_eq!(
            (r.row(0).unwrap()[x], r.row(0).unwrap()[y]),
            (starts[i].x, starts[i].y)
        );
        assert_eq!(r.row(60).unwrap()[x], swarm.robots()[i].state().pose.x);
    }
    // The robots went different ways: their networks saw different readings.
    let xs: Vec<f64> = swarm.robots().iter().map(|w| w.state().pose.x).collect();
    assert!(xs.windows(2).all(|w| w[0] != w[1]), "{xs:?}");
    // run_trial, the evaluation and the fitness function give the same trial.
    let mut copy = network.clone();
    assert_eq!(e.run_trial(&mut copy, &key, None), outcome);
    let (fitness, trials) = e.evaluate_network(&mut network.clone(), 2);
    assert_eq!(trials[1], outcome);
    let ctx = EvalContext::evaluation(11, 2, 0);
    assert_eq!(e.evaluate(&genome(&e), &ctx).to_bits(), fitness.to_bits());
}

/// Robots driving on small circles (0.1 m), spaced so that they never meet and without IR
/// sensors, so that each robot's score is the lone robot's from its start.
const CIRCLING: &str = r#"
name = "circling"
seed = 5
[simulation]
steps = 300
stop_on_collision = false
[robot]
ir_sensors = []
[task]
trials = 1
selection_trials = 0
[task.start]
clearance = 0.3
[team]
size = 3
spacing = 0.6
"#;

#[test]
fn a_lone_robots_task_scores_the_team_by_the_mean_of_each_robots_own_score() {
    let e = experiment(CIRCLING);
    let key = e.trial_key(0, 0);
    let brain = ConstantBrain([0.3, -0.1]);
    let outcome = e.run_trial(&mut brain.clone(), &key, None);
    assert!(!outcome.collided, "{outcome:?}");
    let max_speed = e.config().task.max_speed.unwrap();
    let starts = e.team_start_poses(&key);
    let mut sum = 0.0;
    for (i, &start) in starts.iter().enumerate() {
        let robot_key = key.for_robot(i as u64);
        let mut world = World::new(e.world_config(), &robot_key);
        world.reset(start, &robot_key);
        let mut scorer = ObstacleAvoidance::new(max_speed, 0);
        let mut b = brain;
        for _ in 0..300 {
            world.step(&mut b);
            scorer.observe(&world);
        }
        let score = TrialScorer::finish(&scorer, 300, 300, false);
        sum += tasks::outcome(score, 300, 300, false, CollisionCost::ZeroTrial).fitness;
    }
    let expected = sum / 3.0;
    assert!(expected > 0.01, "the robots move: {expected}");
    assert_eq!(outcome.fitness.to_bits(), expected.to_bits());
}

fn swarm_task(kind: &str, extra: &str) -> String {
    format!(
        "name = \"{kind}\"\nseed = 3\n[simulation]\nsteps = 50\nstop_on_collision = false\n\
         [task]\nkind = \"{kind}\"\ntrials = 2\nselection_trials = 2\ncollision = \"forfeit-rest\"\n{extra}\
         [task.start]\nclearance = 0.05\n[team]\nsize = 5\nspacing = 0.1\n"
    )
}

#[test]
fn a_team_standing_still_aggregates_nothing() {
    let e = experiment(&swarm_task("aggregation", ""));
    assert_eq!(
        e.config().task.own["cluster_gap"].as_float(),
        Some(0.4),
        "a body diameter"
    );
    let outcome = e.run_trial(&mut ConstantBrain([0.0, 0.0]), &e.trial_key(0, 0), None);
    assert_eq!(outcome.fitness, 0.0);
    assert_eq!(outcome.steps, 50);
}

#[test]
fn a_team_standing_still_keeps_its_start_dispersion() {
    let e = experiment(&swarm_task("dispersion", "target_gap = 0.5\n"));
    let key = e.trial_key(0, 1);
    let outcome = e.run_trial(&mut ConstantBrain([0.0, 0.0]), &key, None);
    let poses = e.team_start_poses(&key);
    let r = e.world_config().robot.body.radius;
    let fractions: Vec<f64> = poses
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let gap = poses
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != i)
                .map(|(_, q)| ((p.x - q.x).powi(2) + (p.y - q.y).powi(2)).sqrt() - 2.0 * r)
                .fold(f64::INFINITY, f64::min);
            (gap / 0.5).min(1.0)
        })
        .collect();
    let term = fractions.iter().sum::<f64>() / 5.0;
    assert!(
        (outcome.fitness - term).abs() < 1e-12,
        "{outcome:?} against {term}"
    );
    let dispersed = fractions.iter().filter(|&&f| f >= 1.0).count() as f64 / 5.0;
    assert_eq!(outcome.success, dispersed);
    assert!(term > 0.0 && term < 1.0, "{term}");
}

#[test]
fn swarm_tasks_give_fitness_and_success_in_the_unit_interval() {
    for kind in ["aggregation", "dispersion"] {
        let e = experiment(&swarm_task(kind, ""));
        let mut network = e.spec().decode(&genome(&e)).unwrap();
        for t in 0..3 {
            let o = e.run_trial(&mut network, &e.trial_key(1, t), None);
            assert!((0.0..=1.0).contains(&o.fitness), "{kind}: {o:?}");
            assert!((0.0..=1.0).contains(&o.success), "{kind}: {o:?}");
        }
    }
}

/// The error of a refused experiment, with its line.
fn refused(src: &str) -> (String, Option<usize>) {
    let err = Experiment::from_toml(src, Path::new("team.toml")).expect_err("refused");
    let shown = err.to_string();
    let ExperimentError::Invalid(ScenarioError::Invalid { line, .. }) = err else {
        panic!("{shown}");
    };
    (shown, line)
}

fn line_of(src: &str, text: &str) -> Option<usize> {
    src.lines().position(|l| l.starts_with(text)).map(|i| i + 1)
}

#[test]
fn bad_team_sizes_and_spacings_are_refused_at_their_key() {
    for (size, allowed) in [(0, "from 1 to 10000"), (10_001, "from 1 to 10000")] {
        let src = team(size, 0.1);
        let (err, line) = refused(&src);
        assert!(
            err.contains("`team.size`") && err.contains(allowed),
            "{err}"
        );
        assert_eq!(line, line_of(&src, "size ="), "{err}");
    }
    // 200 robots of 60 000 steps are 1.2e7 robot-steps a trial: beyond a trial's 1e7.
    let src = team(200, 0.1).replace("steps = 60", "steps = 60000");
    let (err, _) = refused(&src);
    assert!(
        err.contains("`team.size`") && err.contains("from 1 to 166"),
        "{err}"
    );
    for spacing in ["-0.1", "nan", "inf"] {
        let src = format!("{LONE}[team]\nsize = 2\nspacing = {spacing}\n");
        let (err, line) = refused(&src);
        assert!(err.contains("`team.spacing`"), "{err}");
        assert_eq!(line, line_of(&src, "spacing ="), "{err}");
    }
}

#[test]
fn a_team_too_large_for_its_start_region_is_refused_by_its_density() {
    // 60 bodies of radius 0.2 with 0.05 m around each cover 11.8 m^2; the region offers
    // 12.25 (centres within [-1.5, 1.5]^2, widened by 0.25 all round), of which 40% is 4.9.
    let src = team(60, 0.1);
    let (err, line) = refused(&src);
    assert!(
        err.contains("`team.size`") && err.contains("too large"),
        "{err}"
    );
    assert!(
        err.contains("11.78") && err.contains("40%") && err.contains("12.25"),
        "{err}"
    );
    assert_eq!(line, line_of(&src, "size ="), "{err}");
    // 20 fit.
    experiment(&team(20, 0.1));
}

#[test]
fn a_team_its_start_regions_free_space_cannot_hold_is_refused_by_drawing() {
    // A block fills the arena but for a ring 0.3 m wide: dense enough by area, but 20 robots
    // 0.6 m apart (centre to centre) do not fit along the ring.
    let src = r#"
name = "ring"
[arena]
preset = "arsim-default"
polygons = [[[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]]]
[robot.body]
radius = 0.05
[task]
selection_trials = 0
[task.start]
clearance = 0.05
[team]
size = 20
spacing = 0.5
"#;
    let (err, line) = refused(src);
    assert!(
        err.contains("`team.size`") && err.contains("no free start poses"),
        "{err}"
    );
    assert_eq!(line, line_of(src, "size ="), "{err}");
    experiment(&src.replace("size = 20", "size = 8"));
}

#[test]
fn swarm_task_keys_are_checked_and_kept_to_their_task() {
    let src = swarm_task("aggregation", "").replace("size = 5", "size = 1");
    let (err, line) = refused(&src);
    assert!(
        err.contains("`task.kind`") && err.contains("size = 2 or more"),
        "{err}"
    );
    assert_eq!(line, line_of(&src, "kind ="), "{err}");
    let src = swarm_task("dispersion", "target_gap = 0.0\n");
    let (err, line) = refused(&src);
    assert!(err.contains("`task.target_gap`"), "{err}");
    assert_eq!(line, line_of(&src, "target_gap"), "{err}");
    let src = swarm_task("aggregation", "cluster_gap = -1.0\n");
    let (err, _) = refused(&src);
    assert!(err.contains("`task.cluster_gap`"), "{err}");
    let src = swarm_task("dispersion", "cluster_gap = 0.2\n");
    let (err, line) = refused(&src);
    assert!(
        err.contains("`task.cluster_gap`") && err.contains("aggregation"),
        "{err}"
    );
    assert_eq!(line, line_of(&src, "cluster_gap"), "{err}");
    let src = LONE.replace("[task]\n", "[task]\ntarget_gap = 0.3\n");
    let (err, line) = refused(&src);
    assert!(
        err.contains("`task.target_gap`") && err.contains("dispersion"),
        "{err}"
    );
    assert_eq!(line, line_of(&src, "target_gap"), "{err}");
}

fn shipped(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments")
        .join(format!("{name}.toml"))
}

#[test]
fn the_shipped_swarm_experiments_load_check_again_and_score_a_motionless_team_as_documented() {
    for name in ["aggregation", "dispersion"] {
        let e = Experiment::load(&shipped(name)).unwrap_or_else(|err| panic!("{err}"));
        let c = e.config();
        assert_eq!(c.name, name);
        assert_eq!(c.task.kind, name);
        assert_eq!(e.team_size(), 10, "{name}");
        assert_eq!(e.world_config().robot.ir_sensors.len(), 8, "{name}");
        assert!(!c.simulation.stop_on_collision, "{name}");
        assert_eq!(c.task.collision, CollisionCost::ForfeitRest, "{name}");
        // The resolved configuration checks again to itself (a resume depends on it).
        let again = Experiment::from_config(c.clone()).unwrap_or_else(|p| panic!("{p:?}"));
        assert_eq!(again.fingerprint(), e.fingerprint(), "{name}");
        let mut config = c.clone();
        config.simulation.steps = 50;
        let short = Experiment::from_config(config).unwrap();
        let mut network = short
            .spec()
            .decode(&vec![0.0; short.spec().genome_len()])
            .unwrap();
        let (fitness, trials) = short.evaluate_network(&mut network, 0);
        assert!(trials.iter().all(|t| t.steps == 50), "{name}: {trials:?}");
        if name == "aggregation" {
            // Only the motors' noise moves it: next to nothing.
            assert!((0.0..1e-3).contains(&fitness), "{fitness}");
        } else {
            // Started close together in the middle: some robots are nearer than the target.
            assert!(fitness > 0.0 && fitness < 1.0, "{fitness}");
        }
    }
}

#[test]
fn a_team_experiment_checks_again_to_itself() {
    let e = experiment(&swarm_task("aggregation", ""));
    let again = Experiment::from_config(e.config().clone()).unwrap();
    assert_eq!(again.config(), e.config());
    assert_eq!(again.fingerprint(), e.fingerprint());
    let json = serde_json::to_string(e.config()).unwrap();
    assert!(
        json.contains("\"team\":{\"size\":5,\"spacing\":0.1}"),
        "{json}"
    );
    assert!(json.contains("\"cluster_gap\":0.4"), "{json}");
}
