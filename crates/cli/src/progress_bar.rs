//! [`ProgressBar`]: an indicatif progress bar on stderr.

use std::io::IsTerminal;

use indicatif::{ProgressDrawTarget, ProgressStyle};

use ares_evo::{Budget, EvoError, GenerationReport, Observer, Progress};

/// The bar's length: it counts the budget in thousandths.
const SCALE: u64 = 1000;

/// Shows "generation, best, mean, evaluations per second, share of the budget, ETA" on stderr.
pub struct ProgressBar {
    bar: indicatif::ProgressBar,
    budget: Budget,
    /// Trials of the champion's end-of-session measurement (0: none shown).
    measure_trials: u64,
}

impl ProgressBar {
    /// A bar over `budget` (whichever of its generations, evaluations and robot-steps runs out
    /// first), `start` of it already spent (a resumed run corrects this from its state when it
    /// starts). Hidden when `hidden` is set or stderr is not a terminal.
    pub fn new(budget: Budget, start: &Progress, hidden: bool) -> Self {
        let target = if hidden || !std::io::stderr().is_terminal() {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = indicatif::ProgressBar::with_draw_target(Some(SCALE), target);
        let style = ProgressStyle::with_template("{prefix} {wide_bar} {msg} ETA {eta}")
            .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        let this = Self {
            bar,
            budget,
            measure_trials: 0,
        };
        this.show(start);
        this
    }

    /// The share of the budget `progress` has spent, in thousandths.
    fn spent(&self, p: &Progress) -> u64 {
        let share = |done: u64, of: u64| {
            if of == 0 {
                0.0
            } else {
                done as f64 / of as f64
            }
        };
        let b = &self.budget;
        let most = share(p.generation, b.generations)
            .max(share(p.evaluations, b.evaluations))
            .max(share(p.cost, b.cost));
        ((most * SCALE as f64) as u64).min(SCALE)
    }

    fn show(&self, p: &Progress) {
        self.bar.set_position(self.spent(p));
        self.bar.set_prefix(format!("generation {}", p.generation));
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
        self.show(progress);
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
        self.show(progress);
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
        let budget = Budget {
            generations: 1,
            evaluations: 0,
            cost: 0,
        };
        let mut bar = ProgressBar::new(budget, &Progress::default(), true).with_measure_trials(100);
        Observer::measuring(&mut bar, &Progress::default()).unwrap();
        let shown = bar.bar.message();
        assert!(
            shown.contains("measuring the champion on 100 fresh trials"),
            "{shown}"
        );
        bar.finish(&Progress::default()).unwrap();
    }

    #[test]
    fn the_bar_counts_the_budget_that_runs_out_first() {
        let budget = Budget {
            generations: 100_000,
            evaluations: 0,
            cost: 2_000,
        };
        let bar = ProgressBar::new(budget, &Progress::default(), true);
        let progress = Progress {
            generation: 10,
            cost: 500,
            ..Progress::default()
        };
        assert_eq!(bar.spent(&progress), 250);
        let past = Progress {
            cost: 2_100,
            ..progress
        };
        assert_eq!(bar.spent(&past), SCALE);
    }
}
