//! End-to-end tests of `ares compare`: two groups of tiny replicates (GA populations of 8 and
//! 12) are evolved by the real binary and compared with a baseline. They check compare.json
//! against the per-run values it lists (medians and quartiles, U, p and A12 recomputed here by
//! hand), that every champion meets the very same fresh trials (`ares validate --trials-seed`
//! gives the same figures, and a champion's own seed does not matter once a trials seed is
//! given), that both pictures are XML with one series per group, and that bad input is refused
//! with exit code 2 without writing anything.

use super::validate::{
    FEEDFORWARD, NOISY, argv, assert_refused, assert_same_summary, experiment, f64_of, json,
    matched, validate,
};
use super::{TempDir, ares, ares_ok, read, stderr};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Fresh trials per champion in these tests.
const TRIALS: u64 = 20;
/// The trials seed given to `ares compare` and `ares validate`.
const TRIALS_SEED: u64 = 42;
/// The colours of the first two groups (crates/cli/src/plot.rs).
const COLOURS: [&str; 2] = ["#1F5FBF", "#D04A02"];

/// Evolves `--replicates 3 --seed 5` of the tiny noisy experiment with this GA population
/// into `dir/name` and returns the replicates folder.
fn replicates(dir: &TempDir, name: &str, population: u64) -> PathBuf {
    let text = experiment(&dir.join("results"), FEEDFORWARD, "", NOISY)
        .replace("population = 8", &format!("population = {population}"));
    let file = dir.write(&format!("{name}.toml"), &text);
    let out = dir.join(name);
    ares_ok(argv(&[
        &"evolve",
        &file,
        &"--out",
        &out,
        &"--replicates",
        &"3",
        &"--seed",
        &"5",
        &"--quiet",
    ]));
    out
}

/// numpy.quantile(values, q), method "linear".
fn quantile(values: &[f64], q: f64) -> f64 {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let h = (v.len() - 1) as f64 * q;
    let i = h.floor() as usize;
    let b = v[(i + 1).min(v.len() - 1)];
    let t = h - h.floor();
    if t >= 0.5 {
        b - (b - v[i]) * (1.0 - t)
    } else {
        v[i] + (b - v[i]) * t
    }
}

fn runs(group: &Value) -> &[Value] {
    group["runs"].as_array().expect("runs is an array")
}

fn fresh_means(group: &Value) -> Vec<f64> {
    runs(group)
        .iter()
        .map(|r| f64_of(&r["fresh"]["mean"], "fresh mean"))
        .collect()
}

/// Asserts that `spread` holds the median and quartiles of `values`.
fn assert_spread(spread: &Value, values: &[f64], what: &str) {
    for (key, q) in [("median", 0.5), ("q1", 0.25), ("q3", 0.75)] {
        assert_eq!(
            f64_of(&spread[key], key),
            quantile(values, q),
            "{what} {key} of {values:?}"
        );
    }
}

/// The exact two-sided p value of U for two samples of 3 without ties: U = 0..9 occurs 1, 1,
/// 2, 3, 3, 3, 3, 2, 1, 1 times in C(6, 3) = 20.
fn exact_p_3_3(u: f64) -> f64 {
    const COUNTS: [u32; 10] = [1, 1, 2, 3, 3, 3, 3, 2, 1, 1];
    let far = u.max(9.0 - u) as usize;
    let tail: u32 = COUNTS[far..].iter().sum();
    (2.0 * f64::from(tail) / 20.0).min(1.0)
}

/// The elements named `tag` of an SVG document with this attribute value.
fn count(svg: &roxmltree::Document, tag: &str, attribute: &str, value: &str) -> usize {
    svg.descendants()
        .filter(|n| n.has_tag_name(tag) && n.attribute(attribute) == Some(value))
        .count()
}

