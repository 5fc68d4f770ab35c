//! The replay viewer (`ares replay --html`) in a real browser: Debian's chromium, headless, opens
//! the page from a `file://` URL with `?autoplay`; the test reads back the DOM it dumps (the
//! page records its step, the robot's position, whether it plays and how many errors it met on
//! `<body>`) and a screenshot, which must show a drawing, not a blank page.
//!
//! Needs `/usr/bin/chromium` (`apt-get install -y chromium`; CI installs it); without it the
//! test fails, unless `ARES_SKIP_BROWSER=1` is set, which skips it.

use super::{Csv, TempDir, ares_ok, read};
use std::collections::{BTreeMap, HashMap};
use std::ffi::OsString;
use std::fs::File;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Debian's chromium, where its package puts it.
const CHROMIUM: &str = "/usr/bin/chromium";

/// How long one chromium run may take before it is killed (it takes about a second).
const TIMEOUT: Duration = Duration::from_secs(60);

/// Steps of the trial: 10 s at 1x, longer than the 4 s the page is played for.
const STEPS: usize = 1000;

/// The chromium binary, or None (after saying why) if the test is to be skipped.
fn chromium() -> Option<&'static Path> {
    if std::env::var_os("ARES_SKIP_BROWSER").is_some_and(|v| v == "1") {
        eprintln!("browser test skipped: ARES_SKIP_BROWSER=1 is set");
        return None;
    }
    let path = Path::new(CHROMIUM);
    assert!(
        path.is_file(),
        "{CHROMIUM} is missing: install Debian's chromium first (`sudo apt-get install -y \
         chromium`, as the README's test section says; CI installs it), or set \
         ARES_SKIP_BROWSER=1 to skip the browser test"
    );
    Some(path)
}

/// A tiny experiment that runs its trial to the end even if the robot hits a wall, so the page
/// always has the full `STEPS` to play.
fn experiment(output: &Path) -> String {
    format!(
        "name = \"browser\"\nseed = 7\noutput = '{}'\n\n[simulation]\nsteps = {STEPS}\n\
         stop_on_collision = false\n\n[brain]\nhidden = [2]\n\n[task]\ntrials = 1\n\n\
         [optimizer]\nkind = \"ga\"\npopulation = 8\ngenerations = 2\n",
        output.display()
    )
}

/// The `file://` URL of `path` with `query`, percent-encoding all but unreserved characters.
fn file_url(path: &Path, query: &str) -> String {
    let mut url = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            url.push(char::from(b));
        } else {
            url.push_str(&format!("%{b:02X}"));
        }
    }
    url + query
}

/// Runs headless chromium on `url` with the common flags, a fresh profile in `profile` and
/// `extra` flags; returns its standard output and how long it took. Kills it after `TIMEOUT`.
fn run_chromium(chromium: &Path, profile: &Path, extra: &[&str], url: &str) -> (String, Duration) {
    let out_file = profile.with_extension("stdout");
    let err_file = profile.with_extension("stderr");
    let mut profile_flag = OsString::from("--user-data-dir=");
    profile_flag.push(profile);
    let mut command = Command::new(chromium);
    command
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
        ])
        .arg(profile_flag)
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        // Files, not pipes: a dumped DOM is larger than a pipe holds.
        .stdout(File::create(&out_file).expect("create chromium's stdout file"))
        .stderr(File::create(&err_file).expect("create chromium's stderr file"));
    // Its own process group, so that a hung browser is killed with all its helpers.
    #[cfg(unix)]
    std::os::unix::process::CommandExt::process_group(&mut command, 0);
    let start = Instant::now();
    let mut child = command.spawn().expect("start chromium");
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for chromium") {
            break status;
        }
        if start.elapsed() > TIMEOUT {
            // The leader is not reaped yet, so its group id still names only its processes.
            let _ = Command::new("kill")
                .args(["-KILL", "--", &format!("-{}", child.id())])
                .status();
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "chromium did not finish within {TIMEOUT:?} on {url}\nstderr:\n{}",
                read(&err_file)
            );
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let took = start.elapsed();
    assert!(
        status.success(),
        "chromium failed ({status}) on {url}\nstderr:\n{}",
        read(&err_file)
    );
    (read(&out_file), took)
}

