//! [`OptimizerConfig`] and [`AnyOptimizer`]: the optimiser an experiment file names, behind
//! one type, so the command line runs any of them the same way.

use serde::{Deserialize, Serialize};

use crate::{
    ArchiveView, Budget, CmaEs, CmaMe, CmaMeParams, CmaMeState, CmaesParams, CmaesState,
    CvtMapElitesParams, DescriptorSpace, EvoError, GaParams, GaState, GeneticAlgorithm, MapElites,
    MapElitesParams, MapElitesState, NoveltyParams, NoveltySearch, NoveltyState, OpenAiEs,
    OpenAiEsParams, OpenAiEsState, Optimizer, QdStats,
};

/// An experiment file's `[optimizer]` table: `kind` and that kind's own keys (a key of
/// another kind is refused, never ignored).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum OptimizerConfig {
    /// `kind = "ga"`: the genetic algorithm.
    Ga(GaParams),
    /// `kind = "cmaes"`: CMA-ES with a full covariance matrix (IPOP restarts by default).
    Cmaes(CmaesParams),
    /// `kind = "sep-cmaes"`: CMA-ES with a diagonal covariance, for long genomes.
    SepCmaes(CmaesParams),
    /// `kind = "openai-es"`: Salimans et al.'s evolution strategy, as evorobotpy2 runs it.
    OpenaiEs(OpenAiEsParams),
    /// `kind = "map-elites"`: MAP-Elites on a grid archive (needs a behaviour descriptor).
    MapElites(MapElitesParams),
    /// `kind = "cvt-map-elites"`: MAP-Elites on k-means centroids (needs a descriptor).
    CvtMapElites(CvtMapElitesParams),
    /// `kind = "cma-me"`: CMA-ES improvement emitters on a grid archive (needs a descriptor).
    CmaMe(CmaMeParams),
    /// `kind = "novelty-search"`: novelty search through the GA (needs a descriptor).
    NoveltySearch(NoveltyParams),
}

impl Default for OptimizerConfig {
    fn default() -> Self {
        Self::Ga(GaParams::default())
    }
}

