//! The world: one robot in one arena, advanced one time step at a time in ARSim's order.

use crate::angle::wrap_once;
use crate::arena::Arena;
use crate::body::Body;
use crate::brain::Brain;
use crate::edge_grid::EdgeGrid;
use crate::geometry::{Disc, Edge, Pose, Vec2};
use crate::motor::DcMotor;
use crate::noise_source::NoiseSource;
use crate::noise_streams::NoiseStreams;
use crate::profile::PhysicsProfile;
use crate::rng::RngKey;
use crate::robot::RobotConfig;
use crate::sensors::schedule::whole_steps;
use crate::sensors::{IrBank, Odometer, Sensor, SensorTiming, Surroundings, UpdateSchedule};
use crate::sight::{BodyEdge, Sights};
use std::sync::Arc;

mod external;

/// Everything a world is built from (already checked, see [`crate::scenario`]). Built outside
/// this crate only by [`crate::ScenarioConfig::check_world`] or [`WorldConfig::new`], which
/// check it.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub struct WorldConfig {
    /// Time step (s).
    pub dt: f64,
    /// Physics profile.
    pub physics: PhysicsProfile,
    /// Whether a collision ends the run. If not, the robot stops at the wall: its position is
    /// kept from before the colliding step and its speed V set to 0 (it may still turn).
    pub stop_on_collision: bool,
    /// The arena.
    pub arena: Arena,
    /// The robot, with its start pose.
    pub robot: RobotConfig,
}

/// The true state of the robot's body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RobotState {
    /// Position and heading.
    pub pose: Pose,
    /// Forward speed V (m/s).
    pub v: f64,
    /// Turn rate phi-dot (rad/s).
    pub phidot: f64,
    /// Velocity components V cos(phi), V sin(phi) (m/s).
    pub velocity: Vec2,
    /// Wheel-axis speeds (left, right) fed back to the motors in the next step (rad/s).
    pub wheel_speeds: [f64; 2],
    /// cos and sin of the heading, kept from the move for the next step's sensors.
    cos_h: f64,
    sin_h: f64,
}

/// A fitted sensor together with when it updates and where its inputs go.
#[derive(Clone, Debug, PartialEq)]
struct Timed {
    sensor: Sensor,
    schedule: UpdateSchedule,
    /// How many consecutive slots of the readings it fills ([`Sensor::inputs`], kept so the step need not ask).
    inputs: usize,
    /// Its bit in [`Sights`] (0 if it sees every edge within reach).
    sight_bit: u64,
}

/// What one step did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepOutcome {
    /// Whether the body touched an edge after the move.
    pub collided: bool,
    /// Whether the run should end here (a collision with `stop_on_collision`).
    pub terminated: bool,
}

