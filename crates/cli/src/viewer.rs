//! The self-contained HTML replay viewer (`ares replay --html`): one file that animates a trial.
//!
//! The page is `viewer.html` with the trial embedded as JSON in a
//! `<script type="application/json" id="data">` block; it needs no network, no other file and
//! no server, so it opens straight from a `file://` URL. The IR rays are cast in the page
//! against the arena's edges (a few dozen segments), which keeps the data to the pose and the
//! charted columns: a 1000-step trial with two IR sensors makes a page of about 150 kB.
//!
//! A team's page ([`team_html`]) animates every robot in its own colour (the SVG drawing's
//! palette) with its index, its IR rays meeting the walls and the other robots' bodies; the
//! charts are robot 0's.

use crate::Failure;
use anyhow::Context;
use ares_experiment::TrialOutcome;
use ares_sim::export::team_svg::PALETTE;
use ares_sim::{MotionRecord, World};
use ares_validate::Replay;
use serde::Serialize;

/// The page: markup, style and script; the data goes where [`DATA_MARKER`] stands.
const TEMPLATE: &str = include_str!("viewer.html");

/// The placeholder in [`TEMPLATE`] that the JSON data replaces.
const DATA_MARKER: &str = "__ARES_REPLAY_DATA__";

/// Everything the page draws, in the shape its script reads.
#[derive(Serialize)]
struct PageData<'a> {
    title: &'a str,
    trial: u64,
    fresh_seed: Option<u64>,
    outcome: &'a TrialOutcome,
    recorded: Option<&'a TrialOutcome>,
    /// Time step (s): at 1x the page plays one step per `dt` seconds.
    dt: f64,
    /// Body radius (m).
    radius: f64,
    polygons: Vec<Vec<[f64; 2]>>,
    lights: Vec<[f64; 2]>,
    ir: Vec<IrDrawing>,
    time: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    heading: Vec<f64>,
    collided: Vec<f64>,
    charts: Vec<Chart>,
    /// A team's other robots (1 to N-1; none for a lone robot).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    others: Vec<Track>,
    /// The colours of a team's robots, robot i in `team_colours[i % 10]` (none for a lone robot).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    team_colours: Vec<&'static str>,
}

/// One robot's motion, a value per row.
#[derive(Serialize)]
struct Track {
    x: Vec<f64>,
    y: Vec<f64>,
    heading: Vec<f64>,
    collided: Vec<f64>,
}

impl Track {
    fn of(record: &MotionRecord) -> Result<Self, Failure> {
        Ok(Self {
            x: column(record, "x")?,
            y: column(record, "y")?,
            heading: column(record, "heading")?,
            collided: column(record, "collided")?,
        })
    }
}

fn column(record: &MotionRecord, name: &str) -> Result<Vec<f64>, Failure> {
    Ok(record
        .column(name)
        .with_context(|| format!("the motion record has no column {name}"))?)
}

/// Which trial a page shows and how it went.
pub struct TrialCaption<'a> {
    /// The trial's index.
    pub trial: u64,
    /// The seed of a fresh trial, if it is one.
    pub fresh_seed: Option<u64>,
    /// What the replay gave.
    pub outcome: &'a TrialOutcome,
    /// What the champion's evaluation recorded, if anything.
    pub recorded: Option<&'a TrialOutcome>,
}

/// What the page needs to cast one IR sensor's rays (as `IrSensor` does, see ares-sim).
#[derive(Serialize)]
struct IrDrawing {
    angle: f64,
    opening: f64,
    rays: u32,
    range: f64,
}

/// One chart: the series that share an axis (all IR readings, both motor signals, ...).
#[derive(Serialize)]
struct Chart {
    name: String,
    series: Vec<Series>,
}

#[derive(Serialize)]
struct Series {
    name: String,
    values: Vec<f64>,
}

/// The chart a brain input belongs to: its name without the sensor number (`ir3` -> `ir`),
/// and `odo` for the odometer's three inputs.
fn chart_name(input: &str) -> &str {
    if input.starts_with("odo_") {
        return "odo";
    }
    input.trim_end_matches(|c: char| c.is_ascii_digit())
}

/// The HTML page that animates `replay`, with `title` (the experiment's name) in its caption.
///
/// Fails as bad input if the record has fewer than two rows: there would be nothing to play.
pub fn replay_html(replay: &Replay, title: &str) -> Result<String, Failure> {
    let caption = TrialCaption {
        trial: replay.trial,
        fresh_seed: replay.fresh_seed,
        outcome: &replay.outcome,
        recorded: replay.recorded.as_ref(),
    };
    team_html(
        &caption,
        std::slice::from_ref(&replay.world),
        std::slice::from_ref(&replay.record),
        title,
    )
}

