//! The printed part of `ares compare` on how the groups searched (see
//! [`ares_validate::search`]).

use ares_validate::Correction;
use ares_validate::quantiles::Spread;
use ares_validate::search::{SearchReport, Test};
use std::fmt::Write;

fn spread(s: &Option<Spread>) -> String {
    s.map_or_else(
        || "-".into(),
        |s| format!("{:.4} [{:.4}, {:.4}]", s.median, s.q1, s.q3),
    )
}

/// A spread of evaluation counts, in whole evaluations.
fn counts(s: &Option<Spread>) -> String {
    s.map_or_else(
        || "-".into(),
        |s| format!("{:.0} [{:.0}, {:.0}]", s.median, s.q1, s.q3),
    )
}

fn test(name: &str, t: &Option<Test>, corrected: &str) -> String {
    t.as_ref().map_or_else(String::new, |t| {
        format!(
            ", {name}: p = {:.4} ({}), {corrected} p = {:.4}, A12 = {:.3} [{:.3}, {:.3}] ({})",
            t.p, t.method, t.p_corrected, t.a12, t.a12_interval[0], t.a12_interval[1], t.magnitude
        )
    })
}

/// The table of the groups' searches and their pairwise tests, their p values corrected by
/// `correction`.
pub fn table(s: &SearchReport, correction: Correction) -> String {
    let c = crate::compare::correction_label(correction);
    let mut t = match s.solved_at {
        Some(f) => format!("search (from the fitness logs; solved: a generation's best >= {f})\n"),
        None => "search (from the fitness logs)\n".to_string(),
    };
    let _ = writeln!(
        t,
        "{:<16} {:>7}  {:<34} {:<28} {:<28} coverage median [IQR]",
        "group",
        "solved",
        "evaluations to solve median [IQR]",
        "best fitness median [IQR]",
        "QD-score median [IQR]",
    );
    for g in &s.groups {
        let solved = g
            .solved
            .map_or_else(|| "-".into(), |k| format!("{k}/{}", g.runs.len()));
        let _ = writeln!(
            t,
            "{:<16} {:>7}  {:<34} {:<28} {:<28} {}",
            g.name,
            solved,
            counts(&g.evaluations_to_solve),
            spread(&Some(g.best_fitness)),
            spread(&g.qd_score),
            spread(&g.coverage)
        );
    }
    for p in &s.pairs {
        let fisher = p.solved_p.map_or_else(String::new, |q| {
            let qc = p.solved_p_corrected.unwrap_or(q);
            format!(", solved: Fisher p = {q:.4}, {c} p = {qc:.4}")
        });
        let _ = writeln!(
            t,
            "{} vs {}{fisher}{}{}{}{}",
            p.a,
            p.b,
            test("evaluations to solve", &p.evaluations_to_solve, c),
            test("best fitness", &p.best_fitness, c),
            test("QD-score", &p.qd_score, c),
            test("coverage", &p.coverage, c)
        );
    }
    t
}
