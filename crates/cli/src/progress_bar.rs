//! [`ProgressBar`]: an indicatif progress bar on stderr.

use std::io::IsTerminal;

use indicatif::{ProgressDrawTarget, ProgressStyle};

use ares_evo::{EvoError, GenerationReport, Observer, Progress};

/// Shows "generation / total, best, mean, evaluations per second, ETA" on stderr.
pub struct ProgressBar {
    bar: indicatif::ProgressBar,
    /// Trials of the champion's end-of-session measurement (0: none shown).
    measure_trials: u64,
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
        Self {
            bar,
            measure_trials: 0,
        }
    }

    /// Shows the champion's measurement on `trials` fresh trials when the session ends: on a
    /// short run it takes most of the time, which would otherwise look like a hang.
    pub fn with_measure_trials(mut self, trials: u64) -> Self {
        self.measure_trials = trials;
        self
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

    fn measuring(&mut self, _progress: &Progress) -> Result<(), EvoError> {
        self.bar.set_message(format!(
            "measuring the champion on {} fresh trials (--skip-measure skips it)",
            self.measure_trials
        ));
        self.bar
            .enable_steady_tick(std::time::Duration::from_millis(200));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_champions_measurement_is_shown_with_its_trials() {
        let mut bar = ProgressBar::new(1, 0, true).with_measure_trials(100);
        Observer::measuring(&mut bar, &Progress::default()).unwrap();
        let shown = bar.bar.message();
        assert!(
            shown.contains("measuring the champion on 100 fresh trials"),
            "{shown}"
        );
        bar.finish(&Progress::default()).unwrap();
    }
}
