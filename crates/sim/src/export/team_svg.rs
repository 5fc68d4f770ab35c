//! A drawing of a team's run: the arena and every robot's path, body and heading in its own
//! colour from a fixed palette, labelled with its index.
//!
//! The rows of a team come step-major (every robot's row of step 0, then of step 1, ...) and
//! each robot's path is one polyline, so the points are kept as they come, four numbers per
//! row (x, y and the odometer's x, y) in a scratch writer ([`TeamSvgTrace`]), and each robot's
//! polyline is read back from it with a stride of the team's size ([`write_team_svg`]): the
//! memory is one buffer whatever the team's size and the run's length.

use super::svg::{SvgOptions, draw_rays, open_drawing};
use crate::geometry::{Disc, Vec2};
use crate::record::MotionRecord;
use crate::world::World;
use std::fmt::Write as _;
use std::io::{self, BufReader, Read, Seek, SeekFrom, Write};

/// The colours of the robots: robot i is drawn in `PALETTE[i % 10]` (Tableau 10, distinct on
/// white and to most colour-blind eyes). The HTML viewer uses the same list.
pub const PALETTE: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
    "#bcbd22", "#17becf",
];

/// The colour of robot `i`.
pub fn colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// Bytes per row kept: x, y, odo_x, odo_y as little-endian doubles.
const POINT: usize = 32;

/// The part of a team's drawing that grows with the run, made as the run goes (see the
/// module's documentation).
pub struct TeamSvgTrace<W: Write> {
    /// The columns of x, y, odo_x and odo_y in a robot's row.
    at: Option<[usize; 4]>,
    points: W,
    robots: usize,
    rows: u64,
    radius: f64,
    lo: Vec2,
    hi: Vec2,
}

/// A finished [`TeamSvgTrace`]: the bounds of the picture (the arena's, widened to hold every
/// robot all along its path) and the writer of the points.
pub struct TeamSvgPaths<W> {
    /// The lower-left corner of the picture before its margin.
    pub lo: Vec2,
    /// The upper-right corner of the picture before its margin.
    pub hi: Vec2,
    /// The points, step-major.
    pub points: W,
    /// Rows per robot.
    pub steps: u64,
}

impl<W: Write> TeamSvgTrace<W> {
    /// The drawing of a run of the team `robots` (one world per robot, in team order), each
    /// robot's rows recorded with `columns` (a [`MotionRecord`]'s, without a robot column);
    /// the points go to `points`.
    pub fn new(robots: &[World], columns: &[String], points: W) -> Self {
        let find = |name: &str| columns.iter().position(|c| c == name);
        let at = (|| Some([find("x")?, find("y")?, find("odo_x")?, find("odo_y")?]))();
        let (lo, hi) = robots
            .first()
            .and_then(|w| w.arena().bounds())
            .unwrap_or((Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)));
        Self {
            at,
            points,
            robots: robots.len(),
            rows: 0,
            radius: robots.first().map_or(0.0, |w| w.robot().body.radius),
            lo,
            hi,
        }
    }

    /// Adds the next row, which is robot `robot`'s: rows must come step-major, every robot's
    /// row of a step in team order.
    pub fn row(&mut self, robot: usize, row: &[f64]) -> io::Result<()> {
        debug_assert_eq!(self.rows % self.robots.max(1) as u64, robot as u64);
        self.rows += 1;
        let Some(at) = self.at else { return Ok(()) };
        let (x, y) = (row[at[0]], row[at[1]]);
        let r = self.radius;
        self.lo = Vec2::new(self.lo.x.min(x - r), self.lo.y.min(y - r));
        self.hi = Vec2::new(self.hi.x.max(x + r), self.hi.y.max(y + r));
        for j in at {
            self.points.write_all(&row[j].to_le_bytes())?;
        }
        Ok(())
    }

    /// Flushes the writer and gives it back with the bounds.
    pub fn finish(mut self) -> io::Result<TeamSvgPaths<W>> {
        self.points.flush()?;
        let steps = match self.at {
            Some(_) => self.rows / self.robots.max(1) as u64,
            None => 0,
        };
        Ok(TeamSvgPaths {
            lo: self.lo,
            hi: self.hi,
            points: self.points,
            steps,
        })
    }
}

