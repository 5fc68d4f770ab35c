//! The noise streams of one run: one random stream per [`NoiseSource`], so that a source's
//! draws never depend on which other sources are fitted or how often they draw.

use crate::noise_source::NoiseSource;
use crate::rng::RngKey;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Every source's stream, indexed by the source.
#[derive(Clone, Debug)]
pub(crate) struct NoiseStreams([ChaCha8Rng; NoiseSource::ALL.len()]);

impl NoiseStreams {
    /// Fresh streams for `key`, one per source (each from its own [`crate::Purpose`]).
    pub(crate) fn new(key: &RngKey) -> Self {
        Self(NoiseSource::ALL.map(|s| key.stream(s.purpose())))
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
pub struct NoiseDraws<'a>(Option<&'a mut ChaCha8Rng>);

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
