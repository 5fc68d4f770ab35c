//! The noise streams of one run: one random stream per [`NoiseSource`], so that a source's
//! draws never depend on which other sources are fitted or how often they draw.

use crate::noise_source::NoiseSource;
use crate::rng::RngKey;
use rand::{Rng, TryRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::convert::Infallible;

/// Words of a stream's buffer: the 256 bytes ChaCha makes in one go.
const WORDS: usize = 32;

/// One source's ChaCha stream, taken 256 bytes at a time so that a draw costs a load: the
/// generator's own `next_u64` walks the same words in the same order (tested), so the normal
/// draws, which take only whole words, are those of the bare generator.
#[derive(Clone, Debug)]
pub struct Stream {
    rng: ChaCha8Rng,
    words: [u64; WORDS],
    next: usize,
}

impl Stream {
    /// The stream of `rng`, from its next word.
    fn new(rng: ChaCha8Rng) -> Self {
        Self {
            rng,
            words: [0; WORDS],
            next: WORDS,
        }
    }

    #[cold]
    fn refill(&mut self) {
        let mut bytes = [0u8; WORDS * 8];
        self.rng.fill_bytes(&mut bytes);
        for (w, b) in self.words.iter_mut().zip(bytes.chunks_exact(8)) {
            *w = u64::from_le_bytes(b.try_into().expect("8 bytes"));
        }
        self.next = 0;
    }
}

impl TryRng for Stream {
    type Error = Infallible;

    #[inline]
    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        if self.next == WORDS {
            self.refill();
        }
        let w = self.words[self.next];
        self.next += 1;
        Ok(w)
    }

    /// The low half of the next word (the normal draws never ask for one).
    #[inline]
    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok(self.next_u64() as u32)
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        for chunk in dst.chunks_mut(8) {
            chunk.copy_from_slice(&self.next_u64().to_le_bytes()[..chunk.len()]);
        }
        Ok(())
    }
}

/// Every source's stream, indexed by the source.
#[derive(Clone, Debug)]
pub(crate) struct NoiseStreams([Stream; NoiseSource::ALL.len()]);

impl NoiseStreams {
    /// Fresh streams for `key`, one per source (each from its own [`crate::Purpose`]).
    pub(crate) fn new(key: &RngKey) -> Self {
        Self(NoiseSource::ALL.map(|s| Stream::new(key.stream(s.purpose()))))
    }

    /// A standard normal draw from `source`'s stream.
    #[inline]
    pub(crate) fn normal(&mut self, source: NoiseSource) -> f64 {
        StandardNormal.sample(&mut self.0[source.index()])
    }

    /// The draws a sensor with noise source `source` may take (none if it has no source).
    #[inline]
    pub(crate) fn draws(&mut self, source: Option<NoiseSource>) -> NoiseDraws<'_> {
        NoiseDraws(source.map(|s| &mut self.0[s.index()]))
    }
}

/// One sensor's access to the stream of its own noise source, and to no other.
#[derive(Debug)]
pub struct NoiseDraws<'a>(Option<&'a mut Stream>);

impl NoiseDraws<'_> {
    /// The next standard normal draw of the sensor's source.
    ///
    /// # Panics
    /// If the sensor's kind declares no noise source ([`crate::sensors::SensorKind::NOISE`]).
    #[inline]
    pub fn normal(&mut self) -> f64 {
        match &mut self.0 {
            Some(rng) => StandardNormal.sample(*rng),
            None => no_source(),
        }
    }
}

#[cold]
fn no_source() -> ! {
    panic!("a sensor drew noise without declaring a noise source")
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn a_buffered_stream_draws_what_the_bare_generator_draws() {
        // Enough normals to cross many refills and to reach the ziggurat's rare tail paths.
        let bare = || ChaCha8Rng::seed_from_u64(7);
        let mut reference = bare();
        let mut buffered = Stream::new(bare());
        for i in 0..200_000 {
            let a: f64 = StandardNormal.sample(&mut reference);
            let b: f64 = StandardNormal.sample(&mut buffered);
            assert_eq!(a.to_bits(), b.to_bits(), "draw {i}");
        }
        assert_eq!(reference.next_u64(), buffered.next_u64());
    }
}
