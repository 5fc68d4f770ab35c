//! [`DescriptorSpace`]: the names and bounds of a behaviour descriptor, and
//! [`DescribedFitness`]: a closure that reports fitness and descriptor together.

use serde::{Deserialize, Serialize};

use crate::{EvalContext, EvoError, FitnessFunction};

/// Names and bounds of a behaviour descriptor (empty: the function reports none).
///
/// Quality-diversity optimisers (`map-elites`, `cvt-map-elites`, `cma-me`) tile the box the
/// bounds span into cells; `novelty-search` scales each dimension by its range before it
/// measures distances. A descriptor outside the bounds is clipped into them (into the edge
/// cells), as pyribs does.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DescriptorSpace {
    /// One name per dimension (`x`, `y`, ...).
    pub names: Vec<String>,
    /// `(lo, hi)` of each dimension, in the descriptor's own units.
    pub bounds: Vec<(f64, f64)>,
}

impl DescriptorSpace {
    /// A space of the named dimensions with their bounds.
    pub fn new(names: Vec<String>, bounds: Vec<(f64, f64)>) -> Self {
        Self { names, bounds }
    }

    /// The number of dimensions.
    pub fn dims(&self) -> usize {
        self.bounds.len()
    }

    /// Whether the function reports no descriptor.
    pub fn is_empty(&self) -> bool {
        self.bounds.is_empty()
    }

    /// Refuses a space a quality-diversity optimiser of kind `kind` cannot use: none at all,
    /// names and bounds of different counts, a bound that is not finite or has `lo >= hi`.
    pub fn check_for(&self, kind: &str) -> Result<(), EvoError> {
        let bad = |value: String, allowed: String| EvoError::InvalidParameter {
            key: "task.descriptor",
            value,
            allowed,
        };
        if self.is_empty() {
            return Err(bad(
                "none".into(),
                format!(
                    "optimizer kind {kind:?} needs a behaviour descriptor: the task must report \
                     one (for example `[task] descriptor = \"final-position\"`)"
                ),
            ));
        }
        if self.names.len() != self.bounds.len() {
            return Err(bad(
                format!("{} names, {} bounds", self.names.len(), self.bounds.len()),
                "one name per dimension".into(),
            ));
        }
        for (name, &(lo, hi)) in self.names.iter().zip(&self.bounds) {
            if !(lo.is_finite() && hi.is_finite() && lo < hi && (hi - lo).is_finite()) {
                return Err(bad(
                    format!("{name} in ({lo}, {hi})"),
                    "bounds must be finite numbers with lo < hi".into(),
                ));
            }
        }
        Ok(())
    }

    /// `descriptor` scaled into \[0, 1\] per dimension (clipped), for distances that do not
    /// depend on the dimensions' units.
    pub fn normalise(&self, descriptor: &[f64]) -> Vec<f64> {
        descriptor
            .iter()
            .zip(&self.bounds)
            .map(|(&d, &(lo, hi))| ((d - lo) / (hi - lo)).clamp(0.0, 1.0))
            .collect()
    }

    /// Whether `descriptor` can be placed: one finite value per dimension.
    pub fn fits(&self, descriptor: &[f64]) -> bool {
        descriptor.len() == self.dims() && descriptor.iter().all(|d| d.is_finite())
    }
}

/// The component-wise mean of `parts` (in order, summed left to right), the default way an
/// evaluation's descriptor comes from its parts' (trials'). Empty when there are no parts or
/// the parts disagree in length.
pub fn mean_descriptor(parts: &[Vec<f64>]) -> Vec<f64> {
    let Some(first) = parts.first() else {
        return Vec::new();
    };
    if parts.iter().any(|p| p.len() != first.len()) {
        return Vec::new();
    }
    let n = parts.len() as f64;
    (0..first.len())
        .map(|j| parts.iter().map(|p| p[j]).sum::<f64>() / n)
        .collect()
}

/// A fitness function made of a closure returning fitness and descriptor together, with its
/// descriptor space: for tests, examples and benchmarks on toy problems.
///
/// ```
/// use ares_evo::{DescribedFitness, DescriptorSpace, EvalContext, FitnessFunction};
///
/// let space = DescriptorSpace::new(vec!["x".into()], vec![(-1.0, 1.0)]);
/// let f = DescribedFitness::new(space, |g: &[f64], _: &EvalContext| (-g[0] * g[0], vec![g[0]]));
/// let ctx = EvalContext::evaluation(1, 0, 0);
/// assert_eq!(f.evaluate(&[0.5], &ctx), -0.25);
/// assert_eq!(f.evaluate_part_described(&[0.5], &ctx, 0), (-0.25, vec![0.5]));
/// assert_eq!(f.descriptor_space().dims(), 1);
/// ```
pub struct DescribedFitness<F> {
    space: DescriptorSpace,
    f: F,
}

impl<F> DescribedFitness<F>
where
    F: Fn(&[f64], &EvalContext) -> (f64, Vec<f64>) + Sync,
{
    /// The function `f` over the descriptor space `space`.
    pub fn new(space: DescriptorSpace, f: F) -> Self {
        Self { space, f }
    }
}

impl<F> FitnessFunction for DescribedFitness<F>
where
    F: Fn(&[f64], &EvalContext) -> (f64, Vec<f64>) + Sync,
{
    fn evaluate(&self, genome: &[f64], ctx: &EvalContext) -> f64 {
        (self.f)(genome, ctx).0
    }

    fn descriptor_space(&self) -> DescriptorSpace {
        self.space.clone()
    }

    fn evaluate_part_described(
        &self,
        genome: &[f64],
        ctx: &EvalContext,
        _part: u64,
    ) -> (f64, Vec<f64>) {
        (self.f)(genome, ctx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_spaces_are_refused_with_what_is_wrong() {
        let e = DescriptorSpace::default()
            .check_for("map-elites")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("map-elites") && e.contains("needs a behaviour descriptor"),
            "{e}"
        );
        let e = DescriptorSpace::new(vec!["x".into()], vec![(0.0, 1.0), (0.0, 1.0)])
            .check_for("map-elites")
            .unwrap_err()
            .to_string();
        assert!(e.contains("1 names, 2 bounds"), "{e}");
        for b in [
            (1.0, 1.0),
            (2.0, 1.0),
            (0.0, f64::INFINITY),
            (f64::NAN, 1.0),
        ] {
            let e = DescriptorSpace::new(vec!["x".into()], vec![b])
                .check_for("cma-me")
                .unwrap_err()
                .to_string();
            assert!(e.starts_with("task.descriptor = x in"), "{e}");
        }
        assert!(
            DescriptorSpace::new(vec!["x".into()], vec![(-1.0, 1.0)])
                .check_for("map-elites")
                .is_ok()
        );
    }

    #[test]
    fn the_mean_of_parts_is_component_wise_and_in_order() {
        let parts = vec![vec![1.0, 2.0], vec![3.0, 6.0], vec![5.0, 1.0]];
        assert_eq!(mean_descriptor(&parts), vec![3.0, 3.0]);
        assert!(mean_descriptor(&[]).is_empty());
        assert!(mean_descriptor(&[vec![1.0], vec![1.0, 2.0]]).is_empty());
        let space =
            DescriptorSpace::new(vec!["a".into(), "b".into()], vec![(0.0, 4.0), (-1.0, 1.0)]);
        assert_eq!(space.normalise(&[1.0, 3.0]), vec![0.25, 1.0]);
        assert!(space.fits(&[0.0, 9.0]) && !space.fits(&[0.0]) && !space.fits(&[0.0, f64::NAN]));
    }
}
