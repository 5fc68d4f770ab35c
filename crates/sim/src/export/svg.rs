//! A drawing of a run: the arena, the path, the robot, optionally its IR rays and the
//! odometer's ghost path (ARSim's ShowSensorRays and ShowOdometricGhost).

use crate::arena::Arena;
use crate::geometry::{Disc, Vec2};
use crate::record::MotionRecord;
use crate::world::World;
use std::fmt::Write as _;
use std::io::{self, Read, Write};

/// What to draw besides the arena, the path and the robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SvgOptions {
    /// Draw the IR sensors' rays at the final pose, each to its hit or its range.
    pub sensor_rays: bool,
    /// Draw the odometer's estimated path as a dashed ghost.
    pub odometric_ghost: bool,
}

pub(crate) fn points(xs: &[f64], ys: &[f64]) -> String {
    let mut s = String::new();
    for (x, y) in xs.iter().zip(ys) {
        let _ = write!(s, "{x:.5},{y:.5} ");
    }
    s.trim_end().to_string()
}

/// A polyline's `points` text, written one point at a time.
struct Points<W: Write> {
    out: W,
    first: bool,
}

impl<W: Write> Points<W> {
    fn push(&mut self, x: f64, y: f64) -> io::Result<()> {
        if !std::mem::take(&mut self.first) {
            self.out.write_all(b" ")?;
        }
        write!(self.out, "{x:.5},{y:.5}")
    }
}

/// The part of a drawing that grows with the run, made as the run goes: the robot's path and
/// the odometer's, as polyline points written to their own writers (memory holds nothing but
/// the writers' buffers), and the bounds of the path, which size the picture.
pub struct SvgTrace<W: Write> {
    /// The columns of x and y.
    xy: Option<[usize; 2]>,
    path: Points<W>,
    /// The columns of the odometer's x and y, and the ghost path's points.
    ghost: Option<(Option<[usize; 2]>, Points<W>)>,
    radius: f64,
    lo: Vec2,
    hi: Vec2,
}

/// A finished [`SvgTrace`]: the path's bounds (the arena's, widened to hold the robot all along
/// its path) and the writers of the points.
pub struct SvgPaths<W> {
    /// The lower-left corner of the picture before its margin.
    pub lo: Vec2,
    /// The upper-right corner of the picture before its margin.
    pub hi: Vec2,
    /// The path's points.
    pub path: W,
    /// The odometer's points, if drawn.
    pub ghost: Option<W>,
}

impl<W: Write> SvgTrace<W> {
    /// The drawing of a run in `world` recorded with these `columns`; the path's points go to
    /// `path`, the odometer's to `ghost` if it is to be drawn.
    pub fn new(world: &World, columns: &[String], path: W, ghost: Option<W>) -> Self {
        let at = |x: &str, y: &str| {
            let find = |name: &str| columns.iter().position(|c| c == name);
            Some([find(x)?, find(y)?])
        };
        let (lo, hi) = world
            .arena()
            .bounds()
            .unwrap_or((Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)));
        let points = |out| Points { out, first: true };
        Self {
            xy: at("x", "y"),
            path: points(path),
            ghost: ghost.map(|g| (at("odo_x", "odo_y"), points(g))),
            radius: world.robot().body.radius,
            lo,
            hi,
        }
    }

    /// Adds one row of the record.
    pub fn row(&mut self, row: &[f64]) -> io::Result<()> {
        if let Some([i, j]) = self.xy {
            let (x, y) = (row[i], row[j]);
            let r = self.radius;
            self.lo = Vec2::new(self.lo.x.min(x - r), self.lo.y.min(y - r));
            self.hi = Vec2::new(self.hi.x.max(x + r), self.hi.y.max(y + r));
            self.path.push(x, y)?;
        }
        if let Some((Some([i, j]), ghost)) = &mut self.ghost {
            ghost.push(row[*i], row[*j])?;
        }
        Ok(())
    }

    /// Flushes the writers and gives them back with the bounds.
    pub fn finish(self) -> io::Result<SvgPaths<W>> {
        let mut path = self.path.out;
        path.flush()?;
        let ghost = match self.ghost {
            Some((_, mut g)) => {
                g.out.flush()?;
                Some(g.out)
            }
            None => None,
        };
        Ok(SvgPaths {
            lo: self.lo,
            hi: self.hi,
            path,
            ghost,
        })
    }
}

