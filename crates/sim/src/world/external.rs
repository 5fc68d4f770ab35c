//! Stepping a world whose brain lives outside it (a Python agent, a reinforcement-learning
//! loop): [`World::sense`], the brain's answer, then [`World::act`], in turn, are exactly
//! [`World::step`] with a brain giving that answer to those readings.

use super::{StepOutcome, World};

impl World {
    /// The first half of [`World::step`]: every sensor that is due reads at the current pose
    /// (drawing its noise) and the odometer integrates; returns the readings, in the order of
    /// [`World::input_names`]. Call it once before each [`World::act`].
    pub fn sense(&mut self) -> &[f64] {
        self.read_sensors(&[]);
        &self.readings
    }

    /// The second half of [`World::step`]: the motor signals `signals` (left, right; 1 is
    /// full voltage, a non-finite signal counts as 0) drive the motors, the robot moves and the
    /// world checks for a collision.
    pub fn act(&mut self, signals: [f64; 2]) -> StepOutcome {
        self.signals = signals.map(|s| if s.is_finite() { s } else { 0.0 });
        let before = self.move_and_survey();
        self.settle(before)
    }
}

#[cfg(test)]
mod tests {
    use crate::Scenario;
    use std::path::Path;

    const SCENARIO: &str = r#"
        steps = 600
        seed = 4
        [arena]
        preset = "arsim-default"
        [robot]
        x = -0.2
        [[robot.ir_sensors]]
        angle = 0.7854
        noise = 0.02
        [[robot.ir_sensors]]
        angle = -0.7854
        noise = 0.02
        [robot.odometer]
        noise = 0.0001
        [brain]
        kind = "linear"
        bias = [0.6, 0.5]
        weights = [[-1.0, -1.5], [-1.5, -1.0]]
    "#;

    #[test]
    fn sense_then_act_is_a_step_to_the_bit() {
        let scenario = Scenario::from_toml(SCENARIO, Path::new("t.toml")).unwrap();
        let (mut inside, mut outside) = (scenario.world(), scenario.world());
        let (mut brain, mut agent) = (scenario.brain(), scenario.brain());
        let dt = outside.dt();
        let mut moved = 0.0;
        for _ in 0..600 {
            let a = inside.step(&mut brain);
            let readings = outside.sense().to_vec();
            let b = outside.act(agent.step(&readings, dt));
            assert_eq!(a, b);
            assert_eq!(inside.readings(), &readings[..]);
            assert_eq!(inside.state().pose, outside.state().pose);
            assert_eq!(inside.odometer_reading(), outside.odometer_reading());
            moved += inside.state().v.abs();
            if a.terminated {
                break;
            }
        }
        assert!(moved > 0.0, "the robot moved");
        assert_eq!(inside.steps(), outside.steps());
    }
}