impl OptimizerConfig {
    /// The kind's name as written in experiment files.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Ga(_) => "ga",
            Self::Cmaes(_) => "cmaes",
            Self::SepCmaes(_) => "sep-cmaes",
            Self::OpenaiEs(_) => "openai-es",
            Self::MapElites(_) => "map-elites",
            Self::CvtMapElites(_) => "cvt-map-elites",
            Self::CmaMe(_) => "cma-me",
            Self::NoveltySearch(_) => "novelty-search",
        }
    }

    /// Whether the kind needs a behaviour descriptor (the quality-diversity kinds and
    /// novelty search).
    pub fn needs_descriptors(&self) -> bool {
        matches!(
            self,
            Self::MapElites(_) | Self::CvtMapElites(_) | Self::CmaMe(_) | Self::NoveltySearch(_)
        )
    }

    /// The most genomes one generation asks for.
    fn population(&self, genome_len: usize) -> usize {
        match self {
            Self::Ga(p) => p.population,
            // IPOP's last restart has the largest population.
            Self::Cmaes(p) | Self::SepCmaes(p) => {
                p.restart_population(genome_len, p.restart_limit(genome_len))
            }
            Self::OpenaiEs(p) => p.population,
            Self::MapElites(p) => p.batch.max(p.initial),
            Self::CvtMapElites(p) => p.batch.max(p.initial),
            Self::CmaMe(p) => p.emitters.saturating_mul(p.batch),
            Self::NoveltySearch(p) => p.population,
        }
    }

    /// When a run of it stops.
    pub fn budget(&self) -> Budget {
        let (generations, evaluations, cost) = match self {
            Self::Ga(p) => (p.generations, p.evaluations, p.robot_steps),
            Self::Cmaes(p) | Self::SepCmaes(p) => (p.generations, p.evaluations, p.robot_steps),
            Self::OpenaiEs(p) => (p.generations, p.evaluations, p.robot_steps),
            Self::MapElites(p) => (p.generations, p.evaluations, p.robot_steps),
            Self::CvtMapElites(p) => (p.generations, p.evaluations, p.robot_steps),
            Self::CmaMe(p) => (p.generations, p.evaluations, p.robot_steps),
            Self::NoveltySearch(p) => (p.generations, p.evaluations, p.robot_steps),
        };
        Budget {
            generations,
            evaluations,
            cost,
        }
    }

    /// Sets the generation budget (`ares evolve --generations`).
    pub fn set_generations(&mut self, generations: u64) {
        match self {
            Self::Ga(p) => p.generations = generations,
            Self::Cmaes(p) | Self::SepCmaes(p) => p.generations = generations,
            Self::OpenaiEs(p) => p.generations = generations,
            Self::MapElites(p) => p.generations = generations,
            Self::CvtMapElites(p) => p.generations = generations,
            Self::CmaMe(p) => p.generations = generations,
            Self::NoveltySearch(p) => p.generations = generations,
        }
    }

    /// Sets the evaluation budget (0: none).
    pub fn set_evaluations(&mut self, evaluations: u64) {
        match self {
            Self::Ga(p) => p.evaluations = evaluations,
            Self::Cmaes(p) | Self::SepCmaes(p) => p.evaluations = evaluations,
            Self::OpenaiEs(p) => p.evaluations = evaluations,
            Self::MapElites(p) => p.evaluations = evaluations,
            Self::CvtMapElites(p) => p.evaluations = evaluations,
            Self::CmaMe(p) => p.evaluations = evaluations,
            Self::NoveltySearch(p) => p.evaluations = evaluations,
        }
    }

    /// Checks the parameters for genomes of `genome_len` genes; the error names the key
    /// (`optimizer.population`, ...). Beyond each kind's own checks, a generation may hold at
    /// most [`MAX_GENERATION_GENES`] genes (population x genome length), so that no run is
    /// refused by the allocator half-way.
    pub fn check(&self, genome_len: usize) -> Result<(), EvoError> {
        match self {
            Self::Ga(p) => p.check()?,
            Self::Cmaes(p) | Self::SepCmaes(p) => p.check(genome_len)?,
            Self::OpenaiEs(p) => p.check(genome_len)?,
            Self::MapElites(p) => p.check()?,
            Self::CvtMapElites(p) => p.check()?,
            Self::CmaMe(p) => {
                p.check()?;
                p.emitter().check(genome_len)?;
            }
            Self::NoveltySearch(p) => p.check()?,
        }
        let population = self.population(genome_len);
        if population.saturating_mul(genome_len.max(1)) > MAX_GENERATION_GENES {
            return Err(EvoError::InvalidParameter {
                key: "optimizer.population",
                value: population.to_string(),
                allowed: format!(
                    "a generation may hold at most {MAX_GENERATION_GENES} genes, and {population} genomes of {genome_len} genes hold more"
                ),
            });
        }
        let bytes = self.memory_bytes(genome_len);
        if bytes > MAX_OPTIMIZER_BYTES {
            let n = genome_len as u64;
            return Err(EvoError::InvalidParameter {
                key: "optimizer.kind",
                value: format!("{:?}", self.kind()),
                allowed: format!(
                    "full CMA-ES on {n} genes keeps 4 matrices of {n} x {n} numbers (covariance, \
                     eigenbasis and the decomposition's copies): {:.1} GB with the population, \
                     at most {:.1} GB are allowed; use kind = \"sep-cmaes\" or a smaller brain",
                    bytes as f64 / 1e9,
                    MAX_OPTIMIZER_BYTES as f64 / 1e9
                ),
            });
        }
        Ok(())
    }

    /// [`OptimizerConfig::check`], and for the kinds that need a behaviour descriptor the
    /// descriptor space `space` the fitness function reports: refused when empty or unusable
    /// (`task.descriptor`), or when `cells` does not fit it (`optimizer.cells`). The other
    /// kinds ignore `space`.
    pub fn check_described(
        &self,
        genome_len: usize,
        space: &DescriptorSpace,
    ) -> Result<(), EvoError> {
        self.check(genome_len)?;
        match self {
            Self::MapElites(p) => p.check_described(space)?,
            Self::CvtMapElites(p) => p.check_described(space)?,
            Self::CmaMe(p) => p.check_described(space)?,
            Self::NoveltySearch(p) => p.check_described(space)?,
            _ => return Ok(()),
        }
        // A full archive holds a genome, a descriptor and a fitness per cell.
        let cells = match self {
            Self::MapElites(p) => p.cells.per_dimension(space.dims()).iter().product(),
            Self::CvtMapElites(p) => p.centroids,
            Self::CmaMe(p) => p.cells.per_dimension(space.dims()).iter().product(),
            _ => 0usize,
        };
        let bytes = (cells as u64)
            .saturating_mul((genome_len + space.dims() + 2) as u64)
            .saturating_mul(8);
        if bytes > MAX_OPTIMIZER_BYTES {
            return Err(EvoError::InvalidParameter {
                key: if matches!(self, Self::CvtMapElites(_)) {
                    "optimizer.centroids"
                } else {
                    "optimizer.cells"
                },
                value: cells.to_string(),
                allowed: format!(
                    "a full archive of {cells} elites of {genome_len} genes holds {:.1} GB, at \
                     most {:.1} GB are allowed: use fewer cells",
                    bytes as f64 / 1e9,
                    MAX_OPTIMIZER_BYTES as f64 / 1e9
                ),
            });
        }
        Ok(())
    }

    /// The memory a run of it holds at its peak, in bytes, estimated: the genomes of a
    /// generation and the optimiser's copy of them (8 bytes a gene each), and for full CMA-ES
    /// four `n x n` matrices. [`OptimizerConfig::check`] refuses more than
    /// [`MAX_OPTIMIZER_BYTES`].
    pub fn memory_bytes(&self, genome_len: usize) -> u64 {
        let n = genome_len.max(1) as u64;
        let population = self.population(genome_len) as u64;
        let matrices = match self {
            Self::Cmaes(_) => 4u64.saturating_mul(n.saturating_mul(n)),
            _ => 0,
        };
        2u64.saturating_mul(population)
            .saturating_mul(n)
            .saturating_add(matrices)
            .saturating_mul(8)
    }
}

