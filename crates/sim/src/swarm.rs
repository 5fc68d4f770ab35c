//! A team: several robots in one arena, stepped together.
//!
//! Each robot is a [`World`] of its own (its body, sensors, readings and noise streams, keyed by
//! [`RngKey::for_robot`]) sharing the arena's edge grid. A step is synchronous, so that no
//! result depends on the order the robots are stepped in:
//!
//! 1. every robot that is not halted reads its sensors with the others where they all stood
//!    at the start of the step (IR rays, the laser and bumpers see the other bodies as discs),
//!    runs its brain and moves;
//! 2. every robot whose body then touches an edge or another robot's body has collided;
//! 3. with `stop_on_collision`, each robot that collided halts where it is for the rest of the
//!    run (its body stays, an obstacle to the others) and the run ends when every robot has
//!    halted; without it, each robot that collided goes back to where it stood before the step,
//!    at rest (as a lone robot does at a wall), and so does, in turn, every robot whose body
//!    then touches one that went back, until no two bodies touch.
//!
//! A team of one steps exactly as a lone [`World`] does.

use crate::brain::Brain;
use crate::geometry::{Disc, Pose, Vec2};
use crate::neighbour_grid::NeighbourGrid;
use crate::rng::RngKey;
use crate::world::{World, WorldConfig};

/// The most robots in one team (robot indices key the noise streams in 32 bits).
pub const MAX_TEAM: usize = 10_000;

/// What one step of a team did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SwarmOutcome {
    /// Robots that collided in this step (with an edge or another robot).
    pub collided: usize,
    /// Pairs of robots whose bodies touched after the move.
    pub robot_contacts: usize,
    /// Robots whose bodies touched an edge after the move (before any was sent back).
    pub wall_contacts: usize,
    /// Whether the run should end here: every robot has halted (`stop_on_collision` only).
    pub terminated: bool,
}

/// Several robots in one arena. Build it once, then [`Swarm::reset`] and [`Swarm::step`] as
/// often as needed: neither allocates.
#[derive(Clone, Debug)]
pub struct Swarm {
    robots: Vec<World>,
    /// Each robot's body, as of the last move or reset.
    discs: Vec<Disc>,
    /// Each robot's pose before the current step's move.
    before: Vec<Pose>,
    halted: Vec<bool>,
    /// Per robot, scratch flags of the contact passes: touching another, sent back.
    touching: Vec<bool>,
    joining: Vec<bool>,
    grid: NeighbourGrid,
    /// The other robots one robot's sensors see, with their indices (scratch).
    nearby: Vec<(u32, Disc)>,
    others: Vec<Disc>,
    stop_on_collision: bool,
    steps: u64,
}

impl Swarm {
    /// A team of `starts.len()` robots (1 to [`MAX_TEAM`]), each built from `config` and put at
    /// its start pose, with noise streams from `key` for robot 0, `key.for_robot(1)` for robot
    /// 1, and so on.
    ///
    /// # Panics
    /// If `starts` is empty or longer than [`MAX_TEAM`] (the checks refuse such teams).
    pub fn new(config: &WorldConfig, starts: &[Pose], key: &RngKey) -> Self {
        assert!(
            (1..=MAX_TEAM).contains(&starts.len()),
            "a team of {} robots",
            starts.len()
        );
        let first = World::new(config, key);
        let reach = first.robot_reach() + config.robot.body.radius;
        let cell = reach.max(2.0 * config.robot.body.radius) * (1.0 + 1e-9);
        let (low, high) = config.arena.bounds().unwrap_or_else(|| {
            let (mut low, mut high) =
                (Vec2::new(f64::MAX, f64::MAX), Vec2::new(f64::MIN, f64::MIN));
            for p in starts {
                low = Vec2::new(low.x.min(p.x), low.y.min(p.y));
                high = Vec2::new(high.x.max(p.x), high.y.max(p.y));
            }
            (low, high)
        });
        let n = starts.len();
        // Each robot built afresh: a clone's edge buffer has only the capacity of its length
        // then, and would grow (allocate) in a later step.
        let mut robots = Vec::with_capacity(n);
        robots.push(first);
        robots.extend((1..n).map(|i| World::new(config, &key.for_robot(i as u64))));
        let mut swarm = Self {
            robots,
            discs: vec![Disc::default(); n],
            before: vec![Pose::default(); n],
            halted: vec![false; n],
            touching: vec![false; n],
            joining: vec![false; n],
            grid: NeighbourGrid::new(low, high, cell, n),
            nearby: Vec::with_capacity(n),
            others: Vec::with_capacity(n),
            stop_on_collision: config.stop_on_collision,
            steps: 0,
        };
        swarm.reset(starts, key);
        swarm
    }

    /// Puts every robot at rest at its start pose and restarts its noise streams (robot i's
    /// from `key.for_robot(i)`). Allocates nothing.
    ///
    /// # Panics
    /// If `starts` does not hold one pose per robot.
    pub fn reset(&mut self, starts: &[Pose], key: &RngKey) {
        assert_eq!(starts.len(), self.robots.len(), "one start pose per robot");
        for (i, (world, &start)) in self.robots.iter_mut().zip(starts).enumerate() {
            world.reset(start, &key.for_robot(i as u64));
        }
        self.halted.fill(false);
        self.steps = 0;
        self.refresh_discs();
        self.grid.rebuild(&self.discs);
        // Bodies that touch at the start have collided, as a lone robot starting at a wall has.
        self.find_contacts();
        for (world, &touching) in self.robots.iter_mut().zip(&self.touching) {
            if touching {
                world.mark_collided();
            }
        }
    }

