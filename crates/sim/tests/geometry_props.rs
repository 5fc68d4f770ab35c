//! Property tests of the plane geometry and heading arithmetic: `Edge::cast_ray` (hits lie on
//! the segment and the ray, aimed rays hit at the right distance, reversed rays miss),
//! `Edge::distance_sq` (bounded by the end points, zero on the segment, the perpendicular
//! distance when the foot falls inside), the world's collision flag against
//! `Arena::clearance`, and `angle::wrap_once` / `angle::wrap`.

use ares_sim::angle::{wrap, wrap_once};
use ares_sim::brains::ConstantBrain;
use ares_sim::geometry::{Edge, Pose, Vec2};
use ares_sim::{Arena, ArenaPreset, PhysicsProfile, RngKey, RobotConfig, World, WorldConfig};
use proptest::prelude::*;
use std::f64::consts::PI;

const TOL: f64 = 1e-9;

fn point(span: f64) -> impl Strategy<Value = Vec2> {
    (-span..span, -span..span).prop_map(|(x, y)| Vec2::new(x, y))
}

fn len(v: Vec2) -> f64 {
    v.norm_sq().sqrt()
}

/// An edge of length at least 1e-3.
fn edge(span: f64) -> impl Strategy<Value = (Vec2, Vec2)> {
    (point(span), point(span)).prop_filter("degenerate edge", |(a, b)| len(*b - *a) > 1e-3)
}

/// Perpendicular distance from `p` to the line through `a` and `b`.
fn line_distance(p: Vec2, a: Vec2, b: Vec2) -> f64 {
    (p - a).cross(b - a).abs() / len(b - a)
}