/// The attributes of the first `<body>` tag of `dom`, values unescaped.
fn body_attributes(dom: &str) -> BTreeMap<String, String> {
    let start = dom
        .find("<body")
        .unwrap_or_else(|| panic!("no <body> in the dumped DOM:\n{dom}"));
    let mut chars = dom[start + "<body".len()..].chars().peekable();
    let mut attributes = BTreeMap::new();
    loop {
        while chars.next_if(|c| c.is_whitespace()).is_some() {}
        match chars.peek() {
            None => panic!("the <body> tag is not closed"),
            Some('>') => break,
            Some(_) => {}
        }
        let mut name = String::new();
        while let Some(c) = chars.next_if(|c| !c.is_whitespace() && *c != '=' && *c != '>') {
            name.push(c);
        }
        let mut value = String::new();
        if chars.next_if_eq(&'=').is_some() {
            let quote = chars.next().expect("an attribute value");
            assert_eq!(quote, '"', "attribute {name} is quoted");
            for c in chars.by_ref() {
                if c == '"' {
                    break;
                }
                value.push(c);
            }
        }
        let value = value
            .replace("&quot;", "\"")
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&nbsp;", "\u{a0}")
            .replace("&amp;", "&");
        attributes.insert(name, value);
    }
    attributes
}

fn attribute<'a>(body: &'a BTreeMap<String, String>, name: &str) -> &'a str {
    body.get(name)
        .unwrap_or_else(|| panic!("<body> has no {name}: {body:?}"))
}