#[test]
fn compare_two_groups_and_a_baseline_on_common_trials() {
    let dir = TempDir::new("compare");
    let (small, large) = (replicates(&dir, "ga8", 8), replicates(&dir, "ga12", 12));
    let baseline = small.join("seed-6").join("champion.json");
    let out = dir.join("cmp");
    let printed = ares_ok(argv(&[
        &"compare",
        &"--group",
        &format!("ga8={}", small.display()),
        &"--group",
        &format!("ga12={}", large.display()),
        &"--baseline",
        &baseline,
        &"--trials",
        &TRIALS.to_string(),
        &"--trials-seed",
        &TRIALS_SEED.to_string(),
        &"--threads",
        &"2",
        &"--out",
        &out,
        &"--quiet",
    ]));
    let c = json(&out.join("compare.json"));
    assert_eq!(c["format"], "ares-compare-1");
    assert_eq!(c["trials"], TRIALS);
    assert_eq!(c["trials_seed"], TRIALS_SEED);
    let groups = c["groups"].as_array().expect("groups is an array");
    assert_eq!(groups.len(), 2);
    for (g, name, population) in [(&groups[0], "ga8", 8), (&groups[1], "ga12", 12)] {
        assert_eq!(g["name"], name);
        assert_eq!(g["n"], 3);
        let seeds: Vec<u64> = runs(g)
            .iter()
            .map(|r| r["seed"].as_u64().unwrap())
            .collect();
        assert_eq!(seeds, [5, 6, 7], "runs in seed order");
        for r in runs(g) {
            assert_eq!(r["fresh"]["trials"], TRIALS);
            assert_eq!(r["evaluations"], 3 * population, "{r}");
            assert!(r["champion_fitness"].is_f64() && r["selection_fitness"].is_f64());
        }
        assert_spread(&g["fitness"], &fresh_means(g), name);
        let collided: Vec<f64> = runs(g)
            .iter()
            .map(|r| f64_of(&r["fresh"]["collision_rate"], "collision rate"))
            .collect();
        assert_spread(&g["collision_rate"], &collided, name);
    }
    // The pair: U counts the pairs in which ga8's run is fitter, ties one half.
    let (x, y) = (fresh_means(&groups[0]), fresh_means(&groups[1]));
    let u: f64 = x
        .iter()
        .flat_map(|a| y.iter().map(move |b| (a, b)))
        .map(|(a, b)| {
            if a > b {
                1.0
            } else if a == b {
                0.5
            } else {
                0.0
            }
        })
        .sum();
    let pair = &c["pairs"][0];
    assert_eq!(c["pairs"].as_array().unwrap().len(), 1);
    assert_eq!((&pair["a"], &pair["b"]), (&"ga8".into(), &"ga12".into()));
    assert_eq!(f64_of(&pair["u"], "u"), u);
    assert_eq!(f64_of(&pair["a12"], "a12"), u / 9.0);
    let tied = x
        .iter()
        .chain(&y)
        .any(|a| x.iter().chain(&y).filter(|b| *b == a).count() > 1);
    assert!(
        !tied,
        "six champions' means over noisy trials differ: {x:?} {y:?}"
    );
    assert_eq!(pair["method"], "exact");
    let p = f64_of(&pair["p"], "p");
    assert!((p - exact_p_3_3(u)).abs() < 1e-15, "p {p} for U {u}");
    assert!(
        printed.contains(&format!("ga8 vs ga12: U = {u}")),
        "{printed}"
    );
    // One pair: Holm leaves its p as it is; its A12 has a bootstrap interval around it.
    assert_eq!(c["correction"], "holm");
    assert_eq!(f64_of(&pair["p_corrected"], "p_corrected"), p);
    let interval = pair["a12_interval"].as_array().expect("an interval");
    let (low, high) = (f64_of(&interval[0], "low"), f64_of(&interval[1], "high"));
    let a = u / 9.0;
    assert!(
        low <= a && a <= high && low < high,
        "[{low}, {high}] around {a}"
    );
    assert!(printed.contains(&format!("Holm p = {p:.4}")), "{printed}");
    assert!(printed.contains("trials seed 42"), "{printed}");
    // The baseline is ga8's seed-6 champion: the same trials give it the same figures.
    let b = &c["baseline"];
    assert_same_summary(&b["fresh"], &runs(&groups[0])[1]["fresh"], "baseline");
    let base = f64_of(&b["fresh"]["mean"], "baseline mean");
    for (g, vs) in groups.iter().zip(b["groups"].as_array().unwrap()) {
        let d: Vec<f64> = fresh_means(g).iter().map(|m| m - base).collect();
        assert_eq!(vs["group"], g["name"]);
        assert_eq!(vs["beat"], d.iter().filter(|&&v| v > 0.0).count());
        assert_eq!(
            f64_of(&vs["median_difference"], "median difference"),
            quantile(&d, 0.5)
        );
        // The sign test: SciPy's binomtest(k, n, 0.5), counted exactly here.
        let above = d.iter().filter(|&&v| v > 0.0).count() as u64;
        let below = d.iter().filter(|&&v| v < 0.0).count() as u64;
        let p = f64_of(&vs["p"], "sign test p");
        assert!((p - sign_test(above, below)).abs() < 1e-12, "{p}");
        assert!(p_corrected_at_least(
            p,
            f64_of(&vs["p_corrected"], "corrected")
        ));
    }
    // Champions of different groups and seeds met the very same trials: `ares validate` with
    // the same trials seed gives exactly the figures compare.json reports.
    for (run, reported) in [
        (small.join("seed-5"), &runs(&groups[0])[0]),
        (large.join("seed-7"), &runs(&groups[1])[2]),
    ] {
        let (_, v) = validate(&run, &dir.join("v.json"), TRIALS, &["--trials-seed", "42"]);
        assert_eq!(v["trials_seed"], TRIALS_SEED);
        assert_same_summary(&matched(&v)["summary"], &reported["fresh"], "validate");
    }
    // The pictures: XML, one median line per group (curves), one box and 3 dots per group.
    let curves = read(&out.join("compare-curves.svg"));
    let curves = roxmltree::Document::parse(&curves).expect("compare-curves.svg is XML");
    let boxes = read(&out.join("compare-box.svg"));
    let boxes = roxmltree::Document::parse(&boxes).expect("compare-box.svg is XML");
    for colour in COLOURS {
        assert_eq!(count(&curves, "polyline", "stroke", colour), 1, "{colour}");
        assert_eq!(count(&boxes, "rect", "stroke", colour), 1, "{colour}");
        assert_eq!(count(&boxes, "circle", "fill", colour), 3, "{colour}");
    }
    assert!(
        boxes
            .descendants()
            .any(|n| n.text().map(str::trim) == Some("baseline")),
        "the baseline is labelled"
    );
}

