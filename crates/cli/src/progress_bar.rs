//! [`ProgressBar`]: an indicatif progress bar on stderr.

use std::io::IsTerminal;

use indicatif::{ProgressDrawTarget, ProgressStyle};

use ares_evo::{EvoError, GenerationReport, Observer, Progress};

/// Shows "generation / total, best, mean, evaluations per second, ETA" on stderr.
pub struct ProgressBar {
    bar: indicatif::ProgressBar,
}

impl ProgressBar {
    /// A bar over `total_generations` generations, `start_generation` of them already done
    /// (a resumed run corrects this from its state when it starts). Hidden when `hidden` is
    /// set or stderr is not a terminal.
    pub fn new(total_generations: u64, start_generation: u64, hidden: bool) -> Self {
        let target = if hidden || !std::io::stderr().is_terminal() {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = indicatif::ProgressBar::with_draw_target(Some(total_generations), target);
        let style =
            ProgressStyle::with_template("generation {pos}/{len} {wide_bar} {msg} ETA {eta}")
                .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        bar.set_position(start_generation.min(total_generations));
        Self { bar }
    }
}

impl Observer for ProgressBar {
    fn start(&mut self, progress: &Progress, _until_generation: u64) -> Result<(), EvoError> {
        self.bar.set_position(progress.generation);
        Ok(())
    }

    fn generation(
        &mut self,
        progress: &Progress,
        report: &GenerationReport<'_>,
    ) -> Result<(), EvoError> {
        let stats = report.stats;
        let n = progress.history.len();
        let before = n
            .checked_sub(2)
            .map_or(0, |i| progress.history[i].evaluations);
        let evaluated = stats.evaluations.saturating_sub(before);
        let per_second = if stats.seconds > 0.0 {
            evaluated as f64 / stats.seconds
        } else {
            0.0
        };
        self.bar.set_position(progress.generation);
        self.bar.set_message(format!(
            "best {:.4} mean {:.4} {per_second:.0} evaluations/s",
            stats.best, stats.mean
        ));
        Ok(())
    }

    fn finish(&mut self, _progress: &Progress) -> Result<(), EvoError> {
        self.bar.finish();
        if !self.bar.is_hidden() {
            // The bar leaves the cursor on its line; what the command prints next starts anew.
            eprintln!();
        }
        Ok(())
    }
}
