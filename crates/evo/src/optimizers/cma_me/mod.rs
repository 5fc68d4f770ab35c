//! [`CmaMe`]: CMA-ME (Fontaine et al. 2020), CMA-ES improvement emitters over a grid archive,
//! reusing ares's CMA-ES.

use ares_rng::{Purpose, RngKey};
use rand::RngExt;
use serde::{Deserialize, Serialize};

use crate::archive::Added;
use crate::bounds::check_bounds;
use crate::optimizers::cmaes::{MAX_POPULATION, MAX_SIGMA, Restarts};
use crate::optimizers::map_elites::{
    Cells, Init, MapElites, check_count, check_offset, invalid, pick,
};
use crate::{
    Archive, ArchiveView, CmaEs, CmaesParams, CmaesState, DescriptorSpace, EvoError, Optimizer,
    QdStats, Tessellation,
};

/// `[optimizer]` with `kind = "cma-me"`: CMA-ME with improvement emitters on a grid archive.
/// Every key has a default; unknown keys are refused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaMeParams {
    /// Generations of a full run (the executor's budget). Default 100; at least 1.
    pub generations: u64,
    /// Evaluations of a full run (the executor's budget; 0: no limit). Default 0.
    pub evaluations: u64,
    /// Robot-steps of a full run, re-tests and measurements included (the executor's
    /// budget of equal compute; 0: no limit). Default 0.
    #[serde(skip_serializing_if = "crate::any::is_zero")]
    pub robot_steps: u64,
    /// Cells per descriptor dimension, as `map-elites`'s `cells`. Default 10.
    pub cells: Cells,
    /// Where the emitters' means start: `uniform` within the bounds (each its own draw, as
    /// `cmaes` starts) or `zero` (the genome 0, clamped into the bounds, as pyribs's `x0 = 0`).
    /// Default `uniform`.
    pub init: Init,
    /// Number of emitters (CMA-ES instances). Default 5; from 1 to 1 000.
    pub emitters: usize,
    /// Genomes each emitter asks for per generation (its CMA-ES population). Default 36; from
    /// 2 to 1 000 000.
    pub batch: usize,
    /// Each emitter's initial (and restart) step size, as a fraction of each gene's width, as
    /// `cmaes`'s `sigma`. Default 0.1; finite, above 0, at most 100.
    pub sigma: f64,
    /// The offset of the QD-score, as `map-elites`'s `qd_offset`. Default 0.
    pub qd_offset: f64,
}

impl Default for CmaMeParams {
    fn default() -> Self {
        Self {
            generations: 100,
            evaluations: 0,
            robot_steps: 0,
            cells: Cells::default(),
            init: Init::Uniform,
            emitters: 5,
            batch: 36,
            sigma: 0.1,
            qd_offset: 0.0,
        }
    }
}

impl CmaMeParams {
    /// Checks every key that does not depend on the descriptor; the error names the key.
    pub fn check(&self) -> Result<(), EvoError> {
        if self.generations < 1 {
            return Err(invalid("optimizer.generations", 0, "must be at least 1"));
        }
        if let Cells::Each(0) = self.cells {
            return Err(invalid(
                "optimizer.cells",
                0,
                "every count must be at least 1",
            ));
        }
        check_count("optimizer.emitters", self.emitters, 1, 1000)?;
        check_count("optimizer.batch", self.batch, 2, MAX_POPULATION)?;
        if !(self.sigma.is_finite() && self.sigma > 0.0 && self.sigma <= MAX_SIGMA) {
            return Err(invalid(
                "optimizer.sigma",
                self.sigma,
                format!("must be a finite number above 0 and at most {MAX_SIGMA}"),
            ));
        }
        check_offset(self.qd_offset)
    }

    /// [`CmaMeParams::check`], and the cells against the descriptor space `space`.
    pub fn check_described(&self, space: &DescriptorSpace) -> Result<(), EvoError> {
        self.check()?;
        space.check_for("cma-me")?;
        self.cells.check(space)
    }

    /// The CMA-ES parameters of one emitter.
    pub fn emitter(&self) -> CmaesParams {
        CmaesParams {
            generations: self.generations,
            evaluations: self.evaluations,
            robot_steps: self.robot_steps,
            population: Some(self.batch),
            sigma: self.sigma,
            restarts: Restarts::None,
            ..CmaesParams::default()
        }
    }
}

