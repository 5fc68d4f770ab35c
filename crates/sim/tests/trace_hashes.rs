//! Golden traces: every shipped scenario, the Enki comparison scenarios, an every-sensor fixture
//! and the benchmark workloads run to a hash of their full trace (every reading, pose, speed,
//! signal, torque and odometer estimate of every step, bit for bit). The hashes were recorded
//! with the code before the sensor seam, so any change to what a sensor reads, to the order of
//! the brain inputs or to the order of noise draws shows up here.

use ares_sim::benchmark::Workload;
use ares_sim::{Brain, RngKey, Scenario, World};
use std::path::{Path, PathBuf};

/// FNV-1a over 64-bit words: small, stable, and sensitive to every bit and to the order.
struct TraceHash(u64);

impl TraceHash {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f(&mut self, v: f64) {
        self.word(v.to_bits());
    }
    /// Everything the world shows after a step (or at the start).
    fn world(&mut self, world: &World) {
        let s = world.state();
        for v in [s.pose.x, s.pose.y, s.pose.heading, s.v, s.phidot] {
            self.f(v);
        }
        for v in world.signals().into_iter().chain(world.torques()) {
            self.f(v);
        }
        let o = world.odometer_reading();
        for v in [o.x, o.y, o.heading] {
            self.f(v);
        }
        for &r in world.readings() {
            self.f(r);
        }
        self.word(u64::from(world.collided()));
    }
}

/// Steps `world` for `steps` steps (or to a terminating collision), hashing every step.
fn trace(world: &mut World, brain: &mut dyn Brain, steps: u64, hash: &mut TraceHash) {
    for name in world.input_names() {
        name.bytes().for_each(|b| hash.word(u64::from(b)));
    }
    hash.world(world);
    for _ in 0..steps {
        let outcome = world.step(brain);
        hash.world(world);
        if outcome.terminated {
            break;
        }
    }
}

fn scenario_hash(path: &Path) -> u64 {
    let scenario = Scenario::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    let mut hash = TraceHash::new();
    trace(&mut world, &mut *brain, scenario.config.steps, &mut hash);
    hash.0
}

/// Each workload from a few start poses, resetting the world in between as evolution does.
fn workload_hash(w: Workload) -> u64 {
    let mut world = World::new(&w.world_config(), &RngKey::default());
    let mut brain = w.brain();
    let mut hash = TraceHash::new();
    for (i, start) in w.start_poses(3, 7).into_iter().enumerate() {
        let key = RngKey {
            trial: i as u64,
            ..RngKey::default()
        };
        world.reset(start, &key);
        brain.reset(&key);
        trace(&mut world, &mut brain, 2000, &mut hash);
    }
    hash.0
}

fn toml_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// The hashes recorded before the sensor seam (name, hash), and those of scenarios shipped
/// since, recorded when they came.
const EXPECTED: &[(&str, u64)] = &[
    ("arsim-default.toml", 0xb5657ae094e0965f),
    // Recorded when the maze came (the goal radar and the laser's listed angles).
    ("deceptive-maze.toml", 0x48ab286fe2a2857e),
    ("khepera-timing.toml", 0xfc2dc8d08f90b752),
    ("light-homing.toml", 0xe33b850aa7802da2),
    ("random-walk.toml", 0x03b21944e90809c3),
    ("all-sensors.toml", 0xd18f390df1162695),
    ("enki-epuck-moving-noise.toml", 0xb6bd40e07f9438b1),
    ("enki-epuck-moving.toml", 0xdb83d0ade82d89b7),
    ("bench:arsim-default", 0x7da64cede2400011),
    ("bench:epuck", 0x12f5f2556f1f4099),
    ("bench:epuck-noise", 0x539c579acdbbf5e6),
];

#[test]
fn every_shipped_trace_is_unchanged() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = toml_files(&root.join("../../experiments/scenarios"));
    files.extend(toml_files(&root.join("tests/data")));
    let mut got: Vec<(String, u64)> = files
        .iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            (name, scenario_hash(p))
        })
        .collect();
    got.extend(
        Workload::ALL
            .into_iter()
            .map(|w| (format!("bench:{}", w.name()), workload_hash(w))),
    );
    for (name, hash) in &got {
        println!("    (\"{name}\", {hash:#018x}),"); // the table's lines, to re-record
    }
    let expected: Vec<(String, u64)> = EXPECTED.iter().map(|&(n, h)| (n.to_string(), h)).collect();
    assert_eq!(got, expected);
}
