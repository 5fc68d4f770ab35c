//! Checks of a file as written, beyond what serde reads from it: what a read configuration
//! can no longer tell (an array element dropped, a key that its table ignores).

use super::arity::check_lengths;
use super::check::Problem;
use serde::Serialize;

/// A configuration read from TOML text by [`super::parse_toml`], which then checks the text
/// with [`Written::check_written`].
pub trait Written: Serialize + Sized {
    /// Checks `src`, from which `self` was read: by default, that no array of `src` holds
    /// more elements than were read.
    fn check_written(&self, src: &str) -> Result<(), Problem> {
        check_lengths(src, self)
    }
}

/// Besides the arrays' lengths, a scenario may not give a start pose both in `[robot]` and in
/// `[team]` (see [`super::team`]).
impl Written for super::ScenarioConfig {
    fn check_written(&self, src: &str) -> Result<(), Problem> {
        check_lengths(src, self)?;
        super::team::check_not_both(src)
    }
}