/// The charts of a viewer page: robot 0's readings, one chart per kind of sensor, and its
/// motor signals.
fn charts(world: &World, record: &MotionRecord) -> Result<Vec<Chart>, Failure> {
    // The brain inputs are the columns right after `vy`, in `input_names` order (see
    // MotionRecord); taken by position, since `odo_x` may appear twice.
    let first_input = record
        .column_index("vy")
        .context("the motion record has no column vy")?
        + 1;
    let mut charts: Vec<Chart> = Vec::new();
    for (i, name) in world.input_names().into_iter().enumerate() {
        let j = first_input + i;
        if record.columns().get(j) != Some(&name) {
            continue;
        }
        let series = Series {
            values: record.rows().map(|r| r[j]).collect(),
            name,
        };
        let group = format!("{} readings", chart_name(&series.name));
        match charts.iter_mut().find(|c| c.name == group) {
            Some(chart) => chart.series.push(series),
            None => charts.push(Chart {
                name: group,
                series: vec![series],
            }),
        }
    }
    charts.push(Chart {
        name: "motor signals".into(),
        series: vec![
            Series {
                name: "sigL".into(),
                values: column(record, "sigL")?,
            },
            Series {
                name: "sigR".into(),
                values: column(record, "sigR")?,
            },
        ],
    });
    Ok(charts)
}

/// The IR sensors of `robot`, as the page draws them.
fn ir_drawings(robot: &ares_sim::RobotConfig) -> Vec<IrDrawing> {
    robot
        .ir_sensors
        .iter()
        .map(|s| IrDrawing {
            angle: s.angle,
            opening: s.opening,
            rays: s.rays,
            range: s.range,
        })
        .collect()
}

/// The HTML page that animates a team's trial: `robots` are the team's worlds at the trial's
/// end and `records` each robot's record, in team order (one of each for a lone robot, whose
/// page is [`replay_html`]'s). The charts show robot 0's readings and signals.
///
/// Fails as bad input if robot 0's record has fewer than two rows: there would be nothing to
/// play.
pub fn team_html(
    caption: &TrialCaption,
    robots: &[World],
    records: &[MotionRecord],
    title: &str,
) -> Result<String, Failure> {
    let (Some(world), Some(record)) = (robots.first(), records.first()) else {
        return Err(Failure::bad_input("--html: the trial has no robot"));
    };
    if record.len() < 2 {
        return Err(Failure::bad_input(format!(
            "--html: the trial recorded {} row(s); the viewer needs at least 2 (the start and one step)",
            record.len()
        )));
    }
    let column = |name: &str| column(record, name);
    let robot = world.robot();

    let charts = charts(world, record)?;

    let others = records[1..]
        .iter()
        .map(Track::of)
        .collect::<Result<Vec<_>, _>>()?;
    let team_colours = match others.is_empty() {
        true => Vec::new(),
        false => PALETTE.to_vec(),
    };
    let data = PageData {
        title,
        trial: caption.trial,
        fresh_seed: caption.fresh_seed,
        outcome: caption.outcome,
        recorded: caption.recorded,
        dt: world.dt(),
        radius: robot.body.radius,
        polygons: arena_polygons(world),
        lights: world.arena().lights().iter().map(|l| [l.x, l.y]).collect(),
        ir: ir_drawings(robot),
        // A halted robot's own clock stops; a team's page runs on the team's.
        time: match others.is_empty() {
            true => column("time")?,
            false => (0..record.len()).map(|k| k as f64 * world.dt()).collect(),
        },
        x: column("x")?,
        y: column("y")?,
        heading: column("heading")?,
        collided: column("collided")?,
        charts,
        others,
        team_colours,
    };
    let json = script_json(&data, "the viewer's data")?;
    Ok(TEMPLATE.replacen(DATA_MARKER, &json, 1))
}

/// The walls of `world`'s arena as the pages draw them: each polygon's corners as `[x, y]`.
pub(crate) fn arena_polygons(world: &World) -> Vec<Vec<[f64; 2]>> {
    world
        .arena()
        .polygons()
        .iter()
        .map(|p| p.iter().map(|v| [v.x, v.y]).collect())
        .collect()
}

