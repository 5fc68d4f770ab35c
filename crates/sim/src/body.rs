//! The robot's body: a circular, differentially steered base and its equations of motion
//! (eqs. 1.40 and 1.41 with A and B from eqs. 1.35 and 1.39).

use serde::{Deserialize, Serialize};

/// Mass, size and damping of the robot. Defaults are ARSim's.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Body {
    /// Body mass M (kg). Default 3.
    pub mass: f64,
    /// Moment of inertia I about the vertical axis (kg m^2). Default 0.2.
    pub inertia: f64,
    /// Body radius R (m); also half the wheel separation. Default 0.2.
    pub radius: f64,
    /// Wheel radius r (m). Default 0.1.
    pub wheel_radius: f64,
    /// Mass m of each wheel (kg); 0 (the default) gives A = 1/r (eq. 1.42).
    pub wheel_mass: f64,
    /// Moment of inertia I_w of each wheel (kg m^2); 0 (the default) with a zero wheel mass
    /// gives B = R/r (eq. 1.43).
    pub wheel_inertia: f64,
    /// Linear damping alpha of eq. 1.40 (kg/s). Default 15.
    pub alpha: f64,
    /// Rotational damping beta of eq. 1.41 (kg m^2/s). Default 0.78.
    pub beta: f64,
}

impl Default for Body {
    fn default() -> Self {
        Self {
            mass: 3.0,
            inertia: 0.2,
            radius: 0.2,
            wheel_radius: 0.1,
            wheel_mass: 0.0,
            wheel_inertia: 0.0,
            alpha: 15.0,
            beta: 0.78,
        }
    }
}

impl Body {
    /// The coefficient A of eq. 1.34 (1/m): eq. 1.35, or 1/r (eq. 1.42) for massless wheels.
    pub fn a(&self) -> f64 {
        let (m, iw, r, big_m) = (
            self.wheel_mass,
            self.wheel_inertia,
            self.wheel_radius,
            self.mass,
        );
        if m == 0.0 && iw == 0.0 {
            1.0 / r
        } else {
            1.0 / (r * (1.0 + 2.0 * (iw / (big_m * r * r) + m / big_m)))
        }
    }

    /// The coefficient B of eq. 1.38 (dimensionless): eq. 1.39, or R/r (eq. 1.43) for massless
    /// wheels.
    pub fn b(&self) -> f64 {
        let (m, iw, r, big_r, i) = (
            self.wheel_mass,
            self.wheel_inertia,
            self.wheel_radius,
            self.radius,
            self.inertia,
        );
        if m == 0.0 && iw == 0.0 {
            big_r / r
        } else {
            1.0 / (r / big_r + 2.0 * (iw * big_r / (i * r) + m * big_r * r / i))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn massless_wheels_give_the_simplified_coefficients() {
        let b = Body::default();
        assert_eq!(b.a(), 10.0);
        assert_eq!(b.b(), 2.0);
    }

    #[test]
    fn wheel_mass_and_inertia_reduce_a_and_b() {
        let b = Body {
            wheel_mass: 0.1,
            wheel_inertia: 0.0005,
            ..Body::default()
        };
        // A = 1 / (0.1 (1 + 2 (0.0005 / (3 * 0.01) + 0.1 / 3))) = 1 / 0.11
        assert!((b.a() - 1.0 / 0.11).abs() < 1e-12, "{}", b.a());
        // B = 1 / (0.5 + 2 (0.0005 * 0.2 / 0.02 + 0.1 * 0.2 * 0.1 / 0.2)) = 1 / 0.53
        assert!((b.b() - 1.0 / 0.53).abs() < 1e-12, "{}", b.b());
    }
}