/// The most genes one generation may hold (population x genome length): 400 MB of genomes.
pub const MAX_GENERATION_GENES: usize = 50_000_000;

/// The most memory a run's optimiser may hold, estimated by [`OptimizerConfig::memory_bytes`]:
/// 2 GB (a full CMA-ES of up to about 7 900 genes).
pub const MAX_OPTIMIZER_BYTES: u64 = 2_000_000_000;

/// The optimiser of an [`OptimizerConfig`].
#[derive(Clone, Debug)]
pub enum AnyOptimizer {
    /// The genetic algorithm.
    Ga(GeneticAlgorithm),
    /// CMA-ES, full or separable.
    Cmaes(CmaEs),
    /// OpenAI-ES.
    OpenaiEs(OpenAiEs),
    /// MAP-Elites, grid or CVT.
    MapElites(MapElites),
    /// CMA-ME.
    CmaMe(CmaMe),
    /// Novelty search.
    NoveltySearch(NoveltySearch),
}

/// The state of an [`AnyOptimizer`], tagged by its kind in checkpoints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AnyState {
    /// The genetic algorithm's.
    Ga(GaState),
    /// CMA-ES's (full or separable).
    Cmaes(Box<CmaesState>),
    /// OpenAI-ES's.
    OpenaiEs(OpenAiEsState),
    /// MAP-Elites's (grid or CVT).
    MapElites(MapElitesState),
    /// CMA-ME's.
    CmaMe(Box<CmaMeState>),
    /// Novelty search's.
    NoveltySearch(NoveltyState),
}

impl AnyOptimizer {
    /// The optimiser `config` describes over genomes with `bounds`, for master seed `seed`.
    /// The kinds that need a behaviour descriptor are refused: build them with
    /// [`AnyOptimizer::new_described`].
    pub fn new(
        config: &OptimizerConfig,
        bounds: Vec<(f64, f64)>,
        seed: u64,
    ) -> Result<Self, EvoError> {
        Self::new_described(config, bounds, &DescriptorSpace::default(), seed)
    }

