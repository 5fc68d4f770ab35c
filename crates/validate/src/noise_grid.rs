//! Noise grids: the levels at which a champion is tested.
//!
//! A grid is written either as scales of the noise the champion was evolved with, all sources
//! together (`0,0.5,1,2,4`, the default), or as levels per source, separated by `;`, each a list
//! of `source=sigma` (`ir=0,odometer=0;ir=0.02,odometer=0.0001`), sources being those of
//! [`NoiseConfig::SOURCES`] (`ir`, `odometer`, `compass`, `motor`, `light`, `laser`,
//! `range_and_bearing`, and the per-trial perturbations `ir_gain`, `motor_gain`); a source a
//! level does not name keeps its evolved level.
//!
//! A champion evolved without any noise has nothing to scale; its scales apply to ARSim
//! v1.1.9's noise instead ([`ARSIM_NOISE`]: IR sigma 0.02, odometer sigma 0.0001), so that its
//! grid still tests it under noise.

use crate::error::ValidateError;
use ares_experiment::NoiseConfig;
use serde::{Deserialize, Serialize};

/// The default grid: the evolved noise scaled by these factors.
pub const DEFAULT_SCALES: [f64; 5] = [0.0, 0.5, 1.0, 2.0, 4.0];

/// ARSim v1.1.9's noise, the unit of the scales for a champion evolved without noise.
///
/// Each source declares its own level here beside its sensor (`unit_level` of
/// [`ares_sim::Noise`]), so a new sensor's noise is in every grid without a word in this crate.
pub const ARSIM_NOISE: NoiseConfig = NoiseConfig::unit_levels();

/// What the scales of a grid multiply: the evolved noise, or ARSim's if that is all zero.
pub fn scale_unit(evolved: &NoiseConfig) -> NoiseConfig {
    let all_zero = NoiseConfig::SOURCES
        .iter()
        .all(|name| evolved.get(name).unwrap_or(0.0) == 0.0);
    if all_zero { ARSIM_NOISE } else { *evolved }
}

/// One level of a grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NoiseLevel {
    /// How the level was written, e.g. "x2" or "ir=0.04".
    pub label: String,
    /// The scale of the evolved noise, for scaled levels.
    pub scale: Option<f64>,
    /// The standard deviations of every source at this level.
    pub noise: NoiseConfig,
}

fn value(text: &str, what: &str) -> Result<f64, ValidateError> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| ValidateError::BadNoise(format!("{what} {text:?} is not a number")))?;
    if !v.is_finite() || v < 0.0 {
        return Err(ValidateError::BadNoise(format!(
            "{what} {text:?} is not allowed: noise levels are finite numbers >= 0"
        )));
    }
    Ok(v)
}

/// The evolved noise times `scale`, every source.
pub fn scaled(evolved: &NoiseConfig, scale: f64) -> NoiseConfig {
    evolved.map(|v| Some(v.unwrap_or(0.0) * scale))
}

/// The default grid for a champion evolved with `evolved`.
pub fn default_grid(evolved: &NoiseConfig) -> Vec<NoiseLevel> {
    let unit = scale_unit(evolved);
    DEFAULT_SCALES
        .iter()
        .map(|&k| NoiseLevel {
            label: format!("x{k}"),
            scale: Some(k),
            noise: scaled(&unit, k),
        })
        .collect()
}

