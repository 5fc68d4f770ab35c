//! [`MapElites`]: MAP-Elites on a grid archive (`map-elites`, Mouret and Clune 2015) or on
//! the Voronoi cells of k-means centroids (`cvt-map-elites`, Vassiliades et al. 2018), with
//! Gaussian or iso+line-DD variation (Vassiliades and Mouret 2018).

mod cvt;
mod params;

pub use cvt::kmeans_centroids;
pub use params::{Cells, CvtMapElitesParams, Init, MAX_CELLS, MapElitesParams, Variation};
pub(crate) use params::{MAX_BATCH, check_count, check_offset, invalid};

use ares_rng::{Purpose, RngKey};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::archive::Added;
use crate::bounds::check_bounds;
use crate::optimizers::ga::uniform_gene;
use crate::{Archive, ArchiveView, DescriptorSpace, EvoError, Optimizer, QdStats, Tessellation};
use params::Breeding;

/// The state of a MAP-Elites run between generations: its archive.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MapElitesState {
    /// The elites.
    pub archive: Archive,
}

/// MAP-Elites over genomes with per-gene bounds and a behaviour descriptor space.
///
/// Generation 0 evaluates `initial` genomes drawn uniformly within the gene bounds (or around
/// 0, see [`Init`]); each later
/// generation `batch` genomes, each a variation of an elite chosen uniformly among the
/// archive's (in the archive's order). Told the fitness and descriptors, each genome in turn
/// (in the order asked) enters its cell if the cell is empty or it beats the cell's elite
/// strictly. A genome whose fitness came out non-finite or whose descriptor does not fit the
/// space is not placed. (A generation whose archive is still empty, all genomes having failed,
/// draws `batch` random genomes again.)
///
/// # Determinism
///
/// Random genome `i` of generation `g` draws its genes from `(seed, Initialisation, g, i)`
/// (uniforms, or normals with `init = "zero"`);
/// variation `i` of generation `g` draws from `(seed, Breeding, g, i)`, in order: the elite
/// (one uniform integer below the archive's size), for iso+line-DD the second elite, then the
/// normal deviates gene by gene (iso+line-DD: one per gene, then one for the line). CVT's
/// centroids are a pure function of the seed and the keys ([`kmeans_centroids`]).
#[derive(Clone, Debug, PartialEq)]
pub struct MapElites {
    kind: &'static str,
    breeding: Breeding,
    bounds: Vec<(f64, f64)>,
    space: DescriptorSpace,
    seed: u64,
    tessellation: Tessellation,
}

impl MapElites {
    /// MAP-Elites on a grid (`kind = "map-elites"`) with checked `params`, gene `bounds` and
    /// descriptor `space`, for master seed `seed`.
    pub fn new(
        params: MapElitesParams,
        bounds: Vec<(f64, f64)>,
        space: DescriptorSpace,
        seed: u64,
    ) -> Result<Self, EvoError> {
        params.check_described(&space)?;
        check_bounds(&bounds)?;
        let tessellation = Tessellation::Grid {
            dims: params.cells.per_dimension(space.dims()),
            bounds: space.bounds.clone(),
        };
        Ok(Self {
            kind: "map-elites",
            breeding: params.breeding(),
            bounds,
            space,
            seed,
            tessellation,
        })
    }

    /// CVT-MAP-Elites (`kind = "cvt-map-elites"`): the centroids are computed now by
    /// [`kmeans_centroids`] (once; store them with [`MapElites::centroids`] and rebuild with
    /// [`MapElites::cvt_with_centroids`] to skip the k-means).
    pub fn cvt(
        params: CvtMapElitesParams,
        bounds: Vec<(f64, f64)>,
        space: DescriptorSpace,
        seed: u64,
    ) -> Result<Self, EvoError> {
        params.check_described(&space)?;
        let centroids = kmeans_centroids(
            &space,
            params.centroids,
            params.sample_count(),
            params.iterations,
            seed,
        );
        Self::cvt_with_centroids(params, bounds, space, seed, centroids)
    }

