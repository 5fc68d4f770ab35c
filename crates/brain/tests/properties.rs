//! Properties over random specifications, genomes and input sequences: genome and JSON round
//! trips bit for bit, bounded motor signals, clamping, and reproducible resets.

use ares_brain::{Activation, BrainError, Network, NetworkKind, NetworkSpec};
use ares_sim::{Brain, RngKey};
use proptest::prelude::*;
use proptest::sample::select;

fn spec() -> impl Strategy<Value = NetworkSpec> {
    (
        select(NetworkKind::ALL.to_vec()),
        0usize..5,
        prop::collection::vec(1usize..5, 0..3),
        1usize..6,
        select(Activation::ALL.to_vec()),
        select(Activation::ALL.to_vec()),
        0.1f64..10.0,
        (0.005f64..0.5, 0.01f64..2.0),
        (-1.0f64..3.0, 0.01f64..5.0),
    )
        .prop_map(
            |(kind, inputs, layers, n, activation, output_activation, b, (t, tw), (g, gw))| {
                let hidden = match kind {
                    NetworkKind::Feedforward => layers,
                    NetworkKind::Recurrent if layers.is_empty() => vec![n],
                    NetworkKind::Recurrent => layers,
                    NetworkKind::Ctrnn => vec![n],
                };
                NetworkSpec {
                    kind,
                    inputs,
                    hidden,
                    activation,
                    output_activation,
                    weight_bound: b,
                    time_constant: [t, t + tw],
                    gain: [g, g + gw],
                }
            },
        )
}

/// A gene in [lo, hi], often exactly a bound or -0.0.
fn gene(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (0u8..10, lo..=hi).prop_map(move |(c, x)| match c {
        0 => lo,
        1 => hi,
        2 if lo <= 0.0 && hi >= 0.0 => -0.0,
        _ => x,
    })
}

fn spec_and_genome() -> impl Strategy<Value = (NetworkSpec, Vec<f64>)> {
    spec().prop_flat_map(|spec| {
        let genes: Vec<_> = spec
            .bounds()
            .into_iter()
            .map(|(lo, hi)| gene(lo, hi))
            .collect();
        (Just(spec), genes)
    })
}

/// A reading: mostly ordinary, sometimes NaN or infinite.
fn reading() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -2.0f64..2.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
    ]
}

fn readings() -> impl Strategy<Value = Vec<Vec<f64>>> {
    prop::collection::vec(prop::collection::vec(reading(), 0..6), 1..25)
}

fn bits(xs: &[f64]) -> Vec<u64> {
    xs.iter().map(|x| x.to_bits()).collect()
}

/// Every step's signals and activations, as bits.
fn trace(net: &mut Network, readings: &[Vec<f64>], dt: f64) -> Vec<Vec<u64>> {
    readings
        .iter()
        .map(|r| {
            let mut row = bits(&net.step(r, dt));
            row.extend(bits(net.activations()));
            row
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn genome_round_trips_bit_for_bit((spec, genome) in spec_and_genome()) {
        prop_assert!(spec.check().is_ok());
        prop_assert_eq!(genome.len(), spec.genome_len());
        let net = spec.decode(&genome).unwrap();
        prop_assert_eq!(bits(&net.encode()), bits(&genome));
        prop_assert_eq!(bits(net.genome()), bits(&genome));
        let again = spec.decode(&net.encode()).unwrap();
        prop_assert_eq!(&again, &net);
        prop_assert_eq!(net.spec(), &spec);
        let hidden: usize = spec.hidden.iter().sum();
        prop_assert_eq!(net.neuron_count(), hidden + 2);
    }

    #[test]
    fn json_round_trips_and_steps_identically(
        (spec, genome) in spec_and_genome(),
        readings in readings(),
        dt in 0.001f64..0.05,
    ) {
        let mut net = spec.decode(&genome).unwrap();
        let text = serde_json::to_string(&net).unwrap();
        let mut back: Network = serde_json::from_str(&text).unwrap();
        prop_assert_eq!(&back, &net);
        prop_assert_eq!(bits(&back.encode()), bits(&genome));
        prop_assert_eq!(trace(&mut back, &readings, dt), trace(&mut net, &readings, dt));

        // A stepped network is written without its state: read back, it steps as after a reset.
        let mut back: Network = serde_json::from_str(&serde_json::to_string(&net).unwrap()).unwrap();
        net.reset(&RngKey::default());
        prop_assert_eq!(trace(&mut back, &readings, dt), trace(&mut net, &readings, dt));
    }

    #[test]
    fn signals_stay_in_range_and_state_finite(
        (spec, genome) in spec_and_genome(),
        readings in readings(),
        dt in 0.0f64..0.1,
    ) {
        let mut net = spec.decode(&genome).unwrap();
        for r in &readings {
            let signals = net.step(r, dt);
            for s in signals {
                prop_assert!(s.is_finite() && (-1.0..=1.0).contains(&s), "signal {}", s);
            }
            prop_assert_eq!(net.activations().len(), net.neuron_count());
            prop_assert!(net.activations().iter().all(|a| a.is_finite()));
        }
    }

    #[test]
    fn reset_makes_runs_repeat(
        (spec, genome) in spec_and_genome(),
        readings in readings(),
    ) {
        let mut net = spec.decode(&genome).unwrap();
        let first = trace(&mut net, &readings, 0.01);
        net.reset(&RngKey::from_seed(7));
        prop_assert_eq!(trace(&mut net, &readings, 0.01), first);
    }

    #[test]
    fn out_of_bounds_genes_are_clamped(
        (spec, genome) in spec_and_genome(),
        scale in 1.0f64..4.0,
    ) {
        let wild: Vec<f64> = genome.iter().map(|g| g * scale + (scale - 1.0)).collect();
        let net = spec.decode(&wild).unwrap();
        let clamped: Vec<f64> = wild
            .iter()
            .zip(spec.bounds())
            .map(|(g, (lo, hi))| g.clamp(lo, hi))
            .collect();
        prop_assert_eq!(bits(&net.encode()), bits(&clamped));
    }

    #[test]
    fn wrong_lengths_are_errors((spec, genome) in spec_and_genome(), cut in 1usize..4) {
        let len = genome.len();
        let mut longer = genome.clone();
        longer.extend(std::iter::repeat_n(0.0, cut));
        let shorter = &genome[..len.saturating_sub(cut)];
        for g in [&longer[..], shorter] {
            let e = spec.decode(g).unwrap_err();
            prop_assert_eq!(
                e,
                BrainError::GenomeLength { kind: spec.kind.name(), expected: len, found: g.len() }
            );
        }
    }
}
