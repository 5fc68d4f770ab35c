//! DC motors with gears: the steady-state motor equations 1.9 and 1.10 of the chapter and the
//! gear box of eq. 1.11, with ARSim's static friction, gear efficiency and torque clamp.

use crate::noise_source::Noise;
use serde::{Deserialize, Serialize};

/// The motors' noise source, `[noise] motor`: additive torque noise (N m).
pub const MOTOR_NOISE: Noise = Noise {
    key: "motor",
    about: "Motor torque noise (N m).",
    stream: 4,
    unit_level: 0.0,
    quiet_at_zero: false,
    fitted: |_| true,
    set: |robot, level| robot.motors.torque_noise = level,
    level: |robot| robot.motors.torque_noise,
};

/// Motor-shaft speeds below this (rad/s) count as "at rest" for static friction (ARSim's value).
const REST_SPEED: f64 = 1e-6;
/// Torques below this (N m) count as zero for static friction (ARSim's value).
const ZERO_TORQUE: f64 = 1e-6;

/// A DC motor and its gear box, driving one wheel. Defaults are ARSim's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DcMotor {
    /// Voltage for a motor signal of 1 (V); signals are scaled, not clipped. Default 12.
    pub max_voltage: f64,
    /// Torque constant c_t (N m / A). Default 0.0333.
    pub torque_constant: f64,
    /// Electrical (back-EMF) constant c_e (V s / rad). Default 0.0333.
    pub emf_constant: f64,
    /// Armature resistance R (ohm). Default 0.62.
    pub resistance: f64,
    /// Coulomb friction c_C (N m), also the static friction to overcome from rest. Default 0.008.
    pub coulomb_friction: f64,
    /// Viscous friction c_v (N m s / rad). Default 0.02.
    pub viscous_friction: f64,
    /// Gear ratio G (motor-shaft turns per wheel turn). Default 2.
    pub gear_ratio: f64,
    /// Gear efficiency in (0, 1]; the wheel torque is efficiency * G * tau. Default 1.
    pub gear_efficiency: f64,
    /// The wheel torque is clamped to [-max_wheel_torque, max_wheel_torque] (N m). Default 1.
    pub max_wheel_torque: f64,
    /// Standard deviation of additive normal noise on each wheel torque, before the clamp
    /// (N m). Default 0 (ARSim adds none).
    pub torque_noise: f64,
}

impl Default for DcMotor {
    fn default() -> Self {
        Self {
            max_voltage: 12.0,
            torque_constant: 0.0333,
            emf_constant: 0.0333,
            resistance: 0.62,
            coulomb_friction: 0.008,
            viscous_friction: 0.02,
            gear_ratio: 2.0,
            gear_efficiency: 1.0,
            max_wheel_torque: 1.0,
            torque_noise: 0.0,
        }
    }
}

impl DcMotor {
    /// The torque on the wheel (N m) for `voltage` (V) when the wheel axis turns at
    /// `wheel_speed` (rad/s), before torque noise and the clamp.
    ///
    /// The motor shaft turns G times faster than the wheel. From rest the motor must overcome
    /// static friction c_C; once moving it loses Coulomb and viscous friction (eq. 1.10).
    #[inline]
    pub fn wheel_torque(&self, voltage: f64, wheel_speed: f64) -> f64 {
        let shaft_speed = self.gear_ratio * wheel_speed;
        let mut tau =
            self.torque_constant * (voltage - self.emf_constant * shaft_speed) / self.resistance;
        if shaft_speed.abs() < REST_SPEED {
            if tau.abs() > ZERO_TORQUE {
                if self.coulomb_friction > tau.abs() {
                    tau = 0.0;
                } else {
                    tau -= tau.signum() * self.coulomb_friction;
                }
            }
        } else {
            tau = tau
                - wheel_speed.signum() * self.coulomb_friction
                - self.viscous_friction * shaft_speed;
        }
        self.gear_efficiency * self.gear_ratio * tau
    }

    /// Clamps a wheel torque to the motor's limit.
    #[inline]
    pub fn clamp(&self, torque: f64) -> f64 {
        torque.clamp(-self.max_wheel_torque, self.max_wheel_torque)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_from_rest_matches_arsim_first_step() {
        // ref_const_b.csv, step 1: signal 0.5 from rest gives 0.62851612903225818 N m.
        let m = DcMotor::default();
        let tau = m.clamp(m.wheel_torque(0.5 * 12.0, 0.0));
        assert!((tau - 0.628_516_129_032_258_2).abs() < 1e-15, "{tau}");
    }

    #[test]
    fn static_friction_holds_a_weak_signal() {
        let m = DcMotor::default();
        // c_t U / R < c_C  <=>  U < 0.008 * 0.62 / 0.0333 = 0.14895 V, signal < 0.012412.
        assert_eq!(m.wheel_torque(0.012 * 12.0, 0.0), 0.0);
        assert!(m.wheel_torque(0.0125 * 12.0, 0.0) > 0.0);
        assert!(m.wheel_torque(-0.0125 * 12.0, 0.0) < 0.0);
    }

    #[test]
    fn clamp_limits_the_wheel_torque() {
        let m = DcMotor::default();
        assert_eq!(m.clamp(m.wheel_torque(5.0 * 12.0, 0.0)), 1.0);
        assert_eq!(m.clamp(m.wheel_torque(-5.0 * 12.0, 0.0)), -1.0);
    }
}
