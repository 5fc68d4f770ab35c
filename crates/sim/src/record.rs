//! The motion record: one row per step, ARSim's MotionResults and more.

use crate::world::World;
use serde::Serialize;
use std::any::Any;
use std::fmt;

/// Where a streaming record sends each row the moment it is made (see
/// [`MotionRecord::streaming_to`]), so that a run of any length is recorded in constant memory.
pub trait RowSink: Any + Send + Sync {
    /// Takes one row: the values of the record's columns, in order. A sink that cannot keep a
    /// row (a full disk) remembers its failure and reports it when it is finished.
    fn row(&mut self, row: &[f64]);
}

/// A table of the run: row 0 the initial state, row k the state after step k.
///
/// Columns: `step, time, x, y, heading, V, phidot, vx, vy`, the brain inputs (`ir1..irN`,
/// `light1..`, `laser1..`, `compass`, `bumper1..`, `rab1..`, `odo_*` when the odometer is an input; the
/// readings used in that step), `odo_x, odo_y, odo_heading` (the estimate read in that step),
/// `sigL, sigR` (signals), `tauL, tauR` (wheel torques), `omegaL, omegaR` (wheel-axis speeds
/// stored for the next step), `collided` (1 if the body touched an edge after the step).
///
/// A record either holds its rows, or, once given a [`RowSink`], hands each row to the sink as
/// it is pushed and holds none.
#[derive(Serialize)]
pub struct MotionRecord {
    columns: Vec<String>,
    /// How many of the last columns hold brain activations (see [`MotionRecord::with_brain`]).
    #[serde(skip)]
    brain_columns: usize,
    /// Row-major values, `columns.len()` per row (while streaming: the row being pushed).
    values: Vec<f64>,
    /// Where rows go instead of `values`, if anywhere.
    #[serde(skip)]
    sink: Option<Box<dyn RowSink>>,
}

/// A clone holds the same columns and rows; a streaming record's clone does not stream.
impl Clone for MotionRecord {
    fn clone(&self) -> Self {
        Self {
            columns: self.columns.clone(),
            brain_columns: self.brain_columns,
            values: self.values.clone(),
            sink: None,
        }
    }
}

/// Records are equal when their columns and held rows are; where rows went is not compared.
impl PartialEq for MotionRecord {
    fn eq(&self, other: &Self) -> bool {
        self.columns == other.columns
            && self.brain_columns == other.brain_columns
            && self.values == other.values
    }
}

impl fmt::Debug for MotionRecord {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("MotionRecord")
            .field("columns", &self.columns)
            .field("brain_columns", &self.brain_columns)
            .field("values", &self.values)
            .field("streaming", &self.sink.is_some())
            .finish()
    }
}

impl MotionRecord {
    /// An empty record with the columns of `world`, room reserved for `rows` rows.
    pub fn new(world: &World, rows: usize) -> Self {
        let mut columns: Vec<String> = [
            "step", "time", "x", "y", "heading", "V", "phidot", "vx", "vy",
        ]
        .map(String::from)
        .into();
        columns.extend(world.input_names());
        columns.extend(
            [
                "odo_x",
                "odo_y",
                "odo_heading",
                "sigL",
                "sigR",
                "tauL",
                "tauR",
                "omegaL",
                "omegaR",
                "collided",
            ]
            .map(String::from),
        );
        let values = Vec::with_capacity(rows.saturating_mul(columns.len()).min(1 << 22));
        Self {
            columns,
            brain_columns: 0,
            values,
            sink: None,
        }
    }

    /// This record, sending its rows to `sink` from now on (the rows it holds first) and
    /// holding none: memory stays one row however long the run.
    pub fn streaming_to(mut self, mut sink: Box<dyn RowSink>) -> Self {
        for row in self.rows() {
            sink.row(row);
        }
        self.values = Vec::with_capacity(self.columns.len());
        self.sink = Some(sink);
        self
    }

    /// Whether rows go to a sink instead of being held.
    pub fn is_streaming(&self) -> bool {
        self.sink.is_some()
    }

    /// The sink of a streaming record, given back to finish it; None if the record does not
    /// stream or its sink is not an `S`.
    pub fn into_sink<S: RowSink>(self) -> Option<Box<S>> {
        let sink: Box<dyn Any> = self.sink?;
        sink.downcast().ok()
    }

    /// A record that also keeps the brain's activations, one column per neuron (`names`), after
    /// the world's columns. Fill it with [`MotionRecord::push_with_brain`].
    pub fn with_brain(world: &World, rows: usize, names: Vec<String>) -> Self {
        let mut record = Self::new(world, rows);
        record.brain_columns = names.len();
        record.columns.extend(names);
        record
    }

