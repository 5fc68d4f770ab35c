//! Running a world with a brain to the end: the termination criteria of the flow (step 6).

use crate::brain::Brain;
use crate::record::MotionRecord;
use crate::world::World;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSummary {
    /// Steps taken.
    pub steps: u64,
    /// Whether the robot touched an edge in any step.
    pub collided: bool,
    /// Whether the run ended early on a collision.
    pub terminated_by_collision: bool,
    /// Path length of the robot's centre (m).
    pub distance: f64,
}

/// Steps `world` with `brain` for at most `max_steps` steps, ending after the step in which a
/// collision is found if the world stops on collisions. With a `record`, row 0 (the state
/// before the first step) and a row after every step are appended.
pub fn run<B: Brain + ?Sized>(
    world: &mut World,
    brain: &mut B,
    max_steps: u64,
    mut record: Option<&mut MotionRecord>,
) -> RunSummary {
    if let Some(r) = record.as_deref_mut() {
        r.push(world);
    }
    let mut summary = RunSummary {
        steps: 0,
        collided: false,
        terminated_by_collision: false,
        distance: 0.0,
    };
    for _ in 0..max_steps {
        let before = world.state().pose;
        let outcome = world.step(brain);
        let after = world.state().pose;
        summary.distance += ((after.x - before.x).powi(2) + (after.y - before.y).powi(2)).sqrt();
        summary.steps += 1;
        summary.collided |= outcome.collided;
        if let Some(r) = record.as_deref_mut() {
            r.push(world);
        }
        if outcome.terminated {
            summary.terminated_by_collision = true;
            break;
        }
    }
    summary
}
