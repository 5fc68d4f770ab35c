//! The JSON form of a [`Network`]: its specification and its parameters as named matrices
//! (one row per receiving neuron) and vectors.

use crate::error::BrainError;
use crate::kind::NetworkKind;
use crate::layout::{GenomeSegment, SegmentShape};
use crate::network::Network;
use crate::spec::NetworkSpec;
use serde::{Deserialize, Serialize};

/// A network as it is written to and read from a file.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct NetworkFile {
    spec: NetworkSpec,
    /// Feedforward and recurrent: the hidden layers.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    layers: Vec<LayerFile>,
    /// CTRNN: the neurons.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ctrnn: Option<CtrnnFile>,
    /// The two motor neurons.
    output: OutputFile,
}

/// A hidden layer.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerFile {
    weights: Vec<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    recurrent: Option<Vec<Vec<f64>>>,
    biases: Vec<f64>,
}

/// A CTRNN's neurons.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CtrnnFile {
    input_weights: Vec<Vec<f64>>,
    weights: Vec<Vec<f64>>,
    biases: Vec<f64>,
    time_constants: Vec<f64>,
    gains: Vec<f64>,
}

/// The output layer.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct OutputFile {
    weights: Vec<Vec<f64>>,
    biases: Vec<f64>,
}

/// One block's values in a file, in genome order.
enum Slot<'a> {
    Matrix(&'a [Vec<f64>]),
    Vector(&'a [f64]),
}

/// Reads the blocks of `network`'s genes in layout order.
struct Reader<'a> {
    genes: &'a [f64],
    segments: std::vec::IntoIter<GenomeSegment>,
}

impl Reader<'_> {
    fn next(&mut self) -> &[f64] {
        let segment = self.segments.next().expect("the layout has every block");
        &self.genes[segment.range()]
    }

    fn matrix(&mut self) -> Vec<Vec<f64>> {
        let segment = self.segments.next().expect("the layout has every block");
        let genes = &self.genes[segment.range()];
        match segment.shape {
            SegmentShape::Matrix { rows, cols } => (0..rows)
                .map(|r| genes[r * cols..(r + 1) * cols].to_vec())
                .collect(),
            SegmentShape::Vector { .. } => unreachable!("a matrix block"),
        }
    }

    fn vector(&mut self) -> Vec<f64> {
        self.next().to_vec()
    }
}

impl From<&Network> for NetworkFile {
    fn from(network: &Network) -> Self {
        let spec = network.spec().clone();
        let mut r = Reader {
            genes: network.genome(),
            segments: spec.layout().into_iter(),
        };
        let mut layers = Vec::new();
        let mut ctrnn = None;
        match spec.kind {
            NetworkKind::Feedforward | NetworkKind::Recurrent => {
                for _ in &spec.hidden {
                    layers.push(LayerFile {
                        weights: r.matrix(),
                        recurrent: (spec.kind == NetworkKind::Recurrent).then(|| r.matrix()),
                        biases: r.vector(),
                    });
                }
            }
            NetworkKind::Ctrnn => {
                ctrnn = Some(CtrnnFile {
                    input_weights: r.matrix(),
                    weights: r.matrix(),
                    biases: r.vector(),
                    time_constants: r.vector(),
                    gains: r.vector(),
                });
            }
        }
        let output = OutputFile {
            weights: r.matrix(),
            biases: r.vector(),
        };
        NetworkFile {
            spec,
            layers,
            ctrnn,
            output,
        }
    }
}

