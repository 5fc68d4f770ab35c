//! The archive of the quality-diversity optimisers: [`Archive`] (the elites, part of an
//! optimiser's state), [`Tessellation`] (how descriptors map to cells: a grid or CVT
//! centroids), and the type-erased [`ArchiveView`] and [`QdStats`] the command line reads.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use crate::DescriptorSpace;
use crate::kdtree::KdTree;

/// One elite: the best genome found for its cell.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Elite {
    /// Its cell: the flat grid index (row-major, the last dimension fastest), the centroid's
    /// index for CVT, or the entry's index in a novelty archive.
    pub cell: usize,
    /// Its behaviour descriptor, as measured (not clipped).
    pub descriptor: Vec<f64>,
    /// Its fitness.
    pub fitness: f64,
    /// Its genome.
    pub genome: Vec<f64>,
    /// The generation it was evaluated in, and
    pub generation: u64,
    /// its index in that generation: with the run's seed, its evaluation's
    /// [`EvalContext`](crate::EvalContext), so that a replay gives its fitness bit for bit.
    pub individual: u64,
}

/// The elites of a run, one per occupied cell, in the order their cells were first filled
/// (an improvement replaces the elite in place). Part of the optimisers' states.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Archive {
    /// The elites.
    pub elites: Vec<Elite>,
}

/// What adding a genome to an [`Archive`] did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Added {
    /// It filled an empty cell (with this fitness).
    New(f64),
    /// It beat the cell's elite by this much.
    Improved(f64),
    /// It did not beat the cell's elite (by this much, at most 0).
    Rejected(f64),
    /// It cannot be placed: non-finite fitness or a descriptor that does not fit.
    Invalid,
}

impl Added {
    /// Whether the archive changed.
    pub(crate) fn added(self) -> bool {
        matches!(self, Self::New(_) | Self::Improved(_))
    }
}

impl Archive {
    /// The slot of each occupied cell.
    pub(crate) fn index(&self) -> HashMap<usize, usize> {
        self.elites
            .iter()
            .enumerate()
            .map(|(slot, e)| (e.cell, slot))
            .collect()
    }

    /// Offers `genome` with `fitness` and `descriptor` to cell `cell`: it becomes the cell's
    /// elite if the cell is empty or its fitness is strictly higher. `index` is
    /// [`Archive::index`], kept up to date.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn offer(
        &mut self,
        index: &mut HashMap<usize, usize>,
        cell: usize,
        genome: &[f64],
        fitness: f64,
        descriptor: &[f64],
        (generation, individual): (u64, u64),
    ) -> Added {
        match index.get(&cell) {
            None => {
                index.insert(cell, self.elites.len());
                self.elites.push(Elite {
                    cell,
                    descriptor: descriptor.to_vec(),
                    fitness,
                    genome: genome.to_vec(),
                    generation,
                    individual,
                });
                Added::New(fitness)
            }
            Some(&slot) => {
                let elite = &mut self.elites[slot];
                let delta = fitness - elite.fitness;
                if fitness > elite.fitness {
                    elite.descriptor = descriptor.to_vec();
                    elite.fitness = fitness;
                    elite.genome = genome.to_vec();
                    elite.generation = generation;
                    elite.individual = individual;
                    Added::Improved(delta)
                } else {
                    Added::Rejected(delta)
                }
            }
        }
    }

    /// `sum(fitness - offset)` over the elites, in order.
    pub fn qd_score(&self, offset: f64) -> f64 {
        self.elites.iter().map(|e| e.fitness - offset).sum()
    }

    /// Why the elites cannot belong to an archive of `cells` cells over genomes with
    /// `bounds` and descriptors of `space` (`cell_of` gives the cell of a descriptor), if they
    /// cannot.
    pub(crate) fn check(
        &self,
        cells: usize,
        bounds: &[(f64, f64)],
        space: &DescriptorSpace,
        cell_of: impl Fn(&[f64]) -> usize,
    ) -> Result<(), String> {
        let mut seen = HashMap::new();
        for (i, e) in self.elites.iter().enumerate() {
            if e.cell >= cells {
                return Err(format!("elite {i} is in cell {}, of {cells}", e.cell));
            }
            if let Some(j) = seen.insert(e.cell, i) {
                return Err(format!("elites {j} and {i} share cell {}", e.cell));
            }
            if !e.fitness.is_finite() || e.fitness == f64::MIN {
                return Err(format!("elite {i}'s fitness {} is not finite", e.fitness));
            }
            if !space.fits(&e.descriptor) {
                return Err(format!(
                    "elite {i}'s descriptor {:?} does not fit the {} dimensions",
                    e.descriptor,
                    space.dims()
                ));
            }
            if cell_of(&e.descriptor) != e.cell {
                return Err(format!(
                    "elite {i}'s descriptor {:?} lies in cell {}, not {}",
                    e.descriptor,
                    cell_of(&e.descriptor),
                    e.cell
                ));
            }
            crate::bounds::check_genomes(std::slice::from_ref(&e.genome), bounds)
                .map_err(|m| format!("elite {i}: {m}"))?;
        }
        Ok(())
    }
}

