//! The motion record as CSV, with floats printed so that they read back exactly.

use crate::record::MotionRecord;
use std::io::{self, Write};

/// Writes a record as CSV one row at a time, holding nothing but the writer's buffer: a
/// header row, then one row per step. `step`, `collided` and a team's `robot` are integers;
/// every other value is the shortest decimal that reads back as the same double.
pub struct CsvWriter<W: Write> {
    out: W,
    /// Which columns are printed as integers.
    integral: Vec<bool>,
    /// The row being printed, handed to `out` whole (one call per row, not one per value).
    line: String,
}

impl<W: Write> CsvWriter<W> {
    /// A writer of a record with these columns; the header row is written at once.
    pub fn new(mut out: W, columns: &[String]) -> io::Result<Self> {
        out.write_all(columns.join(",").as_bytes())?;
        out.write_all(b"\n")?;
        let integral = columns
            .iter()
            .map(|c| c == "step" || c == "collided" || c == "robot")
            .collect();
        Ok(Self {
            out,
            integral,
            line: String::new(),
        })
    }

    /// Writes one row (the values of the columns, in order).
    pub fn row(&mut self, row: &[f64]) -> io::Result<()> {
        use std::fmt::Write as _;
        self.line.clear();
        for (j, v) in row.iter().enumerate() {
            if j > 0 {
                self.line.push(',');
            }
            // Writing to a String cannot fail.
            let _ = if self.integral.get(j).copied().unwrap_or(false) {
                write!(self.line, "{}", *v as u64)
            } else {
                write!(self.line, "{v}")
            };
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())
    }

    /// Flushes the writer and gives it back.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// The record as CSV text (see [`CsvWriter`]).
pub fn to_csv(record: &MotionRecord) -> String {
    let write = || -> io::Result<Vec<u8>> {
        let mut w = CsvWriter::new(Vec::new(), record.columns())?;
        for row in record.rows() {
            w.row(row)?;
        }
        w.finish()
    };
    // Writing to memory cannot fail, and the text is ASCII.
    String::from_utf8(write().unwrap_or_default()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Scenario, run};
    use std::fmt::Write as _;
    use std::path::Path;

    /// `to_csv` as it was before records could stream, kept as the reference.
    fn to_csv_in_memory(record: &MotionRecord) -> String {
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

    #[test]
    fn streamed_csv_is_the_in_memory_csv_byte_for_byte() {
        let s = Scenario::from_toml(
            "steps = 300\nseed = 3\n[brain]\nkind = \"linear\"\nbias = [0.4, 0.2]\n",
            Path::new("csv.toml"),
        )
        .expect("the scenario checks");
        let mut world = s.world();
        let mut record = MotionRecord::new(&world, 301);
        run(&mut world, s.brain().as_mut(), 300, Some(&mut record));
        assert_eq!(record.len(), 301);
        assert_eq!(to_csv(&record), to_csv_in_memory(&record));
    }
}
