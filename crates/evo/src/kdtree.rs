//! [`KdTree`]: a static k-d tree over points of a few dimensions, for the k nearest
//! neighbours of novelty search and the nearest centroid of CVT-MAP-Elites.
//!
//! Built once over a set of points (median splits, cycling through the axes), queried many
//! times. Results are exactly the brute-force ones: the k smallest squared Euclidean distances,
//! ties broken by the lower point index, found in `O(log n)` for points spread in a few
//! dimensions.

/// A k-d tree over `n` points of `dim` coordinates, stored flat.
#[derive(Clone, Debug, PartialEq)]
pub struct KdTree {
    dim: usize,
    points: Vec<f64>,
    /// Point indices in tree order: the node of range `lo..hi` is `order[(lo + hi) / 2]`, its
    /// left subtree `lo..mid`, its right `mid + 1..hi`.
    order: Vec<usize>,
}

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
        let n = points.len() / dim.max(1);
        let mut tree = Self {
            dim: dim.max(1),
            points,
            order: (0..n).collect(),
        };
        let mut order = std::mem::take(&mut tree.order);
        tree.build(&mut order, 0);
        tree.order = order;
        tree
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.order.len()
    }

    /// Whether the tree holds no point.
    pub fn is_empty(&self) -> bool {
        self.order.is_empty()
    }

    /// Coordinates of point `i`.
    pub fn point(&self, i: usize) -> &[f64] {
        &self.points[i * self.dim..(i + 1) * self.dim]
    }

    fn build(&self, slice: &mut [usize], depth: usize) {
        if slice.len() <= 1 {
            return;
        }
        let axis = depth % self.dim;
        let mid = slice.len() / 2;
        slice.select_nth_unstable_by(mid, |&a, &b| {
            self.point(a)[axis]
                .total_cmp(&self.point(b)[axis])
                .then(a.cmp(&b))
        });
        let (left, right) = slice.split_at_mut(mid);
        self.build(left, depth + 1);
        self.build(&mut right[1..], depth + 1);
    }

    /// The `k` points nearest to `query`, as `(squared distance, index)` from nearest to
    /// farthest, ties by lower index (fewer when the tree holds fewer).
    pub fn nearest(&self, query: &[f64], k: usize) -> Vec<(f64, usize)> {
        let mut best: Vec<(f64, usize)> = Vec::with_capacity(k + 1);
        if k > 0 {
            self.search(query, k, 0, self.order.len(), 0, &mut best);
        }
        best
    }

    fn search(
        &self,
        query: &[f64],
        k: usize,
        lo: usize,
        hi: usize,
        depth: usize,
        best: &mut Vec<(f64, usize)>,
    ) {
        if lo >= hi {
            return;
        }
        let mid = (lo + hi) / 2;
        let i = self.order[mid];
        let p = self.point(i);
        let d = distance2(query, p);
        let worse = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if best.len() < k || worse(&(d, i), &best[best.len() - 1]).is_lt() {
            let at = best.partition_point(|e| worse(e, &(d, i)).is_lt());
            best.insert(at, (d, i));
            best.truncate(k);
        }
        let axis = depth % self.dim;
        let delta = query[axis] - p[axis];
        let (near, far) = if delta < 0.0 {
            ((lo, mid), (mid + 1, hi))
        } else {
            ((mid + 1, hi), (lo, mid))
        };
        self.search(query, k, near.0, near.1, depth + 1, best);
        // Visit the far side unless every point there is strictly farther than the k-th.
        if best.len() < k || delta * delta <= best[best.len() - 1].0 {
            self.search(query, k, far.0, far.1, depth + 1, best);
        }
    }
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
            points in prop::collection::vec(prop::collection::vec(-2i32..3, 3), 0..80),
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