    /// The optimiser `config` describes over genomes with `bounds` and behaviour descriptors
    /// in `space` (the fitness function's [`descriptor_space`]), for master seed `seed`. Every
    /// kind is built so; the kinds that need no descriptor ignore `space`, the others refuse
    /// an empty or unusable one. CVT-MAP-Elites computes its centroids here (see
    /// [`AnyOptimizer::with_centroids`] to reuse stored ones).
    ///
    /// [`descriptor_space`]: crate::FitnessFunction::descriptor_space
    pub fn new_described(
        config: &OptimizerConfig,
        bounds: Vec<(f64, f64)>,
        space: &DescriptorSpace,
        seed: u64,
    ) -> Result<Self, EvoError> {
        let space = space.clone();
        Ok(match config {
            OptimizerConfig::Ga(p) => Self::Ga(GeneticAlgorithm::new(p.clone(), bounds, seed)?),
            OptimizerConfig::Cmaes(p) => Self::Cmaes(CmaEs::new(p.clone(), bounds, seed)?),
            OptimizerConfig::SepCmaes(p) => Self::Cmaes(CmaEs::separable(p.clone(), bounds, seed)?),
            OptimizerConfig::OpenaiEs(p) => Self::OpenaiEs(OpenAiEs::new(p.clone(), bounds, seed)?),
            OptimizerConfig::MapElites(p) => {
                Self::MapElites(MapElites::new(p.clone(), bounds, space, seed)?)
            }
            OptimizerConfig::CvtMapElites(p) => {
                Self::MapElites(MapElites::cvt(p.clone(), bounds, space, seed)?)
            }
            OptimizerConfig::CmaMe(p) => Self::CmaMe(CmaMe::new(p.clone(), bounds, space, seed)?),
            OptimizerConfig::NoveltySearch(p) => {
                Self::NoveltySearch(NoveltySearch::new(p.clone(), bounds, space, seed)?)
            }
        })
    }

    /// [`AnyOptimizer::new_described`], but a `cvt-map-elites` takes `centroids` (as
    /// [`AnyOptimizer::centroids`] gave them, stored in a run folder) instead of computing
    /// them; refused if they do not fit (count, dimension, bounds). Other kinds ignore them.
    pub fn with_centroids(
        config: &OptimizerConfig,
        bounds: Vec<(f64, f64)>,
        space: &DescriptorSpace,
        seed: u64,
        centroids: Vec<Vec<f64>>,
    ) -> Result<Self, EvoError> {
        match config {
            OptimizerConfig::CvtMapElites(p) => Ok(Self::MapElites(MapElites::cvt_with_centroids(
                p.clone(),
                bounds,
                space.clone(),
                seed,
                centroids,
            )?)),
            _ => Self::new_described(config, bounds, space, seed),
        }
    }

    /// The CVT centroids of a `cvt-map-elites` (in descriptor units), to store in the run
    /// folder; `None` for every other kind.
    pub fn centroids(&self) -> Option<&[Vec<f64>]> {
        match self {
            Self::MapElites(o) if o.kind() == "cvt-map-elites" => Some(o.centroids()),
            _ => None,
        }
    }
}

fn mismatch(kind: &str, state: &AnyState) -> String {
    let found = match state {
        AnyState::Ga(_) => "ga",
        AnyState::Cmaes(_) => "cmaes",
        AnyState::OpenaiEs(_) => "openai-es",
        AnyState::MapElites(_) => "map-elites",
        AnyState::CmaMe(_) => "cma-me",
        AnyState::NoveltySearch(_) => "novelty-search",
    };
    format!("the state of a {found:?} optimiser, this run's is {kind:?}")
}

impl Optimizer for AnyOptimizer {
    type State = AnyState;