/// How descriptors map to cells.
#[derive(Clone, Debug, PartialEq)]
pub enum Tessellation {
    /// A grid of `dims[j]` equal cells along dimension `j` of the space's bounds.
    Grid {
        /// Cells per dimension.
        dims: Vec<usize>,
        /// The descriptor's bounds.
        bounds: Vec<(f64, f64)>,
    },
    /// The Voronoi cells of centroids (CVT-MAP-Elites): a descriptor belongs to its nearest
    /// centroid (ties by lower index), measured in the space normalised to \[0, 1\] per
    /// dimension.
    Cvt {
        /// The centroids, in descriptor units.
        centroids: Vec<Vec<f64>>,
        /// The descriptor's bounds (for the normalisation).
        bounds: Vec<(f64, f64)>,
        /// The normalised centroids.
        tree: KdTree,
    },
}

impl Tessellation {
    /// The Voronoi tessellation of `centroids` within `bounds`.
    pub fn cvt(centroids: Vec<Vec<f64>>, bounds: Vec<(f64, f64)>) -> Self {
        let normalised: Vec<Vec<f64>> = centroids.iter().map(|c| normalise(c, &bounds)).collect();
        let tree = KdTree::new(bounds.len(), &normalised);
        Self::Cvt {
            centroids,
            bounds,
            tree,
        }
    }

    /// The number of cells.
    pub fn cells(&self) -> usize {
        match self {
            Self::Grid { dims, .. } => dims.iter().product(),
            Self::Cvt { centroids, .. } => centroids.len(),
        }
    }

    /// The cell of `descriptor` (finite, of the space's dimension); clipped into the bounds.
    pub fn cell_of(&self, descriptor: &[f64]) -> usize {
        match self {
            Self::Grid { dims, bounds } => {
                let mut cell = 0;
                for ((&d, &(lo, hi)), &n) in descriptor.iter().zip(bounds).zip(dims) {
                    let t = (d - lo) / (hi - lo) * n as f64;
                    let k = if t.is_nan() || t < 0.0 {
                        0
                    } else {
                        (t.floor() as usize).min(n - 1)
                    };
                    cell = cell * n + k;
                }
                cell
            }
            Self::Cvt { bounds, tree, .. } => tree
                .nearest(&normalise(descriptor, bounds), 1)
                .first()
                .map_or(0, |&(_, i)| i),
        }
    }

    /// Cells per dimension of a grid (empty for CVT).
    pub fn grid_dims(&self) -> Vec<usize> {
        match self {
            Self::Grid { dims, .. } => dims.clone(),
            Self::Cvt { .. } => Vec::new(),
        }
    }

    /// The centroids of CVT (empty for a grid).
    pub fn centroids(&self) -> &[Vec<f64>] {
        match self {
            Self::Grid { .. } => &[],
            Self::Cvt { centroids, .. } => centroids,
        }
    }
}

fn normalise(d: &[f64], bounds: &[(f64, f64)]) -> Vec<f64> {
    d.iter()
        .zip(bounds)
        .map(|(&d, &(lo, hi))| ((d - lo) / (hi - lo)).clamp(0.0, 1.0))
        .collect()
}