    /// Advances every robot by one time step (see the module's documentation); `brains[i]`
    /// drives robot i.
    ///
    /// # Panics
    /// If `brains` does not hold one brain per robot.
    pub fn step<B: Brain>(&mut self, brains: &mut [B]) -> SwarmOutcome {
        assert_eq!(brains.len(), self.robots.len(), "one brain per robot");
        for (i, brain) in brains.iter_mut().enumerate() {
            if self.halted[i] {
                continue;
            }
            self.collect_others(i);
            self.before[i] = self.robots[i].sense_and_move(brain, &self.others);
        }
        self.steps += 1;
        self.refresh_discs();
        self.grid.rebuild(&self.discs);
        let robot_contacts = self.find_contacts();
        let mut collided = 0;
        let mut wall_contacts = 0;
        for i in 0..self.robots.len() {
            if self.halted[i] {
                continue;
            }
            // Only the survey of the edges has set it so far.
            wall_contacts += usize::from(self.robots[i].collided());
            if self.touching[i] {
                self.robots[i].mark_collided();
            }
            self.touching[i] = self.robots[i].collided();
            collided += usize::from(self.touching[i]);
        }
        if self.stop_on_collision {
            for (halted, &touching) in self.halted.iter_mut().zip(&self.touching) {
                *halted |= touching;
            }
        } else if collided > 0 {
            collided += self.send_back();
        }
        SwarmOutcome {
            collided,
            robot_contacts,
            wall_contacts,
            terminated: self.stop_on_collision && self.halted.iter().all(|&h| h),
        }
    }

    /// Lists in `others` the robots (other than `i`) whose rims lie within robot `i`'s sensors'
    /// reach, in robot order.
    fn collect_others(&mut self, i: usize) {
        self.others.clear();
        let reach = self.robots[i].robot_reach();
        if reach <= 0.0 || self.robots.len() == 1 {
            return;
        }
        let me = self.discs[i].centre;
        self.nearby.clear();
        for run in self.grid.around_runs(me) {
            for &j in run {
                let d = self.discs[j as usize];
                let within = reach + d.radius;
                if j as usize != i && (d.centre - me).norm_sq() <= within * within {
                    self.nearby.push((j, d));
                }
            }
        }
        // Most robots see no other, or one: nothing to sort then.
        if self.nearby.len() > 1 {
            self.nearby.sort_unstable_by_key(|&(j, _)| j);
        }
        self.others.extend(self.nearby.iter().map(|&(_, d)| d));
    }

    fn refresh_discs(&mut self) {
        for (d, w) in self.discs.iter_mut().zip(&self.robots) {
            *d = w.body_disc();
        }
    }

    /// Sets `touching` for every robot whose body overlaps another's; returns the pairs.
    fn find_contacts(&mut self) -> usize {
        self.touching.fill(false);
        let mut pairs = 0;
        for i in 0..self.discs.len() {
            let a = self.discs[i];
            for run in self.grid.around_runs(a.centre) {
                for &j in run {
                    let j = j as usize;
                    if j > i && a.overlaps(&self.discs[j]) {
                        self.touching[i] = true;
                        self.touching[j] = true;
                        pairs += 1;
                    }
                }
            }
        }
        pairs
    }

    /// Without `stop_on_collision`: sends every robot in `touching` back to its pose before the
    /// step, then every robot that touches one sent back, until none does. Returns how many
    /// robots were sent back that had not collided themselves.
    fn send_back(&mut self) -> usize {
        let sent = &mut self.joining;
        let mut pushed = 0;
        loop {
            for (i, was_sent) in sent.iter_mut().enumerate() {
                if self.touching[i] && !*was_sent {
                    *was_sent = true;
                    self.robots[i].stop_at(self.before[i]);
                    self.discs[i] = self.robots[i].body_disc();
                }
            }
            self.grid.rebuild(&self.discs);
            // Every robot not yet touching that meets one sent back joins them. Only robots sent
            // back in earlier passes count, so the order of this pass does not; and the few sent
            // back look for the robots they meet (the grid's 3 x 3 cells are symmetric), rather
            // than every robot looking for one sent back.
            let mut added = 0;
            for (j, _) in sent.iter().enumerate().filter(|&(_, &was_sent)| was_sent) {
                let b = self.discs[j];
                for run in self.grid.around_runs(b.centre) {
                    for &i in run {
                        let i = i as usize;
                        if i != j && !self.touching[i] && self.discs[i].overlaps(&b) {
                            self.touching[i] = true;
                            self.robots[i].mark_collided();
                            added += 1;
                        }
                    }
                }
            }
            if added == 0 {
                break;
            }
            pushed += added;
        }
        sent.fill(false);
        pushed
    }

    /// The robots, in team order.
    pub fn robots(&self) -> &[World] {
        &self.robots
    }

    /// How many robots the team has.
    pub fn len(&self) -> usize {
        self.robots.len()
    }

    /// Whether the team has no robots (never: a team has at least one).
    pub fn is_empty(&self) -> bool {
        self.robots.is_empty()
    }

    /// Whether robot `i` has halted (a collision with `stop_on_collision`).
    pub fn halted(&self, i: usize) -> bool {
        self.halted[i]
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }
}
