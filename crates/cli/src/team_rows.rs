//! A team's records streaming into one trace: each robot's [`MotionRecord`] sends its rows,
//! marked with the robot's index, to the [`TraceSink`] they share, so that the rows of a team
//! stepped robot after robot reach the outputs step-major as they are made.

use crate::Failure;
use crate::trace::TraceSink;
use anyhow::Context;
use ares_sim::MotionRecord;
use ares_sim::record::RowSink;
use std::sync::{Arc, Mutex};

/// Robot `robot`'s rows, sent to the shared trace.
struct RobotRows {
    robot: usize,
    trace: Arc<Mutex<TraceSink>>,
}

impl RowSink for RobotRows {
    fn row(&mut self, row: &[f64]) {
        // A poisoned lock means a row was being written when a thread panicked: nothing is
        // written after it, and the run fails when the trace is taken back.
        if let Ok(mut trace) = self.trace.lock() {
            trace.team_row(self.robot, row);
        }
    }
}

/// A team's records, each streaming into one trace.
pub struct TeamRecords {
    records: Vec<MotionRecord>,
    trace: Arc<Mutex<TraceSink>>,
}

impl TeamRecords {
    /// `records` (one per robot, in team order, as yet empty) streaming into `trace` (opened
    /// with [`TraceSink::open_team`] for their columns).
    pub fn new(records: Vec<MotionRecord>, trace: TraceSink) -> Self {
        let trace = Arc::new(Mutex::new(trace));
        let records = records
            .into_iter()
            .enumerate()
            .map(|(robot, r)| {
                r.streaming_to(Box::new(RobotRows {
                    robot,
                    trace: Arc::clone(&trace),
                }))
            })
            .collect();
        Self { records, trace }
    }

    /// The records, one per robot, for the run to push to.
    pub fn records(&mut self) -> &mut [MotionRecord] {
        &mut self.records
    }

    /// The trace back, every record's rows in it, to be finished.
    pub fn into_trace(self) -> Result<TraceSink, Failure> {
        drop(self.records);
        let trace = Arc::try_unwrap(self.trace)
            .ok()
            .context("a team's record still holds the trace")?;
        Ok(trace
            .into_inner()
            .ok()
            .context("writing a team's trace failed part-way")?)
    }
}
