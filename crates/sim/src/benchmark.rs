//! The fixed benchmark workloads, shared by `ares bench` and the criterion benches.
//!
//! Each is a loop of fixed-length evaluations from varied start poses, the world reset in
//! between, as evolution does. The robots drive: they cross their arena and meet its walls, so
//! that the sensors see changing edges and the collision test finds contacts, and the loop
//! reports how far they went and how much of the arena they covered beside the speed.

use crate::arena::ArenaPreset;
use crate::batch::{BatchRuns, WorldBatch};
use crate::body::Body;
use crate::brains::LinearBrain;
use crate::geometry::{Pose, Vec2};
use crate::motor::DcMotor;
use crate::profile::PhysicsProfile;
use crate::rng::{Purpose, RngKey};
use crate::robot::RobotConfig;
use crate::sensors::{IrNoiseKind, IrSensorConfig};
use crate::world::{StepOutcome, World, WorldConfig};
use rand::RngExt;

/// A benchmark workload.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Workload {
    /// ARSim's default arena and robot (2 IR sensors of 3 rays) with a linear Braitenberg brain.
    ArsimDefault,
    /// An e-puck-like robot (radius 0.037 m, 8 IR sensors of 3 rays, range 0.12 m) in a walled
    /// 1 m x 1 m arena with two boxes, with a linear obstacle-avoiding brain. At a wall it stops
    /// and turns away (no stop on collision), as Enki's e-pucks bounce off and drive on.
    Epuck,
    /// [`Workload::Epuck`] with the noise Enki always has: additive noise on every IR reading
    /// and on the wheel torques.
    EpuckNoise,
}

impl Workload {
    /// Every workload.
    pub const ALL: [Workload; 3] = [
        Workload::ArsimDefault,
        Workload::Epuck,
        Workload::EpuckNoise,
    ];

    /// Its name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Workload::ArsimDefault => "arsim-default",
            Workload::Epuck => "epuck",
            Workload::EpuckNoise => "epuck-noise",
        }
    }

    /// The workload called `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|w| w.name() == name)
    }

    /// The world of the workload.
    pub fn world_config(self) -> WorldConfig {
        match self {
            Workload::ArsimDefault => WorldConfig {
                dt: 0.01,
                physics: PhysicsProfile::Arsim119,
                stop_on_collision: true,
                arena: crate::arena::Arena::preset(ArenaPreset::ArsimDefault),
                robot: RobotConfig::default(),
            },
            Workload::Epuck | Workload::EpuckNoise => WorldConfig {
                dt: 0.01,
                physics: PhysicsProfile::Textbook,
                stop_on_collision: false,
                arena: crate::arena::Arena::preset(ArenaPreset::Epuck),
                robot: epuck_robot(self == Workload::EpuckNoise),
            },
        }
    }

    /// The workload's brain.
    pub fn brain(self) -> LinearBrain {
        match self {
            // ir1 looks left, ir2 right: each slows both motors, the opposite one more, so the
            // robot slows down and turns away.
            Workload::ArsimDefault => {
                LinearBrain::new([0.3, 0.3], &[vec![-1.0, -1.5], vec![-1.5, -1.0]], 2)
            }
            Workload::Epuck | Workload::EpuckNoise => {
                // Sensors at +0.314, -0.314, +0.785, -0.785, +1.571, -1.571, +2.478, -2.478 rad:
                // obstacles on the left (positive angles) slow the right motor, and vice versa.
                let left = vec![2.0, -4.0, 1.5, -3.0, 0.5, -1.0, 0.0, 0.0];
                let right = vec![-4.0, 2.0, -3.0, 1.5, -1.0, 0.5, 0.0, 0.0];
                LinearBrain::new([0.6, 0.6], &[left, right], 8)
            }
        }
    }

    /// `n` start poses in free space, at least a body radius plus 2 cm from every edge,
    /// drawn from a stream of `seed`.
    pub fn start_poses(self, n: usize, seed: u64) -> Vec<Pose> {
        let config = self.world_config();
        let arena = &config.arena;
        let radius = config.robot.body.radius;
        let (lo, hi) = arena.bounds().unwrap_or_default();
        let mut rng = RngKey::from_seed(seed).stream(Purpose::StartPose);
        let mut poses = Vec::with_capacity(n);
        while poses.len() < n {
            let p = Vec2::new(
                lo.x + (hi.x - lo.x) * rng.random::<f64>(),
                lo.y + (hi.y - lo.y) * rng.random::<f64>(),
            );
            let heading = std::f64::consts::PI * (2.0 * rng.random::<f64>() - 1.0);
            if arena.clearance(p) > radius + 0.02 && arena.polygon_containing(p).is_none() {
                poses.push(Pose {
                    x: p.x,
                    y: p.y,
                    heading,
                });
            }
        }
        poses
    }
}

