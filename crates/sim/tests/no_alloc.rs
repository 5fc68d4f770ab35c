//! The world step allocates nothing: a counting global allocator sees zero allocations across
//! thousands of steps and resets, with every kind of sensor, noise on every source, and every
//! benchmark workload; nor does a team's step, for the swarm workloads and for a team with every
//! kind of sensor; nor does a batch's step (see [`WorldBatch`]).

// A global allocator can only be written with `unsafe impl`; it forwards to the system one.
#![allow(unsafe_code)]

use ares_sim::benchmark::Workload;
use ares_sim::brains::LinearBrain;
use ares_sim::swarm_benchmark::SwarmWorkload;
use ares_sim::{BatchRuns, Brain, Pose, RngKey, Scenario, StepOutcome, Swarm, World, WorldBatch};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

thread_local! {
    /// Counting is switched on for the measuring thread only: the test harness's own threads
    /// may allocate at any time.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made while stepping `world` with `brain` for `steps` steps from `starts`.
fn allocations_while_stepping(
    world: &mut World,
    brain: &mut dyn Brain,
    starts: &[Pose],
    steps: usize,
) -> usize {
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let mut taken = 0;
    for (i, &start) in starts.iter().enumerate() {
        let key = RngKey {
            trial: i as u64,
            ..RngKey::default()
        };
        world.reset(start, &key);
        brain.reset(&key);
        for _ in 0..steps {
            taken += 1;
            if world.step(brain).terminated {
                break;
            }
        }
    }
    COUNTING.with(|c| c.set(false));
    assert!(taken > steps, "the loop must really step ({taken} steps)");
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Allocations made while resetting `team` to each of `starts` and stepping it `steps` steps.
fn allocations_while_stepping_a_team<B: Brain>(
    team: &mut Swarm,
    brains: &mut [B],
    starts: &[Vec<Pose>],
    steps: usize,
) -> usize {
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    let mut contacts = 0;
    for (i, poses) in starts.iter().enumerate() {
        let key = RngKey {
            trial: i as u64,
            ..RngKey::default()
        };
        team.reset(poses, &key);
        for _ in 0..steps {
            let outcome = team.step(brains);
            contacts += outcome.robot_contacts + outcome.wall_contacts;
        }
    }
    COUNTING.with(|c| c.set(false));
    assert_eq!(team.steps(), steps as u64, "the loop must really step");
    std::hint::black_box(contacts);
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Allocations made while stepping `batch` with `brains` `steps` steps from each lane's reset
/// to `starts` (lane i from start i modulo their number), lane 0 retired half-way through each
/// round; then while [`WorldBatch::run_all`] feeds it `runs` runs of `steps` steps.
fn allocations_while_stepping_a_batch<B: Brain>(
    batch: &mut WorldBatch,
    brains: &mut [B],
    starts: &[Pose],
    steps: usize,
) -> usize {
    let mut outcomes = vec![StepOutcome::default(); batch.len()];
    let mut runs = Runs {
        starts,
        steps,
        taken: vec![0; batch.len()],
        total: 0,
    };
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    for round in 0..2 {
        for lane in 0..batch.len() {
            let key = RngKey {
                trial: (round * batch.len() + lane) as u64,
                ..RngKey::default()
            };
            batch
                .world_mut(lane)
                .reset(starts[lane % starts.len()], &key);
            batch.set_live(lane, true);
        }
        for step in 0..steps {
            if step == steps / 2 {
                batch.set_live(0, false);
            }
            batch.step(brains, &mut outcomes);
        }
    }
    batch.run_all(brains, 3 * batch.len() + 1, &mut runs);
    COUNTING.with(|c| c.set(false));
    assert!(batch.world(1).steps() > 0, "the batch must really step");
    assert_eq!(runs.total, (3 * batch.len() + 1) * steps, "every run ran");
    std::hint::black_box(&outcomes);
    ALLOCATIONS.load(Ordering::Relaxed)
}

/// Runs of [`allocations_while_stepping_a_batch`]: `steps` steps from a start each.
struct Runs<'a> {
    starts: &'a [Pose],
    steps: usize,
    taken: Vec<usize>,
    total: usize,
}

impl<B: Brain> BatchRuns<B> for Runs<'_> {
    fn start(&mut self, lane: usize, run: usize, world: &mut World, brain: &mut B) {
        let key = RngKey {
            trial: run as u64,
            ..RngKey::default()
        };
        world.reset(self.starts[run % self.starts.len()], &key);
        brain.reset(&key);
        self.taken[lane] = 0;
    }

    fn observe(&mut self, lane: usize, _world: &World, _outcome: StepOutcome) -> bool {
        self.taken[lane] += 1;
        self.total += 1;
        self.taken[lane] < self.steps
    }

    fn finish(&mut self, _lane: usize, _run: usize, _world: &World) {}
}

// One test only: the counter is global, and tests in one binary run on parallel threads.
#[test]
fn stepping_and_resetting_allocate_nothing() {
    // The harness itself: a deliberate allocation is counted.
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    drop(std::hint::black_box(vec![1u8; 16]));
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 1);

    for w in Workload::ALL {
        let mut world = World::new(&w.world_config(), &RngKey::default());
        let mut brain = w.brain();
        let starts = w.start_poses(5, 1);
        let n = allocations_while_stepping(&mut world, &mut brain, &starts, 1000);
        assert_eq!(n, 0, "{}: {n} allocations", w.name());
        let mut batch = WorldBatch::new(vec![world; 5]);
        let mut brains = vec![brain; 5];
        let n = allocations_while_stepping_a_batch(&mut batch, &mut brains, &starts, 300);
        assert_eq!(n, 0, "{} in a batch: {n} allocations", w.name());
    }

    let toml = r#"
        seed = 4
        stop_on_collision = false
        [arena]
        preset = "arsim-default"
        lights = [{ x = 1.0, y = 1.0, intensity = 0.5 }]
        [robot]
        x = 0.0
        y = 0.0
        [robot.motors]
        torque_noise = 0.01
        [[robot.ir_sensors]]
        angle = 0.5
        noise = 0.05
        timing = { period = 0.02 }
        [[robot.ir_sensors]]
        angle = -0.5
        noise = 0.05
        noise_kind = "additive"
        [[robot.light_sensors]]
        angle = 0.3
        noise = 0.01
        [robot.laser]
        rays = 31
        noise = 0.01
        [robot.compass]
        noise = 0.05
        [[robot.bumpers]]
        width = 1.5
        [robot.range_and_bearing]
        sectors = 8
        range = 0.6
        noise = 0.02
        [robot.goal_radar]
        goal = [1.0, -1.0]
        range = 1.5
        [robot.odometer]
        noise = 0.001
        brain_input = true
        [brain]
        kind = "random-walk"
    "#;
    let scenario = Scenario::from_toml(toml, Path::new("all-sensors.toml")).unwrap();
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    let starts = [
        Pose {
            x: 0.0,
            y: 0.0,
            heading: 0.0,
        },
        Pose {
            x: 1.0,
            y: -1.2,
            heading: 2.0,
        },
    ];
    let n = allocations_while_stepping(&mut world, &mut *brain, &starts, 3000);
    assert_eq!(n, 0, "all sensors: {n} allocations");
    let mut batch = WorldBatch::new(vec![world; 3]);
    let mut brains: Vec<_> = (0..3).map(|_| scenario.brain()).collect();
    let n = allocations_while_stepping_a_batch(&mut batch, &mut brains, &starts, 1000);
    assert_eq!(n, 0, "all sensors in a batch: {n} allocations");

    // The deceptive maze: the laser's listed rays and the goal radar, in many walls.
    let maze = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../experiments/scenarios/deceptive-maze.toml");
    let scenario_maze = Scenario::load(&maze).unwrap();
    let mut world_maze = scenario_maze.world();
    let mut brain_maze = scenario_maze.brain();
    // From the start, and from the goal heading -x.
    let starts = [
        scenario_maze.starts()[0],
        Pose {
            x: 0.775,
            y: 4.625,
            heading: std::f64::consts::PI,
        },
    ];
    let n = allocations_while_stepping(&mut world_maze, &mut *brain_maze, &starts, 3000);
    assert_eq!(n, 0, "the maze: {n} allocations");

    // The same robot in a team of six, seeing each other through every sensor.
    let team_starts: Vec<Pose> = (0..6)
        .map(|i| Pose {
            x: -0.6 + 0.25 * f64::from(i),
            y: 0.1 * f64::from(i % 2),
            heading: f64::from(i),
        })
        .collect();
    let mut team = Swarm::new(&scenario.world, &team_starts, &RngKey::default());
    let inputs = scenario.world.robot.input_names().len();
    let mut brains = vec![LinearBrain::new([0.5, 0.4], &[], inputs); 6];
    let n = allocations_while_stepping_a_team(&mut team, &mut brains, &[team_starts], 2000);
    assert_eq!(n, 0, "a team with all sensors: {n} allocations");

    for w in SwarmWorkload::ALL {
        let starts = w.all_start_poses(1, 2);
        let mut team = w.swarm(&starts[0]);
        let mut brains = w.brains();
        let n = allocations_while_stepping_a_team(&mut team, &mut brains, &starts, 300);
        assert_eq!(n, 0, "{}: {n} allocations", w.name());
    }
}