/// Appends `slot`'s values to `genes` after checking its shape and every value against
/// `segment`.
fn push(genes: &mut Vec<f64>, segment: &GenomeSegment, slot: Slot<'_>) -> Result<(), BrainError> {
    let start = genes.len();
    match (segment.shape, slot) {
        (SegmentShape::Matrix { rows, cols }, Slot::Matrix(m)) => {
            let bad_row = m.iter().position(|row| row.len() != cols);
            if m.len() != rows || bad_row.is_some() {
                let found = match bad_row {
                    Some(r) if m.len() == rows => {
                        format!("found row {r} with {} numbers", m[r].len())
                    }
                    _ => format!("found {} rows", m.len()),
                };
                return Err(BrainError::invalid(
                    segment.name.clone(),
                    format!(
                        "the spec makes this {rows} rows (receiving neurons) of {cols} numbers \
                         (senders); {found}"
                    ),
                ));
            }
            for row in m {
                genes.extend_from_slice(row);
            }
        }
        (SegmentShape::Vector { len }, Slot::Vector(v)) => {
            if v.len() != len {
                return Err(BrainError::invalid(
                    segment.name.clone(),
                    format!("the spec makes this {len} numbers; found {}", v.len()),
                ));
            }
            genes.extend_from_slice(v);
        }
        _ => unreachable!("slots follow the layout"),
    }
    let (lo, hi) = segment.bounds;
    for (offset, &g) in genes[start..].iter().enumerate() {
        if !(lo..=hi).contains(&g) {
            return Err(BrainError::invalid(
                segment.gene_name(offset),
                format!("{g} is outside [{lo}, {hi}], the bounds the spec sets for it"),
            ));
        }
    }
    Ok(())
}

impl TryFrom<NetworkFile> for Network {
    type Error = BrainError;