/// An optimiser's archive, type-erased for the command line: what `archive.json` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArchiveView {
    /// The optimiser's kind (`map-elites`, `cvt-map-elites`, `cma-me`, `novelty-search`).
    pub kind: String,
    /// The descriptor's names and bounds.
    pub space: DescriptorSpace,
    /// The number of cells (0 for a novelty archive, which has none).
    pub cells: usize,
    /// Cells per dimension of a grid archive (empty otherwise).
    pub grid: Vec<usize>,
    /// The centroids of a CVT archive, in descriptor units (empty otherwise).
    pub centroids: Vec<Vec<f64>>,
    /// The elites (for a novelty archive: its entries, `cell` their index).
    pub elites: Vec<Elite>,
}

impl ArchiveView {
    /// The number of elites.
    pub fn len(&self) -> usize {
        self.elites.len()
    }

    /// Whether the archive holds no elite.
    pub fn is_empty(&self) -> bool {
        self.elites.is_empty()
    }

    /// The fraction of cells filled, in \[0, 1\] (`None` without cells).
    pub fn coverage(&self) -> Option<f64> {
        (self.cells > 0).then(|| self.elites.len() as f64 / self.cells as f64)
    }

    /// `sum(fitness - offset)` over the elites, in order (pyribs's `qd_score` with
    /// `qd_score_offset = offset`).
    pub fn qd_score(&self, offset: f64) -> f64 {
        self.elites.iter().map(|e| e.fitness - offset).sum()
    }

    /// The elite of highest fitness (the first of equals).
    pub fn best(&self) -> Option<&Elite> {
        self.elites
            .iter()
            .reduce(|a, b| if b.fitness > a.fitness { b } else { a })
    }
}

/// Quality-diversity figures of a generation, in the fitness log beside the fitness
/// statistics (only for the optimisers that keep an archive).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QdStats {
    /// Elites in the archive after the generation.
    pub archive_size: u64,
    /// Fraction of cells filled (absent for a novelty archive, which has no cells).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub coverage: Option<f64>,
    /// `sum(fitness - qd_offset)` over the elites.
    pub qd_score: f64,
    /// The offset of `qd_score` (the optimiser's `qd_offset` key).
    pub qd_offset: f64,
}

impl QdStats {
    /// The figures of `archive` with `cells` cells (0: none) and offset `offset`.
    pub fn of(archive: &Archive, cells: usize, offset: f64) -> Self {
        Self {
            archive_size: archive.elites.len() as u64,
            coverage: (cells > 0).then(|| archive.elites.len() as f64 / cells as f64),
            qd_score: archive.qd_score(offset),
            qd_offset: offset,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_cells_are_row_major_and_clipped() {
        let t = Tessellation::Grid {
            dims: vec![4, 10],
            bounds: vec![(0.0, 1.0), (-5.0, 5.0)],
        };
        assert_eq!(t.cells(), 40);
        assert_eq!(t.cell_of(&[0.0, -5.0]), 0);
        assert_eq!(t.cell_of(&[0.3, 0.5]), 10 + 5);
        assert_eq!(t.cell_of(&[1.0, 5.0]), 39);
        assert_eq!(t.cell_of(&[9.0, -99.0]), 30);
        assert_eq!(t.cell_of(&[-1.0, 4.99]), 9);
    }

    #[test]
    fn offers_fill_improve_or_lose() {
        let mut a = Archive::default();
        let mut index = a.index();
        assert_eq!(
            a.offer(&mut index, 3, &[1.0], 2.0, &[0.1], (0, 0)),
            Added::New(2.0)
        );
        assert_eq!(
            a.offer(&mut index, 3, &[2.0], 1.5, &[0.1], (0, 0)),
            Added::Rejected(-0.5)
        );
        assert_eq!(
            a.offer(&mut index, 3, &[3.0], 2.5, &[0.2], (0, 0)),
            Added::Improved(0.5)
        );
        assert_eq!(
            a.offer(&mut index, 0, &[4.0], -1.0, &[0.0], (0, 0)),
            Added::New(-1.0)
        );
        assert_eq!(a.elites.len(), 2);
        assert_eq!(a.elites[0].genome, vec![3.0]);
        assert_eq!(a.qd_score(-1.0), 3.5 + 0.0);
        let cvt = Tessellation::cvt(vec![vec![0.0], vec![10.0]], vec![(0.0, 10.0)]);
        assert_eq!(
            (
                cvt.cell_of(&[4.9]),
                cvt.cell_of(&[5.1]),
                cvt.cell_of(&[5.0])
            ),
            (0, 1, 0)
        );
    }
}
