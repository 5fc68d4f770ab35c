//! The motion record: one row per step, ARSim's MotionResults and more.

use crate::world::World;
use serde::Serialize;

/// A table of the run: row 0 the initial state, row k the state after step k.
///
/// Columns: `step, time, x, y, heading, V, phidot, vx, vy`, the brain inputs (`ir1..irN`,
/// `light1..`, `laser1..`, `compass`, `bumper1..`, `odo_*` when the odometer is an input; the
/// readings used in that step), `odo_x, odo_y, odo_heading` (the estimate read in that step),
/// `sigL, sigR` (signals), `tauL, tauR` (wheel torques), `omegaL, omegaR` (wheel-axis speeds
/// stored for the next step), `collided` (1 if the body touched an edge after the step).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct MotionRecord {
    columns: Vec<String>,
    /// How many of the last columns hold brain activations (see [`MotionRecord::with_brain`]).
    #[serde(skip)]
    brain_columns: usize,
    /// Row-major values, `columns.len()` per row.
    values: Vec<f64>,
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
        }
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

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.values.len() / self.columns.len().max(1)
    }

    /// Whether there are no rows.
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
