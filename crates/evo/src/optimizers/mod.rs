//! Search algorithms behind the [`Optimizer`](crate::Optimizer) seam, other than the genetic
//! algorithm.

pub mod cmaes;