    fn kind(&self) -> &'static str {
        match self {
            Self::Ga(o) => o.kind(),
            Self::Cmaes(o) => o.kind(),
            Self::OpenaiEs(o) => o.kind(),
            Self::MapElites(o) => o.kind(),
            Self::CmaMe(o) => o.kind(),
            Self::NoveltySearch(o) => o.kind(),
        }
    }

    fn bounds(&self) -> &[(f64, f64)] {
        match self {
            Self::Ga(o) => o.bounds(),
            Self::Cmaes(o) => o.bounds(),
            Self::OpenaiEs(o) => o.bounds(),
            Self::MapElites(o) => o.bounds(),
            Self::CmaMe(o) => o.bounds(),
            Self::NoveltySearch(o) => o.bounds(),
        }
    }

    fn init(&self) -> AnyState {
        match self {
            Self::Ga(o) => AnyState::Ga(o.init()),
            Self::Cmaes(o) => AnyState::Cmaes(Box::new(o.init())),
            Self::OpenaiEs(o) => AnyState::OpenaiEs(o.init()),
            Self::MapElites(o) => AnyState::MapElites(o.init()),
            Self::CmaMe(o) => AnyState::CmaMe(Box::new(o.init())),
            Self::NoveltySearch(o) => AnyState::NoveltySearch(o.init()),
        }
    }

    fn ask(&self, state: &AnyState, generation: u64) -> Vec<Vec<f64>> {
        match (self, state) {
            (Self::Ga(o), AnyState::Ga(s)) => o.ask(s, generation),
            (Self::Cmaes(o), AnyState::Cmaes(s)) => o.ask(s, generation),
            (Self::OpenaiEs(o), AnyState::OpenaiEs(s)) => o.ask(s, generation),
            (Self::MapElites(o), AnyState::MapElites(s)) => o.ask(s, generation),
            (Self::CmaMe(o), AnyState::CmaMe(s)) => o.ask(s, generation),
            (Self::NoveltySearch(o), AnyState::NoveltySearch(s)) => o.ask(s, generation),
            // The executor checks the state before it asks; a mismatch cannot reach here.
            _ => Vec::new(),
        }
    }

    fn tell(
        &self,
        state: AnyState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
    ) -> AnyState {
        match (self, state) {
            (Self::Ga(o), AnyState::Ga(s)) => AnyState::Ga(o.tell(s, generation, genomes, fitness)),
            (Self::Cmaes(o), AnyState::Cmaes(s)) => {
                AnyState::Cmaes(Box::new(o.tell(*s, generation, genomes, fitness)))
            }
            (Self::OpenaiEs(o), AnyState::OpenaiEs(s)) => {
                AnyState::OpenaiEs(o.tell(s, generation, genomes, fitness))
            }
            (_, state) => state,
        }
    }

    fn check_state(&self, state: &AnyState) -> Result<(), String> {
        match (self, state) {
            (Self::Ga(o), AnyState::Ga(s)) => o.check_state(s),
            (Self::Cmaes(o), AnyState::Cmaes(s)) => o.check_state(s),
            (Self::OpenaiEs(o), AnyState::OpenaiEs(s)) => o.check_state(s),
            (Self::MapElites(o), AnyState::MapElites(s)) => o.check_state(s),
            (Self::CmaMe(o), AnyState::CmaMe(s)) => o.check_state(s),
            (Self::NoveltySearch(o), AnyState::NoveltySearch(s)) => o.check_state(s),
            _ => Err(mismatch(self.kind(), state)),
        }
    }

    fn needs_descriptors(&self) -> bool {
        matches!(
            self,
            Self::MapElites(_) | Self::CmaMe(_) | Self::NoveltySearch(_)
        )
    }

    fn tell_described(
        &self,
        state: AnyState,
        generation: u64,
        genomes: &[Vec<f64>],
        fitness: &[f64],
        descriptors: &[Vec<f64>],
    ) -> AnyState {
        match (self, state) {
            (Self::MapElites(o), AnyState::MapElites(s)) => {
                AnyState::MapElites(o.tell_described(s, generation, genomes, fitness, descriptors))
            }
            (Self::CmaMe(o), AnyState::CmaMe(s)) => AnyState::CmaMe(Box::new(o.tell_described(
                *s,
                generation,
                genomes,
                fitness,
                descriptors,
            ))),
            (Self::NoveltySearch(o), AnyState::NoveltySearch(s)) => AnyState::NoveltySearch(
                o.tell_described(s, generation, genomes, fitness, descriptors),
            ),
            (_, state) => self.tell(state, generation, genomes, fitness),
        }
    }

    fn archive(&self, state: &AnyState) -> Option<ArchiveView> {
        match (self, state) {
            (Self::MapElites(o), AnyState::MapElites(s)) => o.archive(s),
            (Self::CmaMe(o), AnyState::CmaMe(s)) => o.archive(s),
            (Self::NoveltySearch(o), AnyState::NoveltySearch(s)) => o.archive(s),
            _ => None,
        }
    }

    fn qd_stats(&self, state: &AnyState) -> Option<QdStats> {
        match (self, state) {
            (Self::MapElites(o), AnyState::MapElites(s)) => o.qd_stats(s),
            (Self::CmaMe(o), AnyState::CmaMe(s)) => o.qd_stats(s),
            (Self::NoveltySearch(o), AnyState::NoveltySearch(s)) => o.qd_stats(s),
            _ => None,
        }
    }
}

