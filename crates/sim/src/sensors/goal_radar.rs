//! A goal radar: four pie-slice sensors, each a quarter of the plane around the robot, of which
//! the one holding a goal point reads 1 and the others 0, as in the maze robot of Lehman and
//! Stanley (2011), whose "radar" tells it roughly where the maze's exit lies.
//!
//! The slices are relative to the heading, in the order front, left, back, right (anticlockwise,
//! as the range-and-bearing sensor's sectors): slice k (1-based) holds the bearings from
//! (2k - 3) pi / 4, included, to (2k - 1) pi / 4, excluded, so that a goal exactly on a border
//! between two slices lights the one anticlockwise of the border (the front slice holds -45
//! degrees, the left one +45 degrees, the back one +135 degrees and the right one -135
//! degrees). A goal at the robot's very centre lights the front slice. The slice is found by
//! comparing the goal's body-frame coordinates (no trigonometry), so a border is exact.
//!
//! The goal is a point declared on the sensor (`[robot.goal_radar] goal = [x, y]`): walls do not
//! hide it (the radar of the paper senses through walls), and beyond the optional `range` no
//! slice fires. The paper's radar has no noise, and neither has this one (it declares no noise
//! source; a noisy radar would add one, see [`crate::sensors`]).
//!
//! Lehman and Stanley's maze image has y growing downwards, so their slices, listed front,
//! 45-135 degrees, back, 225-315 degrees, are front, right, back, left once the maze is flipped
//! so that y grows upwards; here they are always front, left, back, right in ares's frame.

use super::kind::{SensorKind, Surroundings, Tables};
use super::schedule::SensorTiming;
use crate::geometry::Vec2;
use crate::noise_source::Noise;
use crate::noise_streams::NoiseDraws;
use crate::robot::RobotConfig;
use crate::scenario::polygon::check_coordinate;
use crate::scenario::values::{Check, positive};
use serde::{Deserialize, Serialize};

/// The number of slices (and brain inputs) of a goal radar.
pub const SLICES: usize = 4;

/// A goal radar as declared in a scenario file (`[robot.goal_radar]`; not fitted unless
/// declared).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalRadarConfig {
    /// The goal point [x, y] (m). Required.
    pub goal: [f64; 2],
    /// The farthest the goal can be from the robot's centre and still light a slice (m, > 0).
    /// Default none: no limit, as in the paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// Update period and hardware read time.
    #[serde(default)]
    pub timing: SensorTiming,
}

impl GoalRadarConfig {
    /// A radar on the goal `[x, y]` (m), without range limit.
    pub fn new(goal: [f64; 2]) -> Self {
        Self {
            goal,
            range: None,
            timing: SensorTiming::default(),
        }
    }

    /// The goal point.
    pub fn goal(&self) -> Vec2 {
        Vec2::new(self.goal[0], self.goal[1])
    }

    /// The slice (0-based: front, left, back, right) that lights for a goal at `ahead` metres
    /// in front of the centre and `left` metres to its left (see the module's border rule).
    #[inline]
    pub fn slice(ahead: f64, left: f64) -> usize {
        // Each slice is the front one rotated by a quarter turn: front holds the points with
        // ahead > left and ahead >= -left.
        if ahead > left && ahead >= -left {
            0
        } else if left >= ahead && left > -ahead {
            1
        } else if -ahead >= left && -ahead > -left {
            2
        } else if -left > ahead && -left >= -ahead {
            3
        } else {
            0 // the goal at the centre (or a NaN pose)
        }
    }

    /// Writes the four readings for a robot at `centre` heading (`cos_h`, `sin_h`): 1 in the
    /// goal's slice (when the goal is within range), 0 elsewhere.
    #[inline]
    pub fn read_at(&self, centre: Vec2, cos_h: f64, sin_h: f64, out: &mut [f64]) {
        out.fill(0.0);
        let offset = self.goal() - centre;
        if let Some(range) = self.range
            && offset.norm_sq() > range * range
        {
            return;
        }
        // The offset in the body frame: x ahead, y to the left.
        let ahead = offset.x * cos_h + offset.y * sin_h;
        let left = offset.y * cos_h - offset.x * sin_h;
        out[Self::slice(ahead, left)] = 1.0;
    }

    /// Checks its values; `key` is its key path in the scenario file (its timing is checked
    /// with the others', against dt).
    pub(crate) fn check(&self, key: &str) -> Check {
        check_coordinate(&format!("{key}.goal[0]"), self.goal[0])?;
        check_coordinate(&format!("{key}.goal[1]"), self.goal[1])?;
        match self.range {
            Some(r) => positive(&format!("{key}.range"), r),
            None => Ok(()),
        }
    }
}

impl SensorKind for GoalRadarConfig {
    /// Noise-free, as the paper's.
    const NOISE: Option<&'static Noise> = None;

    fn fitted(robot: &RobotConfig) -> impl Iterator<Item = Self> {
        robot.goal_radar.into_iter()
    }

    fn timing(&self) -> &SensorTiming {
        &self.timing
    }

    /// One input per slice.
    fn inputs(&self) -> usize {
        SLICES
    }