#[test]
fn wrap_keeps_plus_and_minus_pi() {
    // ARSim subtracts 2 pi only above pi and adds it only below -pi.
    assert_eq!(wrap_once(PI), PI);
    assert_eq!(wrap_once(-PI), -PI);
    assert_eq!(wrap(PI), PI);
    assert_eq!(wrap(-PI), -PI);
    assert_eq!(wrap_once(3.0 * PI), PI);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn ray_hits_lie_on_the_segment_and_the_ray(
        (a, b) in edge(10.0),
        origin in point(10.0),
        angle in -PI..PI,
    ) {
        let e = Edge::new(a, b);
        let dir = Vec2::from_angle(angle);
        if let Some(t) = e.cast_ray(origin, dir) {
            prop_assert!(t >= 0.0, "t = {t}");
            let hit = origin + dir * t;
            let scale = 1.0 + len(origin) + len(a) + len(b) + t;
            // On the segment's line...
            prop_assert!(line_distance(hit, a, b) <= TOL * scale, "off the line by {}", line_distance(hit, a, b));
            // ...between its end points...
            let s = (hit - a).dot(b - a) / (b - a).norm_sq();
            let slack = TOL * scale / len(b - a);
            prop_assert!((-slack..=1.0 + slack).contains(&s), "s = {s}");
            // ...and on the ray, ahead of its origin.
            prop_assert!(line_distance(hit, origin, origin + dir).abs() <= TOL * scale);
            prop_assert!((hit - origin).dot(dir) >= -TOL * scale);
        }
    }

    #[test]
    fn a_ray_aimed_at_the_segment_hits_it_at_the_right_distance(
        (a, b) in edge(10.0),
        origin in point(10.0),
        s in 0.01f64..0.99,
    ) {
        prop_assume!(line_distance(origin, a, b) > 1e-3);
        let e = Edge::new(a, b);
        let target = a + (b - a) * s;
        let distance = len(target - origin);
        let dir = (target - origin) * (1.0 / distance);
        let scale = 1.0 + len(origin) + len(a) + len(b);
        let t = e.cast_ray(origin, dir);
        prop_assert!(t.is_some(), "aimed ray missed");
        let t = t.unwrap();
        prop_assert!((t - distance).abs() <= TOL * scale, "t = {t}, distance {distance}");
        // Turned around, the same ray points away from the segment's line and misses.
        prop_assert_eq!(e.cast_ray(origin, dir * -1.0), None);
    }

    #[test]
    fn end_points_count_as_hits(
        ax in -20i32..20, ay in -20i32..20, bx in -20i32..20, by in -20i32..20,
        below in 1i32..20,
    ) {
        prop_assume!(ax != bx);
        let (a, b) = (Vec2::new(f64::from(ax), f64::from(ay)), Vec2::new(f64::from(bx), f64::from(by)));
        let e = Edge::new(a, b);
        let up = Vec2::new(0.0, 1.0);
        // Straight up at each end point from below it (exact in floating point): a hit there.
        for end in [a, b] {
            let origin = end - up * f64::from(below);
            prop_assert_eq!(e.cast_ray(origin, up), Some(f64::from(below)), "end {:?}", end);
        }
        // Just beside an end point, beyond the segment, the ray misses.
        let outside = if bx > ax { b.x + 0.5 } else { b.x - 0.5 };
        prop_assert_eq!(e.cast_ray(Vec2::new(outside, b.y - f64::from(below)), up), None);
    }

    #[test]
    fn a_ray_parallel_and_beside_the_segment_misses(
        (a, b) in edge(10.0),
        offset in 1e-3f64..5.0,
        back in 0.0f64..5.0,
    ) {
        let e = Edge::new(a, b);
        let along = (b - a) * (1.0 / len(b - a));
        let normal = Vec2::new(-along.y, along.x);
        let origin = a - along * back + normal * offset;
        prop_assert_eq!(e.cast_ray(origin, along), None);
    }

    #[test]
    fn distance_is_at_most_the_distance_to_either_end(
        (a, b) in edge(10.0),
        p in point(20.0),
    ) {
        let d = Edge::new(a, b).distance_sq(p);
        prop_assert!(d >= 0.0);
        prop_assert!(d <= (p - a).norm_sq() * (1.0 + 1e-12) + 1e-24, "{d} > |p - a|^2");
        prop_assert!(d <= (p - b).norm_sq() * (1.0 + 1e-12) + 1e-24, "{d} > |p - b|^2");
        // And never less than the distance to the segment's line.
        let line = line_distance(p, a, b);
        prop_assert!(d.sqrt() >= line - TOL * (1.0 + len(p) + len(a) + len(b)));
    }

    #[test]
    fn distance_is_zero_on_the_segment(
        (a, b) in edge(10.0),
        s in 0.0f64..=1.0,
    ) {
        let e = Edge::new(a, b);
        let p = a + (b - a) * s;
        let scale = 1.0 + len(a) + len(b);
        prop_assert!(e.distance_sq(p).sqrt() <= TOL * scale, "{}", e.distance_sq(p));
        prop_assert_eq!(e.distance_sq(a), 0.0);
        prop_assert!(e.distance_sq(b).sqrt() <= TOL * scale);
    }

    #[test]
    fn distance_is_perpendicular_when_the_foot_is_inside(
        (a, b) in edge(10.0),
        s in 0.0f64..=1.0,
        h in -10.0f64..10.0,
    ) {
        let e = Edge::new(a, b);
        let along = (b - a) * (1.0 / len(b - a));
        let normal = Vec2::new(-along.y, along.x);
        let p = a + (b - a) * s + normal * h;
        let scale = 1.0 + len(a) + len(b) + h.abs();
        let d = e.distance_sq(p).sqrt();
        prop_assert!((d - h.abs()).abs() <= TOL * scale, "{d} vs {}", h.abs());
    }

    #[test]
    fn distance_beyond_an_end_is_the_distance_to_that_end(
        (a, b) in edge(10.0),
        beyond in 0.0f64..10.0,
        h in -10.0f64..10.0,
    ) {
        let e = Edge::new(a, b);
        let along = (b - a) * (1.0 / len(b - a));
        let normal = Vec2::new(-along.y, along.x);
        let scale = 1.0 + len(a) + len(b) + beyond + h.abs();
        let past_b = b + along * beyond + normal * h;
        prop_assert!((e.distance_sq(past_b).sqrt() - len(past_b - b)).abs() <= TOL * scale);
        let before_a = a - along * beyond + normal * h;
        prop_assert!((e.distance_sq(before_a).sqrt() - len(before_a - a)).abs() <= TOL * scale);
    }

    #[test]
    fn world_collision_flag_matches_the_arena_clearance(
        x in -2.3f64..2.3,
        y in -2.3f64..2.3,
        heading in -PI..PI,
        radius in 0.05f64..0.4,
        signals in (-1.0f64..1.0, -1.0f64..1.0),
    ) {
        let arena = Arena::preset(ArenaPreset::ArsimDefault);
        let mut robot = RobotConfig::default();
        robot.body.radius = radius;
        let config = WorldConfig::new(
            0.01,
            PhysicsProfile::Arsim119,
            true,
            arena.clone(),
            robot,
        )
        .expect("a checked world");
        let key = RngKey::from_seed(0);
        let mut world = World::new(&config, &key);
        world.reset(Pose { x, y, heading }, &key);
        let clear = |w: &World| {
            let p = w.state().pose;
            arena.clearance(Vec2::new(p.x, p.y))
        };
        prop_assert_eq!(world.collided(), clear(&world) < radius, "at rest, clearance {}", clear(&world));
        // After each move too (the world is never stopped at the wall here).
        let mut brain = ConstantBrain([signals.0, signals.1]);
        for _ in 0..20 {
            let out = world.step(&mut brain);
            prop_assert_eq!(out.collided, world.collided());
            prop_assert_eq!(out.collided, clear(&world) < radius, "clearance {}", clear(&world));
            prop_assert_eq!(out.terminated, out.collided);
        }
    }

    #[test]
    fn wrap_once_brings_one_turn_back(angle in -3.0 * PI + 1e-9..3.0 * PI - 1e-9) {
        let w = wrap_once(angle);
        prop_assert!((-PI..=PI).contains(&w), "{angle} -> {w}");
        let turns = (angle - w) / (2.0 * PI);
        prop_assert!((turns - turns.round()).abs() < 1e-12, "{angle} -> {w}");
        prop_assert!(turns.round().abs() <= 1.0);
        if (-PI..=PI).contains(&angle) {
            prop_assert_eq!(w, angle);
        }
    }

    #[test]
    fn wrap_brings_any_angle_into_range(angle in -1e6f64..1e6) {
        let w = wrap(angle);
        prop_assert!((-PI..=PI).contains(&w), "{angle} -> {w}");
        let turns = (angle - w) / (2.0 * PI);
        prop_assert!((turns - turns.round()).abs() < 1e-9, "{angle} -> {w}: {turns} turns");
        // Wrapping is idempotent up to the sign of +-pi.
        let again = wrap(w);
        prop_assert!(again == w || (again.abs() - PI).abs() < 1e-12);
        // Within one turn of the range, wrap is wrap_once.
        if angle.abs() < 3.0 * PI - 1e-9 {
            prop_assert_eq!(w, wrap_once(angle));
        }
    }
}
