//! A checked spec decodes exactly what the spec decodes, without checking it again.

use ares_brain::{NetworkKind, NetworkSpec};
use ares_sim::Brain;
use proptest::prelude::*;

fn spec(kind: NetworkKind) -> NetworkSpec {
    NetworkSpec {
        kind,
        inputs: 3,
        hidden: vec![4],
        ..NetworkSpec::default()
    }
}

proptest! {
    #[test]
    fn checked_decoding_is_decoding(genes in prop::collection::vec(-8.0f64..8.0, 64), k in 0usize..3) {
        let kind = [NetworkKind::Feedforward, NetworkKind::Recurrent, NetworkKind::Ctrnn][k];
        let spec = spec(kind);
        let checked = spec.checked().unwrap();
        let genome = &genes[..spec.genome_len().min(genes.len())];
        prop_assume!(genome.len() == spec.genome_len());
        let (mut a, mut b) = (spec.decode(genome).unwrap(), checked.decode(genome).unwrap());
        prop_assert_eq!(&a, &b);
        // The same activations, step for step.
        for step in 0..5 {
            let input = [0.1 * step as f64, -0.3, 0.7];
            let (oa, ob) = (a.step(&input, 0.01), b.step(&input, 0.01));
            prop_assert_eq!(oa[0].to_bits(), ob[0].to_bits());
            prop_assert_eq!(oa[1].to_bits(), ob[1].to_bits());
        }
    }
}

#[test]
fn checked_decoding_refuses_what_decoding_refuses() {
    let spec = spec(NetworkKind::Feedforward);
    let checked = spec.checked().unwrap();
    let n = spec.genome_len();
    assert_eq!(checked.genome_len(), n);
    assert!(checked.decode(&vec![0.0; n + 1]).is_err());
    let mut nan = vec![0.0; n];
    nan[3] = f64::NAN;
    assert_eq!(
        checked.decode(&nan).unwrap_err().to_string(),
        spec.decode(&nan).unwrap_err().to_string()
    );
    let bad = NetworkSpec {
        hidden: vec![0],
        ..spec
    };
    assert!(bad.checked().is_err());
}
