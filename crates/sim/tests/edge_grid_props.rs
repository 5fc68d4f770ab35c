//! The arena's edge grid against brute force, on random arenas: every edge within reach of a
//! point is listed at that point; a walk along a segment finds a blocking edge exactly when one
//! of all the edges blocks it; and a world stepping through a random arena reads the same
//! sensors and collides at the same steps as one whose grid is a single cell holding everything.

use ares_sim::edge_grid::EdgeGrid;
use ares_sim::geometry::{Edge, Vec2};
use ares_sim::sensors::{IrSensorConfig, LightSensorConfig};
use ares_sim::{Arena, Light, PhysicsProfile, RngKey, RobotConfig, World, WorldConfig};
use proptest::prelude::*;

fn point(span: f64) -> impl Strategy<Value = Vec2> {
    (-span..span, -span..span).prop_map(|(x, y)| Vec2::new(x, y))
}

/// Up to 60 edges of any length and direction (zero-length ones included) within `span`.
fn edges(span: f64) -> impl Strategy<Value = Vec<Edge>> {
    prop::collection::vec((point(span), point(span), 0.0..1.0f64), 0..60).prop_map(|v| {
        v.into_iter()
            .map(|(a, b, k)| {
                if k < 0.05 {
                    Edge::new(a, a)
                } else {
                    Edge::new(a, b)
                }
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn near_lists_every_edge_within_reach(
        edges in edges(5.0),
        reach in 0.01..3.0f64,
        points in prop::collection::vec(point(9.0), 50),
    ) {
        let grid = EdgeGrid::new(&edges, reach);
        for p in points {
            let listed = grid.near(p);
            prop_assert!(listed.windows(2).all(|w| w[0] < w[1]), "not ascending");
            for (i, e) in edges.iter().enumerate() {
                if e.distance_sq(p) <= reach * reach {
                    prop_assert!(listed.contains(&(i as u32)), "edge {} missing at {:?}", i, p);
                }
            }
        }
    }

    #[test]
    fn walking_a_segment_finds_what_brute_force_finds(
        edges in edges(5.0),
        segments in prop::collection::vec((point(8.0), point(8.0)), 50),
    ) {
        let grid = EdgeGrid::new(&edges, 0.0);
        for (a, b) in segments {
            let brute = edges.iter().any(|e| e.blocks_segment(a, b));
            let walked = grid.any_along(a, b, |i| edges[i as usize].blocks_segment(a, b));
            prop_assert_eq!(brute, walked, "segment {:?} -> {:?}", a, b);
        }
    }

}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_world_reads_and_collides_as_with_every_edge_at_hand(
        polygons in prop::collection::vec(
            (point(3.0), 0.05..1.0f64, 0.05..1.0f64), 1..25),
        heading in -3.0..3.0f64,
        signals in (0.1..1.0f64, 0.1..1.0f64),
    ) {
        let boxes: Vec<Vec<Vec2>> = polygons
            .iter()
            .map(|&(c, w, h)| ares_sim::arena::rectangle(c.x, c.y, c.x + w, c.y + h))
            .collect();
        let lights = vec![Light { x: 0.3, y: 0.2, intensity: 1.0 }];
        let arena = Arena::new(boxes, lights);
        let robot = RobotConfig {
            x: 0.0,
            y: 0.0,
            heading,
            ir_sensors: vec![
                IrSensorConfig { angle: 0.5, ..IrSensorConfig::default() },
                IrSensorConfig { angle: -0.5, range: 0.3, ..IrSensorConfig::default() },
            ],
            light_sensors: vec![LightSensorConfig::default()],
            ..RobotConfig::default()
        };
        let config = WorldConfig::new(0.01, PhysicsProfile::Textbook, false, arena, robot)
            .expect("a checked world");
        let key = RngKey::from_seed(3);
        let mut gridded = World::new(&config, &key);
        let everywhere = std::sync::Arc::new(EdgeGrid::everywhere(config.arena.edges()));
        let mut brute = World::with_grid(&config, &key, everywhere);
        let mut brain = ares_sim::brains::ConstantBrain([signals.0, signals.1]);
        for _ in 0..1500 {
            let a = gridded.step(&mut brain);
            let b = brute.step(&mut brain);
            prop_assert_eq!(a, b);
            prop_assert_eq!(gridded.readings(), brute.readings());
            prop_assert_eq!(gridded.state(), brute.state());
        }
    }
}
