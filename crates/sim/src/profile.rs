//! The two physics profiles.

use serde::{Deserialize, Serialize};

/// Which kinematics feeds the wheel speeds back to the motors. Everything else is the same.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PhysicsProfile {
    /// The chapter's kinematics (eqs. 1.13, 1.14, 1.28): wheel speeds V -/+ R phi-dot.
    #[default]
    #[serde(rename = "textbook")]
    Textbook,
    /// Exactly what ARSim v1.1.9 computes: wheel speeds V -/+ 0.5 R phi-dot.
    #[serde(rename = "arsim-1.1.9")]
    Arsim119,
}

impl PhysicsProfile {
    /// The factor k in the wheel speeds V -/+ k R phi-dot fed back to the motors.
    #[inline]
    pub fn wheel_speed_factor(self) -> f64 {
        match self {
            PhysicsProfile::Textbook => 1.0,
            PhysicsProfile::Arsim119 => 0.5,
        }
    }

    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            PhysicsProfile::Textbook => "textbook",
            PhysicsProfile::Arsim119 => "arsim-1.1.9",
        }
    }
}