/// One robot in one arena. Build it once, then [`World::reset`] and [`World::step`] as often as
/// needed: neither allocates.
#[derive(Clone, Debug)]
pub struct World {
    dt: f64,
    profile: PhysicsProfile,
    stop_on_collision: bool,
    arena: Arena,
    robot: RobotConfig,
    body: Body,
    coeff_a: f64,
    coeff_b: f64,
    motor: DcMotor,
    /// Every fitted sensor but the odometer, in brain-input order.
    sensors: Vec<Timed>,
    /// The leading IR sensors read in one pass (see [`IrBank`]), if they qualify; the step
    /// then reads `sensors` from the first after them.
    ir_bank: Option<IrBank>,
    odometer: Odometer,
    odometer_schedule: UpdateSchedule,
    odometer_reading: Pose,
    state: RobotState,
    /// Brain inputs in [`RobotConfig::input_names`] order; held between sensor updates.
    readings: Vec<f64>,
    /// The arena's edges around any point, for this robot's reach plus the skin.
    grid: Arc<EdgeGrid>,
    /// The edges within the reach plus the skin of where the survey last listed them (`listed`):
    /// a superset of those within reach now, copied out contiguously for the ray loops.
    near: Reserved<Edge>,
    /// For each `near` edge, the bits of the sensors that may see it.
    near_sight: Reserved<u64>,
    /// The bits of the sensors with an edge in sight.
    in_sight: u64,
    /// The sensors' sight discs, each widened by the skin.
    sights: Sights,
    /// How far the lists may drift before they are made anew (m): see [`World::survey`].
    skin: f64,
    /// The farthest sight disc's centre from the body's centre (m): how far a turn swings it.
    sight_arm: f64,
    /// The pose at which `near` and `near_sight` were made (NaN: make them at the next survey).
    listed: Pose,
    /// The square of how far the centre may move from `listed` before an edge can touch the
    /// body (0: test the edges at every step).
    touch_clear_sq: f64,
    /// The square of how far from the centre an edge is listed: the reach plus the skin (and
    /// its slack).
    list_sq: f64,
    reach_sq: f64,
    /// How far from the centre another robot's rim can matter to a sensor (m).
    robot_reach: f64,
    streams: NoiseStreams,
    /// The draws that every step takes from a source, made ahead while the move waits on the
    /// heading's `sincos` (see [`World::advance`]).
    draws_per_step: Vec<(NoiseSource, usize)>,
    steps: u64,
    collided: bool,
    signals: [f64; 2],
    torques: [f64; 2],
}

/// A list the survey refills at every step, made at the largest length it can take: its clone
/// keeps that capacity (a `Vec`'s clone has only its length), so that a cloned world, such as
/// the lanes of a [`crate::WorldBatch`], allocates nothing in its steps either.
#[derive(Debug)]
struct Reserved<T>(Vec<T>);

impl<T: Clone> Clone for Reserved<T> {
    fn clone(&self) -> Self {
        let mut list = Vec::with_capacity(self.0.capacity());
        list.extend_from_slice(&self.0);
        Self(list)
    }
}

impl<T> std::ops::Deref for Reserved<T> {
    type Target = Vec<T>;
    fn deref(&self) -> &Vec<T> {
        &self.0
    }
}

impl<T> std::ops::DerefMut for Reserved<T> {
    fn deref_mut(&mut self) -> &mut Vec<T> {
        &mut self.0
    }
}

/// The bank of the IR sensors that lead `sensors`, each updating every step with its own
/// sight bit (the i-th 1 << i), if there are enough of them.
fn ir_bank(sensors: &[Timed]) -> Option<IrBank> {
    let leading = sensors
        .iter()
        .enumerate()
        .map_while(|(i, t)| match &t.sensor {
            Sensor::Ir(ir) if t.schedule.period_steps == 1 && t.sight_bit == 1 << i => {
                Some(ir.clone())
            }
            _ => None,
        })
        .collect();
    IrBank::new(leading)
}

fn schedule(timing: &SensorTiming, dt: f64) -> UpdateSchedule {
    let period_steps = timing
        .period
        .and_then(|p| whole_steps(p, dt))
        .unwrap_or(1)
        .max(1);
    let phase_steps = whole_steps(timing.phase, dt).unwrap_or(0) % period_steps;
    UpdateSchedule {
        period_steps,
        phase_steps,
    }
}

/// The survey's skin as a share of the reach: the edges are listed out to the reach plus the
/// skin, and the sight discs widened by it, so that the lists hold until the robot has moved
/// (or a disc swung) that far.
const SKIN_PER_REACH: f64 = 0.06;

/// The share of the skin by which the lists, the widened discs and the collision clearance
/// err on the safe side, so that rounding in the tests of the skin never matters.
const SKIN_SLACK: f64 = 0.01;

/// How far from the centre the survey lists edges, for a robot of `reach`: the reach plus the
/// skin and its slack (the grid is built for the same distance).
fn list_reach(reach: f64) -> f64 {
    reach * (1.0 + SKIN_PER_REACH * (1.0 + SKIN_SLACK))
}

