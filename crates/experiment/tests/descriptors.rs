//! Behaviour descriptors: declared in `[task]`, reported beside fitness, each value within its
//! stated bounds; and validation levels that share the experiment's derived data.

use ares_experiment::{Experiment, NoiseConfig};
use ares_sim::brains::ConstantBrain;
use std::path::Path;
use std::sync::Arc;

fn experiment(task: &str) -> Experiment {
    let src = format!(
        "name = \"d\"\nseed = 5\n[simulation]\nsteps = 200\n[task]\ntrials = 2\n{task}\n\
         [task.start]\nx = [0.0, 0.0]\ny = [0.0, 0.0]\nheading = [0.0, 0.0]\n"
    );
    Experiment::from_toml(&src, Path::new("d.toml")).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_final_position_is_normalised_to_the_arena() {
    let e = experiment("descriptor = \"final-position\"");
    let d = e.describer().unwrap();
    assert_eq!(d.names(), ["x", "y"]);
    assert_eq!(d.bounds(), [(0.0, 1.0), (0.0, 1.0)]);
    // Standing still at the centre of ARSim's [-2, 2] arena: (0.5, 0.5).
    let key = e.trial_key(0, 0);
    let (_, still) = e.run_described_trial(&mut ConstantBrain([0.0, 0.0]), &key);
    assert_eq!(still, [0.5, 0.5]);
    // Driving straight along +x (heading 0): x grows, y stays.
    let (outcome, ahead) = e.run_described_trial(&mut ConstantBrain([0.5, 0.5]), &key);
    let world = {
        let mut w = e.world(&key);
        e.run_trial_in(&mut w, &mut ConstantBrain([0.5, 0.5]), &key, None);
        w
    };
    let x = (world.state().pose.x + 2.0) / 4.0;
    assert_eq!(ahead[0].to_bits(), x.to_bits());
    assert!(ahead[0] > 0.55, "{ahead:?} {outcome:?}");
    assert!((ahead[1] - 0.5).abs() < 1e-9, "{ahead:?}");
}

#[test]
fn a_trajectory_samples_evenly_and_repeats_where_a_trial_stopped() {
    let e = experiment("descriptor = \"trajectory\"\ndescriptor_samples = 4");
    let d = e.describer().unwrap();
    assert_eq!(d.names(), ["x1", "y1", "x2", "y2", "x3", "y3", "x4", "y4"]);
    let key = e.trial_key(0, 0);
    let (_, t) = e.run_described_trial(&mut ConstantBrain([0.6, 0.6]), &key);
    assert_eq!(t.len(), 8);
    // Along +x: each sample east of the one before, the last the final position.
    assert!(
        t[0] > 0.5 && t[2] > t[0] && t[4] > t[2] && t[6] > t[4],
        "{t:?}"
    );
    let (_, end) = experiment("descriptor = \"final-position\"")
        .run_described_trial(&mut ConstantBrain([0.6, 0.6]), &key);
    assert_eq!(t[6].to_bits(), end[0].to_bits());
    // Full speed into the wall (1.6 m ahead, reached after about 2.3 s of the trial's 6 s): the
    // trial stops early, the samples after the stop repeat its end.
    let long = Experiment::from_toml(
        "name = \"d\"\nseed = 5\n[simulation]\nsteps = 600\n[task]\ntrials = 2\n\
         descriptor = \"trajectory\"\ndescriptor_samples = 4\n\
         [task.start]\nx = [0.0, 0.0]\ny = [0.0, 0.0]\nheading = [0.0, 0.0]\n",
        Path::new("d.toml"),
    )
    .unwrap();
    let (o, t) = long.run_described_trial(&mut ConstantBrain([1.0, 1.0]), &key);
    assert!(o.collided && o.steps < 450, "{o:?}");
    assert_eq!(t[6], t[4], "{t:?}");
    assert!(t.iter().all(|v| (0.0..=1.0).contains(v)), "{t:?}");
}

#[test]
fn motion_is_mean_speed_and_turning() {
    let e = experiment("descriptor = \"motion\"");
    let key = e.trial_key(0, 0);
    let (_, still) = e.run_described_trial(&mut ConstantBrain([0.0, 0.0]), &key);
    assert_eq!(still, [0.0, 0.0]);
    // Spinning on the spot: no forward speed, much turning.
    let (_, spin) = e.run_described_trial(&mut ConstantBrain([-0.5, 0.5]), &key);
    assert!(spin[0].abs() < 1e-9 && spin[1] > 0.2, "{spin:?}");
    // Backwards: negative speed.
    let (_, back) = e.run_described_trial(&mut ConstantBrain([-0.3, -0.3]), &key);
    assert!(back[0] < -0.1 && back[1] < 1e-9, "{back:?}");
}

#[test]
fn bad_descriptors_are_refused_with_their_location() {
    let err = |task: &str| {
        let src = format!("name = \"d\"\n[task]\n{task}\n");
        Experiment::from_toml(&src, Path::new("d.toml"))
            .unwrap_err()
            .to_string()
    };
    let e = err("descriptor = \"colour\"");
    assert!(
        e.contains("d.toml:3") && e.contains("final-position"),
        "{e}"
    );
    let e = err("descriptor = \"trajectory\"\ndescriptor_samples = 0");
    assert!(
        e.contains("d.toml:4") && e.contains("from 1 to 1000"),
        "{e}"
    );
}

#[test]
fn noise_levels_share_the_experiments_derived_data() {
    let e = Experiment::load(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("../../experiments/exploration.toml"),
    )
    .unwrap();
    let levels: Vec<Experiment> = [0.0, 0.05, 0.1, 0.2]
        .iter()
        .map(|&ir| {
            let mut noise: NoiseConfig = e.config().noise;
            *noise.slot("ir").unwrap() = Some(ir);
            e.with_noise(&noise).unwrap()
        })
        .collect();
    // One task (with its exploration grid) for the experiment and its four levels.
    assert_eq!(Arc::strong_count(e.task()), 5);
    assert!(levels.iter().all(|l| Arc::ptr_eq(l.task(), e.task())));
    // A level with the experiment's own noise is the experiment, trial for trial.
    let same = e.with_noise(&e.config().noise).unwrap();
    let rebuilt = Experiment::from_config(e.config().clone()).unwrap();
    assert_eq!(same.config(), rebuilt.config());
    let key = e.trial_key(0, 1);
    let brain = ConstantBrain([0.4, 0.7]);
    let a = same.run_trial(&mut brain.clone(), &key, None);
    let b = rebuilt.run_trial(&mut brain.clone(), &key, None);
    assert_eq!(a.fitness.to_bits(), b.fitness.to_bits());
    assert_eq!(levels[0].config().noise.get("ir"), Some(0.0));
}
