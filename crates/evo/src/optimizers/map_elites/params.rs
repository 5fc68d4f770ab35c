//! The `[optimizer]` keys of `map-elites` ([`MapElitesParams`]) and `cvt-map-elites`
//! ([`CvtMapElitesParams`]), and their checks.

use serde::{Deserialize, Serialize};

use crate::{DescriptorSpace, EvoError};

/// The most cells an archive may have (grid cells in all, or CVT centroids).
pub const MAX_CELLS: usize = 10_000_000;

/// Cells per dimension of a grid archive: one number for every dimension, or a list with one
/// number per dimension.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Cells {
    /// The same count along every dimension.
    Each(usize),
    /// One count per dimension, in the descriptor's order.
    PerDimension(Vec<usize>),
}

impl Default for Cells {
    fn default() -> Self {
        Self::Each(10)
    }
}

impl Cells {
    /// Cells per dimension for a descriptor of `dims` dimensions (unchecked).
    pub fn per_dimension(&self, dims: usize) -> Vec<usize> {
        match self {
            Self::Each(n) => vec![*n; dims],
            Self::PerDimension(v) => v.clone(),
        }
    }

    /// Refuses counts of 0, a list of another length than the descriptor's dimensions, and
    /// more than [`MAX_CELLS`] cells in all.
    pub fn check(&self, space: &DescriptorSpace) -> Result<(), EvoError> {
        let text = match self {
            Self::Each(n) => n.to_string(),
            Self::PerDimension(v) => format!("{v:?}"),
        };
        let dims = self.per_dimension(space.dims());
        if dims.len() != space.dims() {
            return Err(invalid(
                "optimizer.cells",
                text,
                format!(
                    "a list needs one count per descriptor dimension ({}: {:?})",
                    space.dims(),
                    space.names
                ),
            ));
        }
        if dims.contains(&0) {
            return Err(invalid(
                "optimizer.cells",
                text,
                "every count must be at least 1",
            ));
        }
        let total = dims.iter().try_fold(1usize, |a, &n| a.checked_mul(n));
        if total.is_none_or(|t| t > MAX_CELLS) {
            return Err(invalid(
                "optimizer.cells",
                text,
                format!("an archive may have at most {MAX_CELLS} cells in all"),
            ));
        }
        Ok(())
    }
}

/// How MAP-Elites varies a selected elite into a new genome.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Variation {
    /// `x + sigma (hi - lo) N(0, 1)` gene by gene, clamped to the bounds.
    Gaussian,
    /// Iso+line-DD (Vassiliades and Mouret 2018): with a second elite `y`,
    /// `x + iso_sigma (hi - lo) N(0, I) + line_sigma (y - x) N(0, 1)`, clamped.
    #[default]
    IsoLineDd,
}

/// Where the first genomes start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Init {
    /// Each gene uniform within its bounds (MAP-Elites's random initial genomes).
    #[default]
    Uniform,
    /// Around the genome 0, as pyribs's emitters start from `x0 = 0`: MAP-Elites's initial
    /// genomes are `0 + s (hi - lo) N(0, 1)` gene by gene (`s` the variation's `sigma`, or
    /// `iso_sigma` for iso+line-DD), clamped to the bounds; CMA-ME's emitters start with
    /// their mean at 0 (clamped into the bounds).
    Zero,
}

/// The variation keys both MAP-Elites kinds share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Breeding {
    pub init: Init,
    pub batch: usize,
    pub initial: usize,
    pub variation: Variation,
    pub sigma: f64,
    pub iso_sigma: f64,
    pub line_sigma: f64,
    pub qd_offset: f64,
}