    fn try_from(file: NetworkFile) -> Result<Self, BrainError> {
        let spec = file.spec;
        spec.check()?;
        let layered = spec.kind != NetworkKind::Ctrnn;
        let want_layers = if layered { spec.hidden.len() } else { 0 };
        if file.layers.len() != want_layers {
            return Err(BrainError::invalid(
                "layers",
                format!(
                    "a {} network with hidden = {:?} has {want_layers} hidden layers; found {}",
                    spec.kind,
                    spec.hidden,
                    file.layers.len()
                ),
            ));
        }
        if file.ctrnn.is_some() == layered {
            return Err(BrainError::invalid(
                "ctrnn",
                format!(
                    "a {} network {}",
                    spec.kind,
                    if layered {
                        "has no ctrnn block"
                    } else {
                        "needs one"
                    }
                ),
            ));
        }
        let mut slots = Vec::new();
        for (l, layer) in file.layers.iter().enumerate() {
            slots.push(Slot::Matrix(&layer.weights));
            match (&layer.recurrent, spec.kind == NetworkKind::Recurrent) {
                (Some(r), true) => slots.push(Slot::Matrix(r)),
                (None, false) => {}
                (_, recurrent) => {
                    return Err(BrainError::invalid(
                        format!("layers[{l}].recurrent"),
                        if recurrent {
                            "a recurrent network needs the recurrent weights of every layer"
                        } else {
                            "only a recurrent network has recurrent weights"
                        },
                    ));
                }
            }
            slots.push(Slot::Vector(&layer.biases));
        }
        if let Some(c) = &file.ctrnn {
            slots.push(Slot::Matrix(&c.input_weights));
            slots.push(Slot::Matrix(&c.weights));
            slots.push(Slot::Vector(&c.biases));
            slots.push(Slot::Vector(&c.time_constants));
            slots.push(Slot::Vector(&c.gains));
        }
        slots.push(Slot::Matrix(&file.output.weights));
        slots.push(Slot::Vector(&file.output.biases));
        let layout = spec.layout();
        debug_assert_eq!(layout.len(), slots.len());
        let mut genes = Vec::with_capacity(spec.genome_len());
        for (segment, slot) in layout.iter().zip(slots) {
            push(&mut genes, segment, slot)?;
        }
        Ok(Network::from_checked(spec, genes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{Value, json};

    fn recurrent() -> Network {
        let spec = NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 2,
            hidden: vec![2],
            ..NetworkSpec::default()
        };
        let genome: Vec<f64> = (0..spec.genome_len())
            .map(|i| i as f64 / 8.0 - 1.0)
            .collect();
        spec.decode(&genome).unwrap()
    }

    fn read(value: &Value) -> Result<Network, String> {
        serde_json::from_value::<Network>(value.clone()).map_err(|e| e.to_string())
    }

    #[test]
    fn the_json_names_every_block_with_rows_per_neuron() {
        let v = serde_json::to_value(recurrent()).unwrap();
        assert_eq!(v["spec"]["kind"], "recurrent");
        assert_eq!(v["spec"]["activation"], "tanh");
        assert_eq!(
            v["layers"][0]["weights"],
            json!([[-1.0, -0.875], [-0.75, -0.625]])
        );
        assert_eq!(
            v["layers"][0]["recurrent"],
            json!([[-0.5, -0.375], [-0.25, -0.125]])
        );
        assert_eq!(v["layers"][0]["biases"], json!([0.0, 0.125]));
        assert_eq!(v["output"]["weights"], json!([[0.25, 0.375], [0.5, 0.625]]));
        assert_eq!(v["output"]["biases"], json!([0.75, 0.875]));
        assert!(v.get("ctrnn").is_none());

        let spec = NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 1,
            hidden: vec![2],
            ..NetworkSpec::default()
        };
        let genome = [
            0.1, 0.2, 1.0, 2.0, 3.0, 4.0, -1.0, -2.0, 0.5, 0.25, 1.5, 2.5, 9.0, 8.0, 7.0, 6.0, 0.0,
            0.5,
        ];
        let v = serde_json::to_value(spec.decode(&genome).unwrap()).unwrap();
        assert!(v.get("layers").is_none());
        assert_eq!(v["ctrnn"]["input_weights"], json!([[0.1], [0.2]]));
        assert_eq!(v["ctrnn"]["weights"], json!([[1.0, 2.0], [3.0, 4.0]]));
        assert_eq!(v["ctrnn"]["biases"], json!([-1.0, -2.0]));
        assert_eq!(v["ctrnn"]["time_constants"], json!([0.5, 0.25]));
        assert_eq!(v["ctrnn"]["gains"], json!([1.5, 2.5]));
        assert_eq!(v["output"]["weights"], json!([[5.0, 5.0], [5.0, 5.0]])); // clamped to 5
        assert_eq!(v["output"]["biases"], json!([0.0, 0.5]));
    }

    #[test]
    fn reading_checks_shapes_bounds_and_blocks() {
        let good = serde_json::to_value(recurrent()).unwrap();
        assert_eq!(read(&good).unwrap(), recurrent());

        let mut v = good.clone();
        v["layers"][0]["weights"] = json!([[0.0, 0.0]]);
        let e = read(&v).unwrap_err();
        assert!(e.contains("key `layers[0].weights`"), "{e}");
        assert!(e.contains("2 rows (receiving neurons) of 2 numbers"), "{e}");
        assert!(e.contains("found 1 rows"), "{e}");

        let mut v = good.clone();
        v["output"]["weights"][1] = json!([0.0, 0.0, 0.0]);
        let e = read(&v).unwrap_err();
        assert!(
            e.contains("output.weights") && e.contains("found row 1 with 3 numbers"),
            "{e}"
        );

        let mut v = good.clone();
        v["layers"][0]["recurrent"][1][0] = json!(5.5);
        let e = read(&v).unwrap_err();
        assert!(
            e.contains("layers[0].recurrent[1][0]") && e.contains("5.5 is outside [-5, 5]"),
            "{e}"
        );

        let mut v = good.clone();
        v["layers"][0]["biases"] = json!([0.0]);
        let e = read(&v).unwrap_err();
        assert!(
            e.contains("layers[0].biases") && e.contains("2 numbers; found 1"),
            "{e}"
        );

        let mut v = good.clone();
        v["layers"][0].as_object_mut().unwrap().remove("recurrent");
        let e = read(&v).unwrap_err();
        assert!(e.contains("layers[0].recurrent"), "{e}");

        let mut v = good.clone();
        v["spec"]["kind"] = json!("feedforward");
        let e = read(&v).unwrap_err();
        assert!(e.contains("only a recurrent network"), "{e}");

        let mut v = good.clone();
        v["spec"]["hidden"] = json!([2, 2]);
        let e = read(&v).unwrap_err();
        assert!(e.contains("key `layers`") && e.contains("found 1"), "{e}");

        let mut v = good.clone();
        v["spec"]["weight_bound"] = json!(-1.0);
        let e = read(&v).unwrap_err();
        assert!(e.contains("brain.weight_bound"), "{e}");

        let mut v = good.clone();
        v["output"]["gains"] = json!([1.0]);
        let e = read(&v).unwrap_err();
        assert!(e.contains("gains"), "{e}");

        let mut v = good;
        v["spec"]["kind"] = json!("ctrnn");
        v["spec"]["hidden"] = json!([2]);
        v.as_object_mut().unwrap().remove("layers");
        let e = read(&v).unwrap_err();
        assert!(e.contains("key `ctrnn`") && e.contains("needs one"), "{e}");
    }
}