/// The e-puck-like robot of the `epuck` workloads, with or without Enki's noise.
///
/// Its motors are ones the 0.01 s Euler step integrates stably (0.5 V, gear ratio 1, no
/// viscous friction): it drives at about 0.14 m/s. With 6 V, gear 2 and viscous friction 0.02
/// the wheel torque flips between its limits every step and the robot vibrates in place.
pub fn epuck_robot(noise: bool) -> RobotConfig {
    let angles = [0.314, -0.314, 0.785, -0.785, 1.571, -1.571, 2.478, -2.478];
    RobotConfig {
        x: 0.5,
        y: 0.5,
        heading: 0.0,
        body: Body {
            mass: 0.16,
            inertia: 0.5 * 0.16 * 0.037 * 0.037,
            radius: 0.037,
            wheel_radius: 0.0205,
            wheel_mass: 0.0,
            wheel_inertia: 0.0,
            alpha: 2.0,
            beta: 0.002,
        },
        motors: DcMotor {
            max_voltage: 0.5,
            gear_ratio: 1.0,
            viscous_friction: 0.0,
            coulomb_friction: 0.0005,
            max_wheel_torque: 0.05,
            torque_noise: if noise { 0.0001 } else { 0.0 },
            ..DcMotor::default()
        },
        ir_sensors: angles
            .iter()
            .map(|&angle| IrSensorConfig {
                angle,
                rays: 3,
                opening: 0.524,
                range: 0.12,
                a: 0.0002,
                b: 0.0,
                noise: if noise { 0.003 } else { 0.0 },
                noise_kind: IrNoiseKind::Additive,
                ..IrSensorConfig::default()
            })
            .collect(),
        ..RobotConfig::default()
    }
}

/// The totals of a benchmark loop.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LoopTotals {
    /// Robot-steps simulated.
    pub steps: u64,
    /// Evaluations in which the robot touched a wall.
    pub collisions: u64,
    /// Steps that ended with the robot touching a wall (contact events).
    pub contact_steps: u64,
    /// Distance travelled, summed over evaluations (m).
    pub distance: f64,
    /// Cells of a [`Coverage`] grid visited, summed over evaluations (when one was kept).
    pub cells_visited: u64,
    /// Steps after which some edge was within the sensors' reach (when a coverage grid was
    /// kept).
    pub sensing_steps: u64,
}

/// Which cells of a square grid over the arena a robot's centre has visited in one evaluation.
#[derive(Clone, Debug)]
pub struct Coverage {
    origin: Vec2,
    cell: f64,
    cols: usize,
    visited: Vec<bool>,
}

impl Coverage {
    /// Cells of `cell` metres over the arena's bounding box.
    pub fn new(config: &WorldConfig, cell: f64) -> Self {
        let (lo, hi) = config.arena.bounds().unwrap_or_default();
        let cols = (((hi.x - lo.x) / cell).ceil() as usize).clamp(1, 4096);
        let rows = (((hi.y - lo.y) / cell).ceil() as usize).clamp(1, 4096);
        Self {
            origin: lo,
            cell,
            cols,
            visited: vec![false; cols * rows],
        }
    }

    fn clear(&mut self) {
        self.visited.fill(false);
    }

    fn visit(&mut self, p: Vec2) {
        let (fx, fy) = (
            (p.x - self.origin.x) / self.cell,
            (p.y - self.origin.y) / self.cell,
        );
        if fx >= 0.0
            && fy >= 0.0
            && (fx as usize) < self.cols
            && let Some(v) = self.visited.get_mut(fy as usize * self.cols + fx as usize)
        {
            *v = true;
        }
    }

    fn count(&self) -> u64 {
        self.visited.iter().filter(|&&v| v).count() as u64
    }
}

/// What one evaluation did, summed in step order (the same alone and in a batch).
#[derive(Clone, Copy, Debug, Default)]
struct Evaluation {
    steps: u64,
    contact_steps: u64,
    collided: bool,
    distance: f64,
    sensing_steps: u64,
    cells_visited: u64,
}

impl Evaluation {
    /// Notes a step that did `outcome` and moved the robot from `before` to where `world` has
    /// it now; `coverage`, if kept, marks its cell. Returns whether the evaluation goes on.
    fn observe(
        &mut self,
        before: Pose,
        world: &World,
        outcome: StepOutcome,
        coverage: Option<&mut Coverage>,
        steps: u64,
    ) -> bool {
        let after = world.state().pose;
        self.distance += ((after.x - before.x).powi(2) + (after.y - before.y).powi(2)).sqrt();
        self.steps += 1;
        self.contact_steps += u64::from(outcome.collided);
        self.collided |= outcome.collided;
        if let Some(c) = coverage {
            c.visit(Vec2::new(after.x, after.y));
            self.sensing_steps += u64::from(world.edges_in_reach() > 0);
        }
        !outcome.terminated && self.steps < steps
    }

    /// Adds it to `totals` (evaluations are added in their order).
    fn add_to(&self, totals: &mut LoopTotals) {
        totals.steps += self.steps;
        totals.collisions += u64::from(self.collided);
        totals.contact_steps += self.contact_steps;
        totals.distance += self.distance;
        totals.cells_visited += self.cells_visited;
        totals.sensing_steps += self.sensing_steps;
    }
}

