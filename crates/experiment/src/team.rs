//! The `[team]` table: how many robots a trial puts in the arena, and how far apart they start.
//!
//! Teams are homogeneous: every robot is built from the experiment's `[robot]` and runs its
//! own copy of the evaluated network. A team of one (the default) is today's lone robot, and
//! its experiment file, results and fingerprint are those of a file without `[team]`.

use serde::{Deserialize, Serialize};

/// The `[team]` table.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TeamConfig {
    /// Robots per trial, from 1 to [`ares_sim::swarm::MAX_TEAM`] (and at most
    /// [`ares_sim::scenario::MAX_STEPS`] robot-steps per trial with `simulation.steps`).
    /// Default 1.
    pub size: usize,
    /// Least free space between two robots' bodies at the start (m, rim to rim). Default:
    /// `task.start.clearance`, the space kept to the walls.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
}

impl Default for TeamConfig {
    fn default() -> Self {
        Self {
            size: 1,
            spacing: None,
        }
    }
}

impl TeamConfig {
    /// Whether this is the default lone robot, which experiment files and champions do not
    /// write (so that their fingerprints stay those of files written before teams).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}
