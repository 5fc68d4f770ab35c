//! The optimisers, each behind the [`Optimizer`](crate::Optimizer) trait.

pub mod cma_me;
pub mod cmaes;
pub mod ga;
pub mod map_elites;
pub mod novelty;
pub mod openai_es;

#[cfg(test)]
pub(crate) mod test_loop;

pub(crate) use crate::bounds::check_bounds;