/// The noise streams of evaluation `i`.
fn evaluation_key(i: usize) -> RngKey {
    RngKey {
        trial: i as u64,
        ..RngKey::default()
    }
}

/// Runs one evaluation of `steps` steps from each start pose, resetting the world in between
/// (each with the noise streams of its own trial number). With `coverage`, also counts the cells
/// each evaluation visits (which costs a little per step: keep it out of timed loops).
/// [`evaluate_batched`] gives the same totals faster.
pub fn evaluate_all(
    world: &mut World,
    brain: &mut LinearBrain,
    poses: &[Pose],
    steps: u64,
    mut coverage: Option<&mut Coverage>,
) -> LoopTotals {
    let mut totals = LoopTotals::default();
    for (i, &pose) in poses.iter().enumerate() {
        world.reset(pose, &evaluation_key(i));
        if let Some(c) = coverage.as_deref_mut() {
            c.clear();
            c.visit(Vec2::new(pose.x, pose.y));
        }
        let mut eval = Evaluation::default();
        for _ in 0..steps {
            let before = world.state().pose;
            let outcome = world.step(brain);
            if !eval.observe(before, world, outcome, coverage.as_deref_mut(), steps) {
                break;
            }
        }
        if let Some(c) = coverage.as_deref() {
            eval.cells_visited = c.count();
        }
        eval.add_to(&mut totals);
    }
    totals
}

/// The evaluations of [`evaluate_batched`], as [`BatchRuns`].
struct Evaluations<'a> {
    poses: &'a [Pose],
    steps: u64,
    /// Per lane: the evaluation under way, and the pose before its last step.
    lanes: Vec<(Evaluation, Pose)>,
    /// Per lane, if the cells visited are counted.
    coverage: Option<Vec<Coverage>>,
    /// Per evaluation, once it has ended.
    done: Vec<Evaluation>,
}

impl BatchRuns<LinearBrain> for Evaluations<'_> {
    fn start(&mut self, lane: usize, run: usize, world: &mut World, _brain: &mut LinearBrain) {
        let pose = self.poses[run];
        world.reset(pose, &evaluation_key(run));
        self.lanes[lane] = (Evaluation::default(), pose);
        if let Some(c) = self.coverage.as_mut().map(|c| &mut c[lane]) {
            c.clear();
            c.visit(Vec2::new(pose.x, pose.y));
        }
    }

    fn observe(&mut self, lane: usize, world: &World, outcome: StepOutcome) -> bool {
        let (eval, before) = &mut self.lanes[lane];
        let coverage = self.coverage.as_mut().map(|c| &mut c[lane]);
        let goes_on = eval.observe(*before, world, outcome, coverage, self.steps);
        *before = world.state().pose;
        goes_on
    }

    fn finish(&mut self, lane: usize, run: usize, _world: &World) {
        let mut eval = self.lanes[lane].0;
        if let Some(c) = self.coverage.as_ref().map(|c| &c[lane]) {
            eval.cells_visited = c.count();
        }
        self.done[run] = eval;
    }
}

/// [`evaluate_all`] with the evaluations stepped together in `batch`'s lanes (each lane with
/// its own brain, `brains[lane]`): the same totals, to the bit, for any batch size. With
/// `coverage` (a grid to copy for each lane), also counts the cells visited.
///
/// # Panics
///
/// If `brains` is shorter than the batch, or `steps` is 0 (a batch steps each run at least
/// once).
pub fn evaluate_batched(
    batch: &mut WorldBatch,
    brains: &mut [LinearBrain],
    poses: &[Pose],
    steps: u64,
    coverage: Option<&Coverage>,
) -> LoopTotals {
    assert!(
        steps > 0,
        "evaluate_batched needs at least one step per evaluation"
    );
    let mut evaluations = Evaluations {
        poses,
        steps,
        lanes: vec![(Evaluation::default(), Pose::default()); batch.len()],
        coverage: coverage.map(|c| vec![c.clone(); batch.len()]),
        done: vec![Evaluation::default(); poses.len()],
    };
    batch.run_all(brains, poses.len(), &mut evaluations);
    let mut totals = LoopTotals::default();
    for eval in &evaluations.done {
        eval.add_to(&mut totals);
    }
    totals
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The benchmark robots drive across their arenas with walls within their sensors' reach.
    #[test]
    fn every_workload_robot_travels_covers_ground_and_meets_walls() {
        for w in Workload::ALL {
            let config = w.world_config();
            let poses = w.start_poses(20, 2026);
            let mut world = World::new(&config, &RngKey::default());
            let mut brain = w.brain();
            let mut cells = Coverage::new(&config, 0.05);
            let t = evaluate_all(&mut world, &mut brain, &poses, 1000, Some(&mut cells));
            let per_eval = |x: f64| x / poses.len() as f64;
            assert!(per_eval(t.distance) > 0.8, "{}: {t:?}", w.name());
            assert!(
                per_eval(t.cells_visited as f64) > 15.0,
                "{}: {t:?}",
                w.name()
            );
            assert!(
                t.sensing_steps as f64 > 0.1 * t.steps as f64,
                "{}: {t:?}",
                w.name()
            );
        }
    }
}
