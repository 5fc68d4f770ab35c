//! A run gives the same bits alone and inside a batch: over random arenas, start poses, noise
//! and stopping rules, every run's trajectory (pose, speeds, readings, signals and outcome at
//! every step, compared bit for bit) and summary are those of [`World::step`] alone, for
//! batches of 1, 3, 8 and 17 lanes fed by [`WorldBatch::run_all`] (lanes refilled as runs end,
//! so that runs share a batch with changing neighbours), and for a batch stepped directly.

use ares_sim::benchmark::{Coverage, Workload, epuck_robot, evaluate_all, evaluate_batched};
use ares_sim::brains::LinearBrain;
use ares_sim::{
    Arena, BatchRuns, PhysicsProfile, RngKey, StepOutcome, World, WorldBatch, WorldConfig,
};
use proptest::prelude::*;

/// One run: its world and the key of its noise streams.
#[derive(Clone, Debug)]
struct Run {
    config: WorldConfig,
    key: RngKey,
}

/// Everything a step leaves, as bits.
fn step_bits(world: &World, outcome: StepOutcome) -> Vec<u64> {
    let st = world.state();
    let mut bits = vec![
        st.pose.x.to_bits(),
        st.pose.y.to_bits(),
        st.pose.heading.to_bits(),
        st.v.to_bits(),
        st.phidot.to_bits(),
        u64::from(outcome.collided) | u64::from(outcome.terminated) << 1,
    ];
    bits.extend(world.readings().iter().map(|r| r.to_bits()));
    bits.extend(world.signals().iter().map(|s| s.to_bits()));
    bits
}

/// The noisy or clean e-puck's obstacle-avoiding brain with its weights scaled by `gain`.
fn brain(gain: f64) -> LinearBrain {
    let left = [2.0, -4.0, 1.5, -3.0, 0.5, -1.0, 0.0, 0.0].map(|w| w * gain);
    let right = [-4.0, 2.0, -3.0, 1.5, -1.0, 0.5, 0.0, 0.0].map(|w| w * gain);
    LinearBrain::new([0.6, 0.6], &[left.to_vec(), right.to_vec()], 8)
}

/// A run alone: the bits of every step, at most `steps` of them, ending at a termination.
fn alone(run: &Run, brain: &mut LinearBrain, steps: usize) -> Vec<Vec<u64>> {
    let mut world = World::new(&run.config, &run.key);
    let mut trace = Vec::new();
    for _ in 0..steps {
        let outcome = world.step(brain);
        trace.push(step_bits(&world, outcome));
        if outcome.terminated {
            break;
        }
    }
    trace
}

/// The runs through a batch, each run's world built afresh in whichever lane takes it.
struct Traced<'a> {
    runs: &'a [Run],
    steps: usize,
    lane_trace: Vec<Vec<Vec<u64>>>,
    traces: Vec<Vec<Vec<u64>>>,
}

impl BatchRuns<LinearBrain> for Traced<'_> {
    fn start(&mut self, lane: usize, run: usize, world: &mut World, _brain: &mut LinearBrain) {
        let r = &self.runs[run];
        *world = World::new(&r.config, &r.key);
        self.lane_trace[lane].clear();
    }

    fn observe(&mut self, lane: usize, world: &World, outcome: StepOutcome) -> bool {
        self.lane_trace[lane].push(step_bits(world, outcome));
        !outcome.terminated && self.lane_trace[lane].len() < self.steps
    }

    fn finish(&mut self, lane: usize, run: usize, _world: &World) {
        self.traces[run] = std::mem::take(&mut self.lane_trace[lane]);
    }
}

/// The traces of `runs` through a batch of `lanes` lanes, every lane with `brain`.
fn batched(runs: &[Run], brain: &LinearBrain, lanes: usize, steps: usize) -> Vec<Vec<Vec<u64>>> {
    let first = World::new(&runs[0].config, &runs[0].key);
    let mut batch = WorldBatch::new(vec![first; lanes]);
    let mut brains = vec![brain.clone(); lanes];
    let mut traced = Traced {
        runs,
        steps,
        lane_trace: vec![Vec::new(); lanes],
        traces: vec![Vec::new(); runs.len()],
    };
    batch.run_all(&mut brains, runs.len(), &mut traced);
    assert!((0..lanes).all(|lane| !batch.is_live(lane)));
    traced.traces
}

/// A room of 2 m x 2 m holding `boxes` (lower-left corner, width, height).
fn arena(boxes: &[((f64, f64), f64, f64)]) -> Arena {
    let polygons = boxes
        .iter()
        .map(|&((x, y), w, h)| ares_sim::arena::rectangle(x, y, x + w, y + h))
        .chain([
            ares_sim::arena::rectangle(-1.0, -1.0, 1.0, -0.95),
            ares_sim::arena::rectangle(-1.0, 0.95, 1.0, 1.0),
            ares_sim::arena::rectangle(-1.0, -1.0, -0.95, 1.0),
            ares_sim::arena::rectangle(0.95, -1.0, 1.0, 1.0),
        ])
        .collect();
    Arena::new(polygons, Vec::new())
}

