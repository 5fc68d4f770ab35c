//! The optimisers, each behind the [`Optimizer`](crate::Optimizer) trait.

pub mod cmaes;
pub mod ga;