/// An SVG drawing of the recorded run in `world`'s arena; the robot is drawn at the world's
/// current (final) pose. World y points up, as in ARSim's plots.
pub fn to_svg(world: &World, record: &MotionRecord, options: SvgOptions) -> String {
    let draw = || -> io::Result<Vec<u8>> {
        let ghost = options.odometric_ghost.then(Vec::new);
        let mut trace = SvgTrace::new(world, record.columns(), Vec::new(), ghost);
        for row in record.rows() {
            trace.row(row)?;
        }
        let paths = trace.finish()?;
        let mut out = Vec::new();
        let ghost = paths.ghost.as_deref();
        write_svg(
            &mut out,
            world,
            options,
            paths.lo,
            paths.hi,
            &paths.path[..],
            ghost,
        )?;
        Ok(out)
    };
    // Drawing to memory cannot fail, and the text is ASCII.
    String::from_utf8(draw().unwrap_or_default()).unwrap_or_default()
}

/// Writes the SVG drawing of a run in `world`'s arena to `out`: the picture spans `lo` to `hi`
/// (see [`SvgPaths`]) and a margin, the path's and the ghost's polyline points are read from
/// `path` and `ghost` (what [`SvgTrace`] wrote; the ghost only with
/// [`SvgOptions::odometric_ghost`]), and the robot is drawn at the world's current pose.
pub fn write_svg(
    out: &mut impl Write,
    world: &World,
    options: SvgOptions,
    lo: Vec2,
    hi: Vec2,
    mut path: impl Read,
    ghost: Option<impl Read>,
) -> io::Result<()> {
    let arena = world.arena();
    let radius = world.robot().body.radius;
    let mut s = String::new();
    let stroke = open_drawing(&mut s, arena, radius, lo, hi);
    if let (true, Some(mut ghost)) = (options.odometric_ghost, ghost) {
        s.push_str(r#"<polyline id="odometer" points=""#);
        out.write_all(s.as_bytes())?;
        s.clear();
        io::copy(&mut ghost, out)?;
        let _ = writeln!(
            s,
            r##"" fill="none" stroke="#d04a02" stroke-dasharray="{} {}"/>"##,
            4.0 * stroke,
            3.0 * stroke
        );
    }
    s.push_str(r#"<polyline id="path" points=""#);
    out.write_all(s.as_bytes())?;
    s.clear();
    io::copy(&mut path, out)?;
    s.push_str("\" fill=\"none\" stroke=\"#1f5fbf\"/>\n");
    if options.sensor_rays {
        s.push_str("<g id=\"rays\" stroke=\"#000\">\n");
        draw_rays(&mut s, world, &[]);
        s.push_str("</g>\n");
    }
    if let Some(radar) = &world.robot().goal_radar {
        // The goal radar's goal, as a ring of the robot's radius around a dot.
        let [gx, gy] = radar.goal;
        let _ = writeln!(
            s,
            r##"<g id="goal" stroke="#c0392b"><circle cx="{gx}" cy="{gy}" r="{radius}" fill="none"/><circle cx="{gx}" cy="{gy}" r="{}" fill="#c0392b"/></g>"##,
            radius / 4.0
        );
    }
    let pose = world.state().pose;
    let nose = Vec2::new(pose.x, pose.y) + Vec2::from_angle(pose.heading) * radius;
    let collided = if world.collided() {
        "#c0392b"
    } else {
        "#2e8b57"
    };
    let _ = writeln!(
        s,
        r##"<g id="robot"><circle cx="{}" cy="{}" r="{radius}" fill="none" stroke="{collided}"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{collided}"/></g>"##,
        pose.x, pose.y, pose.x, pose.y, nose.x, nose.y
    );
    s.push_str("</g>\n</svg>\n");
    out.write_all(s.as_bytes())
}

/// Opens a drawing of `arena` spanning `lo` to `hi` and a margin, for robots of `radius`: the
/// `<svg>` element, its white ground, the flipped group (world y up) and the arena's polygons
/// and lights. Returns the stroke width (m) of one and a half pixels.
pub(crate) fn open_drawing(s: &mut String, arena: &Arena, radius: f64, lo: Vec2, hi: Vec2) -> f64 {
    let margin = 0.05 * (hi.x - lo.x).max(hi.y - lo.y).max(1e-3);
    let (w, h) = (hi.x - lo.x + 2.0 * margin, hi.y - lo.y + 2.0 * margin);
    let px_per_m = 600.0 / w.max(h);
    let stroke = 1.5 / px_per_m;
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="{} {} {} {}">"#,
        w * px_per_m,
        h * px_per_m,
        lo.x - margin,
        -(hi.y + margin),
        w,
        h
    );
    let _ = writeln!(
        s,
        r#"<rect x="{}" y="{}" width="{w}" height="{h}" fill="white"/>"#,
        lo.x - margin,
        -(hi.y + margin)
    );
    let _ = writeln!(s, r#"<g transform="scale(1,-1)" stroke-width="{stroke}">"#);
    s.push_str("<g id=\"arena\" fill=\"#9a9a9a\" stroke=\"#333\">\n");
    for poly in arena.polygons() {
        let px: Vec<f64> = poly.iter().map(|p| p.x).collect();
        let py: Vec<f64> = poly.iter().map(|p| p.y).collect();
        let _ = writeln!(s, r#"<polygon points="{}"/>"#, points(&px, &py));
    }
    s.push_str("</g>\n");
    for l in arena.lights() {
        let _ = writeln!(
            s,
            r##"<circle class="light" cx="{}" cy="{}" r="{}" fill="#f5c400"/>"##,
            l.x,
            l.y,
            2.0 * radius / 3.0
        );
    }
    stroke
}

/// Draws `world`'s IR rays at its current pose, each to the arena's edge or the body of
/// `others` (a team's other robots) it meets first, or to its range, as `<line>` elements.
pub(crate) fn draw_rays(s: &mut String, world: &World, others: &[Disc]) {
    let arena = world.arena();
    for ((origin, dirs), cfg) in world.ir_rays().iter().zip(&world.robot().ir_sensors) {
        for d in dirs {
            let hit = arena
                .edges()
                .iter()
                .filter_map(|e| e.cast_ray(*origin, *d))
                .chain(others.iter().filter_map(|o| o.cast_ray(*origin, *d)))
                .fold(cfg.range, f64::min);
            let end = *origin + *d * hit;
            let _ = writeln!(
                s,
                r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                origin.x, origin.y, end.x, end.y
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Scenario, run};
    use std::path::Path;

    /// `to_svg` as it was before drawings could be made as the run goes, kept as the reference.
    fn to_svg_in_memory(world: &World, record: &MotionRecord, options: SvgOptions) -> String {
        let arena = world.arena();
        let radius = world.robot().body.radius;
        let xs = record.column("x").unwrap_or_default();
        let ys = record.column("y").unwrap_or_default();
        let (mut lo, mut hi) = arena
            .bounds()
            .unwrap_or((Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)));
        for (&x, &y) in xs.iter().zip(&ys) {
            lo = Vec2::new(lo.x.min(x - radius), lo.y.min(y - radius));
            hi = Vec2::new(hi.x.max(x + radius), hi.y.max(y + radius));
        }
        let margin = 0.05 * (hi.x - lo.x).max(hi.y - lo.y).max(1e-3);
        let (w, h) = (hi.x - lo.x + 2.0 * margin, hi.y - lo.y + 2.0 * margin);
        let px_per_m = 600.0 / w.max(h);
        let stroke = 1.5 / px_per_m;
        let mut s = String::new();
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" viewBox="{} {} {} {}">"#,
            w * px_per_m,
            h * px_per_m,
            lo.x - margin,
            -(hi.y + margin),
            w,
            h
        );
        let _ = writeln!(
            s,
            r#"<rect x="{}" y="{}" width="{w}" height="{h}" fill="white"/>"#,
            lo.x - margin,
            -(hi.y + margin)
        );
        let _ = writeln!(s, r#"<g transform="scale(1,-1)" stroke-width="{stroke}">"#);
        s.push_str("<g id=\"arena\" fill=\"#9a9a9a\" stroke=\"#333\">\n");
        for poly in arena.polygons() {
            let px: Vec<f64> = poly.iter().map(|p| p.x).collect();
            let py: Vec<f64> = poly.iter().map(|p| p.y).collect();
            let _ = writeln!(s, r#"<polygon points="{}"/>"#, points(&px, &py));
        }
        s.push_str("</g>\n");
        for l in arena.lights() {
            let _ = writeln!(
                s,
                r##"<circle class="light" cx="{}" cy="{}" r="{}" fill="#f5c400"/>"##,
                l.x,
                l.y,
                2.0 * radius / 3.0
            );
        }
        if options.odometric_ghost {
            let ox = record.column("odo_x").unwrap_or_default();
            let oy = record.column("odo_y").unwrap_or_default();
            let _ = writeln!(
                s,
                r##"<polyline id="odometer" points="{}" fill="none" stroke="#d04a02" stroke-dasharray="{} {}"/>"##,
                points(&ox, &oy),
                4.0 * stroke,
                3.0 * stroke
            );
        }
        let _ = writeln!(
            s,
            r##"<polyline id="path" points="{}" fill="none" stroke="#1f5fbf"/>"##,
            points(&xs, &ys)
        );
        if options.sensor_rays {
            s.push_str("<g id=\"rays\" stroke=\"#000\">\n");
            for ((origin, dirs), cfg) in world.ir_rays().iter().zip(&world.robot().ir_sensors) {
                for d in dirs {
                    let hit = arena
                        .edges()
                        .iter()
                        .filter_map(|e| e.cast_ray(*origin, *d))
                        .fold(cfg.range, f64::min);
                    let end = *origin + *d * hit;
                    let _ = writeln!(
                        s,
                        r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
                        origin.x, origin.y, end.x, end.y
                    );
                }
            }
            s.push_str("</g>\n");
        }
        let pose = world.state().pose;
        let nose = Vec2::new(pose.x, pose.y) + Vec2::from_angle(pose.heading) * radius;
        let collided = if world.collided() {
            "#c0392b"
        } else {
            "#2e8b57"
        };
        let _ = writeln!(
            s,
            r##"<g id="robot"><circle cx="{}" cy="{}" r="{radius}" fill="none" stroke="{collided}"/><line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{collided}"/></g>"##,
            pose.x, pose.y, pose.x, pose.y, nose.x, nose.y
        );
        s.push_str("</g>\n</svg>\n");
        s
    }

    #[test]
    fn streamed_svg_is_the_in_memory_svg_byte_for_byte() {
        let s = Scenario::from_toml(
            "steps = 400\nseed = 5\n[[robot.ir_sensors]]\nangle = 0.3\n[brain]\nkind = \"linear\"\nbias = [0.5, 0.1]\n",
            Path::new("svg.toml"),
        )
        .expect("the scenario checks");
        let mut world = s.world();
        let mut record = MotionRecord::new(&world, 401);
        run(&mut world, s.brain().as_mut(), 400, Some(&mut record));
        for (sensor_rays, odometric_ghost) in
            [(false, false), (true, false), (false, true), (true, true)]
        {
            let options = SvgOptions {
                sensor_rays,
                odometric_ghost,
            };
            assert_eq!(
                to_svg(&world, &record, options),
                to_svg_in_memory(&world, &record, options),
                "{options:?}"
            );
        }
    }
}
