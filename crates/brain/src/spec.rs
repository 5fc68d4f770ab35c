//! The architecture of a network: what an experiment file's `[brain]` table says.

use crate::activation::Activation;
use crate::error::BrainError;
use crate::kind::NetworkKind;
use crate::layout::{self, GenomeSegment};
use crate::network::Network;
use serde::{Deserialize, Serialize};

/// The most genes a network may have (2^24, 128 MiB of parameters); [`NetworkSpec::check`]
/// refuses larger ones.
pub const MAX_GENES: usize = 1 << 24;

/// The most hidden layers a feedforward or recurrent network may have. Building and decoding
/// are linear in layers and neurons; the limit keeps a mistyped `hidden` (a million layers of
/// one neuron) a located error instead of minutes of building, far above any depth that
/// evolves.
pub const MAX_LAYERS: usize = 1000;

/// A network's architecture and the bounds of its parameters.
///
/// In a file every key is optional and unknown keys are refused:
///
/// ```toml
/// [brain]
/// kind = "recurrent"          # "feedforward" (default), "recurrent" (Elman) or "ctrnn"
/// hidden = [6]                # hidden layer sizes; for a ctrnn one entry, its neuron count
/// activation = "tanh"         # hidden neurons: "tanh" (default), "logistic", "linear", "clamp"
/// output_activation = "tanh"  # the two motor neurons, same choices
/// weight_bound = 5.0          # weights and biases lie in [-5, 5]
/// time_constant = [0.02, 1.0] # ctrnn only: bounds of the time constants (s)
/// gain = [0.5, 5.0]           # ctrnn only: bounds of the gains
/// ```
///
/// `inputs` is normally set by the experiment from the robot's sensors. Use
/// [`NetworkSpec::check`] before anything else; [`NetworkSpec::decode`] runs it too.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NetworkSpec {
    /// The kind of network. Default [`NetworkKind::Feedforward`].
    pub kind: NetworkKind,
    /// Number of inputs (sensor readings) per step. Default 0; the experiment sets it from
    /// the robot.
    pub inputs: usize,
    /// Feedforward and recurrent: the hidden layers' sizes, from the inputs towards the
    /// outputs; empty (the default) connects the inputs straight to the two outputs, and a
    /// recurrent network needs at least one layer. CTRNN: exactly one entry, the number of
    /// neurons. Every entry is at least 1.
    pub hidden: Vec<usize>,
    /// The hidden (or CTRNN) neurons' activation function σ. Default [`Activation::Tanh`].
    pub activation: Activation,
    /// The two output neurons' activation function. Default [`Activation::Tanh`].
    pub output_activation: Activation,
    /// Every weight and bias lies in [-weight_bound, weight_bound]. Above 0, at most 1e6; default 5.
    pub weight_bound: f64,
    /// CTRNN: the bounds [min, max] of the neurons' time constants τ, in seconds,
    /// 0 < min <= max <= 1e6; default [0.02, 1.0]. See the crate documentation for Euler's stability
    /// condition, dt < 2 τ.
    pub time_constant: [f64; 2],
    /// CTRNN: the bounds [min, max] of the neurons' gains g, -1e6 <= min <= max <= 1e6; default
    /// [0.5, 5.0].
    pub gain: [f64; 2],
}

impl Default for NetworkSpec {
    fn default() -> Self {
        Self {
            kind: NetworkKind::Feedforward,
            inputs: 0,
            hidden: Vec::new(),
            activation: Activation::Tanh,
            output_activation: Activation::Tanh,
            weight_bound: 5.0,
            time_constant: [0.02, 1.0],
            gain: [0.5, 5.0],
        }
    }
}

/// The largest |value| of a gene bound (`weight_bound`, `time_constant`, `gain`): beyond it
/// the width of a gene's interval, which the optimisers scale their steps by, may overflow.
pub const MAX_BOUND: f64 = 1e6;

/// A number as an error shows it: scientific when huge or tiny, so 1e308 is not 309 digits.
fn shown(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-4..1e9).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