/// The state of a CMA-ME run between generations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CmaMeState {
    /// The elites.
    pub archive: Archive,
    /// Each emitter's CMA-ES state (its `restart` counts the emitter's restarts).
    pub emitters: Vec<CmaesState>,
}

/// CMA-ME with improvement emitters (Fontaine, Togelius, Nikolaidis and Hoover 2020, as
/// pyribs's `EvolutionStrategyEmitter` with the two-stage improvement ranker, the `mu`
/// selection rule and the `no_improvement` restart rule).
///
/// Each generation every emitter asks its CMA-ES ([`CmaEs`], full covariance, no IPOP) for
/// `batch` genomes; the emitters' batches are concatenated in emitter order. Told, each
/// emitter's genomes are offered to the grid archive in order, and ranked for its CMA-ES
/// update (eigendecompositions as pycma spaces them, every `ceil(0.5 / (n (c_1 + c_mu)))`
/// generations): first those that filled a new cell, by fitness, then those that improved an elite,
/// by the improvement, then the rest by how far they fell short (ties by lower index); the
/// distribution moves towards the first `floor(batch / 2)` of that ranking. An emitter
/// none of whose genomes entered the archive, or whose CMA-ES met a termination criterion, is
/// restarted: the initial step size, `C = I`, its mean at an elite chosen uniformly.
///
/// # Determinism
///
/// Emitter `e`'s CMA-ES has its own seed, a `u64` drawn from `(seed, Initialisation,
/// generation u64::MAX, individual e, trial 2)`, and draws as [`CmaEs`] documents; its restart
/// in generation `g` picks the elite from `(seed, Restart, g, individual e)` (a uniform mean
/// instead, while the archive is empty).
#[derive(Clone, Debug, PartialEq)]
pub struct CmaMe {
    params: CmaMeParams,
    bounds: Vec<(f64, f64)>,
    space: DescriptorSpace,
    seed: u64,
    tessellation: Tessellation,
    emitters: Vec<CmaEs>,
}