/// The fitted sensors, each prepared for `arena` (so that no step allocates), with its
/// schedule at time step `dt` and its sight widened by `widening` (m); also the input slots
/// they fill, their sights, and the farthest sight centre from the body's (m).
fn fit_sensors(
    fitted: Vec<Sensor>,
    arena: &Arena,
    dt: f64,
    widening: f64,
) -> (Vec<Timed>, usize, Sights, f64) {
    let mut slots = 0;
    let mut sights = Sights::default();
    let mut sight_arm: f64 = 0.0;
    let sensors: Vec<Timed> = fitted
        .into_iter()
        .map(|sensor| {
            sensor.prepare(arena); // so that no step allocates
            let inputs = sensor.inputs();
            slots += inputs;
            let sight = sensor.sight().map(|d| {
                sight_arm = sight_arm.max(d.centre.norm_sq().sqrt());
                Disc {
                    radius: d.radius + widening,
                    ..d
                }
            });
            Timed {
                schedule: schedule(sensor.timing(), dt),
                sight_bit: sights.add(sight),
                sensor,
                inputs,
            }
        })
        .collect();
    (sensors, slots, sights, sight_arm)
}

/// The noise draws of one step from each source that draws any.
fn draws_per_step(ir_bank: Option<&IrBank>, robot: &RobotConfig) -> Vec<(NoiseSource, usize)> {
    [
        (NoiseSource::IR, ir_bank.map_or(0, IrBank::draws)),
        (
            NoiseSource::MOTOR,
            2 * usize::from(robot.motors.torque_noise > 0.0),
        ),
        (
            NoiseSource::ODOMETER,
            2 * usize::from(robot.odometer.noise > 0.0),
        ),
    ]
    .into_iter()
    .filter(|&(_, n)| n > 0)
    .collect()
}

/// How far from the robot's centre an edge can matter: to the body or to any sensor.
fn reach(sensors: &[Sensor], radius: f64) -> f64 {
    sensors
        .iter()
        .map(|s| s.reach(radius))
        .fold(radius, f64::max)
}

/// How far from the robot's centre another robot's rim can matter to any sensor.
fn robot_reach(sensors: &[Sensor], radius: f64) -> f64 {
    sensors
        .iter()
        .map(|s| s.robot_reach(radius))
        .fold(0.0, f64::max)
}

/// A pose no survey has listed the edges at.
fn unlisted() -> Pose {
    Pose {
        x: f64::NAN,
        y: f64::NAN,
        heading: f64::NAN,
    }
}

impl World {
    /// Builds the world at its start pose with noise streams from `key`.
    pub fn new(config: &WorldConfig, key: &RngKey) -> Self {
        let sensors = Sensor::fitted(&config.robot);
        let reach = reach(&sensors, config.robot.body.radius);
        let grid = config.arena.near_grid(list_reach(reach));
        Self::build(config, key, grid, sensors)
    }

    /// [`World::new`] with the edges looked up in `grid`, which must list, around any point,
    /// every edge within the robot's reach of it, plus the survey's skin (as
    /// [`Arena::near_grid`] of that distance does).
    pub fn with_grid(config: &WorldConfig, key: &RngKey, grid: Arc<EdgeGrid>) -> Self {
        Self::build(config, key, grid, Sensor::fitted(&config.robot))
    }