/// The pixels of a PNG file as RGB triples, with its width and height.
fn png_pixels(path: &Path) -> (u32, u32, Vec<[u8; 3]>) {
    let file = File::open(path).unwrap_or_else(|e| panic!("open {}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().expect("a PNG header");
    let mut buf = vec![0; reader.output_buffer_size().expect("a PNG of a sane size")];
    let info = reader.next_frame(&mut buf).expect("a PNG frame");
    let channels = info.color_type.samples();
    let pixels = buf[..info.buffer_size()]
        .chunks_exact(channels)
        .map(|p| match channels {
            1 | 2 => [p[0]; 3],
            _ => [p[0], p[1], p[2]],
        })
        .collect();
    (info.width, info.height, pixels)
}

/// How many pixels are within `tolerance` (per channel) of the colour `hex`.
fn count_near(pixels: &[[u8; 3]], hex: u32, tolerance: u8) -> usize {
    let want = [(hex >> 16) as u8, (hex >> 8) as u8, hex as u8];
    pixels
        .iter()
        .filter(|p| (0..3).all(|i| p[i].abs_diff(want[i]) <= tolerance))
        .count()
}

/// Evolves the experiment `text` in `dir` and replays its champion's trial 0 as a viewer page
/// with its CSV: the page's path, the CSV and what replay printed.
fn evolved_page(dir: &TempDir, text: &str) -> (std::path::PathBuf, Csv, String) {
    let file = dir.write("experiment.toml", text);
    let run = dir.join("run");
    ares_ok([
        "evolve".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        run.as_os_str(),
        "--quiet".as_ref(),
    ]);
    let (page, csv_file) = (dir.join("page.html"), dir.join("trial.csv"));
    let printed = ares_ok([
        "replay".as_ref(),
        run.as_os_str(),
        "--html".as_ref(),
        page.as_os_str(),
        "--csv".as_ref(),
        csv_file.as_os_str(),
    ]);
    let csv = Csv::parse(&read(&csv_file));
    (page, csv, printed)
}

#[test]
fn replay_page_plays_draws_and_counts_errors_in_chromium() {
    let Some(chromium) = chromium() else {
        return;
    };
    let dir = TempDir::new("browser");
    let (page, csv, printed) = evolved_page(&dir, &experiment(&dir.join("results")));
    let html = read(&page);
    assert_eq!(csv.rows.len(), STEPS + 1, "the trial ran to its end");
    assert!(
        html.len() < 2_000_000,
        "a {STEPS}-step page is {} bytes",
        html.len()
    );
    for external in ["http:", "https:", "src=", "href=", "@import", "url("] {
        assert!(!html.contains(external), "the page refers out: {external}");
    }

    // Played for 4 s of the browser's virtual time: it is still playing, about 400 steps in,
    // and the robot is drawn where the trace has it at that step.
    let (dom, took) = run_chromium(
        chromium,
        &dir.join("profile-play"),
        &["--virtual-time-budget=4000", "--dump-dom"],
        &file_url(&page, "?autoplay"),
    );
    eprintln!("chromium --dump-dom took {took:?}");
    let body = body_attributes(&dom);
    assert_eq!(
        attribute(&body, "data-errors"),
        "0",
        "the page met errors; the last: {:?}",
        body.get("data-last-error")
    );
    assert_eq!(attribute(&body, "data-playing"), "true", "{body:?}");
    let step: usize = attribute(&body, "data-step")
        .parse()
        .expect("data-step is a step index");
    assert!(
        (1..STEPS).contains(&step),
        "after 4 s the page is at step {step}, not within (0, {STEPS})"
    );
    let number = |name: &str| -> f64 {
        let text = attribute(&body, name);
        text.parse()
            .unwrap_or_else(|e| panic!("{name}={text:?}: {e}"))
    };
    let (x, y) = (number("data-robot-x"), number("data-robot-y"));
    assert_eq!(
        (x, y),
        (csv.num(step, "x"), csv.num(step, "y")),
        "the robot is drawn at the trace's position of step {step}"
    );
    let (x0, y0) = (csv.num(0, "x"), csv.num(0, "y"));
    assert!(
        (x - x0).hypot(y - y0) > 0.01,
        "the robot moved on the page: ({x}, {y}) against the start ({x0}, {y0})"
    );
    let fitness = printed
        .split("fitness ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next())
        .unwrap_or_else(|| panic!("no fitness in:\n{printed}"));
    assert!(
        dom.contains(&format!(r#"id="fitness">{fitness}<"#)),
        "the caption gives the fitness {fitness}"
    );

    // A screenshot 2 s in: a drawing (the arena's grey walls, the robot, the chart lines), not
    // a blank or single-colour page.
    let shot = dir.join("shot.png");
    let (_, took) = run_chromium(
        chromium,
        &dir.join("profile-shot"),
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1200,800",
            "--virtual-time-budget=2000",
        ],
        &file_url(&page, "?autoplay"),
    );
    eprintln!("chromium --screenshot took {took:?}");
    let (width, height, pixels) = png_pixels(&shot);
    assert_eq!((width, height), (1200, 800), "the screenshot's size");
    let mut histogram: HashMap<[u8; 3], usize> = HashMap::new();
    for p in &pixels {
        *histogram.entry(*p).or_default() += 1;
    }
    let commonest = histogram.values().copied().max().unwrap_or(0);
    let walls = count_near(&pixels, 0x9a9a9a, 0);
    let robot = count_near(&pixels, 0x2e8b57, 24);
    let path = count_near(&pixels, 0x1f5fbf, 24);
    eprintln!(
        "screenshot: {} colours, commonest {:.1}% of pixels, {walls} wall, {robot} robot, {path} path pixels",
        histogram.len(),
        100.0 * commonest as f64 / pixels.len() as f64
    );
    assert!(
        histogram.len() >= 100,
        "{} colours: a blank page?",
        histogram.len()
    );
    assert!(
        commonest * 10 < pixels.len() * 8,
        "one colour covers {commonest} of {} pixels: a blank page?",
        pixels.len()
    );
    assert!(walls > 10_000, "{walls} pixels of the walls' grey");
    assert!(robot > 50, "{robot} pixels of the robot's green");
    assert!(path > 50, "{path} pixels of the path's blue");

    // The error counter counts: a page with a planted error and a planted rejection says so.
    let planted = dir.join("planted.html");
    let at = html.rfind("</body>").expect("the page ends with </body>");
    let mut bad = html.clone();
    bad.insert_str(
        at,
        "<script>Promise.reject(new Error('planted rejection'));\
         setTimeout(() => { throw new Error('planted error'); }, 50);</script>\n",
    );
    std::fs::write(&planted, bad).expect("write the planted page");
    let (dom, took) = run_chromium(
        chromium,
        &dir.join("profile-planted"),
        &["--virtual-time-budget=1000", "--dump-dom"],
        &file_url(&planted, ""),
    );
    eprintln!("chromium --dump-dom (planted errors) took {took:?}");
    let body = body_attributes(&dom);
    assert_eq!(attribute(&body, "data-errors"), "2", "{body:?}");
    assert!(
        attribute(&body, "data-last-error").contains("planted"),
        "{body:?}"
    );
    assert_eq!(attribute(&body, "data-playing"), "false", "{body:?}");
    assert_eq!(attribute(&body, "data-step"), "0", "{body:?}");
}

/// A tiny team experiment (4 robots gathering) whose trial runs to its end.
fn team_experiment(output: &Path) -> String {
    format!(
        "name = \"browser-team\"\nseed = 7\noutput = '{}'\n\n[simulation]\nsteps = {STEPS}\n\
         stop_on_collision = false\n\n[brain]\nhidden = [2]\n\n[task]\nkind = \"aggregation\"\n\
         collision = \"forfeit-rest\"\ntrials = 1\n\n[team]\nsize = 4\nspacing = 0.1\n\n\
         [optimizer]\nkind = \"ga\"\npopulation = 8\ngenerations = 2\n",
        output.display()
    )
}

#[test]
fn team_replay_page_plays_every_robot_in_chromium() {
    let Some(chromium) = chromium() else {
        return;
    };
    let dir = TempDir::new("browser-team");
    let (page, csv, _) = evolved_page(&dir, &team_experiment(&dir.join("results")));
    assert_eq!(csv.rows.len(), 4 * (STEPS + 1), "every robot, every step");

    // Played for 4 s: still playing, every robot drawn, robot 0 where the trace has it.
    let (dom, _) = run_chromium(
        chromium,
        &dir.join("profile-play"),
        &["--virtual-time-budget=4000", "--dump-dom"],
        &file_url(&page, "?autoplay"),
    );
    let body = body_attributes(&dom);
    assert_eq!(
        attribute(&body, "data-errors"),
        "0",
        "the page met errors; the last: {:?}",
        body.get("data-last-error")
    );
    assert_eq!(attribute(&body, "data-playing"), "true", "{body:?}");
    assert_eq!(attribute(&body, "data-robots"), "4", "{body:?}");
    let step: usize = attribute(&body, "data-step").parse().expect("a step");
    assert!((1..STEPS).contains(&step), "at step {step}");
    let x: f64 = attribute(&body, "data-robot-x").parse().expect("a number");
    let y: f64 = attribute(&body, "data-robot-y").parse().expect("a number");
    // Rows are step-major: robot 0 of step k is row 4 k.
    assert_eq!(csv.num(4 * step, "robot"), 0.0);
    assert_eq!((x, y), (csv.num(4 * step, "x"), csv.num(4 * step, "y")));

    // A screenshot: the robots' palette colours are all on the page.
    let shot = dir.join("shot.png");
    run_chromium(
        chromium,
        &dir.join("profile-shot"),
        &[
            &format!("--screenshot={}", shot.display()),
            "--window-size=1200,800",
            "--virtual-time-budget=2000",
        ],
        &file_url(&page, "?autoplay"),
    );
    let (_, _, pixels) = png_pixels(&shot);
    for (robot, colour) in [(0, 0x1f77b4), (1, 0xff7f0e), (2, 0x2ca02c), (3, 0xd62728)] {
        let n = count_near(&pixels, colour, 24);
        assert!(n > 30, "{n} pixels of robot {robot}'s colour {colour:06x}");
    }
}

/// A small MAP-Elites run over the final position whose trials run to their end.
fn archive_experiment(output: &Path) -> String {
    format!(
        "name = \"browser-archive\"\nseed = 3\noutput = '{}'\n\n[simulation]\nsteps = 3000\n\
         stop_on_collision = false\n\n[brain]\nhidden = [2]\n\n[task]\ntrials = 1\n\
         selection_trials = 0\nmeasure_trials = 0\ndescriptor = \"final-position\"\n\n\
         [optimizer]\nkind = \"map-elites\"\ncells = 6\ninitial = 24\nbatch = 12\ngenerations = 6\n",
        output.display()
    )
}

#[test]
fn archive_page_plays_the_clicked_elite_in_chromium() {
    let Some(chromium) = chromium() else {
        return;
    };
    let dir = TempDir::new("browser-archive");
    let file = dir.write("experiment.toml", &archive_experiment(&dir.join("results")));
    let run = dir.join("run");
    ares_ok([
        "evolve".as_ref(),
        file.as_os_str(),
        "--out".as_ref(),
        run.as_os_str(),
        "--quiet".as_ref(),
    ]);
    let page = dir.join("archive.html");
    let printed = ares_ok([
        "replay".as_ref(),
        run.as_os_str(),
        "--archive-html".as_ref(),
        page.as_os_str(),
    ]);
    let archive: serde_json::Value =
        serde_json::from_str(&read(&run.join("archive.json"))).expect("archive.json");
    let elites = archive["elites"].as_array().expect("elites").len();
    assert!(elites >= 4, "{elites} elites");
    assert!(printed.contains(&format!("{elites} elites")), "{printed}");
    let html = read(&page);
    for external in ["http:", "https:", "src=", "href=", "@import", "url("] {
        assert!(!html.contains(external), "the page refers out: {external}");
    }

    // Click an elite's cell (the last, or the one before if the last is the fittest, which the
    // page shows first) where the page draws it; 2 s later (virtual time) the page plays that
    // elite, and the robot is where its replayed trace has it at that step.
    let best = archive["elites"]
        .as_array()
        .unwrap()
        .iter()
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |(bi, bf), (i, e)| {
            let f = e["fitness"].as_f64().unwrap();
            if f > bf { (i, f) } else { (bi, bf) }
        })
        .0;
    let chosen = if best == elites - 1 {
        elites - 2
    } else {
        elites - 1
    };
    let (dom, took) = run_chromium(
        chromium,
        &dir.join("profile-click"),
        &[
            "--window-size=1400,1000",
            "--virtual-time-budget=2000",
            "--dump-dom",
        ],
        &file_url(&page, &format!("?click={chosen}")),
    );
    eprintln!("chromium --dump-dom (archive) took {took:?}");
    let body = body_attributes(&dom);
    assert_eq!(
        attribute(&body, "data-errors"),
        "0",
        "the page met errors; the last: {:?}",
        body.get("data-last-error")
    );
    assert_eq!(attribute(&body, "data-elites"), elites.to_string());
    assert_eq!(
        attribute(&body, "data-elite"),
        chosen.to_string(),
        "{body:?}"
    );
    assert_eq!(attribute(&body, "data-playing"), "true", "{body:?}");
    let step: usize = attribute(&body, "data-trial-step").parse().expect("a step");
    assert!(
        (1..3000).contains(&step),
        "after 2 s at 10x the page is at step {step}"
    );
    let csv_file = dir.join("elite.csv");
    ares_ok([
        "replay".as_ref(),
        run.as_os_str(),
        "--elite".as_ref(),
        chosen.to_string().as_ref(),
        "--csv".as_ref(),
        csv_file.as_os_str(),
    ]);
    let csv = Csv::parse(&read(&csv_file));
    let number = |name: &str| -> f64 { attribute(&body, name).parse().expect("a number") };
    let (x, y) = (number("data-robot-x"), number("data-robot-y"));
    let (want_x, want_y) = (csv.num(step, "x"), csv.num(step, "y"));
    assert!(
        (x - want_x).abs() <= 5e-5 && (y - want_y).abs() <= 5e-5,
        "the robot is drawn at ({x}, {y}), the trace has ({want_x}, {want_y}) at step {step}"
    );
    assert!(
        dom.contains(&format!("elite <b>{chosen}</b>")),
        "the caption names elite {chosen}"
    );

    // Without a click the fittest elite is shown, standing at its start.
    let (dom, _) = run_chromium(
        chromium,
        &dir.join("profile-still"),
        &["--virtual-time-budget=1000", "--dump-dom"],
        &file_url(&page, ""),
    );
    let body = body_attributes(&dom);
    assert_eq!(attribute(&body, "data-elite"), best.to_string(), "{body:?}");
    assert_eq!(attribute(&body, "data-playing"), "false");
    assert_eq!(attribute(&body, "data-step"), "0");
}