/// Whether a budget key is unset, so that a config without it serialises as before (its
/// fingerprint unchanged).
pub(crate) fn is_zero(n: &u64) -> bool {
    *n == 0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_takes_its_defaults_at_100_and_1000_genes() {
        let space = DescriptorSpace::new(vec!["x".into(), "y".into()], vec![(0.0, 1.0); 2]);
        for kind in [
            "ga",
            "cmaes",
            "sep-cmaes",
            "openai-es",
            "map-elites",
            "cvt-map-elites",
            "cma-me",
            "novelty-search",
        ] {
            let config: OptimizerConfig =
                serde_json::from_str(&format!(r#"{{"kind": "{kind}"}}"#)).unwrap();
            for genes in [100, 1000] {
                config
                    .check_described(genes, &space)
                    .unwrap_or_else(|e| panic!("{kind} at {genes} genes: {e}"));
            }
        }
    }

    #[test]
    fn a_table_names_its_kind_and_refuses_keys_of_another() {
        let ga: OptimizerConfig =
            serde_json::from_str(r#"{"kind": "ga", "population": 12}"#).unwrap();
        assert_eq!(ga.kind(), "ga");
        let OptimizerConfig::Ga(p) = &ga else {
            panic!("{ga:?}")
        };
        assert_eq!(p.population, 12);
        let cmaes: OptimizerConfig =
            serde_json::from_str(r#"{"kind": "sep-cmaes", "sigma": 0.1}"#).unwrap();
        assert_eq!(cmaes.kind(), "sep-cmaes");
        let e = serde_json::from_str::<OptimizerConfig>(r#"{"kind": "cmaes", "elites": 2}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `elites`"), "{e}");
        let e = serde_json::from_str::<OptimizerConfig>(r#"{"kind": "ga", "sigma": 0.3}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `sigma`"), "{e}");
        let huge: OptimizerConfig =
            serde_json::from_str(r#"{"kind": "ga", "population": 9223372036854775807}"#).unwrap();
        let e = huge.check(30).unwrap_err().to_string();
        assert!(e.starts_with("optimizer.population"), "{e}");
        let big: OptimizerConfig =
            serde_json::from_str(r#"{"kind": "openai-es", "population": 2000000}"#).unwrap();
        // Full CMA-ES on 20 000 genes: four 20 000 x 20 000 matrices, 12.8 GB.
        let cmaes: OptimizerConfig =
            serde_json::from_str(r#"{"kind": "cmaes", "restarts": "none"}"#).unwrap();
        let e = cmaes.check(20_000).unwrap_err().to_string();
        assert!(
            e.starts_with("optimizer.kind") && e.contains("sep-cmaes"),
            "{e}"
        );
        assert!(cmaes.check(7_000).is_ok());
        let sep: OptimizerConfig =
            serde_json::from_str(r#"{"kind": "sep-cmaes", "restarts": "none"}"#).unwrap();
        assert!(sep.check(20_000).is_ok());
        assert!(big.check(30).is_err());
        assert!(ga.check(30).is_ok());
        let e = serde_json::from_str::<OptimizerConfig>(r#"{"kind": "gaa"}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown variant `gaa`"), "{e}");
    }
}