/// Writes robot `robot`'s points (`which` 0 for its path, 2 for its odometer's) of a team of
/// `robots` from `points` (what [`TeamSvgTrace`] wrote) as polyline points text.
fn copy_points<R: Read + Seek>(
    points: &mut BufReader<R>,
    robots: usize,
    steps: u64,
    robot: usize,
    which: usize,
    out: &mut impl Write,
) -> io::Result<()> {
    points.seek(SeekFrom::Start((robot * POINT) as u64))?;
    let skip = ((robots - 1) * POINT) as i64;
    let mut row = [0u8; POINT];
    for k in 0..steps {
        points.read_exact(&mut row)?;
        let value = |i: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&row[8 * i..8 * i + 8]);
            f64::from_le_bytes(b)
        };
        if k > 0 {
            out.write_all(b" ")?;
        }
        write!(out, "{:.5},{:.5}", value(which), value(which + 1))?;
        if k + 1 < steps {
            points.seek_relative(skip)?;
        }
    }
    Ok(())
}

/// Each robot's IR rays, each to the wall or the other robot's body it meets.
fn draw_team_rays(s: &mut String, robots: &[World]) {
    s.push_str("<g id=\"rays\" stroke=\"#000\">\n");
    let bodies: Vec<Disc> = robots.iter().map(World::body_disc).collect();
    for (i, w) in robots.iter().enumerate() {
        let others: Vec<Disc> = bodies
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != i)
            .map(|(_, &d)| d)
            .collect();
        draw_rays(s, w, &others);
    }
    s.push_str("</g>\n");
}

/// Each robot's body and heading at its final pose (filled in red if it touched something),
/// closing the flipped group, then the robots' indices, upright.
fn draw_team_bodies(s: &mut String, robots: &[World], radius: f64) {
    s.push_str("<g id=\"robots\">\n");
    for (i, w) in robots.iter().enumerate() {
        let pose = w.state().pose;
        let nose = Vec2::new(pose.x, pose.y) + Vec2::from_angle(pose.heading) * radius;
        let fill = if w.collided() { "#c0392b" } else { "none" };
        let _ = writeln!(
            s,
            r#"<g class="robot" id="robot-{i}" stroke="{c}"><circle cx="{}" cy="{}" r="{radius}" fill="{fill}" fill-opacity="0.4"/><line x1="{}" y1="{}" x2="{}" y2="{}"/></g>"#,
            pose.x,
            pose.y,
            pose.x,
            pose.y,
            nose.x,
            nose.y,
            c = colour(i)
        );
    }
    s.push_str("</g>\n</g>\n");
    // The labels, outside the flipped group so that the text reads upright.
    let _ = writeln!(
        s,
        r#"<g id="labels" font-family="sans-serif" font-size="{}" text-anchor="middle" dominant-baseline="central">"#,
        radius
    );
    for (i, w) in robots.iter().enumerate() {
        let pose = w.state().pose;
        let _ = writeln!(
            s,
            r#"<text x="{}" y="{}" fill="{}">{i}</text>"#,
            pose.x,
            -pose.y,
            colour(i)
        );
    }
    s.push_str("</g>\n</svg>\n");
}

