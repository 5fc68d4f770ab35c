//! Inputs a hostile user would try: every one is refused as bad input (exit code 2) with one
//! short, located line on stderr that cannot drive the terminal, before any folder is made or
//! any work is done.

use super::evolve::assert_bad_experiment;

#[test]
fn control_characters_in_a_refused_value_are_escaped() {
    for (section, key) in [("task", "kind"), ("brain", "activation"), ("", "name")] {
        let (_, _, line) = assert_bad_experiment(
            &[(section, key, r#""\u001b[2J\u001b]0;owned\u0007x""#)],
            &[],
            &[key, "\\u{1b}[2J", "\\u{7}"],
        );
        assert!(!line.chars().any(|c| c.is_control()), "{line:?}");
    }
}

#[test]
fn a_long_list_in_an_error_is_cut_with_a_count_of_the_rest() {
    // Twenty IR sensors of three rays give 20 inputs; the brain claims one.
    let sensors: Vec<String> = (0..20)
        .map(|i| format!("{{ angle = {:.2} }}", f64::from(i) * 0.3 - 3.0))
        .collect();
    let sensors = format!("[{}]", sensors.join(", "));
    let (_, _, line) = assert_bad_experiment(
        &[("robot", "ir_sensors", &sensors), ("brain", "inputs", "1")],
        &[],
        &["brain.inputs", "and 12 more"],
    );
    assert!(line.len() < 400, "{} characters: {line}", line.len());
}
