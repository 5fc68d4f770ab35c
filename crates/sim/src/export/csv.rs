//! The motion record as CSV, with floats printed so that they read back exactly.

use crate::record::MotionRecord;
use std::fmt::Write;

/// The record as CSV text: a header row, then one row per step. `step` and `collided` are
/// integers; every other value is the shortest decimal that reads back as the same double.
pub fn to_csv(record: &MotionRecord) -> String {
    let mut out = String::new();
    out.push_str(&record.columns().join(","));
    out.push('\n');
    let integral: Vec<bool> = record
        .columns()
        .iter()
        .map(|c| c == "step" || c == "collided")
        .collect();
    for row in record.rows() {
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                out.push(',');
            }
            if integral[j] {
                let _ = write!(out, "{}", *v as u64);
            } else {
                let _ = write!(out, "{v}");
            }
        }
        out.push('\n');
    }
    out
}