/// The run of the e-puck (noisy or not) at `start` in `arena`.
fn run(arena: &Arena, start: (f64, f64, f64), noise: bool, stop: bool, trial: u64) -> Run {
    let mut robot = epuck_robot(noise);
    (robot.x, robot.y, robot.heading) = start;
    let config = WorldConfig::new(0.01, PhysicsProfile::Textbook, stop, arena.clone(), robot)
        .expect("a checked world");
    let key = RngKey {
        trial,
        ..RngKey::from_seed(11)
    };
    Run { config, key }
}

type Boxes = Vec<((f64, f64), f64, f64)>;

fn boxes() -> impl Strategy<Value = Boxes> {
    prop::collection::vec(
        ((-0.8..0.6f64, -0.8..0.6f64), 0.02..0.3f64, 0.02..0.3f64),
        0..8,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// 17 runs in two random arenas from random poses, each with its own noise, some stopping
    /// at a collision, alone and through batches of 1, 3, 8 and 17 lanes.
    #[test]
    fn a_run_gives_the_same_bits_alone_and_in_any_batch(
        arenas in (boxes(), boxes()),
        starts in prop::collection::vec(
            ((-0.9..0.9f64, -0.9..0.9f64, -3.1..3.1f64), any::<bool>(), any::<bool>()), 17),
        gain in 0.5..2.0f64,
    ) {
        let arenas = [arena(&arenas.0), arena(&arenas.1)];
        let runs: Vec<Run> = starts
            .iter()
            .enumerate()
            .map(|(i, &(start, noise, stop))| run(&arenas[i % 2], start, noise, stop, i as u64))
            .collect();
        let steps = 300;
        let mut brain = brain(gain);
        let expected: Vec<_> = runs.iter().map(|r| alone(r, &mut brain, steps)).collect();
        prop_assert!(expected.iter().any(|t| t.len() == steps), "some run goes the distance");
        for lanes in [1, 3, 8, 17] {
            let got = batched(&runs, &brain, lanes, steps);
            for (i, (g, e)) in got.iter().zip(&expected).enumerate() {
                let (got, want) = (g.len(), e.len());
                prop_assert!(g == e, "{} lanes, run {}: {} steps against {}", lanes, i, got, want);
            }
        }
    }

    /// A batch stepped directly, every lane live, gives each world what stepping it alone does.
    #[test]
    fn a_batch_stepped_directly_steps_each_world_as_alone(
        walls in boxes(),
        starts in prop::collection::vec((-0.9..0.9f64, -0.9..0.9f64, -3.1..3.1f64), 1..9),
    ) {
        let arena = arena(&walls);
        let runs: Vec<Run> = starts
            .iter()
            .enumerate()
            .map(|(i, &s)| run(&arena, s, true, false, i as u64))
            .collect();
        let worlds = || runs.iter().map(|r| World::new(&r.config, &r.key));
        let mut batch = WorldBatch::new(worlds().collect());
        let mut brains = vec![brain(1.0); runs.len()];
        let mut outcomes = vec![StepOutcome::default(); runs.len()];
        let mut alone: Vec<World> = worlds().collect();
        for _ in 0..200 {
            batch.step(&mut brains, &mut outcomes);
            for (lane, world) in alone.iter_mut().enumerate() {
                let outcome = world.step(&mut brains[lane]);
                let got = step_bits(batch.world(lane), outcomes[lane]);
                prop_assert_eq!(got, step_bits(world, outcome));
            }
        }
    }
}

/// `ares bench`'s batched loop reports exactly the sequential loop's totals (every float to
/// the bit), for every workload and batch size, ARSim's stopping at collisions included.
#[test]
fn batched_benchmark_totals_are_the_sequential_ones() {
    for w in Workload::ALL {
        let config = w.world_config();
        let poses = w.start_poses(23, 7);
        let cells = Coverage::new(&config, 0.05);
        let mut world = World::new(&config, &RngKey::default());
        let want = evaluate_all(
            &mut world,
            &mut w.brain(),
            &poses,
            400,
            Some(&mut cells.clone()),
        );
        for lanes in [1, 3, 8, 17, 40] {
            let mut batch = WorldBatch::new(vec![world.clone(); lanes]);
            let mut brains = vec![w.brain(); lanes];
            let got = evaluate_batched(&mut batch, &mut brains, &poses, 400, Some(&cells));
            assert_eq!(got, want, "{} with {lanes} lanes", w.name());
            assert_eq!(got.distance.to_bits(), want.distance.to_bits());
            let timed = evaluate_batched(&mut batch, &mut brains, &poses, 400, None);
            assert_eq!(
                (timed.steps, timed.distance.to_bits()),
                (want.steps, want.distance.to_bits())
            );
        }
        assert!(
            want.distance > 1.0 && want.cells_visited > 0,
            "{}: {want:?}",
            w.name()
        );
    }
}
