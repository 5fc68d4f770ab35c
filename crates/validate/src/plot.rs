//! A plot of fitness against noise level: the mean with its 95% confidence interval per level,
//! the matched level marked.

use crate::validation::Validation;
use std::fmt::Write;

/// The validation as an SVG plot.
pub fn validation_svg(v: &Validation) -> String {
    let (w, h) = (640.0, 400.0);
    let (left, right, top, bottom) = (70.0, 20.0, 40.0, 60.0);
    let n = v.levels.len().max(1);
    let lo = v
        .levels
        .iter()
        .map(|l| l.summary.ci95[0].min(l.summary.min))
        .fold(0.0f64, f64::min);
    let hi = v
        .levels
        .iter()
        .map(|l| l.summary.ci95[1].max(l.summary.max))
        .fold(1.0f64, f64::max);
    let x = |i: usize| left + (w - left - right) * (i as f64 + 0.5) / n as f64;
    let y = |f: f64| top + (h - top - bottom) * (1.0 - (f - lo) / (hi - lo).max(1e-12));
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}: fitness against noise ({} fresh trials per level)</text>"#,
        w / 2.0,
        v.experiment,
        v.trials
    );
    let _ = writeln!(
        s,
        r##"<g id="axes" stroke="#333"><line x1="{left}" y1="{}" x2="{}" y2="{}"/><line x1="{left}" y1="{top}" x2="{left}" y2="{}"/></g>"##,
        h - bottom,
        w - right,
        h - bottom,
        h - bottom
    );
    for k in 0..=4 {
        let f = lo + (hi - lo) * f64::from(k) / 4.0;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="end">{f:.2}</text>"#,
            left - 6.0,
            y(f) + 4.0
        );
    }
    let _ = writeln!(
        s,
        r#"<text x="18" y="{}" transform="rotate(-90 18 {})" text-anchor="middle">fitness (mean, 95% CI)</text>"#,
        (top + h - bottom) / 2.0,
        (top + h - bottom) / 2.0
    );
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">noise level (scale of the evolved noise)</text>"#,
        (left + w - right) / 2.0,
        h - 14.0
    );
    s.push_str("<g id=\"levels\">\n");
    for (i, l) in v.levels.iter().enumerate() {
        let colour = if l.matched { "#c0392b" } else { "#1f5fbf" };
        let m = &l.summary;
        let _ = writeln!(
            s,
            r#"<line x1="{0}" y1="{1}" x2="{0}" y2="{2}" stroke="{colour}" stroke-width="2"/><circle cx="{0}" cy="{3}" r="5" fill="{colour}"><title>{4}: mean {5:.4}, CI [{6:.4}, {7:.4}], collisions {8:.0}%</title></circle>"#,
            x(i),
            y(m.ci95[0]),
            y(m.ci95[1]),
            y(m.mean),
            l.label,
            m.mean,
            m.ci95[0],
            m.ci95[1],
            100.0 * m.collision_rate
        );
        let label = if l.matched {
            format!("{} (matched)", l.label)
        } else {
            l.label.clone()
        };
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            x(i),
            h - bottom + 18.0,
            label.replace('&', "&amp;").replace('<', "&lt;")
        );
    }
    s.push_str("</g>\n</svg>\n");
    s
}
