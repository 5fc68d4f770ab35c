//! The `arsim-1.1.9` profile reproduces ARSim's own output (recorded under GNU Octave) to 1e-9
//! in every column, step by step.

use ares_sim::{MotionRecord, Scenario, run};
use std::path::Path;

fn read_reference(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name);
    let text = std::fs::read_to_string(&path).expect("reference file");
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn simulate(signals: [f64; 2]) -> MotionRecord {
    let toml = format!(
        "physics = \"arsim-1.1.9\"\nsteps = 1000\n[brain]\nkind = \"constant\"\nsignals = [{}, {}]\n",
        signals[0], signals[1]
    );
    let scenario = Scenario::from_toml(&toml, Path::new("reference.toml")).unwrap();
    let mut world = scenario.world();
    let mut brain = scenario.brain();
    let mut record = MotionRecord::new(&world, 1001);
    run(&mut world, &mut brain, 1000, Some(&mut record));
    record
}

fn assert_reproduces(name: &str, signals: [f64; 2]) {
    let (header, reference) = read_reference(name);
    let record = simulate(signals);
    assert_eq!(record.len(), reference.len(), "row count of {name}");
    let mut worst = (0.0f64, String::new());
    for column in &header {
        let j = record
            .column_index(column)
            .unwrap_or_else(|| panic!("column {column} missing"));
        let k = header.iter().position(|c| c == column).unwrap();
        for (step, (ours, theirs)) in record.rows().zip(&reference).enumerate() {
            let diff = (ours[j] - theirs[k]).abs();
            assert!(
                diff <= 1e-9,
                "{name}: {column} at step {step}: ours {} ARSim {} (diff {diff:e})",
                ours[j],
                theirs[k]
            );
            if diff > worst.0 {
                worst = (diff, format!("{column} at step {step}"));
            }
        }
    }
    eprintln!("{name}: largest difference {:e} ({})", worst.0, worst.1);
}

#[test]
fn constant_signals_reproduce_ref_const_b() {
    assert_reproduces("ref_const_b.csv", [0.5, 0.3]);
}

#[test]
fn spin_on_the_spot_reproduces_ref_spin() {
    assert_reproduces("ref_spin.csv", [-0.3, 0.3]);
}
