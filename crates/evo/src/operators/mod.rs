//! The genetic operators: parent selection, crossover and mutation. Each draws only from the
//! random stream it is handed, in a fixed order, so a child is a pure function of its parents'
//! generation and its own stream.

mod crossover;
mod mutation;
mod selection;

pub(crate) use crossover::crossover;
pub(crate) use mutation::{mutate, uniform_gene};
pub(crate) use selection::Selector;