    /// CVT-MAP-Elites with the given `centroids` (as stored in a run folder): exactly
    /// `params.centroids` of them, each of the space's dimension, finite and within its
    /// bounds.
    pub fn cvt_with_centroids(
        params: CvtMapElitesParams,
        bounds: Vec<(f64, f64)>,
        space: DescriptorSpace,
        seed: u64,
        centroids: Vec<Vec<f64>>,
    ) -> Result<Self, EvoError> {
        params.check_described(&space)?;
        check_bounds(&bounds)?;
        if centroids.len() != params.centroids {
            return Err(invalid(
                "optimizer.centroids",
                params.centroids,
                format!("the stored centroids are {} in number", centroids.len()),
            ));
        }
        if let Some(i) = centroids.iter().position(|c| {
            !space.fits(c)
                || c.iter()
                    .zip(&space.bounds)
                    .any(|(x, (lo, hi))| !(lo..=hi).contains(&x))
        }) {
            return Err(EvoError::InvalidBounds(format!(
                "centroid {i} = {:?} is not a point of the descriptor's box {:?}",
                centroids[i], space.bounds
            )));
        }
        let tessellation = Tessellation::cvt(centroids, space.bounds.clone());
        Ok(Self {
            kind: "cvt-map-elites",
            breeding: params.breeding(),
            bounds,
            space,
            seed,
            tessellation,
        })
    }

    /// How descriptors map to cells.
    pub fn tessellation(&self) -> &Tessellation {
        &self.tessellation
    }

    /// The CVT centroids (empty for a grid).
    pub fn centroids(&self) -> &[Vec<f64>] {
        self.tessellation.centroids()
    }

    /// The descriptor space.
    pub fn space(&self) -> &DescriptorSpace {
        &self.space
    }

    /// The offset of the QD-score.
    pub fn qd_offset(&self) -> f64 {
        self.breeding.qd_offset
    }

    fn key(&self, generation: u64, individual: usize) -> RngKey {
        RngKey::individual(self.seed, generation, individual as u64)
    }

    fn random_genome(&self, generation: u64, i: usize) -> Vec<f64> {
        let mut rng = self.key(generation, i).stream(Purpose::Initialisation);
        let b = &self.breeding;
        match b.init {
            Init::Uniform => self
                .bounds
                .iter()
                .map(|&b| uniform_gene(b, &mut rng))
                .collect(),
            Init::Zero => {
                let s = match b.variation {
                    Variation::Gaussian => b.sigma,
                    Variation::IsoLineDd => b.iso_sigma,
                };
                let mut genome: Vec<f64> = self
                    .bounds
                    .iter()
                    .map(|&(lo, hi)| s * (hi - lo) * normal(&mut rng))
                    .collect();
                clamp(&mut genome, &self.bounds);
                genome
            }
        }
    }

    fn vary(&self, archive: &Archive, generation: u64, i: usize) -> Vec<f64> {
        let mut rng = self.key(generation, i).stream(Purpose::Breeding);
        let elites = &archive.elites;
        let x = &elites[pick(&mut rng, elites.len())].genome;
        let b = &self.breeding;
        let mut child: Vec<f64> = match b.variation {
            Variation::Gaussian => x
                .iter()
                .zip(&self.bounds)
                .map(|(&g, &(lo, hi))| g + b.sigma * (hi - lo) * normal(&mut rng))
                .collect(),
            Variation::IsoLineDd => {
                let y = &elites[pick(&mut rng, elites.len())].genome;
                let iso: Vec<f64> = x
                    .iter()
                    .zip(&self.bounds)
                    .map(|(&g, &(lo, hi))| g + b.iso_sigma * (hi - lo) * normal(&mut rng))
                    .collect();
                let line = b.line_sigma * normal(&mut rng);
                iso.iter()
                    .zip(x.iter().zip(y))
                    .map(|(&g, (&x, &y))| g + line * (y - x))
                    .collect()
            }
        };
        clamp(&mut child, &self.bounds);
        child
    }

