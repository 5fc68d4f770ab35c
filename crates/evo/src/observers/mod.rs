//! The observers that ship with the crate (the progress bar lives with the command line).

mod fitness_curve_writer;

pub use fitness_curve_writer::FitnessCurveWriter;
