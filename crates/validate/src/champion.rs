//! Finding and loading the champion a command names.

use crate::error::ValidateError;
use ares_experiment::{ChampionFile, Experiment};
use std::path::{Path, PathBuf};

/// A champion with its checked experiment and the file it came from.
#[derive(Debug)]
pub struct LoadedChampion {
    /// The champion file's contents.
    pub champion: ChampionFile,
    /// Its embedded experiment, checked.
    pub experiment: Experiment,
    /// The champion file.
    pub path: PathBuf,
}

/// Loads `target`: a champion file, or a run folder holding `champion.json`.
pub fn load_champion(target: &Path) -> Result<LoadedChampion, ValidateError> {
    let path = if target.is_dir() {
        target.join("champion.json")
    } else {
        target.to_path_buf()
    };
    let (champion, experiment) = ChampionFile::load(&path)?;
    Ok(LoadedChampion {
        champion,
        experiment,
        path,
    })
}
