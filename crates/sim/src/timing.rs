//! The hardware timing budget of one step (chapter section 1.5.1, Fig. 1.15).
//!
//! A simulation is realistic only if the events of every step (sensor reads, brain, motor
//! transfer) would fit within dt on the real robot.

use crate::sensors::UpdateSchedule;

/// An event with its hardware duration and, for sensors, when it happens.
#[derive(Clone, Debug, PartialEq)]
pub struct TimedEvent {
    /// What the event is, e.g. "ir1 read".
    pub name: String,
    /// Where it is declared in a scenario file, e.g. `robot.ir_sensors[0].timing.read_time`.
    pub key: String,
    /// Duration on the real robot (s).
    pub duration: f64,
    /// When it happens; None for events of every step.
    pub schedule: Option<UpdateSchedule>,
}

/// The busiest step: its index within the schedules' common cycle, total duration and events.
#[derive(Clone, Debug, PartialEq)]
pub struct BusiestStep {
    /// The step (0-based, within one cycle of all schedules).
    pub step: u64,
    /// Sum of its events' durations (s).
    pub total: f64,
    /// The events of that step with a non-zero duration: name, key and duration.
    pub events: Vec<(String, String, f64)>,
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

/// Finds the step whose events take longest, over one common cycle of all the schedules
/// (capped at a million steps).
pub fn busiest_step(events: &[TimedEvent]) -> BusiestStep {
    let cycle = events
        .iter()
        .filter_map(|e| e.schedule.map(|s| s.period_steps))
        .fold(1u64, |acc, p| {
            (acc / gcd(acc, p)).saturating_mul(p).min(1_000_000)
        });
    let mut best = BusiestStep {
        step: 0,
        total: -1.0,
        events: Vec::new(),
    };
    for k in 0..cycle {
        let due = |e: &&TimedEvent| e.schedule.is_none_or(|s| s.is_due(k));
        let total: f64 = events.iter().filter(due).map(|e| e.duration).sum();
        if total > best.total {
            best = BusiestStep {
                step: k,
                total,
                events: events
                    .iter()
                    .filter(due)
                    .filter(|e| e.duration > 0.0)
                    .map(|e| (e.name.clone(), e.key.clone(), e.duration))
                    .collect(),
            };
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ir(i: u64, phase: u64) -> TimedEvent {
        TimedEvent {
            name: format!("ir{i} read"),
            key: String::new(),
            duration: 0.0025,
            schedule: Some(UpdateSchedule {
                period_steps: 2,
                phase_steps: phase,
            }),
        }
    }

    #[test]
    fn staggered_sensors_halve_the_busiest_step() {
        let brain = TimedEvent {
            name: "brain".into(),
            key: String::new(),
            duration: 0.001,
            schedule: None,
        };
        let together: Vec<_> = (1..=4).map(|i| ir(i, 0)).chain([brain.clone()]).collect();
        assert!((busiest_step(&together).total - 0.011).abs() < 1e-12);
        let staggered: Vec<_> = (1..=4).map(|i| ir(i, i % 2)).chain([brain]).collect();
        let b = busiest_step(&staggered);
        assert!((b.total - 0.006).abs() < 1e-12);
        assert_eq!(b.events.len(), 3);
    }
}
