//! The swarm benchmark workloads, shared by `ares bench` and the criterion benches: teams of
//! e-pucks in one arena, as Enki's `enki_bench` cases b and c run them.
//!
//! Each robot is the noisy e-puck of [`Workload::EpuckNoise`] with its linear obstacle-avoiding
//! brain, and the team steps together ([`Swarm::step`]) without stopping on collisions. An
//! evaluation puts the robots on distinct, jittered free cells of a grid over the arena, as
//! Enki does, and runs a fixed number of steps; the loop reports how far the robots went and
//! how often they touched each other and the walls beside the speed.

use crate::arena::{Arena, ArenaPreset, rectangle};
use crate::benchmark::Workload;
use crate::brains::LinearBrain;
use crate::geometry::{Pose, Vec2};
use crate::rng::{Purpose, RngKey};
use crate::swarm::Swarm;
use crate::world::WorldConfig;
use rand::RngExt;
use std::f64::consts::PI;

/// A swarm benchmark workload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SwarmWorkload {
    /// 10 e-pucks in the 1 m e-puck arena, 10,000 steps per evaluation (Enki's case b).
    Swarm10,
    /// 100 e-pucks in a 3.16 m arena, the two boxes where Enki's case c puts them, 1000 steps
    /// per evaluation (Enki's case c): the density of [`SwarmWorkload::Swarm10`].
    Swarm100,
}

/// Side of the cells of the start grid, at least (m): Enki's 9 cm.
const START_CELL: f64 = 0.09;
/// How far a start is jittered from its cell's centre along each axis, at most (m).
const START_JITTER: f64 = 0.01;
/// The clearance a cell's centre needs from every edge: a body radius, the jitter and half a
/// centimetre, as Enki's 3.7 + 1 + 0.5 cm.
const START_CLEARANCE: f64 = 0.037 + START_JITTER + 0.005;

