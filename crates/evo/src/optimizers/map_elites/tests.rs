use super::*;

fn space() -> DescriptorSpace {
    DescriptorSpace::new(vec!["x".into(), "y".into()], vec![(0.0, 1.0), (0.0, 1.0)])
}

#[test]
fn variation_without_spread_copies_an_elite_and_stays_in_bounds() {
    let params = MapElitesParams {
        iso_sigma: 0.0,
        line_sigma: 0.0,
        batch: 5,
        initial: 3,
        ..MapElitesParams::default()
    };
    let o = MapElites::new(params, vec![(0.0, 1.0); 3], space(), 1).unwrap();
    let s = o.init();
    let first = o.ask(&s, 0);
    assert_eq!(first.len(), 3);
    let descriptors: Vec<Vec<f64>> = first.iter().map(|g| g[..2].to_vec()).collect();
    let s = o.tell_described(s, 0, &first, &[1.0, 2.0, 3.0], &descriptors);
    let children = o.ask(&s, 1);
    assert_eq!(children.len(), 5);
    for c in &children {
        assert!(s.archive.elites.iter().any(|e| &e.genome == c), "{c:?}");
    }
    let wide = MapElitesParams {
        variation: Variation::Gaussian,
        sigma: 50.0,
        ..MapElitesParams::default()
    };
    let o = MapElites::new(wide, vec![(0.0, 1.0); 3], space(), 1).unwrap();
    for c in o.ask(&s, 1) {
        assert!(c.iter().all(|x| (0.0..=1.0).contains(x)), "{c:?}");
    }
}

#[test]
fn a_non_finite_fitness_or_a_misshapen_descriptor_is_not_placed() {
    let o = MapElites::new(MapElitesParams::default(), vec![(0.0, 1.0); 2], space(), 1).unwrap();
    let genomes = vec![vec![0.5, 0.5]; 4];
    let descriptors = vec![
        vec![0.5, 0.5],
        vec![0.5],
        vec![f64::NAN, 0.1],
        vec![2.0, -1.0],
    ];
    let s = o.tell_described(
        o.init(),
        0,
        &genomes,
        &[f64::MIN, 1.0, 1.0, 1.0],
        &descriptors,
    );
    // Only the last is placed, clipped into the corner cell (9, 0).
    assert_eq!(s.archive.elites.len(), 1);
    assert_eq!(s.archive.elites[0].cell, 90);
    assert_eq!(s.archive.elites[0].descriptor, vec![2.0, -1.0]);
    assert!(o.check_state(&s).is_ok());
    let mut bad = s.clone();
    bad.archive.elites[0].cell = 3;
    assert!(o.check_state(&bad).unwrap_err().contains("lies in cell 90"));
}
