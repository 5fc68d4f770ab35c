//! The observers that ship with the crate: a progress bar, a fitness-curve writer and a
//! checkpoint writer.

mod checkpoint_writer;
mod fitness_curve_writer;
mod progress_bar;

pub use checkpoint_writer::CheckpointWriter;
pub use fitness_curve_writer::FitnessCurveWriter;
pub use progress_bar::ProgressBar;