/// `data` as JSON to embed in a page's `<script type="application/json">` block (`what` names
/// it in errors).
pub(crate) fn script_json(data: &impl Serialize, what: &str) -> Result<String, Failure> {
    let json = serde_json::to_string(data).with_context(|| format!("encoding {what}"))?;
    // Inside <script>, `</` could close the block and `<!--` change how it is parsed; both
    // can only come from strings (the title), where the escapes read back the same.
    Ok(json.replace("</", "<\\/").replace("<!--", "<\\u0021--"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ares_sim::{MotionRecord, Scenario};
    use std::path::Path;

    /// A replay of the default scenario's robot (linear brain) with `rows` rows.
    fn replay_of(rows: usize) -> Replay {
        let scenario = Scenario::from_toml("steps = 10\n", Path::new("viewer-test.toml"))
            .expect("the test scenario checks");
        let mut world = scenario.world();
        let mut brain = scenario.brain();
        let mut record = MotionRecord::new(&world, rows);
        record.push(&world);
        for _ in 1..rows {
            world.step(brain.as_mut());
            record.push(&world);
        }
        Replay {
            trial: 3,
            fresh_seed: None,
            outcome: TrialOutcome {
                fitness: 0.25,
                success: 1.0,
                collided: false,
                steps: rows as u64 - 1,
            },
            recorded: None,
            record,
            world,
            others: Vec::new(),
        }
    }

    /// The JSON of the page's data block.
    fn data_of(page: &str) -> serde_json::Value {
        let open = r#"<script type="application/json" id="data">"#;
        let start = page.find(open).expect("a data block") + open.len();
        let end = start + page[start..].find("</script>").expect("the block closes");
        serde_json::from_str(&page[start..end]).expect("the data block is JSON")
    }

    #[test]
    fn a_record_of_one_row_is_refused_as_bad_input() {
        let failure = replay_html(&replay_of(1), "t").expect_err("one row is refused");
        assert_eq!(failure.exit_code(), 2);
        let message = failure.to_string();
        assert!(
            message.contains("--html") && message.contains("at least 2"),
            "{message}"
        );
    }

    #[test]
    fn the_page_embeds_the_trace_and_survives_a_hostile_title() {
        let title = "a</script><!--<script>b";
        let page = replay_html(&replay_of(5), title).expect("a page");
        let data = data_of(&page);
        assert_eq!(data["title"], title);
        assert_eq!(data["trial"], 3);
        assert_eq!(data["x"].as_array().map(Vec::len), Some(5));
        assert_eq!(data["outcome"]["fitness"], 0.25);
        let charts: Vec<&str> = data["charts"]
            .as_array()
            .expect("charts")
            .iter()
            .map(|c| c["name"].as_str().unwrap_or(""))
            .collect();
        assert_eq!(charts, ["ir readings", "motor signals"]);
        assert_eq!(data["charts"][0]["series"][1]["name"], "ir2");
        assert_eq!(data["ir"].as_array().map(Vec::len), Some(2));
        // The template's own closing tags, and not one more from the title.
        assert_eq!(
            page.matches("</script>").count(),
            TEMPLATE.matches("</script>").count()
        );
        assert!(!page.contains("<!--<script>"));
    }

    /// A team of three robots' page, after a run of `steps` steps.
    fn team_page(steps: u64) -> String {
        let scenario = Scenario::from_toml(
            &format!(
                "steps = {steps}\nstop_on_collision = false\n[brain]\nkind = \"constant\"\nsignals = [0.6, 0.5]\n\
                 [team]\nposes = [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 3.0]]\n"
            ),
            Path::new("viewer-team.toml"),
        )
        .expect("the test scenario checks");
        let mut swarm = scenario.swarm();
        let mut records: Vec<MotionRecord> = swarm
            .robots()
            .iter()
            .map(|w| MotionRecord::new(w, steps as usize + 1))
            .collect();
        ares_sim::run_team(
            &mut swarm,
            &mut scenario.brains(),
            steps,
            Some(&mut records),
        );
        let outcome = TrialOutcome {
            fitness: 0.5,
            success: 0.0,
            collided: false,
            steps,
        };
        let caption = TrialCaption {
            trial: 1,
            fresh_seed: None,
            outcome: &outcome,
            recorded: None,
        };
        team_html(&caption, swarm.robots(), &records, "team").expect("a page")
    }

    #[test]
    fn a_team_page_carries_every_robots_track_and_the_palette() {
        let data = data_of(&team_page(40));
        assert_eq!(data["x"].as_array().map(Vec::len), Some(41));
        let others = data["others"].as_array().expect("the other robots");
        assert_eq!(others.len(), 2);
        for track in others {
            for key in ["x", "y", "heading", "collided"] {
                assert_eq!(track[key].as_array().map(Vec::len), Some(41), "{key}");
            }
        }
        assert_eq!(others[1]["x"][0], 1.0, "robot 2 starts where its pose is");
        assert_ne!(others[0]["x"][40], others[0]["x"][0], "robot 1 moves");
        assert_eq!(data["team_colours"][1], PALETTE[1]);
        assert_eq!(data["time"][40], 40.0 * 0.01, "the team's clock");
        // A lone robot's page has neither.
        let lone = data_of(&replay_html(&replay_of(5), "t").expect("a page"));
        assert!(lone.get("others").is_none() && lone.get("team_colours").is_none());
    }

    #[test]
    fn inputs_are_charted_by_sensor_kind() {
        assert_eq!(chart_name("ir1"), "ir");
        assert_eq!(chart_name("ir12"), "ir");
        assert_eq!(chart_name("light2"), "light");
        assert_eq!(chart_name("compass"), "compass");
        assert_eq!(chart_name("odo_heading"), "odo");
    }

    #[test]
    fn the_template_has_one_data_block() {
        assert_eq!(TEMPLATE.matches(DATA_MARKER).count(), 1);
        assert!(TEMPLATE.contains(r#"<script type="application/json" id="data">"#));
        for id in [r#"id="play""#, r#"id="speed""#, r#"id="slider""#] {
            assert!(TEMPLATE.contains(id), "{id}");
        }
        // Self-contained: nothing is fetched.
        for external in ["src=", "href=", "@import", "url(", "fetch("] {
            assert!(!TEMPLATE.contains(external), "{external}");
        }
    }
}