/// Writes the SVG drawing of a team's run to `out`: the arena of `robots` (the team's worlds
/// at the run's end), spanning `lo` to `hi` and a margin, robot i's path (`<polyline
/// id="path-i">`, and with [`SvgOptions::odometric_ghost`] its odometer's, dashed) read from
/// `points` (what [`TeamSvgTrace`] wrote, `steps` rows per robot), then each robot's body,
/// heading and index at its final pose (and its IR rays with [`SvgOptions::sensor_rays`], each
/// to the wall or the other robot's body it meets). A robot whose body touched an edge or
/// another robot at the end is filled in red.
pub fn write_team_svg<R: Read + Seek>(
    out: &mut impl Write,
    robots: &[World],
    options: SvgOptions,
    paths: TeamSvgPaths<R>,
) -> io::Result<()> {
    let Some(first) = robots.first() else {
        return Ok(());
    };
    let radius = first.robot().body.radius;
    let mut s = String::new();
    let stroke = open_drawing(&mut s, first.arena(), radius, paths.lo, paths.hi);
    out.write_all(s.as_bytes())?;
    s.clear();
    let mut points = BufReader::with_capacity(1 << 16, paths.points);
    let n = robots.len();
    for i in 0..n {
        let c = colour(i);
        if options.odometric_ghost {
            write!(out, r#"<polyline id="odometer-{i}" points=""#)?;
            copy_points(&mut points, n, paths.steps, i, 2, out)?;
            writeln!(
                out,
                r#"" fill="none" stroke="{c}" stroke-opacity="0.6" stroke-dasharray="{} {}"/>"#,
                4.0 * stroke,
                3.0 * stroke
            )?;
        }
        write!(out, r#"<polyline id="path-{i}" points=""#)?;
        copy_points(&mut points, n, paths.steps, i, 0, out)?;
        writeln!(
            out,
            r#"" fill="none" stroke="{c}"><title>robot {i}</title></polyline>"#
        )?;
    }
    if options.sensor_rays {
        draw_team_rays(&mut s, robots);
    }
    draw_team_bodies(&mut s, robots, radius);
    out.write_all(s.as_bytes())
}

/// An SVG drawing of a team's recorded run: `robots` the team's worlds at the end, `records`
/// each robot's record (as [`crate::run_team()`] fills them), in team order.
pub fn to_team_svg(robots: &[World], records: &[MotionRecord], options: SvgOptions) -> String {
    let draw = || -> io::Result<Vec<u8>> {
        let columns = records.first().map(MotionRecord::columns).unwrap_or(&[]);
        let mut trace = TeamSvgTrace::new(robots, columns, Vec::new());
        let steps = records.iter().map(MotionRecord::len).min().unwrap_or(0);
        for k in 0..steps {
            for (i, r) in records.iter().enumerate() {
                if let Some(row) = r.row(k) {
                    trace.row(i, row)?;
                }
            }
        }
        let paths = trace.finish()?;
        let paths = TeamSvgPaths {
            points: io::Cursor::new(paths.points),
            lo: paths.lo,
            hi: paths.hi,
            steps: paths.steps,
        };
        let mut out = Vec::new();
        write_team_svg(&mut out, robots, options, paths)?;
        Ok(out)
    };
    // Drawing to memory cannot fail, and the text is ASCII.
    String::from_utf8(draw().unwrap_or_default()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Scenario, run_team};
    use std::path::Path;

    #[test]
    fn every_robot_has_its_path_in_its_colour_with_every_point() {
        let s = Scenario::from_toml(
            "steps = 50\n[brain]\nkind = \"constant\"\nsignals = [0.5, 0.4]\n[team]\nposes = [[-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 2.0]]\n",
            Path::new("team-svg.toml"),
        )
        .expect("checks");
        let mut swarm = s.swarm();
        let mut records: Vec<MotionRecord> = swarm
            .robots()
            .iter()
            .map(|w| MotionRecord::new(w, 51))
            .collect();
        run_team(&mut swarm, &mut s.brains(), 50, Some(&mut records));
        let options = SvgOptions {
            sensor_rays: true,
            odometric_ghost: true,
        };
        let svg = to_team_svg(swarm.robots(), &records, options);
        for (i, r) in records.iter().enumerate() {
            let open = format!(r#"<polyline id="path-{i}" points=""#);
            let start = svg.find(&open).expect("a path per robot") + open.len();
            let text = &svg[start..start + svg[start..].find('"').expect("closed")];
            assert_eq!(text.split(' ').count(), 51, "robot {i}: a point per row");
            let x = r.column("x").expect("x");
            let y = r.column("y").expect("y");
            let last = text.split(' ').next_back().expect("a point");
            assert_eq!(last, format!("{:.5},{:.5}", x[50], y[50]));
            assert!(svg.contains(&format!(r#"id="odometer-{i}""#)));
            assert!(svg.contains(&format!(r#"id="robot-{i}" stroke="{}""#, colour(i))));
            assert!(svg.contains(&format!(r#">{i}</text>"#)));
        }
        assert_eq!(svg.matches("<polyline id=\"path-").count(), 3);
    }
}
