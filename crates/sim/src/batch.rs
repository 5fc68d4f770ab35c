//! Batches of independent worlds stepped in stages.
//!
//! One robot's step is one chain of dependent work (pose, sensors, brain, motors, pose): each
//! part waits on the one before, so a core runs it far below its width. The worlds of
//! independent runs (the start poses of `ares bench`, the trials of a generation) have no such
//! ties to each other. A [`WorldBatch`] steps K of them stage by stage: the sensors of every
//! world, then every brain, then every world's motors, move and collision survey. Each world's
//! arithmetic is exactly that of [`World::step`], in the same order, so a run gives the same
//! bits alone and in any batch, with any neighbours; the core meanwhile overlaps the chains of
//! different worlds.
//!
//! ```
//! use ares_sim::benchmark::Workload;
//! use ares_sim::{RngKey, World, WorldBatch};
//!
//! let w = Workload::EpuckNoise;
//! let world = World::new(&w.world_config(), &RngKey::default());
//! let mut alone = world.clone();
//! let mut batch = WorldBatch::new(vec![world; 3]);
//! let mut brains = vec![w.brain(); 3];
//! let mut outcomes = vec![Default::default(); 3];
//! let mut brain = w.brain();
//! for _ in 0..100 {
//!     batch.step(&mut brains, &mut outcomes);
//!     alone.step(&mut brain);
//! }
//! assert_eq!(batch.world(2).state(), alone.state());
//! ```

use crate::brain::Brain;
use crate::world::{StepOutcome, World};

/// K independent worlds, each in a *lane*, stepped together stage by stage (see the module
/// docs). A lane is live from its reset until it is retired; only live lanes step.
/// [`WorldBatch::step`] allocates nothing.
#[derive(Clone, Debug)]
pub struct WorldBatch {
    worlds: Vec<World>,
    /// Which lanes step.
    live: Vec<bool>,
    /// The run each lane holds in [`WorldBatch::run_all`].
    lane_run: Vec<usize>,
    /// The outcomes of the last step, one per lane, for [`WorldBatch::run_all`].
    outcomes: Vec<StepOutcome>,
}

/// Numbered runs that [`WorldBatch::run_all`] feeds through a batch's lanes: each is started in
/// a free lane, observed after every step and finished when it ends, in whichever lane and
/// order the lanes free up. A run's result must depend on its number only (start it from a
/// reset world and brain), so that it does not depend on the batch's size.
pub trait BatchRuns<B> {
    /// Starts run `run` in `lane`: resets `world` (and `brain`, if it has state) for it.
    fn start(&mut self, lane: usize, run: usize, world: &mut World, brain: &mut B);

    /// After each step of the run in `lane`, which did `outcome`: whether it goes on.
    fn observe(&mut self, lane: usize, world: &World, outcome: StepOutcome) -> bool;

    /// The run in `lane`, number `run`, has ended; `world` is as its last step left it.
    fn finish(&mut self, lane: usize, run: usize, world: &World);
}

impl WorldBatch {
    /// A batch of `worlds`, one lane each, every lane live. The worlds may differ in anything
    /// (arena, robot, noise): they only share the stepping.
    pub fn new(worlds: Vec<World>) -> Self {
        let k = worlds.len();
        Self {
            worlds,
            live: vec![true; k],
            lane_run: vec![0; k],
            outcomes: vec![StepOutcome::default(); k],
        }
    }

    /// How many lanes it has.
    pub fn len(&self) -> usize {
        self.worlds.len()
    }

    /// Whether it has no lanes.
    pub fn is_empty(&self) -> bool {
        self.worlds.is_empty()
    }

    /// The world in `lane`.
    pub fn world(&self, lane: usize) -> &World {
        &self.worlds[lane]
    }

    /// The world in `lane`, to reset or rebuild it (a reset does not make a retired lane live:
    /// see [`WorldBatch::set_live`]).
    pub fn world_mut(&mut self, lane: usize) -> &mut World {
        &mut self.worlds[lane]
    }

    /// The worlds, in lane order.
    pub fn worlds(&self) -> &[World] {
        &self.worlds
    }

    /// Whether `lane` steps.
    pub fn is_live(&self, lane: usize) -> bool {
        self.live[lane]
    }

    /// Makes `lane` step (true) or idle (false) from the next step on.
    pub fn set_live(&mut self, lane: usize, live: bool) {
        self.live[lane] = live;
    }

    /// Steps every live lane's world once with its brain (`brains[lane]`), writing what the
    /// step did to `outcomes[lane]` (idle lanes' entries are left as they are). Each world
    /// gets exactly what [`World::step`] would give it. Allocates nothing.
    ///
    /// # Panics
    ///
    /// If `brains` or `outcomes` is shorter than the batch.
    pub fn step<B: Brain>(&mut self, brains: &mut [B], outcomes: &mut [StepOutcome]) {
        let k = self.worlds.len();
        let (brains, outcomes) = (&mut brains[..k], &mut outcomes[..k]);
        let (worlds, live) = (&mut self.worlds[..], &self.live[..k]);
        for (world, _) in worlds.iter_mut().zip(live).filter(|(_, l)| **l) {
            world.read_sensors(&[]);
        }
        for ((world, brain), _) in worlds.iter_mut().zip(brains).zip(live).filter(|(_, l)| **l) {
            world.think(brain);
        }
        // The move and the collision check in one stage: split, the check's wait on the new
        // pose is hidden no better and the batch's own loops cost 20 instructions a step more.
        for ((world, outcome), _) in worlds
            .iter_mut()
            .zip(outcomes)
            .zip(live)
            .filter(|(_, l)| **l)
        {
            let before = world.move_and_survey();
            *outcome = world.settle(before);
        }
    }

    /// Runs `runs` numbered runs (0 to `runs - 1`) through the lanes: each lane takes the next
    /// run when its own ends, until all have ended; lanes with no run left idle. Run `r` is
    /// started, observed and finished through `runs_of` (see [`BatchRuns`]). Leaves every lane
    /// retired. Allocates nothing itself.
    ///
    /// # Panics
    ///
    /// If `brains` is shorter than the batch.
    pub fn run_all<B: Brain, R: BatchRuns<B>>(
        &mut self,
        brains: &mut [B],
        runs: usize,
        runs_of: &mut R,
    ) {
        let k = self.worlds.len();
        let brains = &mut brains[..k];
        let mut next = 0;
        for (lane, brain) in brains.iter_mut().enumerate() {
            next = self.start_next(lane, next, runs, brain, runs_of);
        }
        let mut outcomes = std::mem::take(&mut self.outcomes);
        while self.live.iter().any(|&l| l) {
            self.step(brains, &mut outcomes);
            for lane in 0..k {
                if !self.live[lane] || runs_of.observe(lane, &self.worlds[lane], outcomes[lane]) {
                    continue;
                }
                runs_of.finish(lane, self.lane_run[lane], &self.worlds[lane]);
                next = self.start_next(lane, next, runs, &mut brains[lane], runs_of);
            }
        }
        self.outcomes = outcomes;
    }

    /// Starts run `next` in `lane` if there is one (the lane live), else retires the lane;
    /// returns the next run still to start.
    fn start_next<B, R: BatchRuns<B>>(
        &mut self,
        lane: usize,
        next: usize,
        runs: usize,
        brain: &mut B,
        runs_of: &mut R,
    ) -> usize {
        let live = next < runs;
        self.live[lane] = live;
        if !live {
            return next;
        }
        self.lane_run[lane] = next;
        runs_of.start(lane, next, &mut self.worlds[lane], brain);
        next + 1
    }
}
