//! The settings every task shares: how trial fitnesses combine, what a collision costs, where
//! trials start.

use serde::{Deserialize, Serialize};

/// How the fitnesses of an evaluation's trials are combined.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Combine {
    /// Their mean.
    #[default]
    Mean,
    /// The worst of them (a robust brain must do well from every start).
    Min,
}

/// What a collision costs a trial.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CollisionCost {
    /// The whole trial scores 0: a brain that collides in a fifth of its trials loses a fifth
    /// of its fitness at least, so evolved brains rarely collide.
    #[default]
    ZeroTrial,
    /// The trial keeps what it scored before the collision and forfeits only the steps it did
    /// not run (ARSim's way: the run ends at a collision).
    ForfeitRest,
}

/// Where the start poses of trials are drawn from (uniformly, rejecting poses closer than the
/// clearance to an edge or inside a polygon).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StartRegion {
    /// Range of x (m). Default: the arena's bounding box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub x: Option<[f64; 2]>,
    /// Range of y (m). Default: the arena's bounding box.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub y: Option<[f64; 2]>,
    /// Range of the heading (rad). Default [-pi, pi].
    pub heading: [f64; 2],
    /// Least free space between the body and any edge at the start (m). Default 0.05.
    pub clearance: f64,
}

impl Default for StartRegion {
    fn default() -> Self {
        Self {
            x: None,
            y: None,
            heading: [-std::f64::consts::PI, std::f64::consts::PI],
            clearance: 0.05,
        }
    }
}
