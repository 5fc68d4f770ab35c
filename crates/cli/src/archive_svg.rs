//! `archive.svg`: an archive as a heat map over its first two descriptor dimensions (one for a
//! 1-D descriptor): a grid archive's cells as squares, a CVT or novelty archive's elites as
//! dots at their descriptors, each coloured by fitness from dark (lowest) to yellow (highest).

use crate::Failure;
use crate::archive::ArchiveFile;
use anyhow::Context;
use std::fmt::Write;
use std::path::Path;

const SIZE: f64 = 480.0;
const MARGIN: f64 = 60.0;

/// Writes the picture of `archive` to `path`.
pub fn write(path: &Path, archive: &ArchiveFile) -> Result<(), Failure> {
    let svg = draw(archive);
    ares_sim::export::write_atomic(path, svg.as_bytes())
        .with_context(|| format!("{}: cannot write the file", path.display()))?;
    Ok(())
}

/// A colour from dark purple (t = 0) through teal to yellow (t = 1).
fn colour(t: f64) -> String {
    let stops = [
        (68.0, 1.0, 84.0),
        (33.0, 145.0, 140.0),
        (253.0, 231.0, 37.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (i, f) = if t < 0.5 {
        (0, t * 2.0)
    } else {
        (1, t * 2.0 - 1.0)
    };
    let mix = |a: f64, b: f64| (a + (b - a) * f).round() as u8;
    let (a, b) = (stops[i], stops[i + 1]);
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// How descriptors and fitness become positions and colours.
struct Frame<'a> {
    bounds: &'a [(f64, f64)],
    two_d: bool,
    low: f64,
    high: f64,
}

impl Frame<'_> {
    /// Descriptor value `v` of dimension `d` in pixels from the plot's edge.
    fn at(&self, d: usize, v: f64) -> f64 {
        let (a, b) = self.bounds.get(d).copied().unwrap_or((0.0, 1.0));
        ((v - a) / (b - a)).clamp(0.0, 1.0) * SIZE
    }

    fn shade(&self, f: f64) -> String {
        let (lo, hi) = (self.low, self.high);
        colour(if hi > lo { (f - lo) / (hi - lo) } else { 1.0 })
    }

    /// The mark of one elite: its grid cell's square (or strip), or a dot at its descriptor.
    fn mark(&self, s: &mut String, grid: &[usize], index: usize, e: &crate::archive::ArchiveElite) {
        let x = MARGIN + self.at(0, e.descriptor.first().copied().unwrap_or(0.0));
        let y = if self.two_d {
            MARGIN + SIZE - self.at(1, e.descriptor[1])
        } else {
            MARGIN + SIZE / 2.0
        };
        let data = format!(
            "fill=\"{}\" data-elite=\"{index}\" data-cell=\"{}\" data-fitness=\"{}\"",
            self.shade(e.fitness),
            e.cell,
            e.fitness
        );
        if grid.len() != self.bounds.len() || grid.is_empty() {
            let _ = writeln!(s, "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"3\" {data}/>");
            return;
        }
        let cw = SIZE / grid[0] as f64;
        let ch = if self.two_d {
            SIZE / grid[1] as f64
        } else {
            SIZE
        };
        let cx = ((x - MARGIN) / cw).floor().min(grid[0] as f64 - 1.0) * cw + MARGIN;
        let cy = if self.two_d {
            ((y - MARGIN) / ch).floor().min(grid[1] as f64 - 1.0) * ch + MARGIN
        } else {
            MARGIN
        };
        let _ = writeln!(
            s,
            "<rect x=\"{cx:.2}\" y=\"{cy:.2}\" width=\"{cw:.2}\" height=\"{ch:.2}\" {data}/>"
        );
    }
}

/// The SVG text of `archive`.
pub fn draw(archive: &ArchiveFile) -> String {
    let (low, high) = archive
        .elites
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), e| {
            (l.min(e.fitness), h.max(e.fitness))
        });
    let frame = Frame {
        bounds: &archive.descriptor.bounds,
        two_d: archive.descriptor.bounds.len() >= 2,
        low,
        high,
    };
    let (w, h) = (SIZE + 2.0 * MARGIN, SIZE + 2.0 * MARGIN);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n\
         <rect width=\"{w}\" height=\"{h}\" fill=\"#ffffff\"/>\n\
         <rect x=\"{MARGIN}\" y=\"{MARGIN}\" width=\"{SIZE}\" height=\"{SIZE}\" fill=\"#eeeeee\" stroke=\"#000000\"/>\n"
    );
    for (i, e) in archive.elites.iter().enumerate() {
        frame.mark(&mut s, &archive.grid, i, e);
    }
    labels(&mut s, archive, &frame);
    s.push_str("</svg>\n");
    s
}

/// The title (kind, elites, coverage, fitness range) and the axes' names and bounds.
fn labels(s: &mut String, archive: &ArchiveFile, frame: &Frame<'_>) {
    let (w, h) = (SIZE + 2.0 * MARGIN, SIZE + 2.0 * MARGIN);
    let names = &archive.descriptor.names;
    let label = |d: usize| {
        let name = names.get(d).map_or("", String::as_str);
        let (a, b) = frame.bounds.get(d).copied().unwrap_or((0.0, 1.0));
        format!("{} [{a}, {b}]", xml(name))
    };
    let coverage = archive
        .coverage
        .map_or_else(String::new, |c| format!(", coverage {:.1}%", 100.0 * c));
    let font = "text-anchor=\"middle\" font-family=\"sans-serif\"";
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"30\" {font} font-size=\"14\">{}: {} elites{coverage}, fitness {:.3} to {:.3}</text>",
        w / 2.0,
        xml(&archive.kind),
        archive.elites.len(),
        frame.low,
        frame.high
    );
    let _ = writeln!(
        s,
        "<text x=\"{}\" y=\"{}\" {font} font-size=\"12\">{}</text>",
        w / 2.0,
        h - 20.0,
        label(0)
    );
    if frame.two_d {
        let _ = writeln!(
            s,
            "<text x=\"20\" y=\"{}\" {font} font-size=\"12\" transform=\"rotate(-90 20 {})\">{}</text>",
            h / 2.0,
            h / 2.0,
            label(1)
        );
    }
}

fn xml(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
