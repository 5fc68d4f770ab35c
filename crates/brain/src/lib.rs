//! # ares-brain: neural-network brains and their genomes
//!
//! The brains ares evolves: feedforward networks, recurrent (Elman) networks and
//! continuous-time recurrent neural networks (CTRNN, Beer), each a flat vector of real-valued
//! genes for the optimisers (ares-evo) and an [`ares_sim::Brain`] for the simulator.
//!
//! A [`NetworkSpec`] is the architecture (an experiment file's `[brain]` table);
//! [`NetworkSpec::check`] validates it, [`NetworkSpec::genome_len`] and
//! [`NetworkSpec::bounds`] tell the optimisers what to evolve, and
//! [`NetworkSpec::decode`] turns a genome into a [`Network`], which steps without allocating.
//! [`Network::encode`] gives the genome back bit for bit.
//!
//! ```
//! use ares_brain::{Activation, NetworkKind, NetworkSpec};
//! use ares_sim::Brain;
//! use ares_sim::math::tanh; // the portable tanh every network uses
//!
//! // Two IR sensors straight to the two motors, no hidden layer.
//! let spec = NetworkSpec { inputs: 2, ..NetworkSpec::default() };
//! spec.check().unwrap();
//! assert_eq!(spec.genome_len(), 6);
//! //            left row    right row   left, right biases
//! let genome = [0.5, -0.25, -0.25, 0.5, 0.25, 0.25];
//! let mut brain = spec.decode(&genome).unwrap();
//! let [left, right] = brain.step(&[1.0, 2.0], 0.01);
//! assert_eq!(left, tanh(0.25f64 + 0.5 * 1.0 - 0.25 * 2.0)); // tanh(0.25)
//! assert_eq!(right, tanh(0.25f64 - 0.25 * 1.0 + 0.5 * 2.0)); // tanh(1)
//! assert_eq!(brain.encode(), genome);
//!
//! // A CTRNN of 3 neurons for the same robot.
//! let ctrnn = NetworkSpec {
//!     kind: NetworkKind::Ctrnn,
//!     inputs: 2,
//!     hidden: vec![3],
//!     activation: Activation::Logistic,
//!     ..NetworkSpec::default()
//! };
//! // v (3 x 2), w (3 x 3), theta, tau, g (3 each), u (2 x 3), b (2)
//! assert_eq!(ctrnn.genome_len(), 6 + 9 + 3 + 3 + 3 + 6 + 2);
//! assert_eq!(ctrnn.bounds()[18], (0.02, 1.0)); // the first time constant
//! ```
//!
//! ## The networks
//!
//! Every neuron's net input is accumulated from its bias, adding the weighted inputs in order
//! (then, in a recurrent layer, the weighted context units in order); its activation is
//! σ(net input), where σ is [`NetworkSpec::activation`] for hidden and CTRNN neurons and
//! [`NetworkSpec::output_activation`] for the two output neurons (left motor, right motor).
//!
//! - **Feedforward**: inputs → hidden layers (if any) → 2 outputs; neuron i of a layer is
//!   σ(b_i + Σ_k W_ik x_k) over the previous layer's activations x.
//! - **Recurrent** (Elman): as feedforward, and each hidden layer also receives its own
//!   activations of the previous step (its context units c) through a recurrent matrix R:
//!   σ(b_i + Σ_k W_ik x_k + Σ_j R_ij c_j). The outputs have no context units. Context units
//!   are 0 after a reset.
//! - **CTRNN** (Beer): N neurons with states y, τ_i dy_i/dt = -y_i + Σ_j w_ij σ(g_j (y_j +
//!   θ_j)) + Σ_k v_ik I_k, integrated by one Euler step per brain step with the `dt` passed to
//!   [`ares_sim::Brain::step`] (the brain's rate): y_i ← y_i + dt / τ_i (-y_i + Σ_j w_ij σ_j +
//!   Σ_k v_ik I_k), all σ_j taken from the states before the step. The motor neurons are then
//!   o_m = output_activation(b_m + Σ_i u_mi σ(g_i (y_i + θ_i))) with the new states. States
//!   are 0 after a reset.
//!
//!   *Stability*: Euler's method follows the neuron's decay only if dt < 2 τ (and without
//!   overshoot only if dt <= τ); with dt ≥ 2 τ the state oscillates with growing amplitude.
//!   Nothing is refused: keep `time_constant[0]` at a few times the brain's dt (the default
//!   0.02 s is 2 dt at ARSim's dt = 0.01 s).
//!
//! The output neurons' activations become motor signals in [-1, 1]
//! ([`Activation::to_motor`]): tanh and clamp as they are, logistic y → 2y - 1, linear clamped
//! to [-1, 1].
//!
//! Inputs: missing inputs (fewer readings than [`NetworkSpec::inputs`]) read as 0, extra ones
//! are ignored, and non-finite readings are replaced by 0. Any activation or state that would
//! be non-finite (an unbounded linear network diverging, say) is stored as 0, so no NaN ever
//! enters the state.
//!
//! [`ares_sim::Brain::activations`] returns [`Network::neuron_count`] numbers: every hidden
//! neuron's activation, layer by layer (for a CTRNN every neuron's firing rate
//! σ(g (y + θ))), then the two output neurons' activations (before the mapping to motor
//! signals).
//!
//! ## The genome
//!
//! A genome is a `Vec<f64>`; [`NetworkSpec::layout`] lists its blocks by name and range.
//! Matrices are row-major, one row per receiving neuron, its senders in order (inputs in the
//! robot's reading order, neurons by index). In genome order:
//!
//! - **Feedforward**: for each hidden layer l in order, its input weights `layers[l].weights`
//!   (n_l × n_(l-1), where n_(-1) is `inputs`) then its biases `layers[l].biases` (n_l); then
//!   the output weights `output.weights` (2 × n_last, or 2 × `inputs` with no hidden layer)
//!   and the output biases `output.biases` (2).
//! - **Recurrent**: the same, with each hidden layer's recurrent weights
//!   `layers[l].recurrent` (n_l × n_l, row i: the weights from context units 0, 1, ... into
//!   neuron i) between its input weights and its biases.
//! - **CTRNN** with N neurons: input weights v `ctrnn.input_weights` (N × inputs), recurrent
//!   weights w `ctrnn.weights` (N × N, row i: from neurons 0, 1, ... into neuron i), biases θ
//!   `ctrnn.biases` (N), time constants τ `ctrnn.time_constants` (N), gains g `ctrnn.gains`
//!   (N), then the output weights u `output.weights` (2 × N) and biases b `output.biases` (2).
//!
//! For example, a recurrent network with 2 inputs and `hidden = [3]` has 26 genes: 0..6 the
//! input weights (neuron 0 from inputs 0 and 1, then neuron 1, then neuron 2), 6..15 the
//! recurrent weights, 15..18 the biases, 18..24 the output weights (left motor from hidden
//! neurons 0, 1, 2, then right), 24..26 the left and right output biases.
//!
//! Bounds ([`NetworkSpec::bounds`]): every weight and bias lies in [-`weight_bound`,
//! `weight_bound`], time constants in `time_constant`, gains in `gain`. [`NetworkSpec::decode`]
//! clamps a gene outside its bounds into them (for a genome within its bounds
//! `encode(decode(g)) == g` bit for bit); a NaN gene or a wrong length is an error.
//!
//! ## JSON
//!
//! A [`Network`] serialises (serde) to readable JSON: `spec` (kind, activations, sizes,
//! bounds), `layers` (feedforward and recurrent: `weights` as rows, `recurrent`, `biases`),
//! `ctrnn` (CTRNN: `input_weights`, `weights`, `biases`, `time_constants`, `gains`) and
//! `output` (`weights`, `biases`). Reading checks the spec, every shape and every bound, and
//! rebuilds the buffers; the running state is not stored.

mod activation;
mod error;
mod json;
mod kind;
mod layout;
mod network;
mod spec;

pub use activation::Activation;
pub use error::BrainError;
pub use kind::NetworkKind;
pub use layout::{GenomeSegment, SegmentShape};
pub use network::Network;
pub use spec::{CheckedSpec, MAX_GENES, MAX_LAYERS, NetworkSpec};
