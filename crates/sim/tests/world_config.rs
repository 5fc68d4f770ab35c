//! A world built outside a scenario file goes through the scenario's checks.

use ares_sim::{Arena, ArenaPreset, PhysicsProfile, RobotConfig, ScenarioConfig, WorldConfig};

#[test]
fn a_world_built_by_hand_is_checked_as_a_scenarios_is() {
    let arena = || Arena::preset(ArenaPreset::ArsimDefault);
    let ok = WorldConfig::new(
        0.01,
        PhysicsProfile::Textbook,
        true,
        arena(),
        RobotConfig::default(),
    );
    // The same world as a checked scenario with that robot and arena gives.
    let scenario = ScenarioConfig::default().check_world().unwrap();
    assert_eq!(ok.as_ref().map(|w| &w.robot), Ok(&scenario.robot));
    let bad = |dt: f64, robot: RobotConfig| {
        WorldConfig::new(dt, PhysicsProfile::Textbook, true, arena(), robot)
            .unwrap_err()
            .key
    };
    assert_eq!(bad(0.0, RobotConfig::default()), "dt");
    let mut heavy = RobotConfig::default();
    heavy.body.mass = -1.0;
    assert_eq!(bad(0.01, heavy), "robot.body.mass");
    let mut slow = RobotConfig::default();
    slow.ir_sensors[0].timing.period = Some(0.015);
    assert!(bad(0.01, slow).starts_with("robot.ir_sensors[0].timing"));
}

#[test]
fn the_top_speed_is_the_terminal_speed_at_full_signals() {
    let w = ScenarioConfig::default().check_world().unwrap();
    let v = w.top_speed();
    // ARSim's robot: about 0.785 m/s (the shipped experiments' max_speed), whatever its noise.
    assert!((v - 0.785).abs() < 0.001, "{v}");
    let mut noisy = w.clone();
    noisy.robot.motors.torque_noise = 0.5;
    assert_eq!(noisy.top_speed().to_bits(), v.to_bits());
}
