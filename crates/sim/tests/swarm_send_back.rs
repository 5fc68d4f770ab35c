//! A team's collision rule, in its cascade: a robot that touches one sent back goes back too.
//!
//! Three robots in a row on the x axis, the back two driving forward and the front one still:
//! each gap is half of what the drivers cover in the first step. The middle robot runs into the
//! front one, so both go back; the back robot, having closed up on the middle one's old place,
//! then touches it and goes back as well, though it touched nothing when it moved.

use ares_sim::WorldConfig;
use ares_sim::brains::ConstantBrain;
use ares_sim::{Arena, ArenaPreset, PhysicsProfile, Pose, RngKey, RobotConfig, Swarm, World};

#[test]
fn a_robot_that_meets_one_sent_back_goes_back_too() {
    let config = WorldConfig::new(
        0.01,
        PhysicsProfile::Textbook,
        false,
        Arena::preset(ArenaPreset::ArsimDefault),
        RobotConfig::default(),
    )
    .expect("a checked world");
    let drive = ConstantBrain([1.0, 1.0]);
    let still = ConstantBrain([0.0, 0.0]);
    // How far a driving robot goes in its first step.
    let at = |x: f64| Pose {
        x,
        y: 0.0,
        heading: 0.0,
    };
    let mut lone = World::new(&config, &RngKey::default());
    lone.reset(at(0.0), &RngKey::default());
    let mut driver = drive;
    lone.step(&mut driver);
    let step = lone.state().pose.x;
    assert!(step > 0.0);

    let diameter = 2.0 * config.robot.body.radius;
    let gap = diameter + step / 2.0;
    let starts = [at(-0.5), at(-0.5 + gap), at(-0.5 + 2.0 * gap)];
    let mut team = Swarm::new(&config, &starts, &RngKey::default());
    let mut brains = [drive, drive, still];
    let outcome = team.step(&mut brains);
    assert_eq!(
        outcome.robot_contacts, 1,
        "{outcome:?}: only the middle and front robots touched"
    );
    assert_eq!(outcome.collided, 3, "{outcome:?}: all three collided");
    assert_eq!(outcome.wall_contacts, 0, "{outcome:?}");
    for (robot, start) in team.robots().iter().zip(starts) {
        let p = robot.state().pose;
        assert_eq!(
            (p.x, p.y),
            (start.x, start.y),
            "every robot is back at its start"
        );
        assert!(robot.collided());
        assert_eq!(robot.state().v, 0.0);
    }
}