/// Copies the champion file `from` to `to` with its own seed (and its experiment's, which must
/// agree) replaced by `seed`.
fn with_seed(from: &Path, to: &Path, seed: u64) {
    let mut champion = json(from);
    champion["seed"] = seed.into();
    champion["experiment"]["seed"] = seed.into();
    std::fs::write(to, serde_json::to_string(&champion).unwrap()).expect("write the champion");
}

#[test]
fn validate_with_a_trials_seed_ignores_the_champions_own_seed() {
    let dir = TempDir::new("compare-trials-seed");
    let group = replicates(&dir, "ga", 8);
    let original = group.join("seed-5").join("champion.json");
    let reseeded = dir.join("reseeded.json");
    with_seed(&original, &reseeded, 99);
    let out = |name: &str| dir.join(name);
    let k = ["--trials-seed", "42"];
    let (_, a) = validate(&original, &out("a.json"), TRIALS, &k);
    let (_, b) = validate(&reseeded, &out("b.json"), TRIALS, &k);
    // Both say K, and the same brain meets the same start poses and noise draws.
    assert_eq!(
        (&a["trials_seed"], &b["trials_seed"]),
        (&42.into(), &42.into())
    );
    assert_same_summary(
        &matched(&a)["summary"],
        &matched(&b)["summary"],
        "trials seed 42",
    );
    // Without a trials seed each champion's own seed draws its trials: they differ.
    let (_, own) = validate(&original, &out("own.json"), TRIALS, &[]);
    let (_, other) = validate(&reseeded, &out("other.json"), TRIALS, &[]);
    assert_eq!(
        (&own["trials_seed"], &other["trials_seed"]),
        (&5.into(), &99.into())
    );
    assert_ne!(
        matched(&own)["summary"],
        matched(&a)["summary"],
        "seed 5 is not 42"
    );
    assert_ne!(
        matched(&own)["summary"],
        matched(&other)["summary"],
        "5 is not 99"
    );
    // A champion of another seed, validated with K, also says K.
    let (_, c) = validate(&group.join("seed-6"), &out("c.json"), TRIALS, &k);
    assert_eq!(c["trials_seed"], 42);
}