    fn build(config: &WorldConfig, key: &RngKey, grid: Arc<EdgeGrid>, fitted: Vec<Sensor>) -> Self {
        let robot = config.robot.clone();
        let dt = config.dt;
        let reach = reach(&fitted, robot.body.radius);
        let robot_reach = robot_reach(&fitted, robot.body.radius);
        let skin = SKIN_PER_REACH * reach;
        let widening = skin * (1.0 + SKIN_SLACK);
        let (sensors, slots, sights, sight_arm) = fit_sensors(fitted, &config.arena, dt, widening);
        let ir_bank = ir_bank(&sensors);
        let draws_per_step = draws_per_step(ir_bank.as_ref(), &robot);
        let inputs = slots + if robot.odometer.brain_input { 3 } else { 0 };
        debug_assert_eq!(inputs, robot.input_names().len());
        let start = Pose {
            x: robot.x,
            y: robot.y,
            heading: robot.heading,
        };
        let mut world = Self {
            dt,
            profile: config.physics,
            stop_on_collision: config.stop_on_collision,
            arena: config.arena.clone(),
            body: robot.body,
            coeff_a: robot.body.a(),
            coeff_b: robot.body.b(),
            motor: robot.motors,
            sensors,
            ir_bank,
            odometer: Odometer::new(robot.odometer, start),
            odometer_schedule: schedule(&robot.odometer.timing, dt),
            odometer_reading: start,
            readings: vec![0.0; inputs],
            near: Reserved(Vec::with_capacity(grid.longest_list())),
            near_sight: Reserved(Vec::with_capacity(grid.longest_list())),
            in_sight: 0,
            sights,
            skin,
            sight_arm,
            listed: unlisted(),
            touch_clear_sq: 0.0,
            list_sq: list_reach(reach).powi(2),
            grid,
            reach_sq: reach * reach,
            robot_reach,
            robot,
            state: RobotState::default(),
            streams: NoiseStreams::new(key),
            draws_per_step,
            steps: 0,
            collided: false,
            signals: [0.0; 2],
            torques: [0.0; 2],
        };
        world.reset(start, key);
        world
    }

    /// The same world reading its IR sensors one by one, as any other sensor (for the bank's
    /// tests).
    #[cfg(test)]
    pub(crate) fn without_ir_bank(mut self) -> Self {
        self.ir_bank = None;
        self
    }

    /// Whether it reads its leading IR sensors in one pass.
    #[cfg(test)]
    pub(crate) fn has_ir_bank(&self) -> bool {
        self.ir_bank.is_some()
    }

    /// Puts the robot at rest at `start`, clears every reading and restarts the noise streams
    /// from `key`. Allocates nothing.
    pub fn reset(&mut self, start: Pose, key: &RngKey) {
        let (sin_h, cos_h) = crate::math::sin_cos(start.heading);
        self.state = RobotState {
            pose: start,
            cos_h,
            sin_h,
            ..RobotState::default()
        };
        self.odometer.reset(start);
        self.odometer_reading = start;
        self.readings.fill(0.0);
        self.streams = NoiseStreams::new(key);
        self.steps = 0;
        self.signals = [0.0; 2];
        self.torques = [0.0; 2];
        self.listed = unlisted();
        self.collided = self.survey();
    }

    /// Advances the world by one time step, in ARSim's order: read the sensors, run the brain,
    /// compute the motor torques, move the robot, check for collisions.
    pub fn step<B: Brain + ?Sized>(&mut self, brain: &mut B) -> StepOutcome {
        let before = self.sense_and_move(brain, &[]);
        self.settle(before)
    }

    /// The step up to the collision check with the edges: read the sensors (which also see
    /// `robots`, the other robots' bodies within [`World::robot_reach`]), run the brain,
    /// move, and survey the edges at the new pose. Returns the pose before the move.
    #[inline]
    pub(crate) fn sense_and_move<B: Brain + ?Sized>(
        &mut self,
        brain: &mut B,
        robots: &[Disc],
    ) -> Pose {
        self.read_sensors(robots);
        self.think(brain);
        self.move_and_survey()
    }

    /// The brain's stage of a step: the readings in, the motor signals out (non-finite ones
    /// replaced by 0). A [`crate::WorldBatch`] runs it for all its worlds between their
    /// sensors and their moves.
    #[inline]
    pub(crate) fn think<B: Brain + ?Sized>(&mut self, brain: &mut B) {
        let signals = brain.step(&self.readings, self.dt);
        self.signals = signals.map(|s| if s.is_finite() { s } else { 0.0 });
    }