impl SwarmWorkload {
    /// Every swarm workload.
    pub const ALL: [SwarmWorkload; 2] = [SwarmWorkload::Swarm10, SwarmWorkload::Swarm100];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            SwarmWorkload::Swarm10 => "swarm-10",
            SwarmWorkload::Swarm100 => "swarm-100",
        }
    }

    /// The workload called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|w| w.name() == name)
    }

    /// How many robots the team has.
    pub fn robots(self) -> usize {
        match self {
            SwarmWorkload::Swarm10 => 10,
            SwarmWorkload::Swarm100 => 100,
        }
    }

    /// Steps per evaluation (Enki's T).
    pub fn steps(self) -> u64 {
        match self {
            SwarmWorkload::Swarm10 => 10_000,
            SwarmWorkload::Swarm100 => 1000,
        }
    }

    /// Side of the square arena (m).
    pub fn side(self) -> f64 {
        match self {
            SwarmWorkload::Swarm10 => 1.0,
            SwarmWorkload::Swarm100 => 3.16,
        }
    }

    /// The world every robot of the team is built from: the noisy e-puck of the `epuck-noise`
    /// workload in this workload's arena.
    pub fn world_config(self) -> WorldConfig {
        WorldConfig {
            arena: self.arena(),
            ..Workload::EpuckNoise.world_config()
        }
    }

    /// The arena: walled by four 0.1 m thick boxes around [0, side]^2, with a 0.2 x 0.1 m box
    /// centred at (0.30, 0.65) x side and a 0.1 x 0.25 m one at (0.70, 0.35) x side (Enki's
    /// boxes keep their size as its arena grows). For a side of 1 m, the e-puck preset.
    pub fn arena(self) -> Arena {
        let w = self.side();
        if w == 1.0 {
            return Arena::preset(ArenaPreset::Epuck);
        }
        let t = 0.1;
        let centred = |cx: f64, cy: f64, lx: f64, ly: f64| {
            rectangle(cx - lx / 2.0, cy - ly / 2.0, cx + lx / 2.0, cy + ly / 2.0)
        };
        let polygons = vec![
            rectangle(-t, -t, 0.0, w + t),
            rectangle(w, -t, w + t, w + t),
            rectangle(0.0, -t, w, 0.0),
            rectangle(0.0, w, w, w + t),
            centred(0.30 * w, 0.65 * w, 0.2, 0.1),
            centred(0.70 * w, 0.35 * w, 0.1, 0.25),
        ];
        Arena::new(polygons, Vec::new())
    }

    /// One robot's brain (every robot runs its own copy): a linear obstacle avoider of the
    /// `epuck` workload's form (bias 0.6 on both motors, the same eight IR inputs), its weights
    /// those of the `epuck` brain less 3 on the left motor and plus 3 on the right for the four
    /// front sensors, all times 0.3.
    ///
    /// The `epuck` brain itself is left-right symmetric and slows both wheels to a stop in
    /// front of an obstacle: in a team, robots meeting head-on or in a crowd at a wall stand
    /// still for good (half of a team of 10 within 10,000 steps, even with Enki's 10% of
    /// asymmetry). The extra term turns the robot to its left whenever something is ahead, so
    /// both wheels are never at rest together while it sees something there; the factor 0.3
    /// makes it react late enough that robots do touch now and then, as Enki's do.
    pub fn brain(self) -> LinearBrain {
        let left = [-1.0, -7.0, -1.5, -6.0, 0.5, -1.0, 0.0, 0.0];
        let right = [-1.0, 5.0, 0.0, 4.5, -1.0, 0.5, 0.0, 0.0];
        let row = |w: [f64; 8]| w.iter().map(|x| 0.3 * x).collect::<Vec<f64>>();
        LinearBrain::new([0.6, 0.6], &[row(left), row(right)], 8)
    }

    /// The centres of the start grid's free cells: k x k cells of at least 9 cm over the
    /// arena, those whose centre clears every edge by a body radius, the jitter and 5 mm and
    /// lies in no box (Enki's `freeCells`).
    pub fn free_cells(self) -> Vec<Vec2> {
        let w = self.side();
        let arena = self.arena();
        let k = ((w / START_CELL).floor() as usize).max(1);
        let size = w / k as f64;
        let mut cells = Vec::new();
        for i in 0..k {
            for j in 0..k {
                let c = Vec2::new((i as f64 + 0.5) * size, (j as f64 + 0.5) * size);
                if arena.clearance(c) >= START_CLEARANCE && arena.polygon_containing(c).is_none() {
                    cells.push(c);
                }
            }
        }
        cells
    }

    /// The start poses of evaluation `evaluation`: each robot on a distinct free cell (a
    /// partial Fisher-Yates shuffle), jittered by up to 1 cm along each axis, with a uniform
    /// heading, drawn from the start-pose stream of (`seed`, trial `evaluation`).
    ///
    /// Two neighbouring cells 9 cm apart, jittered towards each other, would leave less than a
    /// body's 7.4 cm between the centres: where Enki's physics pushes such robots apart, here
    /// they would touch for good, so a robot's jitter is drawn again until its body clears those
    /// already placed by 5 mm.
    pub fn start_poses(self, seed: u64, evaluation: u64, cells: &[Vec2]) -> Vec<Pose> {
        let n = self.robots();
        assert!(
            cells.len() >= n,
            "{} free cells for {n} robots",
            cells.len()
        );
        let key = RngKey {
            seed,
            trial: evaluation,
            ..RngKey::default()
        };
        let mut rng = key.stream(Purpose::StartPose);
        let apart = 2.0 * self.world_config().robot.body.radius + 0.005;
        let mut order: Vec<usize> = (0..cells.len()).collect();
        let mut poses: Vec<Pose> = Vec::with_capacity(n);
        for i in 0..n {
            let pick = rng.random_range(i..order.len());
            order.swap(i, pick);
            let c = cells[order[i]];
            let at = loop {
                let mut jitter = || START_JITTER * (2.0 * rng.random::<f64>() - 1.0);
                let at = Vec2::new(c.x + jitter(), c.y + jitter());
                let clear = |p: &Pose| (Vec2::new(p.x, p.y) - at).norm_sq() >= apart * apart;
                if poses.iter().all(clear) {
                    break at;
                }
            };
            let heading = PI * (2.0 * rng.random::<f64>() - 1.0);
            poses.push(Pose {
                x: at.x,
                y: at.y,
                heading,
            });
        }
        poses
    }

    /// The start poses of evaluations 0 to `evaluations - 1`, from `seed`.
    pub fn all_start_poses(self, seed: u64, evaluations: usize) -> Vec<Vec<Pose>> {
        let cells = self.free_cells();
        (0..evaluations as u64)
            .map(|e| self.start_poses(seed, e, &cells))
            .collect()
    }

    /// A team of this workload's robots at the first evaluation's start poses.
    pub fn swarm(self, starts: &[Pose]) -> Swarm {
        Swarm::new(&self.world_config(), starts, &RngKey::default())
    }

    /// One brain per robot.
    pub fn brains(self) -> Vec<LinearBrain> {
        vec![self.brain(); self.robots()]
    }
}