    /// Offers each told genome to `archive` in order (genome `i` is individual `first + i` of
    /// `generation`); what each offer did.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn place(
        tessellation: &Tessellation,
        space: &DescriptorSpace,
        archive: &mut Archive,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        descriptors: &[Vec<f64>],
        (generation, first): (u64, usize),
    ) -> Vec<Added> {
        let mut index = archive.index();
        genomes
            .iter()
            .enumerate()
            .map(|(i, genome)| {
                let f = fitness.get(i).copied().unwrap_or(f64::MIN);
                let d = descriptors.get(i).map_or(&[][..], Vec::as_slice);
                if f == f64::MIN || !f.is_finite() || !space.fits(d) {
                    return Added::Invalid;
                }
                archive.offer(
                    &mut index,
                    tessellation.cell_of(d),
                    genome,
                    f,
                    d,
                    (generation, (first + i) as u64),
                )
            })
            .collect()
    }

    /// The archive view of `archive` for an optimiser of `kind`.
    pub(crate) fn view(
        kind: &str,
        space: &DescriptorSpace,
        tessellation: &Tessellation,
        archive: &Archive,
    ) -> ArchiveView {
        ArchiveView {
            kind: kind.into(),
            space: space.clone(),
            cells: tessellation.cells(),
            grid: tessellation.grid_dims(),
            centroids: tessellation.centroids().to_vec(),
            elites: archive.elites.clone(),
        }
    }
}

/// A uniform index below `n` (one draw of a `u64`, portable).
pub(crate) fn pick(rng: &mut ChaCha8Rng, n: usize) -> usize {
    rng.random_range(0..n as u64) as usize
}

pub(crate) fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

pub(crate) fn clamp(genome: &mut [f64], bounds: &[(f64, f64)]) {
    for (g, &(lo, hi)) in genome.iter_mut().zip(bounds) {
        *g = if g.is_nan() { lo } else { g.clamp(lo, hi) };
    }
}

impl Optimizer for MapElites {
    type State = MapElitesState;

    fn kind(&self) -> &'static str {
        self.kind
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn init(&self) -> MapElitesState {
        MapElitesState::default()
    }

    fn ask(&self, state: &MapElitesState, generation: u64) -> Vec<Vec<f64>> {
        if state.archive.elites.is_empty() {
            let n = if generation == 0 {
                self.breeding.initial
            } else {
                self.breeding.batch
            };
            return (0..n).map(|i| self.random_genome(generation, i)).collect();
        }
        (0..self.breeding.batch)
            .map(|i| self.vary(&state.archive, generation, i))
            .collect()
    }

    /// # Panics
    ///
    /// Always: MAP-Elites needs descriptors ([`Optimizer::tell_described`]).
    fn tell(&self, _: MapElitesState, _: u64, _: &[Vec<f64>], _: &[f64]) -> MapElitesState {
        panic!(
            "{}: tell without descriptors; the executor calls tell_described",
            self.kind
        )
    }

    fn needs_descriptors(&self) -> bool {
        true
    }

    fn tell_described(
        &self,
        state: MapElitesState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        descriptors: &[Vec<f64>],
    ) -> MapElitesState {
        let mut state = state;
        Self::place(
            &self.tessellation,
            &self.space,
            &mut state.archive,
            genomes,
            fitness,
            descriptors,
            (generation, 0),
        );
        state
    }

    fn check_state(&self, state: &MapElitesState) -> Result<(), String> {
        state
            .archive
            .check(self.tessellation.cells(), &self.bounds, &self.space, |d| {
                self.tessellation.cell_of(d)
            })
    }

    fn archive(&self, state: &MapElitesState) -> Option<ArchiveView> {
        Some(Self::view(
            self.kind,
            &self.space,
            &self.tessellation,
            &state.archive,
        ))
    }

    fn qd_stats(&self, state: &MapElitesState) -> Option<QdStats> {
        Some(QdStats::of(
            &state.archive,
            self.tessellation.cells(),
            self.breeding.qd_offset,
        ))
    }
}

#[cfg(test)]
mod tests;
