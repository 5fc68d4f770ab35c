//! A lone robot's start pose: drawn uniformly from the start region until it lies clear of the
//! walls (a body radius and the clearance) and outside every polygon; the experiment's check
//! draws the first trials' poses, so that a region with no free pose is refused at load time.

use crate::experiment::{Experiment, START_ATTEMPTS};
use ares_rng::{Purpose, RngKey};
use ares_sim::scenario::Problem;
use ares_sim::{Pose, Vec2};
use rand::RngExt;

impl Experiment {
    /// Refuses a start region in which the first trials' start poses cannot be drawn.
    pub(crate) fn check_starts(&self) -> Result<(), Problem> {
        for trial in 0..20 {
            if self.try_start_pose(&self.trial_key(0, trial)).is_none() {
                return Err(Problem {
                    fallback: Some("arena".into()),
                    ..Problem::new(
                        "task.start",
                        "no free start pose found in the start region: widen task.start.x / \
                         task.start.y or lower task.start.clearance",
                    )
                });
            }
        }
        Ok(())
    }

    fn try_start_pose(&self, key: &RngKey) -> Option<Pose> {
        let mut rng = key.stream(Purpose::StartPose);
        let arena = &self.world.arena;
        let need = self.start_clearance();
        self.draw_pose(&mut rng, START_ATTEMPTS, |p| arena.clearance(p) >= need)
    }

    /// How far a robot's centre must start from every edge: a body radius and the clearance.
    pub(crate) fn start_clearance(&self) -> f64 {
        self.world.robot.body.radius + self.config.task.start.clearance
    }

    /// Draws poses from `rng` in the start region until one lies where `free` allows (clear of
    /// the walls, and of whatever else the caller asks) and outside every polygon, in at most
    /// `attempts` draws.
    pub(crate) fn draw_pose(
        &self,
        rng: &mut rand_chacha::ChaCha8Rng,
        attempts: usize,
        free: impl Fn(Vec2) -> bool,
    ) -> Option<Pose> {
        let [x, y, h] = self.region;
        let arena = &self.world.arena;
        let draw = |rng: &mut rand_chacha::ChaCha8Rng, r: [f64; 2]| {
            r[0] + (r[1] - r[0]) * rng.random::<f64>()
        };
        for _ in 0..attempts {
            let p = Vec2::new(draw(rng, x), draw(rng, y));
            let heading = draw(rng, h);
            if free(p) && arena.polygon_containing(p).is_none() {
                return Some(Pose {
                    x: p.x,
                    y: p.y,
                    heading,
                });
            }
        }
        None
    }

    /// The start pose of the trial with this key.
    pub fn start_pose(&self, key: &RngKey) -> Pose {
        // The check found free poses; should a draw still fail, start at the region's centre.
        self.try_start_pose(key).unwrap_or_else(|| {
            let [x, y, _] = self.region;
            Pose {
                x: (x[0] + x[1]) / 2.0,
                y: (y[0] + y[1]) / 2.0,
                heading: 0.0,
            }
        })
    }
}
