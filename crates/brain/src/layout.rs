//! Where each parameter of a network sits in its genome.

use crate::kind::NetworkKind;
use crate::spec::NetworkSpec;
use std::ops::Range;

/// The shape of a [`GenomeSegment`]: a weight matrix or a vector.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentShape {
    /// A matrix stored row-major: one row per receiving neuron, one column per sending input or
    /// neuron, in order.
    Matrix {
        /// Number of rows (receiving neurons).
        rows: usize,
        /// Number of columns (senders).
        cols: usize,
    },
    /// A vector, one entry per neuron.
    Vector {
        /// Number of entries.
        len: usize,
    },
}

/// One block of consecutive genes: a weight matrix, a bias vector, or a CTRNN's time
/// constants or gains. [`NetworkSpec::layout`] lists them in genome order.
#[derive(Clone, Debug, PartialEq)]
pub struct GenomeSegment {
    /// The block's path in the network's JSON form, e.g. `layers[0].weights`,
    /// `layers[1].recurrent`, `ctrnn.time_constants`, `output.biases`.
    pub name: String,
    /// Index of the block's first gene in the genome.
    pub start: usize,
    /// The block's shape.
    pub shape: SegmentShape,
    /// The closed interval every gene of the block lies in.
    pub bounds: (f64, f64),
}

impl GenomeSegment {
    /// Number of genes in the block.
    pub fn len(&self) -> usize {
        match self.shape {
            SegmentShape::Matrix { rows, cols } => rows.saturating_mul(cols),
            SegmentShape::Vector { len } => len,
        }
    }

    /// Whether the block has no genes (a matrix of a network with no inputs).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The block's genes' indices in the genome.
    pub fn range(&self) -> Range<usize> {
        self.start..self.start.saturating_add(self.len())
    }

    /// The name of the gene `offset` places into the block, e.g. `layers[0].weights[1][2]`
    /// (row 1, column 2) or `output.biases[0]`.
    pub fn gene_name(&self, offset: usize) -> String {
        match self.shape {
            SegmentShape::Matrix { cols, .. } if cols > 0 => {
                format!("{}[{}][{}]", self.name, offset / cols, offset % cols)
            }
            _ => format!("{}[{offset}]", self.name),
        }
    }
}

/// Builds the list of segments, block after block.
struct Builder {
    segments: Vec<GenomeSegment>,
    next: usize,
}

impl Builder {
    fn push(&mut self, name: String, shape: SegmentShape, bounds: (f64, f64)) {
        let segment = GenomeSegment {
            name,
            start: self.next,
            shape,
            bounds,
        };
        self.next = self.next.saturating_add(segment.len());
        self.segments.push(segment);
    }

    fn matrix(&mut self, name: String, rows: usize, cols: usize, bounds: (f64, f64)) {
        self.push(name, SegmentShape::Matrix { rows, cols }, bounds);
    }

    fn vector(&mut self, name: String, len: usize, bounds: (f64, f64)) {
        self.push(name, SegmentShape::Vector { len }, bounds);
    }
}