/// The totals of a swarm benchmark loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SwarmTotals {
    /// Robot-steps simulated (robots times steps, over every evaluation).
    pub robot_steps: u64,
    /// Evaluations run.
    pub evaluations: u64,
    /// Distance travelled, summed over robots and evaluations (m).
    pub distance: f64,
    /// Robot-robot contacts: pairs of touching bodies after a step, summed over steps.
    pub robot_contacts: u64,
    /// Wall contacts: robots touching an edge after a step, summed over steps.
    pub wall_contacts: u64,
}

impl SwarmTotals {
    /// Metres travelled per robot per evaluation.
    pub fn path_per_robot(&self, robots: usize) -> f64 {
        self.distance / (self.evaluations.max(1) * robots as u64) as f64
    }

    /// Robot-robot contacts per robot-step.
    pub fn robot_contact_rate(&self) -> f64 {
        self.robot_contacts as f64 / self.robot_steps.max(1) as f64
    }

    /// Wall contacts per robot-step.
    pub fn wall_contact_rate(&self) -> f64 {
        self.wall_contacts as f64 / self.robot_steps.max(1) as f64
    }
}

/// Runs one evaluation of `steps` steps from each set of start poses, resetting the team in
/// between (each with the noise streams of its own trial number); `brains[i]` drives robot i.
/// Allocates only its scratch of previous positions, once.
pub fn evaluate_swarm(
    swarm: &mut Swarm,
    brains: &mut [LinearBrain],
    starts: &[Vec<Pose>],
    steps: u64,
) -> SwarmTotals {
    let mut totals = SwarmTotals::default();
    let mut before = vec![Vec2::default(); swarm.len()];
    for (e, poses) in starts.iter().enumerate() {
        let key = RngKey {
            trial: e as u64,
            ..RngKey::default()
        };
        swarm.reset(poses, &key);
        for _ in 0..steps {
            for (b, w) in before.iter_mut().zip(swarm.robots()) {
                *b = w.body_disc().centre;
            }
            let outcome = swarm.step(brains);
            for (b, w) in before.iter().zip(swarm.robots()) {
                totals.distance += (w.body_disc().centre - *b).norm_sq().sqrt();
            }
            totals.robot_contacts += outcome.robot_contacts as u64;
            totals.wall_contacts += outcome.wall_contacts as u64;
        }
        totals.robot_steps += steps * swarm.len() as u64;
        totals.evaluations += 1;
    }
    totals
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_large_arena_is_the_small_one_grown_at_the_same_density() {
        let small = SwarmWorkload::Swarm10;
        let large = SwarmWorkload::Swarm100;
        let density = |w: SwarmWorkload| w.robots() as f64 / (w.side() * w.side());
        assert!((density(large) / density(small) - 1.0).abs() < 0.01);
        // The same free cells as Enki's: 11 x 11 and 35 x 35 grids less those near edges.
        let (cs, cl) = (small.free_cells(), large.free_cells());
        assert!(cs.len() >= 3 * small.robots(), "{}", cs.len());
        assert!(cl.len() >= 10 * large.robots(), "{}", cl.len());
        // The large arena's boxes sit where Enki's case c puts them, at their case-b size.
        let a = large.arena();
        assert_eq!(a.edges().len(), 24);
        assert_eq!(a.polygon_containing(Vec2::new(0.948, 2.054)), Some(4));
        assert_eq!(a.polygon_containing(Vec2::new(0.948 + 0.11, 2.054)), None);
    }

    #[test]
    fn starts_are_distinct_jittered_free_cells_apart_from_each_other() {
        for w in SwarmWorkload::ALL {
            let config = w.world_config();
            let cells = w.free_cells();
            let starts = w.start_poses(1, 3, &cells);
            assert_eq!(starts.len(), w.robots());
            assert_eq!(starts, w.start_poses(1, 3, &cells), "reproducible");
            assert_ne!(starts, w.start_poses(1, 4, &cells), "per evaluation");
            for (i, p) in starts.iter().enumerate() {
                let at = Vec2::new(p.x, p.y);
                assert!(config.arena.clearance(at) > 0.042, "{p:?}");
                for q in &starts[..i] {
                    // Distinct cells, the bodies 5 mm apart at least.
                    let gap = (Vec2::new(q.x, q.y) - at).norm_sq().sqrt();
                    assert!(gap >= 2.0 * 0.037 + 0.005, "{p:?} {q:?}");
                    assert!(gap > START_CELL - 2.0 * START_JITTER - 1e-9, "{p:?} {q:?}");
                }
            }
        }
    }

    /// The robots drive (more than 0.5 m per 10 s each), and meet each other, rarely.
    #[test]
    fn every_swarm_robot_travels_and_robots_meet_but_rarely() {
        for w in SwarmWorkload::ALL {
            let starts = w.all_start_poses(2026, 1);
            let mut swarm = w.swarm(&starts[0]);
            let mut brains = w.brains();
            let mut travelled = vec![0.0; w.robots()];
            let mut t = SwarmTotals::default();
            swarm.reset(&starts[0], &RngKey::default());
            for k in 1..=w.steps() {
                let before: Vec<Vec2> = swarm
                    .robots()
                    .iter()
                    .map(|r| r.body_disc().centre)
                    .collect();
                let outcome = swarm.step(&mut brains);
                for ((d, b), r) in travelled.iter_mut().zip(&before).zip(swarm.robots()) {
                    *d += (r.body_disc().centre - *b).norm_sq().sqrt();
                }
                t.robot_contacts += outcome.robot_contacts as u64;
                t.wall_contacts += outcome.wall_contacts as u64;
                // Every 10 s, every robot has gone more than half a metre.
                if k % 1000 == 0 {
                    for (i, d) in travelled.iter_mut().enumerate() {
                        assert!(*d > 0.5, "{}: robot {i} went {d} m by step {k}", w.name());
                        *d = 0.0;
                    }
                }
            }
            t.robot_steps = w.steps() * w.robots() as u64;
            let rate = t.robot_contact_rate();
            assert!(t.robot_contacts > 0, "{}: {t:?}", w.name());
            assert!(rate < 0.01, "{}: {rate} contacts per robot-step", w.name());
            // In 10 s the large team's robots seldom reach a wall; in 100 s the small one's do.
            if w == SwarmWorkload::Swarm10 {
                assert!(t.wall_contacts > 0, "{}: {t:?}", w.name());
            }
            // The benchmark loop counts the same.
            let mut again = w.swarm(&starts[0]);
            let looped = evaluate_swarm(&mut again, &mut brains, &starts, w.steps());
            assert_eq!(looped.robot_contacts, t.robot_contacts);
            assert_eq!(looped.wall_contacts, t.wall_contacts);
            assert_eq!(looped.robot_steps, t.robot_steps);
        }
    }

    /// Robots that touched go back where they stood, and so does, in turn, every robot that
    /// then touches one of them: after every step no two bodies overlap, though many touched
    /// after the move.
    #[test]
    fn after_every_step_no_two_robots_overlap() {
        let w = SwarmWorkload::Swarm100;
        let starts = w.all_start_poses(5, 1);
        let mut swarm = w.swarm(&starts[0]);
        let mut brains = w.brains();
        let mut contacts = 0;
        for _ in 0..600 {
            let outcome = swarm.step(&mut brains);
            contacts += outcome.robot_contacts;
            let discs: Vec<_> = swarm.robots().iter().map(|r| r.body_disc()).collect();
            for (i, a) in discs.iter().enumerate() {
                for b in &discs[..i] {
                    assert!(!a.overlaps(b), "{a:?} overlaps {b:?}");
                }
            }
        }
        assert!(contacts > 20, "{contacts} contacts");
    }
}