    /// The last stage of a step: torques, the move, and the survey of the edges at the new
    /// pose (a collision is noted, not yet acted on). Returns the pose before the move.
    #[inline]
    pub(crate) fn move_and_survey(&mut self) -> Pose {
        self.torques = self.motor_torques();
        let before = self.state.pose;
        self.advance();
        self.steps += 1;
        self.collided = self.survey();
        before
    }

    /// After [`World::move_and_survey`]: without `stop_on_collision` a colliding robot stays
    /// where it was (`before`); returns what the step did. The end of [`World::step`].
    #[inline]
    pub(crate) fn settle(&mut self, before: Pose) -> StepOutcome {
        if self.collided && !self.stop_on_collision {
            self.stop_at(before);
        }
        StepOutcome {
            collided: self.collided,
            terminated: self.collided && self.stop_on_collision,
        }
    }

    /// Marks the current pose as colliding (a team's robot touching another robot).
    pub(crate) fn mark_collided(&mut self) {
        self.collided = true;
    }

    /// Step 1 of the flow: every sensor that is due takes a reading at the current pose, and
    /// the odometer integrates the step's wheel displacements. The leading IR sensors are read
    /// in one pass when they qualify (see [`IrBank`]), with the readings and noise draws of
    /// reading them one by one.
    pub(crate) fn read_sensors(&mut self, robots: &[Disc]) {
        let k = self.steps;
        let st = self.state;
        let mut at = Surroundings {
            centre: Vec2::new(st.pose.x, st.pose.y),
            cos_h: st.cos_h,
            sin_h: st.sin_h,
            heading: st.pose.heading,
            body_radius: self.body.radius,
            near: &self.near,
            near_sight: &self.near_sight,
            in_sight: self.in_sight,
            sight_bit: 0,
            arena: &self.arena,
            robots,
        };
        // The sensors' slots are consecutive: split them off in turn (one bounds check each).
        let mut rest = &mut self.readings[..];
        let mut sensors = &self.sensors[..];
        if let Some(bank) = &self.ir_bank {
            let (out, tail) = std::mem::take(&mut rest).split_at_mut(bank.len());
            rest = tail;
            sensors = &sensors[bank.len()..];
            bank.read(&at, &mut self.streams.draws(Some(NoiseSource::IR)), out);
        }
        for t in sensors {
            let (out, tail) = std::mem::take(&mut rest).split_at_mut(t.inputs);
            rest = tail;
            if t.schedule.is_due(k) {
                at.sight_bit = t.sight_bit;
                t.sensor.read(&at, &mut self.streams, out);
            }
        }

        let noise = if self.odometer.config().noise > 0.0 {
            let left = self.streams.normal(NoiseSource::ODOMETER);
            [left, self.streams.normal(NoiseSource::ODOMETER)]
        } else {
            [0.0; 2]
        };
        self.odometer
            .integrate(st.v, st.phidot, self.body.radius, self.dt, noise);
        if self.odometer_schedule.is_due(k) {
            self.odometer_reading = self.odometer.estimate();
        }
        if self.robot.odometer.brain_input {
            let o = self.odometer_reading;
            let n = self.readings.len();
            self.readings[n - 3..].copy_from_slice(&[o.x, o.y, o.heading]);
        }
    }

    /// Steps 4 and 5: signals to volts, volts to clamped wheel torques (eqs. 1.9 to 1.11).
    fn motor_torques(&mut self) -> [f64; 2] {
        let m = self.motor;
        let mut torques = [0.0; 2];
        for ((tau, &signal), &omega) in torques
            .iter_mut()
            .zip(&self.signals)
            .zip(&self.state.wheel_speeds)
        {
            let mut t = m.wheel_torque(signal * m.max_voltage, omega);
            if m.torque_noise > 0.0 {
                t += m.torque_noise * self.streams.normal(NoiseSource::MOTOR);
            }
            *tau = m.clamp(t);
        }
        torques
    }

