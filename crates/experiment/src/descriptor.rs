//! Behaviour descriptors: what a trial's behaviour is described by, beside its fitness, for
//! quality-diversity search (MAP-Elites, CMA-ME) and novelty search. `[task] descriptor`
//! names one; each has names and bounds, and every value lies within its bounds.

use ares_sim::scenario::Problem;
use ares_sim::{Vec2, World};
use serde::{Deserialize, Serialize};

/// The descriptors ares knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DescriptorKind {
    /// The robot's final position (x, y), each normalised to the arena's bounds: [0, 1].
    FinalPosition,
    /// The robot's position at `task.descriptor_samples` evenly spaced times (x1, y1, x2,
    /// ...), normalised as the final position; a trial cut short repeats where it stopped.
    Trajectory,
    /// Mean forward speed over the robot's top speed, in [-1, 1], and mean turning (the
    /// wheels' speed difference over twice the top speed), in [0, 1].
    Motion,
}

impl DescriptorKind {
    /// The name used in experiment files.
    pub fn name(self) -> &'static str {
        match self {
            Self::FinalPosition => "final-position",
            Self::Trajectory => "trajectory",
            Self::Motion => "motion",
        }
    }
}

/// Most positions a trajectory descriptor samples.
pub const MAX_SAMPLES: usize = 1000;

/// A checked descriptor: how to describe a trial of this experiment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Describer {
    kind: DescriptorKind,
    samples: usize,
    /// The box positions are normalised to (the arena's bounds).
    low: Vec2,
    high: Vec2,
    max_speed: f64,
    steps: u64,
}

impl Describer {
    /// The describer of `kind` for an arena within `bounds`, a full speed of `max_speed`
    /// and trials of `steps` steps; `samples` positions for a trajectory.
    pub fn new(
        kind: DescriptorKind,
        samples: usize,
        bounds: Option<(Vec2, Vec2)>,
        max_speed: f64,
        steps: u64,
    ) -> Result<Self, Problem> {
        let positional = kind != DescriptorKind::Motion;
        let (low, high) = bounds.unwrap_or_default();
        if positional && !(high.x > low.x && high.y > low.y) {
            return Err(Problem::new(
                "task.descriptor",
                format!(
                    "{} needs an arena with walls: its bounds normalise the position; give \
                     arena walls, or descriptor = \"motion\"",
                    kind.name()
                ),
            ));
        }
        if kind == DescriptorKind::Trajectory && !(1..=MAX_SAMPLES).contains(&samples) {
            return Err(Problem::new(
                "task.descriptor_samples",
                format!(
                    "{samples} is out of range: allowed are whole numbers from 1 to {MAX_SAMPLES}"
                ),
            ));
        }
        Ok(Self {
            kind,
            samples,
            low,
            high,
            max_speed,
            steps,
        })
    }

    /// The descriptor's kind.
    pub fn kind(&self) -> DescriptorKind {
        self.kind
    }

    /// The names of the descriptor's dimensions, in order.
    pub fn names(&self) -> Vec<String> {
        match self.kind {
            DescriptorKind::FinalPosition => vec!["x".into(), "y".into()],
            DescriptorKind::Trajectory => (1..=self.samples)
                .flat_map(|i| [format!("x{i}"), format!("y{i}")])
                .collect(),
            DescriptorKind::Motion => vec!["speed".into(), "turning".into()],
        }
    }

    /// The bounds (low, high) of each dimension.
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        match self.kind {
            DescriptorKind::Motion => vec![(-1.0, 1.0), (0.0, 1.0)],
            _ => vec![(0.0, 1.0); self.names().len()],
        }
    }

    /// A recorder for one trial.
    pub fn recorder(&self) -> DescriptorRecorder {
        DescriptorRecorder {
            describer: *self,
            values: Vec::with_capacity(self.names().len()),
            steps: 0,
            speed: 0.0,
            turning: 0.0,
        }
    }

    fn normalised(&self, world: &World) -> [f64; 2] {
        let p = world.state().pose;
        let unit = |v: f64, lo: f64, hi: f64| ((v - lo) / (hi - lo)).clamp(0.0, 1.0);
        [
            unit(p.x, self.low.x, self.high.x),
            unit(p.y, self.low.y, self.high.y),
        ]
    }
}

/// Watches one trial and gives its descriptor at the end.
#[derive(Clone, Debug)]
pub struct DescriptorRecorder {
    describer: Describer,
    values: Vec<f64>,
    steps: u64,
    speed: f64,
    turning: f64,
}

impl DescriptorRecorder {
    /// Takes note of the world after a step.
    pub fn observe(&mut self, world: &World) {
        self.steps += 1;
        let d = &self.describer;
        match d.kind {
            DescriptorKind::FinalPosition => {}
            DescriptorKind::Trajectory => {
                // Sample i (0-based) is taken after step ceil((i + 1) * steps / samples).
                let taken = self.values.len() as u64 / 2;
                let due = ((taken + 1) * d.steps).div_ceil(d.samples as u64);
                if taken < d.samples as u64 && self.steps >= due {
                    self.values.extend(d.normalised(world));
                }
            }
            DescriptorKind::Motion => {
                let (v, w, r) = (
                    world.state().v,
                    world.state().phidot,
                    world.robot().body.radius,
                );
                self.speed += (v / d.max_speed).clamp(-1.0, 1.0);
                self.turning += (r * w.abs() / d.max_speed).clamp(0.0, 1.0);
            }
        }
    }

    /// The trial's descriptor, the world standing as it ended.
    pub fn finish(mut self, world: &World) -> Vec<f64> {
        let d = self.describer;
        match d.kind {
            DescriptorKind::FinalPosition => d.normalised(world).to_vec(),
            DescriptorKind::Trajectory => {
                let last = d.normalised(world);
                while self.values.len() < 2 * d.samples {
                    self.values.extend(last);
                }
                self.values
            }
            DescriptorKind::Motion => {
                let n = self.steps.max(1) as f64;
                vec![self.speed / n, self.turning / n]
            }
        }
    }
}
