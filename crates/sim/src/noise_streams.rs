//! The noise streams of one run: one random stream per [`NoiseSource`], so that a source's
//! draws never depend on which other sources are fitted or how often they draw.

use crate::noise_source::NoiseSource;
use crate::rng::RngKey;
use rand::{Rng, TryRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use std::convert::Infallible;
use std::sync::OnceLock;

/// Words of a generator's buffer: the 256 bytes ChaCha makes in one go.
const WORDS: usize = 32;

/// A ChaCha generator taken 256 bytes at a time so that a word costs a load: the generator's
/// own `next_u64` walks the same words in the same order (tested).
#[derive(Clone, Debug)]
struct Words {
    rng: ChaCha8Rng,
    words: [u64; WORDS],
    next: usize,
}

impl Words {
    /// The words of `rng`, from its next one.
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

impl Words {
    /// A draw of the sampler itself, from the next word on.
    #[cold]
    #[inline(never)]
    fn sample_normal(&mut self) -> f64 {
        StandardNormal.sample(self)
    }
}

impl TryRng for Words {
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

/// Normals a stream holds ready: the most a batch of draws may ask for at once.
pub(crate) const NORMALS: usize = 64;

/// One source's stream of standard normals: the ziggurat draws of its ChaCha generator, made
/// ahead in a loop of their own. A stream is only ever asked for normals, so making them ahead
/// changes no draw (tested against the bare generator); in the step a draw is then a load, and
/// the ziggurat's rare paths (calls to `exp` and `ln`) no longer make the step's loops keep
/// their values on the stack.
#[derive(Clone, Debug)]
pub struct Stream {
    words: Words,
    /// The draws made and not yet taken are `normals[next..end]`, in order.
    normals: [f64; NORMALS],
    next: usize,
    end: usize,
}

impl Stream {
    /// The stream of `rng`, from its next word.
    fn new(rng: ChaCha8Rng) -> Self {
        Self {
            words: Words::new(rng),
            normals: [0.0; NORMALS],
            next: 0,
            end: 0,
        }
    }

    /// The next standard normal draw.
    #[inline(always)]
    fn normal(&mut self) -> f64 {
        if self.next == self.end {
            self.make(0, NORMALS);
        }
        let n = self.normals[self.next];
        self.next += 1;
        n
    }

    /// The next `n` draws (at most [`NORMALS`]), in order.
    #[inline(always)]
    fn batch(&mut self, n: usize) -> &[f64] {
        self.ready(n, NORMALS);
        let from = self.next;
        self.next += n;
        &self.normals[from..from + n]
    }

    /// Makes sure that the next `n` draws (at most [`NORMALS`]) are made: if fewer are in
    /// hand, keeps those at the front and makes draws after them until `fill` (at least `n`)
    /// are in hand.
    #[inline(always)]
    fn ready(&mut self, n: usize, fill: usize) {
        if self.end - self.next < n {
            let kept = self.end - self.next;
            if kept > 0 {
                self.normals.copy_within(self.next..self.end, 0);
            }
            self.make(kept, fill);
        }
    }

    /// Makes `normals[kept..fill]` anew, from the generator, after the `kept` draws in hand at
    /// the front, and starts from the first.
    ///
    /// Each draw tries the ziggurat's common case here, with the word index in a register:
    /// one word, one product, one comparison, as the sampler's own first step (the layers'
    /// edges read out of it by [`layer_edges`]). When that step would not accept, the word goes
    /// back and the sampler draws from it, so the draws are its own, word for word.
    ///
    /// Marked cold although [`NoiseStreams::make_ahead`] calls it every step: the calls from
    /// [`Stream::normal`] and [`Stream::batch`] are the rare ones, and without the mark
    /// `arsim-default` runs 17 more instructions per step in the same time.
    #[cold]
    #[inline(never)]
    fn make(&mut self, kept: usize, fill: usize) {
        let edges = layer_edges();
        let mut next = self.words.next;
        for n in &mut self.normals[kept..fill] {
            if next == WORDS {
                self.words.refill();
                next = 0;
            }
            let bits = self.words.words[next];
            next += 1;
            let layer = (bits & 0xff) as usize;
            let x = (f64::from_bits((bits >> 12) | TWO_TO_FOUR) - 3.0) * edges[layer];
            if x.abs() < edges[layer + 1] {
                *n = x;
            } else {
                self.words.next = next - 1;
                *n = self.words.sample_normal();
                next = self.words.next;
            }
        }
        self.words.next = next;
        self.next = 0;
        self.end = fill;
    }
}

/// The exponent bits that put a 52-bit fraction in [2, 4): how the sampler turns a word's top
/// bits into a uniform number in [-1, 1) (after subtracting 3).
const TWO_TO_FOUR: u64 = 1024 << 52;

/// The ziggurat's 257 layer edges x_i of rand_distr's `StandardNormal` (x_256 = 0), read out
/// of the sampler itself once: its first step returns u x_i when |u x_i| < x_{i+1}, for the
/// layer i in a word's low byte and u from its top bits, so a word giving u = 1/2 makes it
/// return x_i / 2 exactly (for the top layer, 255, whose first step never accepts, a second
/// word of all ones makes its wedge test accept). A test checks that the draws made with
/// them are the sampler's, so a rand_distr that changed its table would be caught.
fn layer_edges() -> &'static [f64; 257] {
    static EDGES: OnceLock<[f64; 257]> = OnceLock::new();
    EDGES.get_or_init(|| {
        let mut edges = [0.0; 257];
        for (layer, edge) in edges.iter_mut().enumerate().take(256) {
            let half = (3 << 62) | layer as u64; // u = 3.5 - 3
            let x: f64 = StandardNormal.sample(&mut Probe([half, u64::MAX], 0));
            *edge = 2.0 * x;
        }
        edges
    })
}

/// A generator that gives its words in turn, then the last one for ever.
struct Probe([u64; 2], usize);

impl TryRng for Probe {
    type Error = Infallible;

    fn try_next_u64(&mut self) -> Result<u64, Infallible> {
        let w = self.0[self.1.min(1)];
        self.1 += 1;
        Ok(w)
    }

    fn try_next_u32(&mut self) -> Result<u32, Infallible> {
        Ok(self.next_u64() as u32)
    }

    fn try_fill_bytes(&mut self, dst: &mut [u8]) -> Result<(), Infallible> {
        dst.fill(0xff);
        Ok(())
    }
}

/// Every source's stream, indexed by the source.
#[derive(Clone, Debug)]
pub(crate) struct NoiseStreams([Stream; NoiseSource::ALL.len()]);

impl NoiseStreams {
    /// Fresh streams for `key`, one per source (each from its own stream number).
    pub(crate) fn new(key: &RngKey) -> Self {
        Self(NoiseSource::ALL.map(|s| Stream::new(key.numbered(s.stream()))))
    }

    /// Makes the next `n` draws of `source` (at most [`NORMALS`]) now, if they are not made
    /// yet, and no more. The step calls this while it waits on a long computation, so that it
    /// then finds its draws made: the draws stay the same, only the time they are made moves.
    #[inline]
    pub(crate) fn make_ahead(&mut self, source: NoiseSource, n: usize) {
        debug_assert!(n <= NORMALS, "{n} draws made ahead");
        self.0[source.index()].ready(n, n);
    }

    /// A standard normal draw from `source`'s stream.
    #[inline]
    pub(crate) fn normal(&mut self, source: NoiseSource) -> f64 {
        self.0[source.index()].normal()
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
    #[inline(always)]
    pub fn normal(&mut self) -> f64 {
        match &mut self.0 {
            Some(stream) => stream.normal(),
            None => no_source(),
        }
    }

    /// The next `n` standard normal draws (at most [`NORMALS`]), in order: the same as `n`
    /// calls of [`NoiseDraws::normal`].
    ///
    /// # Panics
    /// As [`NoiseDraws::normal`], or if `n` exceeds [`NORMALS`].
    #[inline(always)]
    pub(crate) fn batch(&mut self, n: usize) -> &[f64] {
        assert!(n <= NORMALS, "a batch of {n} normal draws");
        match &mut self.0 {
            Some(stream) => stream.batch(n),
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
    fn the_layer_edges_are_marsaglias_for_256_layers() {
        // Marsaglia and Tsang's ziggurat: x_1 = r = 3.6541528853610088, the others falling to
        // x_255 = 0.2152 and x_256 = 0; x_0 = v / f(r) for the layers' common area v.
        let edges = layer_edges();
        assert!(
            (edges[1] - 3.654_152_885_361_009).abs() < 1e-12,
            "{}",
            edges[1]
        );
        assert!(
            (edges[0] - 3.910_757_959_537_09).abs() < 1e-9,
            "{}",
            edges[0]
        );
        assert!(
            (edges[255] - 0.215_241_895_913_273_8).abs() < 1e-9,
            "{}",
            edges[255]
        );
        assert_eq!(edges[256], 0.0);
        assert!(edges.windows(2).all(|w| w[0] > w[1]));
    }

    #[test]
    fn buffered_words_are_the_bare_generators_words() {
        let mut reference = ChaCha8Rng::seed_from_u64(3);
        let mut words = Words::new(ChaCha8Rng::seed_from_u64(3));
        for i in 0..1000 {
            assert_eq!(reference.next_u64(), words.next_u64(), "word {i}");
        }
    }

    #[test]
    fn a_stream_draws_what_the_bare_generator_draws_one_by_one_in_batches_or_made_ahead() {
        // Enough normals to cross many refills and to reach the ziggurat's rare tail paths;
        // batches of every size, so that some straddle the end of what is in hand, some after
        // draws made ahead.
        let mut reference = ChaCha8Rng::seed_from_u64(7);
        let mut stream = Stream::new(ChaCha8Rng::seed_from_u64(7));
        let mut drawn = 0;
        for (i, size) in (0..=NORMALS).cycle().take(6000).enumerate() {
            // Some draws made ahead first: as many as the batch asks, or fewer or more.
            match i % 4 {
                1 => stream.ready(size, size),
                2 => stream.ready(size / 2, size / 2),
                3 => stream.ready((size * 7) % (NORMALS + 1), (size * 7) % (NORMALS + 1)),
                _ => {}
            }
            let draws: Vec<f64> = if size % 3 == 0 {
                (0..size).map(|_| stream.normal()).collect()
            } else {
                stream.batch(size).to_vec()
            };
            for d in draws {
                let r: f64 = StandardNormal.sample(&mut reference);
                assert_eq!(r.to_bits(), d.to_bits(), "draw {drawn}");
                drawn += 1;
            }
        }
        assert!(drawn > 150_000, "{drawn}");
        // Far more draws one by one, through every path of the sampler many times over (the
        // wedges take about 1 draw in 100, the tail about 1 in 4000).
        for i in 0..2_000_000 {
            let r: f64 = StandardNormal.sample(&mut reference);
            assert_eq!(r.to_bits(), stream.normal().to_bits(), "draw {i}");
        }
    }
}
