//! [`Traffic`]: what a rank sent, received and waited for.

use std::time::Duration;

/// Counters of a rank's part in the distributed maps so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Traffic {
    /// Calls of `map` that went over the network.
    pub maps: u64,
    /// Point-to-point messages sent and received by this rank (requests, results, chunks).
    pub messages: u64,
    /// Bytes of those messages.
    pub bytes: u64,
    /// Bytes of the ordered result vectors this rank sent to every worker (coordinator) or
    /// received (worker) at the end of each map.
    pub broadcast_bytes: u64,
    /// Time inside `map` (wall clock).
    pub in_map: Duration,
    /// Of that, time computing units on this rank's threads.
    pub computing: Duration,
}
