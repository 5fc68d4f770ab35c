//! Golden traces of the swarm benchmark workloads: every robot's pose, speeds, signals, torques
//! and readings after every step, and each step's contact counts, hashed bit for bit. Recorded
//! when the workloads were added, so that any change to the team step, the neighbour search or
//! the sensors' view of other robots that alters a result shows up here.

use ares_sim::RngKey;
use ares_sim::swarm_benchmark::SwarmWorkload;

/// FNV-1a over 64-bit words.
struct TraceHash(u64);

impl TraceHash {
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn f(&mut self, v: f64) {
        self.word(v.to_bits());
    }
}

fn swarm_hash(w: SwarmWorkload, evaluations: usize, steps: u64) -> u64 {
    let starts = w.all_start_poses(7, evaluations);
    let mut team = w.swarm(&starts[0]);
    let mut brains = w.brains();
    let mut hash = TraceHash(0xcbf2_9ce4_8422_2325);
    for (e, poses) in starts.iter().enumerate() {
        let key = RngKey {
            trial: e as u64,
            ..RngKey::default()
        };
        team.reset(poses, &key);
        for _ in 0..steps {
            let outcome = team.step(&mut brains);
            for n in [
                outcome.collided,
                outcome.robot_contacts,
                outcome.wall_contacts,
            ] {
                hash.word(n as u64);
            }
            for robot in team.robots() {
                let s = robot.state();
                for v in [s.pose.x, s.pose.y, s.pose.heading, s.v, s.phidot] {
                    hash.f(v);
                }
                for v in robot.signals().into_iter().chain(robot.torques()) {
                    hash.f(v);
                }
                for &r in robot.readings() {
                    hash.f(r);
                }
                hash.word(u64::from(robot.collided()));
            }
        }
    }
    hash.0
}

#[test]
fn every_swarm_trace_is_unchanged() {
    let got = [
        ("swarm-10", swarm_hash(SwarmWorkload::Swarm10, 2, 2000)),
        ("swarm-100", swarm_hash(SwarmWorkload::Swarm100, 2, 300)),
    ];
    for (name, hash) in &got {
        println!("    (\"{name}\", {hash:#018x}),"); // the table's lines, to re-record
    }
    assert_eq!(got, EXPECTED);
}

/// The hashes (name, hash), re-recorded when the step's sine and cosine became ares's own
/// (`ares_sim::math`) instead of the C library's.
const EXPECTED: [(&str, u64); 2] = [
    ("swarm-10", 0x459541eb09bf33ed),
    ("swarm-100", 0x9c97c555c0849e93),
];
