//! `ares replay` of a team champion (issue 13): the trial is replayed as the evaluation ran it
//! (the recorded fitness comes back identical), and the CSV, SVG and viewer page carry every
//! robot of the team.

use super::evolve::{STEPS, evolve_new, experiment};
use super::{Csv, TempDir, ares_ok, read};

#[test]
fn a_team_champion_replays_identically_with_every_robot_in_every_output() {
    let dir = TempDir::new("team-replay");
    let text = experiment(
        &dir.join("results"),
        &[
            ("simulation", "stop_on_collision", "false"),
            ("task", "kind", "\"aggregation\""),
            ("task", "collision", "\"forfeit-rest\""),
            ("team", "size", "4"),
            ("team", "spacing", "0.1"),
        ],
    );
    let file = dir.write("team.toml", &text);
    let run = dir.join("run");
    evolve_new(&file, &run, &["--generations", "2"]);
    let (csv, svg, html) = (dir.join("t.csv"), dir.join("t.svg"), dir.join("t.html"));
    let printed = ares_ok([
        "replay".as_ref(),
        run.as_os_str(),
        "--trial".as_ref(),
        "1".as_ref(),
        "--csv".as_ref(),
        csv.as_os_str(),
        "--svg".as_ref(),
        svg.as_os_str(),
    ]);
    assert!(printed.contains("a team of 4 robots"), "{printed}");
    assert!(printed.contains("(identical)"), "{printed}");

    let table = Csv::parse(&read(&csv));
    assert_eq!(table.header[..2], ["robot", "step"]);
    assert_eq!(table.rows.len(), 4 * (STEPS as usize + 1));
    let robot = table.col("robot");
    for (i, row) in table.rows.iter().enumerate() {
        assert_eq!(row[robot], (i % 4).to_string(), "row {i}");
    }
    assert_eq!(read(&svg).matches(r#"<polyline id="path-"#).count(), 4);

    // The page, and the same outputs from the trial held in memory for it.
    let (csv2, svg2) = (dir.join("t2.csv"), dir.join("t2.svg"));
    ares_ok([
        "replay".as_ref(),
        run.as_os_str(),
        "--trial".as_ref(),
        "1".as_ref(),
        "--html".as_ref(),
        html.as_os_str(),
        "--csv".as_ref(),
        csv2.as_os_str(),
        "--svg".as_ref(),
        svg2.as_os_str(),
    ]);
    assert!(read(&csv) == read(&csv2), "the CSV is the streamed one");
    assert!(read(&svg) == read(&svg2), "the SVG is the streamed one");
    let page = read(&html);
    let open = r#"<script type="application/json" id="data">"#;
    let start = page.find(open).expect("a data block") + open.len();
    let end = start + page[start..].find("</script>").expect("closed");
    let data: serde_json::Value = serde_json::from_str(&page[start..end]).expect("JSON");
    assert_eq!(data["others"].as_array().map(Vec::len), Some(3));
    assert_eq!(
        data["others"][2]["x"].as_array().map(Vec::len),
        Some(STEPS as usize + 1)
    );
    let last = |name: &str| table.num(table.rows.len() - 1, name);
    assert_eq!(data["others"][2]["x"][STEPS as usize], last("x"));
    assert_eq!(data["others"][2]["y"][STEPS as usize], last("y"));

    // The run's trajectory picture draws every robot's path, each in its own colour.
    let picture = read(&run.join("trajectory.svg"));
    let parsed = roxmltree::Document::parse(&picture).unwrap();
    let paths: Vec<(usize, &str)> = parsed
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .filter_map(|n| Some((n.attribute("points")?, n.attribute("stroke")?)))
        .map(|(points, stroke)| (points.split_whitespace().count(), stroke))
        .filter(|&(n, _)| n > 10)
        .collect();
    assert_eq!(paths.len(), 4, "{paths:?}");
    let mut colours: Vec<&str> = paths.iter().map(|&(_, c)| c).collect();
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 4, "{paths:?}");
    assert!(picture.contains("team of 4"), "the caption names the team");
}