    /// Appends the world's current state and the brain's activations as a row; missing
    /// activations are recorded as 0, extra ones dropped.
    pub fn push_with_brain(&mut self, world: &World, activations: &[f64]) {
        self.push_world(world);
        let n = self.brain_columns;
        self.values
            .extend((0..n).map(|i| activations.get(i).copied().unwrap_or(0.0)));
        if let Some(sink) = &mut self.sink {
            sink.row(&self.values);
            self.values.clear();
        }
    }

    /// Appends the world's current state as a row (activations, if kept, as 0).
    pub fn push(&mut self, world: &World) {
        self.push_with_brain(world, &[]);
    }

    fn push_world(&mut self, world: &World) {
        let st = world.state();
        let odo = world.odometer_reading();
        let [sig_l, sig_r] = world.signals();
        let [tau_l, tau_r] = world.torques();
        let [om_l, om_r] = st.wheel_speeds;
        self.values.extend_from_slice(&[
            world.steps() as f64,
            world.time(),
            st.pose.x,
            st.pose.y,
            st.pose.heading,
            st.v,
            st.phidot,
            st.velocity.x,
            st.velocity.y,
        ]);
        self.values.extend_from_slice(world.readings());
        self.values.extend_from_slice(&[
            odo.x,
            odo.y,
            odo.heading,
            sig_l,
            sig_r,
            tau_l,
            tau_r,
            om_l,
            om_r,
            f64::from(u8::from(world.collided())),
        ]);
    }

    /// The column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The number of rows held (none while streaming).
    pub fn len(&self) -> usize {
        self.values.len() / self.columns.len().max(1)
    }

    /// Whether no rows are held.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Row `i`, if it exists.
    pub fn row(&self, i: usize) -> Option<&[f64]> {
        let n = self.columns.len();
        self.values.get(i * n..(i + 1) * n)
    }

    /// The rows in order.
    pub fn rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns.len().max(1))
    }

    /// The index of the column called `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// All values of the column called `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.column_index(name)?;
        Some(self.rows().map(|r| r[j]).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Scenario, run};
    use std::path::Path;

    /// A sink that keeps what it is sent, to compare with a record that holds its rows.
    #[derive(Default)]
    struct Kept(Vec<Vec<f64>>);

    impl RowSink for Kept {
        fn row(&mut self, row: &[f64]) {
            self.0.push(row.to_vec());
        }
    }

    fn scenario() -> Scenario {
        Scenario::from_toml(
            "steps = 2000\nseed = 2\n[brain]\nkind = \"linear\"\nbias = [0.3, 0.2]\n",
            Path::new("record.toml"),
        )
        .expect("the scenario checks")
    }

    #[test]
    fn a_streaming_record_holds_no_rows_and_sends_every_row_in_order() {
        let s = scenario();
        let mut world = s.world();
        let mut held = MotionRecord::new(&world, 2001);
        run(&mut world, s.brain().as_mut(), 2000, Some(&mut held));

        let mut world = s.world();
        let mut streamed = MotionRecord::new(&world, 1).streaming_to(Box::<Kept>::default());
        run(&mut world, s.brain().as_mut(), 2000, Some(&mut streamed));
        assert!(streamed.is_streaming());
        assert_eq!(streamed.len(), 0, "no row is held");
        assert!(
            streamed.values.capacity() <= 2 * streamed.columns().len(),
            "room for about one row, not {} values",
            streamed.values.capacity()
        );
        assert_eq!(streamed.columns(), held.columns());
        let kept = streamed.into_sink::<Kept>().expect("the sink comes back");
        assert!(held.len() > 100, "a run of some length: {}", held.len());
        assert_eq!(kept.0.len(), held.len());
        assert!(kept.0.iter().map(Vec::as_slice).eq(held.rows()));
    }

    #[test]
    fn a_record_can_be_shared_between_threads_as_before_it_could_stream() {
        fn shared<T: Send + Sync>() {}
        shared::<MotionRecord>();
    }

    #[test]
    fn rows_held_before_streaming_are_sent_first() {
        let s = scenario();
        let world = s.world();
        let mut record = MotionRecord::new(&world, 2);
        record.push(&world);
        let first = record.row(0).expect("one row").to_vec();
        let mut record = record.streaming_to(Box::<Kept>::default());
        record.push(&world);
        assert!(record.is_empty());
        let kept = record.into_sink::<Kept>().expect("the sink comes back");
        assert_eq!(kept.0, vec![first.clone(), first]);
    }

    #[test]
    fn a_sink_of_another_type_is_not_given_back() {
        struct Other;
        impl RowSink for Other {
            fn row(&mut self, _: &[f64]) {}
        }
        let world = scenario().world();
        let record = MotionRecord::new(&world, 1).streaming_to(Box::new(Other));
        assert!(record.into_sink::<Kept>().is_none());
        assert!(MotionRecord::new(&world, 1).into_sink::<Kept>().is_none());
    }
}