/// The segments of `spec`'s genome in order (see the crate documentation). Sizes saturate
/// instead of overflowing, so an unchecked specification never panics here.
pub(crate) fn layout(spec: &NetworkSpec) -> Vec<GenomeSegment> {
    let b = spec.weight_bound;
    let w = (-b, b);
    let mut out = Builder {
        segments: Vec::new(),
        next: 0,
    };
    let last = match spec.kind {
        NetworkKind::Feedforward | NetworkKind::Recurrent => {
            let mut senders = spec.inputs;
            for (l, &n) in spec.hidden.iter().enumerate() {
                out.matrix(format!("layers[{l}].weights"), n, senders, w);
                if spec.kind == NetworkKind::Recurrent {
                    out.matrix(format!("layers[{l}].recurrent"), n, n, w);
                }
                out.vector(format!("layers[{l}].biases"), n, w);
                senders = n;
            }
            senders
        }
        NetworkKind::Ctrnn => {
            let n = spec.hidden.first().copied().unwrap_or(0);
            out.matrix("ctrnn.input_weights".into(), n, spec.inputs, w);
            out.matrix("ctrnn.weights".into(), n, n, w);
            out.vector("ctrnn.biases".into(), n, w);
            let tau = (spec.time_constant[0], spec.time_constant[1]);
            out.vector("ctrnn.time_constants".into(), n, tau);
            out.vector("ctrnn.gains".into(), n, (spec.gain[0], spec.gain[1]));
            n
        }
    };
    out.matrix("output.weights".into(), 2, last, w);
    out.vector("output.biases".into(), 2, w);
    out.segments
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Activation;

    fn names_and_ranges(spec: &NetworkSpec) -> Vec<(String, Range<usize>)> {
        spec.layout()
            .into_iter()
            .map(|s| (s.name.clone(), s.range()))
            .collect()
    }

    #[test]
    fn feedforward_blocks_follow_the_layers() {
        let spec = NetworkSpec {
            inputs: 3,
            hidden: vec![4, 2],
            ..NetworkSpec::default()
        };
        let expected = [
            ("layers[0].weights", 0..12),
            ("layers[0].biases", 12..16),
            ("layers[1].weights", 16..24),
            ("layers[1].biases", 24..26),
            ("output.weights", 26..30),
            ("output.biases", 30..32),
        ];
        let got = names_and_ranges(&spec);
        assert_eq!(got.len(), expected.len());
        for ((name, range), (want_name, want_range)) in got.iter().zip(expected) {
            assert_eq!((name.as_str(), range.clone()), (want_name, want_range));
        }
        assert_eq!(spec.genome_len(), 32);
    }

    #[test]
    fn recurrent_weights_follow_each_layers_input_weights() {
        let spec = NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 2,
            hidden: vec![3],
            ..NetworkSpec::default()
        };
        let got = names_and_ranges(&spec);
        assert_eq!(got[0], ("layers[0].weights".into(), 0..6));
        assert_eq!(got[1], ("layers[0].recurrent".into(), 6..15));
        assert_eq!(got[2], ("layers[0].biases".into(), 15..18));
        assert_eq!(got[3], ("output.weights".into(), 18..24));
        assert_eq!(got[4], ("output.biases".into(), 24..26));
        assert_eq!(spec.genome_len(), 26);
    }

    #[test]
    fn ctrnn_blocks_and_bounds() {
        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 2,
            hidden: vec![3],
            activation: Activation::Logistic,
            weight_bound: 4.0,
            time_constant: [0.05, 0.5],
            gain: [1.0, 2.0],
            ..NetworkSpec::default()
        };
        let got = names_and_ranges(&spec);
        let want = [
            ("ctrnn.input_weights", 0..6),
            ("ctrnn.weights", 6..15),
            ("ctrnn.biases", 15..18),
            ("ctrnn.time_constants", 18..21),
            ("ctrnn.gains", 21..24),
            ("output.weights", 24..30),
            ("output.biases", 30..32),
        ];
        for ((name, range), (want_name, want_range)) in got.iter().zip(want) {
            assert_eq!((name.as_str(), range.clone()), (want_name, want_range));
        }
        let bounds = spec.bounds();
        assert_eq!(bounds.len(), 32);
        assert_eq!(bounds[0], (-4.0, 4.0));
        assert_eq!(bounds[17], (-4.0, 4.0));
        assert_eq!(bounds[18], (0.05, 0.5));
        assert_eq!(bounds[20], (0.05, 0.5));
        assert_eq!(bounds[21], (1.0, 2.0));
        assert_eq!(bounds[23], (1.0, 2.0));
        assert_eq!(bounds[24], (-4.0, 4.0));
        assert_eq!(bounds[31], (-4.0, 4.0));
    }

    #[test]
    fn gene_names_give_row_and_column() {
        let spec = NetworkSpec {
            inputs: 3,
            ..NetworkSpec::default()
        };
        let layout = spec.layout();
        assert_eq!(layout[0].gene_name(4), "output.weights[1][1]");
        assert_eq!(layout[1].gene_name(1), "output.biases[1]");
    }
}