/// `[optimizer]` with `kind = "map-elites"`: MAP-Elites (Mouret and Clune 2015) on a grid
/// archive over the descriptor's bounds. Every key has a default; unknown keys are refused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MapElitesParams {
    /// Generations of a full run (the executor's budget). Default 100; at least 1.
    pub generations: u64,
    /// Evaluations of a full run (the executor's budget; 0: no limit). Default 0.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// Cells per descriptor dimension: a number, or a list of one per dimension. Default 10;
    /// each at least 1, at most [`MAX_CELLS`] in all.
    pub cells: Cells,
    /// Where the initial genomes start: `uniform` or `zero`. Default `uniform`.
    pub init: Init,
    /// Genomes per generation after the first. Default 100; from 1 to 1 000 000.
    pub batch: usize,
    /// Random genomes (uniform within the gene bounds) of generation 0. Default 100; from 1 to
    /// 1 000 000.
    pub initial: usize,
    /// How an elite is varied. Default `iso-line-dd`.
    pub variation: Variation,
    /// Standard deviation of the `gaussian` variation, as a fraction of each gene's width.
    /// Default 0.05; finite and above 0.
    pub sigma: f64,
    /// Isotropic standard deviation of `iso-line-dd`, as a fraction of each gene's width.
    /// Default 0.01; finite and at least 0.
    pub iso_sigma: f64,
    /// Standard deviation along the line between the two elites of `iso-line-dd`. Default
    /// 0.2; finite and at least 0.
    pub line_sigma: f64,
    /// The offset of the QD-score, `sum(fitness - qd_offset)` over the elites (pick one below
    /// every fitness the task can give, so that each elite adds to it). Default 0; finite.
    pub qd_offset: f64,
}

impl Default for MapElitesParams {
    fn default() -> Self {
        Self {
            generations: 100,
            evaluations: 0,
            robot_steps: 0,
            cells: Cells::default(),
            init: Init::Uniform,
            batch: 100,
            initial: 100,
            variation: Variation::default(),
            sigma: 0.05,
            iso_sigma: 0.01,
            line_sigma: 0.2,
            qd_offset: 0.0,
        }
    }
}

/// `[optimizer]` with `kind = "cvt-map-elites"`: MAP-Elites on the Voronoi cells of
/// centroids (Vassiliades et al. 2018), made once by k-means (Lloyd's iterations) over a
/// seeded uniform sample of the descriptor's box. Every key has a default; unknown keys are
/// refused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CvtMapElitesParams {
    /// Generations of a full run (the executor's budget). Default 100; at least 1.
    pub generations: u64,
    /// Evaluations of a full run (the executor's budget; 0: no limit). Default 0.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// Number of centroids (cells). Default 100; from 1 to [`MAX_CELLS`].
    pub centroids: usize,
    /// Uniform samples of the descriptor's box that k-means clusters. Default `None`:
    /// `max(10 000, 10 x centroids)`; otherwise from `centroids` to 10 000 000.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<usize>,
    /// Lloyd iterations at most (they stop early once no sample changes centroid). Default
    /// 20; from 0 to 10 000.
    pub iterations: usize,
    /// As `map-elites`'s `init`. Default `uniform`.
    pub init: Init,
    /// As `map-elites`'s `batch`. Default 100.
    pub batch: usize,
    /// As `map-elites`'s `initial`. Default 100.
    pub initial: usize,
    /// As `map-elites`'s `variation`. Default `iso-line-dd`.
    pub variation: Variation,
    /// As `map-elites`'s `sigma`. Default 0.05.
    pub sigma: f64,
    /// As `map-elites`'s `iso_sigma`. Default 0.01.
    pub iso_sigma: f64,
    /// As `map-elites`'s `line_sigma`. Default 0.2.
    pub line_sigma: f64,
    /// As `map-elites`'s `qd_offset`. Default 0.
    pub qd_offset: f64,
}

impl Default for CvtMapElitesParams {
    fn default() -> Self {
        let m = MapElitesParams::default();
        Self {
            generations: m.generations,
            evaluations: m.evaluations,
            robot_steps: m.robot_steps,
            centroids: 100,
            samples: None,
            iterations: 20,
            init: m.init,
            batch: m.batch,
            initial: m.initial,
            variation: m.variation,
            sigma: m.sigma,
            iso_sigma: m.iso_sigma,
            line_sigma: m.line_sigma,
            qd_offset: m.qd_offset,
        }
    }
}

pub(crate) fn invalid(
    key: &'static str,
    value: impl ToString,
    allowed: impl Into<String>,
) -> EvoError {
    EvoError::InvalidParameter {
        key,
        value: value.to_string(),
        allowed: allowed.into(),
    }
}