impl CmaMe {
    /// CMA-ME with checked `params`, gene `bounds` and descriptor `space`.
    pub fn new(
        params: CmaMeParams,
        bounds: Vec<(f64, f64)>,
        space: DescriptorSpace,
        seed: u64,
    ) -> Result<Self, EvoError> {
        params.check_described(&space)?;
        check_bounds(&bounds)?;
        let emitters = (0..params.emitters)
            .map(|e| {
                let key = RngKey {
                    seed,
                    generation: u64::MAX,
                    individual: e as u64,
                    trial: 2,
                    robot: 0,
                };
                let emitter_seed = key.stream(Purpose::Initialisation).random::<u64>();
                CmaEs::new(params.emitter(), bounds.clone(), emitter_seed).map(|mut e| {
                    e.lazy_gap = true;
                    e
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let tessellation = Tessellation::Grid {
            dims: params.cells.per_dimension(space.dims()),
            bounds: space.bounds.clone(),
        };
        Ok(Self {
            params,
            bounds,
            space,
            seed,
            tessellation,
            emitters,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &CmaMeParams {
        &self.params
    }

    /// The descriptor space.
    pub fn space(&self) -> &DescriptorSpace {
        &self.space
    }

    fn restart(&self, e: usize, s: &CmaesState, archive: &Archive, generation: u64) -> CmaesState {
        let key = RngKey::individual(self.seed, generation, e as u64);
        let mut rng = key.stream(Purpose::Restart);
        let emitter = &self.emitters[e];
        let genotype = if archive.elites.is_empty() {
            (0..self.bounds.len())
                .map(|_| rng.random::<f64>())
                .collect()
        } else {
            let elite = &archive.elites[pick(&mut rng, archive.elites.len())];
            emitter.genotype_of(&elite.genome)
        };
        let mut fresh = emitter.fresh_at(
            genotype,
            s.restart.saturating_add(1),
            s.generations,
            s.evaluations,
        );
        fresh.last_termination = s.last_termination;
        fresh
    }
}

/// The improvement ranking of one emitter's genomes: new cells by fitness, then improvements
/// by their gain, then the rest by their shortfall, then the unplaceable; ties by lower index.
fn improvement_order(added: &[Added]) -> Vec<usize> {
    let key = |a: &Added| match *a {
        Added::New(f) => (0, f),
        Added::Improved(d) => (1, d),
        Added::Rejected(d) => (2, d),
        Added::Invalid => (3, 0.0),
    };
    let mut order: Vec<usize> = (0..added.len()).collect();
    order.sort_by(|&a, &b| {
        let (ca, va) = key(&added[a]);
        let (cb, vb) = key(&added[b]);
        ca.cmp(&cb).then(vb.total_cmp(&va)).then(a.cmp(&b))
    });
    order
}

impl Optimizer for CmaMe {
    type State = CmaMeState;

    fn kind(&self) -> &'static str {
        "cma-me"
    }

    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn init(&self) -> CmaMeState {
        CmaMeState {
            archive: Archive::default(),
            emitters: self
                .emitters
                .iter()
                .map(|e| match self.params.init {
                    Init::Uniform => e.init(),
                    Init::Zero => {
                        let zero: Vec<f64> = self
                            .bounds
                            .iter()
                            .map(|&(lo, hi)| 0.0f64.clamp(lo, hi))
                            .collect();
                        e.fresh_at(e.genotype_of(&zero), 0, 0, 0)
                    }
                })
                .collect(),
        }
    }

    fn ask(&self, state: &CmaMeState, generation: u64) -> Vec<Vec<f64>> {
        self.emitters
            .iter()
            .zip(&state.emitters)
            .flat_map(|(e, s)| e.ask(s, generation))
            .collect()
    }

    /// # Panics
    ///
    /// Always: CMA-ME needs descriptors ([`Optimizer::tell_described`]).
    fn tell(&self, _: CmaMeState, _: u64, _: &[Vec<f64>], _: &[f64]) -> CmaMeState {
        panic!("cma-me: tell without descriptors; the executor calls tell_described")
    }

    fn needs_descriptors(&self) -> bool {
        true
    }

    /// # Panics
    ///
    /// If the genomes are not `emitters x batch` (what `ask` returned).
    fn tell_described(
        &self,
        state: CmaMeState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        descriptors: &[Vec<f64>],
    ) -> CmaMeState {
        let CmaMeState {
            mut archive,
            emitters,
        } = state;
        let batch = self.params.batch;
        assert_eq!(
            genomes.len(),
            batch * self.emitters.len(),
            "cma-me: told {} genomes",
            genomes.len()
        );
        let mut next = Vec::with_capacity(emitters.len());
        for (e, s) in emitters.into_iter().enumerate() {
            let range = e * batch..(e + 1) * batch;
            let g = &genomes[range.clone()];
            let f = &fitness[range.clone()];
            let d = descriptors.get(range).unwrap_or(&[]);
            let added = MapElites::place(
                &self.tessellation,
                &self.space,
                &mut archive,
                g,
                f,
                d,
                (generation, e * batch),
            );
            let order = improvement_order(&added);
            let (s, met) = self.emitters[e].tell_ordered(s, generation, g, f, &order);
            let s = if met.is_some() || !added.iter().any(|a| a.added()) {
                self.restart(e, &s, &archive, generation)
            } else {
                s
            };
            next.push(s);
        }
        CmaMeState {
            archive,
            emitters: next,
        }
    }

    fn check_state(&self, state: &CmaMeState) -> Result<(), String> {
        if state.emitters.len() != self.emitters.len() {
            return Err(format!(
                "{} emitters, optimizer.emitters is {}",
                state.emitters.len(),
                self.emitters.len()
            ));
        }
        for (e, s) in state.emitters.iter().enumerate() {
            s.check(self.bounds.len(), false)
                .map_err(|m| format!("emitter {e}: {m}"))?;
            if s.population != self.params.batch {
                return Err(format!(
                    "emitter {e}: population {}, optimizer.batch is {}",
                    s.population, self.params.batch
                ));
            }
        }
        state
            .archive
            .check(self.tessellation.cells(), &self.bounds, &self.space, |d| {
                self.tessellation.cell_of(d)
            })
    }

    fn archive(&self, state: &CmaMeState) -> Option<ArchiveView> {
        Some(MapElites::view(
            self.kind(),
            &self.space,
            &self.tessellation,
            &state.archive,
        ))
    }

    fn qd_stats(&self, state: &CmaMeState) -> Option<QdStats> {
        Some(QdStats::of(
            &state.archive,
            self.tessellation.cells(),
            self.params.qd_offset,
        ))
    }
}

#[cfg(test)]
mod tests;
