//! Results on the wire: postcard bytes, which carry every bit of an `f64` (NaN included).

use serde::Serialize;
use serde::de::DeserializeOwned;

/// `value` as bytes.
pub(crate) fn encode<V: Serialize>(value: &V) -> Vec<u8> {
    match postcard::to_stdvec(value) {
        Ok(bytes) => bytes,
        Err(e) => die(&format!("cannot encode a result: {e}")),
    }
}

/// The value of `bytes`.
pub(crate) fn decode<V: DeserializeOwned>(bytes: &[u8]) -> V {
    match postcard::from_bytes(bytes) {
        Ok(value) => value,
        Err(e) => die(&format!("cannot decode a message from another rank: {e}")),
    }
}

/// Ends the whole job with `message`: a rank that cannot go on must not leave the others
/// waiting for it.
pub(crate) fn die(message: &str) -> ! {
    use mpi::traits::Communicator;
    let world = mpi::topology::SimpleCommunicator::world();
    eprintln!("error: rank {}: {message}", world.rank());
    world.abort(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_and_signed_zero_cross_unchanged() {
        let values = (
            7u64,
            vec![f64::NAN, f64::INFINITY, -0.0, 0.1 + 0.2, f64::MIN],
        );
        let back: (u64, Vec<f64>) = decode(&encode(&values));
        assert_eq!(back.0, 7);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.1), bits(&values.1));
    }

    #[test]
    fn fitness_and_descriptor_pairs_cross_unchanged() {
        // What `Evaluator::evaluate_described` maps: one (fitness, descriptor) per unit.
        let values: Vec<(f64, Vec<f64>)> = vec![
            (0.1 + 0.2, vec![-0.0, 1e-300, f64::NAN]),
            (f64::MIN, Vec::new()),
            (f64::NEG_INFINITY, vec![0.5; 40]),
        ];
        let back: Vec<(f64, Vec<f64>)> = decode(&encode(&values));
        let bits = |v: &[(f64, Vec<f64>)]| {
            v.iter()
                .map(|(f, d)| {
                    (
                        f.to_bits(),
                        d.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                    )
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&back), bits(&values));
    }
}