    /// Euler integration of eqs. 1.40 and 1.41, then eqs. 1.55 to 1.61, in ARSim's order.
    fn advance(&mut self) {
        let st = &mut self.state;
        let (dt, b) = (self.dt, &self.body);
        let [tau_l, tau_r] = self.torques;
        let v_dot = (-b.alpha * st.v + self.coeff_a * (tau_l + tau_r)) / b.mass;
        let phi_ddot = (-b.beta * st.phidot + self.coeff_b * (-tau_l + tau_r)) / b.inertia;
        st.v += v_dot * dt;
        st.phidot += phi_ddot * dt;
        let heading = wrap_once(st.pose.heading + st.phidot * dt);
        let (sin_h, cos_h) = crate::math::sin_cos(heading);
        // Everything after waits on the sine and cosine: make the next step's draws meanwhile
        // (a step is far longer than what the core holds in flight, so they cost time anywhere
        // else). They are the same draws as made one by one.
        for &(source, n) in &self.draws_per_step {
            self.streams.make_ahead(source, n);
        }
        st.velocity = Vec2::new(st.v * cos_h, st.v * sin_h);
        st.pose = Pose {
            x: st.pose.x + st.velocity.x * dt,
            y: st.pose.y + st.velocity.y * dt,
            heading,
        };
        st.cos_h = cos_h;
        st.sin_h = sin_h;
        self.update_wheel_speeds();
    }

    /// The wheel-axis speeds for the next step's torques, by the profile's kinematics.
    fn update_wheel_speeds(&mut self) {
        let st = &mut self.state;
        let k = self.profile.wheel_speed_factor();
        let (big_r, r) = (self.body.radius, self.body.wheel_radius);
        st.wheel_speeds = [
            (st.v - k * big_r * st.phidot) / r,
            (st.v + k * big_r * st.phidot) / r,
        ];
    }

    /// Without `stop_on_collision`: the robot stays where it was before the step, at rest.
    pub(crate) fn stop_at(&mut self, before: Pose) {
        let st = &mut self.state;
        st.pose.x = before.x;
        st.pose.y = before.y;
        st.v = 0.0;
        st.velocity = Vec2::default();
        self.update_wheel_speeds();
        self.survey();
    }

    /// Step 7: checks the body (circle) against the edges within reach, which the survey
    /// lists, with the bits of the sensors that may see each (see [`crate::sight`]). Returns
    /// whether an edge is closer than the radius.
    ///
    /// The lists hold for a while: they take the edges out to the reach plus a skin, and the
    /// marks use sight discs widened by it, so they stay supersets of what the step needs
    /// until the centre has moved, or a disc swung with a turn, as far as the skin. Only then
    /// are they made anew. Supersets change no reading: what they add lies beyond every
    /// sensor's range. Collisions are tested against the list only when the centre has come
    /// near enough to the nearest edge.
    fn survey(&mut self) -> bool {
        let st = &self.state;
        let centre = Vec2::new(st.pose.x, st.pose.y);
        let at = Vec2::new(self.listed.x, self.listed.y);
        let mut moved_sq = (centre - at).norm_sq();
        // Each sight disc's centre moves by at most the centre's move plus its arm times the
        // turn (NaN, as after a reset, fails the test).
        let left = self.skin - self.sight_arm * (st.pose.heading - self.listed.heading).abs();
        if !(left >= 0.0 && moved_sq <= left * left) {
            self.list_edges(centre);
            moved_sq = 0.0;
        }
        if moved_sq < self.touch_clear_sq {
            return false;
        }
        let r_sq = self.body.radius * self.body.radius;
        self.near.iter().any(|e| e.distance_sq(centre) < r_sq)
    }

