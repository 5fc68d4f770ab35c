//! [`digest`]: what ranks compare to agree that they hold the same inputs.

/// A 64-bit FNV-1a hash of `bytes`: the same on every machine and build, so ranks can compare
/// their inputs by sending eight bytes.
pub fn digest(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// A version string in a fixed-size record (so that ranks of any version can gather it).
#[cfg_attr(not(feature = "mpi"), allow(dead_code))]
pub(crate) const VERSION_BYTES: usize = 48;

/// `version` padded (or cut) to [`VERSION_BYTES`].
#[cfg_attr(not(feature = "mpi"), allow(dead_code))]
pub(crate) fn version_record(version: &str) -> [u8; VERSION_BYTES] {
    let mut record = [0u8; VERSION_BYTES];
    let n = version.len().min(VERSION_BYTES);
    record[..n].copy_from_slice(&version.as_bytes()[..n]);
    record
}

/// The version in a record.
#[cfg_attr(not(feature = "mpi"), allow(dead_code))]
pub(crate) fn version_of(record: &[u8]) -> String {
    let end = record.iter().position(|&b| b == 0).unwrap_or(record.len());
    String::from_utf8_lossy(&record[..end]).into_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn digests_are_fnv1a_and_versions_round_trip() {
        assert_eq!(digest(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(digest(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_ne!(digest(b"ab"), digest(b"ba"));
        assert_eq!(version_of(&version_record("0.1.0")), "0.1.0");
    }
}