#[test]
fn compare_refuses_bad_input_without_writing() {
    let dir = TempDir::new("compare-bad");
    let group = replicates(&dir, "ga", 8);
    let run = group.join("seed-5");
    let empty = dir.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let out = dir.join("cmp");
    let file = dir.write("file.txt", "not a folder\n");
    let g = |name: &str, spec: &Path| format!("{name}={}", spec.display());
    let refuse = |args: &[String], expected: &[&str]| {
        let mut all = vec!["compare".to_string(), "--quiet".into()];
        all.extend(args.iter().cloned());
        if !args.iter().any(|a| a == "--out") {
            all.extend(["--out".into(), out.display().to_string()]);
        }
        let all: Vec<std::ffi::OsString> = all.into_iter().map(Into::into).collect();
        assert_refused(&all, expected, &[&out]);
    };
    let group_args = |a: String, b: String| vec!["--group".into(), a, "--group".into(), b];
    refuse(
        &group_args(g("a", &group), g("b", &dir.join("missing"))),
        &["group b", "missing", "not a folder"],
    );
    refuse(
        &group_args(g("a", &group), g("b", &empty)),
        &["group b", "champion.json", "no champion"],
    );
    refuse(
        &group_args(g("a", &group), g("a", &run)),
        &["the name a is given twice"],
    );
    refuse(
        &group_args(g("a", &group), run.display().to_string()),
        &["NAME=SPEC"],
    );
    refuse(
        &group_args(g("a b", &group), g("b", &run)),
        &["\"a b\"", "not allowed"],
    );
    let mut zero = group_args(g("a", &group), g("b", &run));
    zero.extend(["--trials".into(), "0".into()]);
    refuse(&zero, &["--trials 0"]);
    refuse(
        &["--group".into(), g("a", &group)],
        &["at least 2 groups, or 1 group and a baseline"],
    );
    let mut missing_baseline = vec!["--group".into(), g("a", &group)];
    missing_baseline.extend([
        "--baseline".into(),
        dir.join("nope.json").display().to_string(),
    ]);
    refuse(&missing_baseline, &["--baseline", "nope.json"]);
    let mut to_file = group_args(g("a", &group), g("b", &run));
    to_file.extend(["--out".into(), file.display().to_string()]);
    refuse(&to_file, &["--out", "file.txt", "is a file"]);
    assert_eq!(read(&file), "not a folder\n", "the file is untouched");
}

/// Holm's adjusted p values of `p`, written out as its definition says: the i-th smallest times
/// m - i, running maximum, capped at 1.
fn holm_by_hand(p: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..p.len()).collect();
    order.sort_by(|&a, &b| p[a].total_cmp(&p[b]));
    let mut out = vec![0.0; p.len()];
    let mut running: f64 = 0.0;
    for (i, &k) in order.iter().enumerate() {
        running = running.max(((p.len() - i) as f64 * p[k]).min(1.0));
        out[k] = running;
    }
    out
}