    /// Lists the edges the grid gives around `centre` that lie within the reach plus the skin
    /// (in arena order), marks them with the sensors that may see each, and notes how far the centre may
    /// move before one can touch the body.
    fn list_edges(&mut self, centre: Vec2) {
        self.near.clear();
        let edges = self.arena.edges();
        let mut nearest_sq = f64::INFINITY;
        for &i in self.grid.near(centre) {
            let edge = edges[i as usize];
            let d_sq = edge.distance_sq(centre);
            if d_sq <= self.list_sq {
                self.near.push(edge);
                nearest_sq = nearest_sq.min(d_sq);
            }
        }
        // Edges beyond the list are farther than the skin from touching.
        let clear = (nearest_sq.sqrt() - self.body.radius).min(self.skin) - self.skin * SKIN_SLACK;
        self.touch_clear_sq = if clear > 0.0 { clear * clear } else { 0.0 };
        self.listed = self.state.pose;
        if !self.sights.is_empty() {
            self.mark_sights(centre);
        }
    }

    /// Marks each listed edge with the bits of the sensors that may see it.
    fn mark_sights(&mut self, centre: Vec2) {
        let (cos_h, sin_h) = (self.state.cos_h, self.state.sin_h);
        self.near_sight.clear();
        let mut in_sight = 0;
        for edge in self.near.iter() {
            let mask = self.sights.mask(&BodyEdge::new(edge, centre, cos_h, sin_h));
            self.near_sight.push(mask);
            in_sight |= mask;
        }
        self.in_sight = in_sight;
    }

    /// The true state of the robot.
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// The brain inputs as last read (held between sensor updates).
    pub fn readings(&self) -> &[f64] {
        &self.readings
    }

    /// The odometer's estimate as last read by the robot.
    pub fn odometer_reading(&self) -> Pose {
        self.odometer_reading
    }

    /// The motor signals of the last step (non-finite ones replaced by 0).
    pub fn signals(&self) -> [f64; 2] {
        self.signals
    }

    /// The wheel torques of the last step (N m).
    pub fn torques(&self) -> [f64; 2] {
        self.torques
    }

    /// Whether the body touched an edge at the current pose.
    pub fn collided(&self) -> bool {
        self.collided
    }

    /// The robot's body where it is now, as the other robots of a team meet it.
    pub fn body_disc(&self) -> Disc {
        Disc {
            centre: Vec2::new(self.state.pose.x, self.state.pose.y),
            radius: self.body.radius,
        }
    }

    /// How far from the centre another robot's rim can change a sensor's reading (m; 0 for a
    /// robot whose sensors see no robots).
    pub fn robot_reach(&self) -> f64 {
        self.robot_reach
    }

    /// How many edges lie within the sensors' reach of the robot at the current pose.
    pub fn edges_in_reach(&self) -> usize {
        let centre = Vec2::new(self.state.pose.x, self.state.pose.y);
        self.near
            .iter()
            .filter(|e| e.distance_sq(centre) <= self.reach_sq)
            .count()
    }

    /// Steps taken since the last reset.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// Simulated time since the last reset (s): steps times dt.
    pub fn time(&self) -> f64 {
        self.steps as f64 * self.dt
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The arena.
    pub fn arena(&self) -> &Arena {
        &self.arena
    }

    /// The robot's configuration.
    pub fn robot(&self) -> &RobotConfig {
        &self.robot
    }

    /// Names of the brain inputs, in order.
    pub fn input_names(&self) -> Vec<String> {
        self.robot.input_names()
    }

    /// The IR sensors' world-frame positions and ray directions at the current pose, for drawing.
    pub fn ir_rays(&self) -> Vec<(Vec2, Vec<Vec2>)> {
        let centre = Vec2::new(self.state.pose.x, self.state.pose.y);
        let (c, s) = (self.state.cos_h, self.state.sin_h);
        self.sensors
            .iter()
            .filter_map(|t| match &t.sensor {
                Sensor::Ir(ir) => {
                    Some((ir.position(centre, c, s), ir.ray_directions(c, s).collect()))
                }
                _ => None,
            })
            .collect()
    }
}
