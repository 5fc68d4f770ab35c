//! A drawing of a run: the arena, the path, the robot, optionally its IR rays and the
//! odometer's ghost path (ARSim's ShowSensorRays and ShowOdometricGhost).

use crate::geometry::Vec2;
use crate::record::MotionRecord;
use crate::world::World;
use std::fmt::Write;

/// What to draw besides the arena, the path and the robot.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SvgOptions {
    /// Draw the IR sensors' rays at the final pose, each to its hit or its range.
    pub sensor_rays: bool,
    /// Draw the odometer's estimated path as a dashed ghost.
    pub odometric_ghost: bool,
}

fn points(xs: &[f64], ys: &[f64]) -> String {
    let mut s = String::new();
    for (x, y) in xs.iter().zip(ys) {
        let _ = write!(s, "{x:.5},{y:.5} ");
    }
    s.trim_end().to_string()
}

/// An SVG drawing of the recorded run in `world`'s arena; the robot is drawn at the world's
/// current (final) pose. World y points up, as in ARSim's plots.
pub fn to_svg(world: &World, record: &MotionRecord, options: SvgOptions) -> String {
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