#[test]
fn compare_corrects_every_pair_by_holm_or_by_benjamini_hochberg() {
    let dir = TempDir::new("compare-correction");
    let groups = [
        replicates(&dir, "ga8", 8),
        replicates(&dir, "ga10", 10),
        replicates(&dir, "ga12", 12),
    ];
    let run = |correction: &str| {
        let out = dir.join(&format!("cmp-{correction}"));
        let mut args: Vec<String> = vec!["compare".into()];
        for (g, name) in groups.iter().zip(["ga8", "ga10", "ga12"]) {
            args.extend(["--group".into(), format!("{name}={}", g.display())]);
        }
        args.extend(["--trials", "4", "--correction", correction, "--out"].map(String::from));
        args.extend([out.display().to_string(), "--quiet".into()]);
        let printed = ares_ok(args.iter().map(String::as_str));
        (json(&out.join("compare.json")), printed)
    };
    let ((holm, printed), (bh, _)) = (run("holm"), run("bh"));
    // Populations of 8, 10 and 12 for the same generations: unequal compute, and said so.
    let mut medians = Vec::new();
    for g in holm["groups"].as_array().unwrap() {
        for r in runs(g) {
            let record = json(&Path::new(r["folder"].as_str().unwrap()).join("run.json"));
            assert_eq!(r["robot_steps"], record["robot_steps"], "{r}");
        }
        medians.push(f64_of(&g["robot_steps"]["median"], "robot-steps median"));
    }
    let (low, high) = (medians[0].min(medians[2]), medians[0].max(medians[2]));
    assert!(low < medians[1] && medians[1] < high, "{medians:?}");
    let difference = f64_of(&holm["compute_difference"], "compute_difference");
    assert!(
        (difference - (high / low - 1.0)).abs() < 1e-12,
        "{difference}"
    );
    assert!(difference > 0.05, "{difference}");
    assert!(
        printed.contains(&format!(
            "warning: the groups' median robot-steps differ by {:.1}%",
            100.0 * difference
        )),
        "{printed}"
    );
    assert_eq!(
        (&holm["correction"], &bh["correction"]),
        (&"holm".into(), &"benjamini-hochberg".into())
    );
    let raw = |c: &Value, key: &str| -> Vec<f64> {
        c["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| f64_of(&p[key], key))
            .collect()
    };
    let p = raw(&holm, "p");
    assert_eq!(p.len(), 3, "three groups make three pairs");
    assert_eq!(
        raw(&bh, "p"),
        p,
        "the raw p values do not depend on the correction"
    );
    assert_eq!(raw(&holm, "p_corrected"), holm_by_hand(&p));
    let q = raw(&bh, "p_corrected");
    for (q, p) in q.iter().zip(&p) {
        assert!(q >= p && *q <= 1.0, "BH {q} against raw {p}");
    }
    assert!(
        q.iter().zip(holm_by_hand(&p)).all(|(b, h)| *b <= h),
        "BH is never above Holm"
    );
    let out = ares(["compare", "--group", "a=x", "--correction", "bonferroni"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("holm") && stderr(&out).contains("bh"),
        "{}",
        stderr(&out)
    );
}

/// Whether a Holm-corrected p value is at least the raw one (and at most 1).
fn p_corrected_at_least(p: f64, corrected: f64) -> bool {
    p <= corrected && corrected <= 1.0
}

/// The two-sided sign test's p value, from exact binomial counts.
fn sign_test(above: u64, below: u64) -> f64 {
    let n = above + below;
    let choose = |k: u64| (0..k).fold(1u128, |c, i| c * u128::from(n - i) / u128::from(i + 1));
    let tail: u128 = (0..=above.min(below)).map(choose).sum();
    (2.0 * tail as f64 / 2f64.powi(n as i32)).min(1.0)
}