impl NetworkSpec {
    /// Checks that the specification describes a network: every hidden layer has at least one
    /// neuron, a CTRNN has exactly one `hidden` entry and a recurrent network at least one,
    /// `weight_bound` is finite and > 0, `time_constant` is finite with 0 < min <= max, `gain`
    /// is finite with min <= max (both checked whatever the kind), and the genome has at most
    /// [`MAX_GENES`] genes. The error names the key (`brain.hidden`, ...), the value and what
    /// is allowed.
    pub fn check(&self) -> Result<(), BrainError> {
        self.check_hidden()?;
        self.check_bounds()?;
        self.check_genome_len()
    }

    /// Every hidden layer has a neuron; a CTRNN has one entry, an Elman network one at least.
    fn check_hidden(&self) -> Result<(), BrainError> {
        let found = ares_rng::shown::cut_brackets(&self.hidden);
        if self.hidden.len() > MAX_LAYERS {
            return Err(BrainError::invalid(
                "brain.hidden",
                format!(
                    "{} hidden layers; at most {MAX_LAYERS} are allowed (found {found})",
                    self.hidden.len()
                ),
            ));
        }
        if let Some(l) = self.hidden.iter().position(|&n| n == 0) {
            return Err(BrainError::invalid(
                "brain.hidden",
                format!(
                    "entry {l} is 0; every hidden layer needs at least 1 neuron (found {found})"
                ),
            ));
        }
        match self.kind {
            NetworkKind::Ctrnn if self.hidden.len() != 1 => {
                return Err(BrainError::invalid(
                    "brain.hidden",
                    format!(
                        "a ctrnn takes exactly one entry, its number of neurons, e.g. \
                         hidden = [4] (found {found})"
                    ),
                ));
            }
            NetworkKind::Recurrent if self.hidden.is_empty() => {
                return Err(BrainError::invalid(
                    "brain.hidden",
                    "a recurrent (Elman) network needs at least one hidden layer, e.g. \
                     hidden = [4] (found [])",
                ));
            }
            _ => {}
        }
        Ok(())
    }

    /// The weight bound, time constants and gains.
    fn check_bounds(&self) -> Result<(), BrainError> {
        let b = self.weight_bound;
        if !(b.is_finite() && b > 0.0 && b <= MAX_BOUND) {
            return Err(BrainError::invalid(
                "brain.weight_bound",
                format!(
                    "must be a number > 0 and <= {} (found {})",
                    shown(MAX_BOUND),
                    shown(b)
                ),
            ));
        }
        let [lo, hi] = self.time_constant;
        if !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo <= hi && hi <= MAX_BOUND) {
            return Err(BrainError::invalid(
                "brain.time_constant",
                format!(
                    "must be [min, max] in seconds, with 0 < min <= max <= {} (found [{}, {}])",
                    shown(MAX_BOUND),
                    shown(lo),
                    shown(hi)
                ),
            ));
        }
        let [lo, hi] = self.gain;
        if !(lo.is_finite() && hi.is_finite() && lo <= hi && lo.abs().max(hi.abs()) <= MAX_BOUND) {
            return Err(BrainError::invalid(
                "brain.gain",
                format!(
                    "must be [min, max], with -{m} <= min <= max <= {m} (found [{}, {}])",
                    shown(lo),
                    shown(hi),
                    m = shown(MAX_BOUND)
                ),
            ));
        }
        Ok(())
    }

    /// At most [`MAX_GENES`] genes.
    fn check_genome_len(&self) -> Result<(), BrainError> {
        let len = self.genome_len();
        if len > MAX_GENES {
            return Err(BrainError::invalid(
                "brain.hidden",
                format!(
                    "inputs = {} and hidden = {} make a genome of {} genes; at most {MAX_GENES} \
                     are allowed",
                    self.inputs,
                    ares_rng::shown::cut_brackets(&self.hidden),
                    if len == usize::MAX {
                        "more than 2^64".to_string()
                    } else {
                        len.to_string()
                    }
                ),
            ));
        }
        Ok(())
    }

    /// Number of genes (parameters) of the network. Meaningful for a specification that
    /// passes [`NetworkSpec::check`]; never panics (sizes saturate) for one that does not.
    pub fn genome_len(&self) -> usize {
        self.layout().last().map_or(0, |s| s.range().end)
    }

    /// The closed interval of each gene, in genome order (`genome_len` pairs): weights and
    /// biases in [-weight_bound, weight_bound], CTRNN time constants in `time_constant`, gains
    /// in `gain`. For a specification that passes [`NetworkSpec::check`].
    pub fn bounds(&self) -> Vec<(f64, f64)> {
        let mut out = Vec::with_capacity(self.genome_len().min(MAX_GENES));
        for segment in self.layout() {
            out.extend(std::iter::repeat_n(segment.bounds, segment.len()));
        }
        out
    }

    /// The genome's blocks (weight matrices, bias vectors, time constants, gains) in genome
    /// order, as the crate documentation describes.
    pub fn layout(&self) -> Vec<GenomeSegment> {
        layout::layout(self)
    }

    /// The network of this architecture whose parameters are `genome`. Runs
    /// [`NetworkSpec::check`] first. A gene outside its bounds (infinite ones included) is
    /// clamped into them; a genome of the wrong length, or with a NaN gene, is an error.
    /// Decoding preallocates every buffer the network needs to step.
    pub fn decode(&self, genome: &[f64]) -> Result<Network, BrainError> {
        self.checked()?.decode(genome)
    }

    /// This architecture checked ([`NetworkSpec::check`]) with its genome layout worked out,
    /// to decode many genomes without checking it again.
    pub fn checked(&self) -> Result<CheckedSpec, BrainError> {
        self.check()?;
        let layout = self.layout();
        let len = layout.last().map_or(0, |s| s.range().end);
        let template = Network::from_checked(self.clone(), vec![0.0; len]);
        Ok(CheckedSpec { layout, template })
    }
}