/// The most genomes a generation may ask for.
pub(crate) const MAX_BATCH: usize = 1_000_000;

pub(crate) fn check_count(
    key: &'static str,
    n: usize,
    min: usize,
    max: usize,
) -> Result<(), EvoError> {
    if (min..=max).contains(&n) {
        Ok(())
    } else {
        Err(invalid(key, n, format!("must be from {min} to {max}")))
    }
}

pub(crate) fn check_sigma(key: &'static str, x: f64, zero_allowed: bool) -> Result<(), EvoError> {
    let ok = x.is_finite() && (x > 0.0 || (zero_allowed && x == 0.0));
    if ok {
        Ok(())
    } else if zero_allowed {
        Err(invalid(key, x, "must be a finite number, at least 0"))
    } else {
        Err(invalid(key, x, "must be a finite number above 0"))
    }
}

pub(crate) fn check_offset(x: f64) -> Result<(), EvoError> {
    if x.is_finite() {
        Ok(())
    } else {
        Err(invalid("optimizer.qd_offset", x, "must be a finite number"))
    }
}

fn check_generations(g: u64) -> Result<(), EvoError> {
    if g >= 1 {
        Ok(())
    } else {
        Err(invalid("optimizer.generations", g, "must be at least 1"))
    }
}

impl Breeding {
    fn check(&self) -> Result<(), EvoError> {
        check_count("optimizer.batch", self.batch, 1, MAX_BATCH)?;
        check_count("optimizer.initial", self.initial, 1, MAX_BATCH)?;
        check_sigma("optimizer.sigma", self.sigma, false)?;
        check_sigma("optimizer.iso_sigma", self.iso_sigma, true)?;
        check_sigma("optimizer.line_sigma", self.line_sigma, true)?;
        check_offset(self.qd_offset)
    }
}

impl MapElitesParams {
    pub(crate) fn breeding(&self) -> Breeding {
        Breeding {
            init: self.init,
            batch: self.batch,
            initial: self.initial,
            variation: self.variation,
            sigma: self.sigma,
            iso_sigma: self.iso_sigma,
            line_sigma: self.line_sigma,
            qd_offset: self.qd_offset,
        }
    }

    /// Checks every key that does not depend on the descriptor; the error names the key.
    pub fn check(&self) -> Result<(), EvoError> {
        check_generations(self.generations)?;
        if let Cells::Each(0) = self.cells {
            return Err(invalid(
                "optimizer.cells",
                0,
                "every count must be at least 1",
            ));
        }
        self.breeding().check()
    }

    /// [`MapElitesParams::check`], and the cells against the descriptor space `space`.
    pub fn check_described(&self, space: &DescriptorSpace) -> Result<(), EvoError> {
        self.check()?;
        space.check_for("map-elites")?;
        self.cells.check(space)
    }
}

impl CvtMapElitesParams {
    pub(crate) fn breeding(&self) -> Breeding {
        Breeding {
            init: self.init,
            batch: self.batch,
            initial: self.initial,
            variation: self.variation,
            sigma: self.sigma,
            iso_sigma: self.iso_sigma,
            line_sigma: self.line_sigma,
            qd_offset: self.qd_offset,
        }
    }

    /// The number of samples k-means clusters.
    pub fn sample_count(&self) -> usize {
        self.samples
            .unwrap_or_else(|| self.centroids.saturating_mul(10).max(10_000))
    }

    /// Checks every key; the error names the key.
    pub fn check(&self) -> Result<(), EvoError> {
        check_generations(self.generations)?;
        check_count("optimizer.centroids", self.centroids, 1, MAX_CELLS)?;
        if let Some(s) = self.samples {
            check_count("optimizer.samples", s, self.centroids, 10_000_000)?;
        }
        check_count("optimizer.iterations", self.iterations, 0, 10_000)?;
        self.breeding().check()
    }

    /// [`CvtMapElitesParams::check`] and the descriptor space.
    pub fn check_described(&self, space: &DescriptorSpace) -> Result<(), EvoError> {
        self.check()?;
        space.check_for("cvt-map-elites")
    }
}
