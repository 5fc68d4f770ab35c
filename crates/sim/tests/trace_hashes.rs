//! Golden traces: every shipped scenario, the Enki comparison scenarios, an every-sensor fixture
//! and the benchmark workloads run to a hash of their full trace (every reading, pose, speed,
//! signal, torque and odometer estimate of every step, bit for bit). Any change to what a
//! sensor reads, to the order of the brain inputs or to the order of noise draws shows up here.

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

/// The hashes (name, hash), re-recorded when the step's sine and cosine and the brains'
/// activations became ares's own (`ares_sim::math`) instead of the C library's.
const EXPECTED: &[(&str, u64)] = &[
    ("arsim-default.toml", 0x6d1dc85361d40a20),
    ("deceptive-maze.toml", 0xdeaf7fed5b0e00b7),
    ("khepera-timing.toml", 0x0de7a5944c2f90f2),
    ("light-homing.toml", 0x1debcb24af6f8da3),
    ("random-walk.toml", 0x430fe71ce66675fb),
    ("all-sensors.toml", 0x92934aca1d7bfcdd),
    ("enki-epuck-moving-noise.toml", 0x76a973b466c93b6d),
    ("enki-epuck-moving.toml", 0xfb87c7af8b899451),
    ("bench:arsim-default", 0xb58e7db5fb9504f0),
    ("bench:epuck", 0x16219a1129268270),
    ("bench:epuck-noise", 0x97c8d156a99d2e60),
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