/// Parses a grid (see the module docs) for a champion evolved with `evolved`.
pub fn parse_grid(text: &str, evolved: &NoiseConfig) -> Result<Vec<NoiseLevel>, ValidateError> {
    let text = text.trim();
    if text.is_empty() {
        return Err(ValidateError::BadNoise("the grid is empty".into()));
    }
    let levels = if text.contains('=') {
        text.split(';')
            .map(|level| {
                if level.trim().is_empty() {
                    return Err(ValidateError::BadNoise(format!(
                        "{text:?} has an empty level: separate levels with ';', each a list of source=sigma"
                    )));
                }
                let mut noise = scaled(evolved, 1.0);
                let mut named: Vec<&str> = Vec::new();
                for part in level.split(',').filter(|p| !p.trim().is_empty()) {
                    let (source, sigma) = part.split_once('=').ok_or_else(|| {
                        ValidateError::BadNoise(format!(
                            "{part:?}: write source=sigma, with source one of {}",
                            NoiseConfig::SOURCES.join(", ")
                        ))
                    })?;
                    let v = Some(value(sigma, source.trim())?);
                    let slot = noise.slot(source.trim()).ok_or_else(|| {
                        ValidateError::BadNoise(format!(
                            "unknown noise source {:?}: allowed are {}",
                            source.trim(),
                            NoiseConfig::SOURCES.join(", ")
                        ))
                    })?;
                    // A source named twice in one level would keep only its last sigma.
                    if named.contains(&source.trim()) {
                        return Err(ValidateError::BadNoise(format!(
                            "{:?} names {:?} twice: give each source at most once per level",
                            level.trim(),
                            source.trim()
                        )));
                    }
                    named.push(source.trim());
                    *slot = v;
                }
                Ok(NoiseLevel {
                    label: level.trim().to_string(),
                    scale: None,
                    noise,
                })
            })
            .collect::<Result<Vec<_>, _>>()?
    } else {
        let unit = scale_unit(evolved);
        text.split(',')
            .map(|k| {
                let k = value(k, "noise scale")?;
                Ok(NoiseLevel {
                    label: format!("x{k}"),
                    scale: Some(k),
                    noise: scaled(&unit, k),
                })
            })
            .collect::<Result<Vec<_>, ValidateError>>()?
    };
    if levels.is_empty() {
        return Err(ValidateError::BadNoise("the grid has no levels".into()));
    }
    Ok(levels)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn evolved() -> NoiseConfig {
        let mut noise = NoiseConfig::default();
        let levels = [
            ("ir", 0.02),
            ("odometer", 0.0001),
            ("compass", 0.0),
            ("motor", 0.0),
            ("light", 0.01),
            ("ir_gain", 0.1),
            ("motor_gain", 0.0),
        ];
        for (key, level) in levels {
            *noise.slot(key).unwrap() = Some(level);
        }
        noise
    }

    #[test]
    fn light_and_laser_are_sources_of_a_grid() {
        let g = parse_grid("light=0.05;laser=0.1,ir=0", &evolved()).unwrap();
        assert_eq!(g[0].noise.get("light"), Some(0.05));
        assert_eq!(g[0].noise.get("ir"), Some(0.02));
        assert_eq!(g[1].noise.get("laser"), Some(0.1));
        assert_eq!(g[1].noise.get("light"), Some(0.01));
    }

    #[test]
    fn scales_multiply_every_source() {
        let g = parse_grid("0, 2", &evolved()).unwrap();
        assert_eq!(g.len(), 2);
        assert_eq!(g[0].noise.get("ir"), Some(0.0));
        assert_eq!(g[1].noise.get("ir"), Some(0.04));
        assert_eq!(g[1].noise.get("light"), Some(0.02));
        assert_eq!(g[1].noise.get("odometer"), Some(0.0002));
        assert_eq!(default_grid(&evolved()).len(), 5);
    }

    #[test]
    fn per_source_levels_keep_the_others() {
        let g = parse_grid("ir=0.1;odometer=0.5,ir=0", &evolved()).unwrap();
        assert_eq!(g[0].noise.get("ir"), Some(0.1));
        assert_eq!(g[0].noise.get("odometer"), Some(0.0001));
        assert_eq!(g[1].noise.get("ir"), Some(0.0));
        assert_eq!(g[1].noise.get("odometer"), Some(0.5));
    }

    #[test]
    fn a_noise_free_champion_is_tested_under_arsims_noise() {
        let g = default_grid(&NoiseConfig::default());
        assert_eq!(g[0].noise.get("ir"), Some(0.0));
        assert_eq!(g[2].noise.get("ir"), Some(0.02));
        assert_eq!(g[4].noise.get("odometer"), Some(0.0004));
    }

    #[test]
    fn bad_levels_are_refused() {
        for bad in [
            "-1",
            "nan",
            "x",
            "ir=-0.1",
            "sonar=0.1",
            "",
            "ir=inf",
            "ir",
            "ir=0.1;",
            ";ir=0",
        ] {
            assert!(parse_grid(bad, &evolved()).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_source_named_twice_in_a_level_is_refused() {
        let e = parse_grid("ir=0.1,ir=0.5", &evolved())
            .unwrap_err()
            .to_string();
        assert!(e.contains("\"ir\" twice"), "{e}");
        // The same source in two levels is what a grid is for.
        assert!(parse_grid("ir=0.1;ir=0.5", &evolved()).is_ok());
    }
}