    fn input_names(&self, _nth: usize, names: &mut Vec<String>) {
        names.extend((1..=SLICES).map(|i| format!("radar{i}")));
    }

    /// It sees neither edges nor robots: the goal is all it senses.
    fn robot_reach(&self, _body_radius: f64) -> f64 {
        0.0
    }

    #[inline]
    fn read(&self, at: &Surroundings<'_>, _noise: &mut NoiseDraws<'_>, out: &mut [f64]) {
        self.read_at(at.centre, at.cos_h, at.sin_h, out);
    }
}

impl Tables for GoalRadarConfig {
    const EVENT: &'static str = "goal radar";

    fn check_table(&self, key: &str) -> Check {
        self.check(key)
    }

    fn timing(&mut self) -> &mut SensorTiming {
        &mut self.timing
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

    /// The slice atan2 gives, for bearings off the borders.
    fn by_angle(ahead: f64, left: f64) -> usize {
        let bearing = crate::math::atan2(left, ahead);
        ((bearing / FRAC_PI_2 + 0.5).floor() as i64).rem_euclid(4) as usize
    }

    #[test]
    fn borders_go_to_the_slice_anticlockwise_of_them() {
        // Exactly on the diagonals (ahead and left equal in size).
        assert_eq!(GoalRadarConfig::slice(1.0, -1.0), 0, "-45 degrees: front");
        assert_eq!(GoalRadarConfig::slice(1.0, 1.0), 1, "+45 degrees: left");
        assert_eq!(GoalRadarConfig::slice(-1.0, 1.0), 2, "+135 degrees: back");
        assert_eq!(GoalRadarConfig::slice(-1.0, -1.0), 3, "-135 degrees: right");
        assert_eq!(GoalRadarConfig::slice(0.0, 0.0), 0, "at the centre: front");
        // The axes are slice centres.
        assert_eq!(GoalRadarConfig::slice(2.0, 0.0), 0);
        assert_eq!(GoalRadarConfig::slice(0.0, 2.0), 1);
        assert_eq!(GoalRadarConfig::slice(-2.0, 0.0), 2);
        assert_eq!(GoalRadarConfig::slice(0.0, -2.0), 3);
    }

    #[test]
    fn off_the_borders_the_slice_is_the_bearings_quarter() {
        for i in 0..720 {
            // Avoid the borders, every 90 degrees from 45.
            let bearing = -PI + (f64::from(i) + 0.37) * TAU / 720.0;
            let (left, ahead) = crate::math::sin_cos(bearing);
            assert_eq!(
                GoalRadarConfig::slice(3.0 * ahead, 3.0 * left),
                by_angle(ahead, left),
                "bearing {bearing}"
            );
        }
    }

    #[test]
    fn readings_follow_the_heading_and_the_range() {
        let mut radar = GoalRadarConfig::new([1.0, 2.0]);
        let mut out = [f64::NAN; 4];
        // From the origin the goal is at 63 degrees: left while heading +x, front while
        // heading +y, right while heading pi, back while heading -y.
        for (heading, lit) in [(0.0, 1), (FRAC_PI_2, 0), (PI, 3), (-FRAC_PI_2, 2)] {
            let (s, c) = f64::sin_cos(heading);
            radar.read_at(Vec2::new(0.0, 0.0), c, s, &mut out);
            let mut want = [0.0; 4];
            want[lit] = 1.0;
            assert_eq!(out, want, "heading {heading}");
        }
        // Out of range, no slice fires; at the range, it still does.
        radar.range = Some(5f64.sqrt() - 1e-9);
        radar.read_at(Vec2::new(0.0, 0.0), 1.0, 0.0, &mut out);
        assert_eq!(out, [0.0; 4]);
        radar.range = Some(1.0);
        radar.read_at(Vec2::new(1.0, 1.0), 1.0, 0.0, &mut out);
        assert_eq!(out, [0.0, 1.0, 0.0, 0.0]);
        // Rotated 45 degrees, a goal straight ahead of the robot's diagonal is in front.
        radar.range = None;
        let (s, c) = FRAC_PI_4.sin_cos();
        radar.read_at(Vec2::new(0.0, 1.0), c, s, &mut out);
        assert_eq!(out, [1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn its_inputs_and_reach() {
        let radar = GoalRadarConfig::new([0.0, 0.0]);
        let mut names = Vec::new();
        radar.input_names(0, &mut names);
        assert_eq!(names, ["radar1", "radar2", "radar3", "radar4"]);
        assert_eq!(radar.inputs(), 4);
        assert_eq!((radar.reach(0.2), radar.robot_reach(0.2)), (0.0, 0.0));
        assert!(radar.check("robot.goal_radar").is_ok());
        let far = GoalRadarConfig {
            range: Some(0.0),
            ..radar
        };
        assert_eq!(
            far.check("robot.goal_radar").unwrap_err().key,
            "robot.goal_radar.range"
        );
        let nowhere = GoalRadarConfig::new([f64::NAN, 0.0]);
        assert_eq!(
            nowhere.check("robot.goal_radar").unwrap_err().key,
            "robot.goal_radar.goal[0]"
        );
    }
}
