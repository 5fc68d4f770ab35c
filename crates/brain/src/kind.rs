//! The three kinds of network.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Which kind of network a [`crate::NetworkSpec`] describes.
///
/// In a file: `"feedforward"`, `"recurrent"` or `"ctrnn"`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum NetworkKind {
    /// Layers from the inputs through the hidden layers to the two outputs; no memory. The
    /// default.
    #[default]
    Feedforward,
    /// An Elman network: a feedforward network whose hidden layers also receive their own
    /// activations of the previous step (the context units) through a recurrent weight matrix.
    Recurrent,
    /// A continuous-time recurrent neural network (Beer): fully connected neurons with a state,
    /// a time constant and a gain each, integrated by Euler's method at the brain's time step.
    Ctrnn,
}

impl NetworkKind {
    /// Every kind, in declaration order.
    pub const ALL: [NetworkKind; 3] = [
        NetworkKind::Feedforward,
        NetworkKind::Recurrent,
        NetworkKind::Ctrnn,
    ];

    /// The name used in files: `feedforward`, `recurrent` or `ctrnn`.
    pub fn name(self) -> &'static str {
        match self {
            NetworkKind::Feedforward => "feedforward",
            NetworkKind::Recurrent => "recurrent",
            NetworkKind::Ctrnn => "ctrnn",
        }
    }
}

impl fmt::Display for NetworkKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_the_file_names() {
        for k in NetworkKind::ALL {
            let json = serde_json::to_string(&k).unwrap();
            assert_eq!(json, format!("\"{}\"", k.name()));
            assert_eq!(serde_json::from_str::<NetworkKind>(&json).unwrap(), k);
        }
        assert!(serde_json::from_str::<NetworkKind>("\"elman\"").is_err());
    }
}