/// A network architecture that passed [`NetworkSpec::check`], with its genome layout and a
/// network's plan and buffers made once: decoding a genome copies them and the genes.
#[derive(Clone, Debug)]
pub struct CheckedSpec {
    layout: Vec<GenomeSegment>,
    template: Network,
}

impl CheckedSpec {
    /// The architecture.
    pub fn spec(&self) -> &NetworkSpec {
        self.template.spec()
    }

    /// Genes per genome.
    pub fn genome_len(&self) -> usize {
        self.template.genome().len()
    }

    /// [`NetworkSpec::decode`], without checking the architecture again.
    pub fn decode(&self, genome: &[f64]) -> Result<Network, BrainError> {
        let expected = self.genome_len();
        if genome.len() != expected {
            return Err(BrainError::GenomeLength {
                kind: self.spec().kind.name(),
                expected,
                found: genome.len(),
            });
        }
        let mut genes = Vec::with_capacity(expected);
        for segment in &self.layout {
            let (lo, hi) = segment.bounds;
            for (offset, &g) in genome[segment.range()].iter().enumerate() {
                if g.is_nan() {
                    return Err(BrainError::NanGene {
                        index: segment.start + offset,
                        name: segment.gene_name(offset),
                    });
                }
                genes.push(g.clamp(lo, hi));
            }
        }
        Ok(self.template.with_genes(genes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refused(spec: &NetworkSpec) -> (String, String) {
        match spec.check() {
            Err(BrainError::Invalid { key, message }) => (key, message),
            other => panic!("expected a refusal, got {other:?}"),
        }
    }

    #[test]
    fn defaults_are_the_documented_ones() {
        let spec: NetworkSpec = serde_json::from_str("{}").unwrap();
        assert_eq!(spec, NetworkSpec::default());
        assert_eq!(spec.kind, NetworkKind::Feedforward);
        assert_eq!(spec.inputs, 0);
        assert!(spec.hidden.is_empty());
        assert_eq!(spec.activation, Activation::Tanh);
        assert_eq!(spec.output_activation, Activation::Tanh);
        assert_eq!(spec.weight_bound, 5.0);
        assert_eq!(spec.time_constant, [0.02, 1.0]);
        assert_eq!(spec.gain, [0.5, 5.0]);
        assert!(spec.check().is_ok());
        // Outputs only: 2 x 0 weights and 2 biases.
        assert_eq!(spec.genome_len(), 2);
    }

    #[test]
    fn unknown_keys_and_kinds_are_refused() {
        let e = serde_json::from_str::<NetworkSpec>(r#"{"hiden": [3]}"#).unwrap_err();
        assert!(e.to_string().contains("hiden"), "{e}");
        let e = serde_json::from_str::<NetworkSpec>(r#"{"kind": "lstm"}"#).unwrap_err();
        assert!(e.to_string().contains("lstm"), "{e}");
        let spec: NetworkSpec =
            serde_json::from_str(r#"{"kind": "ctrnn", "hidden": [3], "activation": "logistic"}"#)
                .unwrap();
        assert_eq!(spec.kind, NetworkKind::Ctrnn);
        assert_eq!(spec.activation, Activation::Logistic);
    }

    #[test]
    fn zero_size_hidden_layers_are_refused() {
        let spec = NetworkSpec {
            inputs: 2,
            hidden: vec![3, 0],
            ..NetworkSpec::default()
        };
        let (key, message) = refused(&spec);
        assert_eq!(key, "brain.hidden");
        assert!(message.contains("entry 1 is 0"), "{message}");
        assert!(message.contains("[3, 0]"), "{message}");
        let ctrnn = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            hidden: vec![0],
            ..NetworkSpec::default()
        };
        assert_eq!(refused(&ctrnn).0, "brain.hidden");
    }

    #[test]
    fn ctrnn_takes_exactly_one_hidden_entry() {
        for hidden in [vec![], vec![3, 2]] {
            let spec = NetworkSpec {
                kind: NetworkKind::Ctrnn,
                inputs: 2,
                hidden: hidden.clone(),
                ..NetworkSpec::default()
            };
            let (key, message) = refused(&spec);
            assert_eq!(key, "brain.hidden");
            assert!(message.contains("exactly one entry"), "{message}");
            assert!(message.contains(&format!("{hidden:?}")), "{message}");
            assert!(spec.decode(&vec![0.0; spec.genome_len()]).is_err());
        }
        let ok = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 2,
            hidden: vec![3],
            ..NetworkSpec::default()
        };
        assert!(ok.check().is_ok());
    }

    #[test]
    fn recurrent_needs_a_hidden_layer() {
        let spec = NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 2,
            ..NetworkSpec::default()
        };
        let (key, message) = refused(&spec);
        assert_eq!(key, "brain.hidden");
        assert!(message.contains("at least one hidden layer"), "{message}");
    }

    #[test]
    fn weight_bound_must_be_positive_and_at_most_a_million() {
        for (b, shown) in [
            (0.0, "0"),
            (-1.0, "-1"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (1e308, "1e308"),
        ] {
            let spec = NetworkSpec {
                weight_bound: b,
                ..NetworkSpec::default()
            };
            let (key, message) = refused(&spec);
            assert_eq!(key, "brain.weight_bound");
            assert!(message.contains("number > 0 and <= 1000000"), "{message}");
            assert!(message.contains(&format!("found {shown})")), "{message}");
        }
        let small = NetworkSpec {
            weight_bound: 1e-9,
            ..NetworkSpec::default()
        };
        assert!(small.check().is_ok());
    }

    #[test]
    fn time_constants_must_be_positive_and_ordered() {
        for tc in [
            [1.0, 0.5],
            [0.0, 1.0],
            [-0.1, 1.0],
            [0.1, f64::INFINITY],
            [f64::NAN, 1.0],
        ] {
            let spec = NetworkSpec {
                kind: NetworkKind::Ctrnn,
                hidden: vec![2],
                time_constant: tc,
                ..NetworkSpec::default()
            };
            let (key, message) = refused(&spec);
            assert_eq!(key, "brain.time_constant");
            assert!(message.contains("0 < min <= max"), "{message}");
        }
        let fixed = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            hidden: vec![2],
            time_constant: [0.1, 0.1],
            ..NetworkSpec::default()
        };
        assert!(fixed.check().is_ok());
    }

    #[test]
    fn gain_bounds_must_be_ordered() {
        for gain in [[5.0, 0.5], [f64::NEG_INFINITY, 1.0], [0.5, f64::NAN]] {
            let spec = NetworkSpec {
                kind: NetworkKind::Ctrnn,
                hidden: vec![2],
                gain,
                ..NetworkSpec::default()
            };
            let (key, message) = refused(&spec);
            assert_eq!(key, "brain.gain");
            assert!(message.contains("min <= max"), "{message}");
        }
    }

    #[test]
    fn huge_networks_are_refused_without_overflow() {
        let spec = NetworkSpec {
            inputs: usize::MAX,
            hidden: vec![usize::MAX, usize::MAX],
            ..NetworkSpec::default()
        };
        assert_eq!(spec.genome_len(), usize::MAX);
        let (key, message) = refused(&spec);
        assert_eq!(key, "brain.hidden");
        assert!(message.contains("more than 2^64"), "{message}");
        let just_too_big = NetworkSpec {
            inputs: 4096,
            hidden: vec![4096],
            ..NetworkSpec::default()
        };
        // 4096 * 4096 + 4096 + 2 * 4096 + 2 genes.
        assert_eq!(just_too_big.genome_len(), 16_789_506);
        assert!(just_too_big.check().is_err());
    }

    #[test]
    fn more_layers_than_the_limit_are_refused_at_once_with_a_short_message() {
        let at_limit = NetworkSpec {
            hidden: vec![1; MAX_LAYERS],
            ..NetworkSpec::default()
        };
        let started = std::time::Instant::now();
        let checked = at_limit.checked().unwrap();
        assert!(checked.decode(&vec![0.1; checked.genome_len()]).is_ok());
        let deep = NetworkSpec {
            hidden: vec![1; 1_000_000],
            ..NetworkSpec::default()
        };
        let (key, message) = refused(&deep);
        assert!(started.elapsed().as_secs_f64() < 2.0);
        assert_eq!(key, "brain.hidden");
        assert!(message.contains("1000000 hidden layers"), "{message}");
        assert!(message.contains("at most 1000"), "{message}");
        assert!(message.contains("and 999992 more"), "{message}");
        assert!(message.len() < 200, "{message}");
    }

    #[test]
    fn wrong_genome_lengths_are_errors() {
        let spec = NetworkSpec {
            inputs: 2,
            hidden: vec![3],
            ..NetworkSpec::default()
        };
        assert_eq!(spec.genome_len(), 17);
        for len in [0, 16, 18] {
            let e = spec.decode(&vec![0.0; len]).unwrap_err();
            assert_eq!(
                e,
                BrainError::GenomeLength {
                    kind: "feedforward",
                    expected: 17,
                    found: len
                }
            );
            assert!(e.to_string().contains("takes exactly 17"), "{e}");
        }
        assert!(spec.decode(&[0.0; 17]).is_ok());
    }

    #[test]
    fn out_of_bounds_genes_are_clamped_and_nan_refused() {
        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 1,
            hidden: vec![1],
            weight_bound: 2.0,
            ..NetworkSpec::default()
        };
        // v, w, theta, tau, g, u (2), b (2)
        let genome = [
            9.0,
            -9.0,
            f64::INFINITY,
            0.0,
            100.0,
            1.5,
            f64::NEG_INFINITY,
            0.5,
            -0.5,
        ];
        let net = spec.decode(&genome).unwrap();
        assert_eq!(
            net.encode(),
            vec![2.0, -2.0, 2.0, 0.02, 5.0, 1.5, -2.0, 0.5, -0.5]
        );
        let mut bad = genome;
        bad[5] = f64::NAN;
        let e = spec.decode(&bad).unwrap_err();
        assert_eq!(
            e,
            BrainError::NanGene {
                index: 5,
                name: "output.weights[0][0]".into()
            }
        );
    }
}
