//! [`KdTree`]: a static k-d tree over points of a few dimensions, for the k nearest
//! neighbours of novelty search and the nearest centroid of CVT-MAP-Elites.
//!
//! Built once over a set of points (median splits, cycling through the axes), queried many
//! times. Results are exactly the brute-force ones: the k smallest squared Euclidean distances,
//! ties broken by the lower point index, found in `O(log n)` for points spread in a few
//! dimensions.

/// A k-d tree over `n` points of `dim` coordinates, stored flat in tree order.
#[derive(Clone, Debug, PartialEq)]
pub struct KdTree {
    dim: usize,
    /// The points' coordinates in tree order: position `p` holds point `order[p]`.
    points: Vec<f64>,
    /// Point indices in tree order: the node of range `lo..hi` (more than [`LEAF`] points)
    /// is position `(lo + hi) / 2`, its left subtree `lo..mid`, its right `mid + 1..hi`; a
    /// range of at most [`LEAF`] points is a leaf, scanned whole.
    order: Vec<usize>,
}

/// The most points a leaf holds.
const LEAF: usize = 8;

/// The squared Euclidean distance of two points, summed in coordinate order.
pub fn distance2(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

impl KdTree {
    /// The tree over `points` (each of `dim` coordinates, all finite).
    pub fn new(dim: usize, points: &[Vec<f64>]) -> Self {
        let flat: Vec<f64> = points.iter().flat_map(|p| p.iter().copied()).collect();
        Self::from_flat(dim.max(1), flat)
    }

    /// The tree over `points` laid flat, `dim` coordinates after another.
    pub fn from_flat(dim: usize, points: Vec<f64>) -> Self {
        let dim = dim.max(1);
        let n = points.len() / dim;
        let mut order: Vec<usize> = (0..n).collect();
        build(&points, dim, &mut order, 0);
        let sorted = order
            .iter()
            .flat_map(|&i| points[i * dim..(i + 1) * dim].iter().copied())
            .collect();
        Self {
            dim,
            points: sorted,
            order,
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether the tree holds no point.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Coordinates of the point at tree position `p`.
    fn at(&self, p: usize) -> &[f64] {
        &self.points[p * self.dim..(p + 1) * self.dim]
    }

    /// The `k` points nearest to `query`, as `(squared distance, index)` from nearest to
    /// farthest, ties by lower index (fewer when the tree holds fewer).
    pub fn nearest(&self, query: &[f64], k: usize) -> Vec<(f64, usize)> {
        let mut best: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
        if k > 0 && !self.order.is_empty() {
            let mut offsets = vec![0.0; self.dim];
            self.search(
                query,
                k,
                0,
                self.order.len(),
                0,
                0.0,
                &mut offsets,
                &mut best,
            );
        }
        best
    }

    fn offer(&self, query: &[f64], k: usize, p: usize, best: &mut Vec<(f64, usize)>) {
        let candidate = (distance2(query, self.at(p)), self.order[p]);
        let before = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if best.len() < k || before(&candidate, &best[best.len() - 1]).is_lt() {
            let at = best.partition_point(|e| before(e, &candidate).is_lt());
            best.insert(at, candidate);
            best.truncate(k);
        }
    }

    /// Searches the range `lo..hi` at `depth`, whose cell lies at squared distance at least
    /// `cell` from the query (`offsets`: the query's distance to the cell along each axis, as
    /// Arya and Mount's incremental distance).
    #[allow(clippy::too_many_arguments)]
    fn search(
        &self,
        query: &[f64],
        k: usize,
        lo: usize,
        hi: usize,
        depth: usize,
        cell: f64,
        offsets: &mut [f64],
        best: &mut Vec<(f64, usize)>,
    ) {
        if hi - lo <= LEAF {
            for p in lo..hi {
                self.offer(query, k, p, best);
            }
            return;
        }
        let mid = (lo + hi) / 2;
        self.offer(query, k, mid, best);
        let axis = depth % self.dim;
        let delta = query[axis] - self.at(mid)[axis];
        let (near, far) = if delta < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        if near.0 < near.1 {
            self.search(query, k, near.0, near.1, depth + 1, cell, offsets, best);
        }
        // The far cell is at least this far: the near cell's bound with this axis's offset
        // replaced by the distance to the splitting plane.
        let old = offsets[axis];
        let far_cell = cell - old * old + delta * delta;
        // Visit it unless every point there is strictly farther than the k-th.
        if far.0 < far.1 && (best.len() < k || far_cell <= best[best.len() - 1].0) {
            offsets[axis] = delta;
            self.search(query, k, far.0, far.1, depth + 1, far_cell, offsets, best);
            offsets[axis] = old;
        }
    }
}

fn build(points: &[f64], dim: usize, slice: &mut [usize], depth: usize) {
    if slice.len() <= LEAF {
        return;
    }
    let axis = depth % dim;
    let mid = slice.len() / 2;
    slice.select_nth_unstable_by(mid, |&a, &b| {
        points[a * dim + axis]
            .total_cmp(&points[b * dim + axis])
            .then(a.cmp(&b))
    });
    let (left, right) = slice.split_at_mut(mid);
    build(points, dim, left, depth + 1);
    build(points, dim, &mut right[1..], depth + 1);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn brute(points: &[Vec<f64>], q: &[f64], k: usize) -> Vec<(f64, usize)> {
        let mut all: Vec<(f64, usize)> = points
            .iter()
            .enumerate()
            .map(|(i, p)| (distance2(q, p), i))
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all
    }

    proptest! {
        #[test]
        fn nearest_are_the_brute_force_ones(
            points in prop::collection::vec(prop::collection::vec(-2i32..3, 3), 0..200),
            q in prop::collection::vec(-3.0f64..3.0, 3),
            k in 0usize..12,
        ) {
            // Small integer coordinates: many ties and duplicates.
            let points: Vec<Vec<f64>> = points
                .iter()
                .map(|p| p.iter().map(|&x| f64::from(x) * 0.5).collect())
                .collect();
            let tree = KdTree::new(3, &points);
            prop_assert_eq!(tree.nearest(&q, k), brute(&points, &q, k));
        }
    }
}
