//! `ares replay` of a team champion: every robot of the trial's team runs its own copy of the
//! champion's network in one [`ares_sim::Swarm`], as the evaluation ran it
//! ([`ares_experiment::Experiment::run_team_trial_in`]), and the outputs carry every robot
//! (the team layout of [`TraceSink::open_team`]; the viewer's team page).

use crate::Failure;
use crate::staging::Staging;
use crate::team_rows::TeamRecords;
use crate::trace::{TraceOutputs, TraceSink};
use crate::viewer::{TrialCaption, team_html};
use ares_experiment::TrialOutcome;
use ares_sim::{MotionRecord, RngKey, World};
use ares_validate::LoadedChampion;

/// What a replayed team trial gave.
pub struct TeamPlayed {
    /// What the replay scored.
    pub outcome: TrialOutcome,
    /// The team's worlds at the trial's end, in team order.
    pub robots: Vec<World>,
    /// The outputs, their rows all sent, to be finished (if any was asked for).
    pub sink: Option<TraceSink>,
    /// The viewer's page (if asked for).
    pub html: Option<String>,
}

/// Replays the team trial of `key`. With `html` (the viewer's page is asked for) the records
/// are held in memory for the page and sent to `outputs` afterwards; without, they stream to
/// `outputs` as the trial goes. `recorded` is what the evaluation recorded, for the page's
/// caption.
pub fn replay_team(
    loaded: &LoadedChampion,
    key: &RngKey,
    caption: (u64, Option<u64>, Option<TrialOutcome>),
    outputs: &TraceOutputs,
    html: bool,
    staging: &mut Staging,
) -> Result<TeamPlayed, Failure> {
    let experiment = &loaded.experiment;
    let network = &loaded.champion.network;
    let mut swarm = experiment.swarm(key);
    let mut brains = vec![network.clone(); swarm.len()];
    let names = network.neuron_names();
    let record_of = |w: &World, rows: usize| MotionRecord::with_brain(w, rows, names.clone());
    if html {
        let rows = experiment.config().simulation.steps as usize + 1;
        let mut records: Vec<MotionRecord> =
            swarm.robots().iter().map(|w| record_of(w, rows)).collect();
        let outcome =
            experiment.run_team_trial_in(&mut swarm, &mut brains, key, Some(&mut records));
        let (trial, fresh_seed, recorded) = caption;
        let page_caption = TrialCaption {
            trial,
            fresh_seed,
            outcome: &outcome,
            recorded: recorded.as_ref(),
        };
        let title = &experiment.config().name;
        let page = team_html(&page_caption, swarm.robots(), &records, title)?;
        let robots = swarm.robots();
        let mut sink = None;
        if outputs.any() {
            let mut s = TraceSink::open_team(outputs, staging, robots, records[0].columns())?;
            let steps = records.iter().map(MotionRecord::len).min().unwrap_or(0);
            for k in 0..steps {
                for (i, r) in records.iter().enumerate() {
                    if let Some(row) = r.row(k) {
                        s.team_row(i, row);
                    }
                }
            }
            sink = Some(s);
        }
        return Ok(TeamPlayed {
            outcome,
            robots: robots.to_vec(),
            sink,
            html: Some(page),
        });
    }
    let mut team = None;
    if outputs.any() {
        let robots = swarm.robots();
        let records: Vec<MotionRecord> = robots.iter().map(|w| record_of(w, 1)).collect();
        let sink = TraceSink::open_team(outputs, staging, robots, records[0].columns())?;
        team = Some(TeamRecords::new(records, sink));
    }
    let outcome = experiment.run_team_trial_in(
        &mut swarm,
        &mut brains,
        key,
        team.as_mut().map(TeamRecords::records),
    );
    let sink = team.map(TeamRecords::into_trace).transpose()?;
    Ok(TeamPlayed {
        outcome,
        robots: swarm.robots().to_vec(),
        sink,
        html: None,
    })
}
