use super::*;

#[test]
fn new_cells_come_first_by_fitness_then_improvements_then_the_rest() {
    let added = [
        Added::Rejected(-0.5),
        Added::Improved(0.2),
        Added::New(-3.0),
        Added::Invalid,
        Added::New(1.0),
        Added::Improved(0.9),
        Added::Rejected(-0.1),
        Added::New(1.0),
    ];
    assert_eq!(improvement_order(&added), vec![4, 7, 2, 5, 1, 6, 0, 3]);
}

#[test]
fn an_emitter_restarts_at_an_elite_when_it_adds_nothing() {
    let space = DescriptorSpace::new(vec!["x".into()], vec![(-1.0, 1.0)]);
    let params = CmaMeParams {
        emitters: 2,
        batch: 4,
        cells: Cells::Each(4),
        ..CmaMeParams::default()
    };
    let o = CmaMe::new(params, vec![(-1.0, 1.0); 3], space, 7).unwrap();
    let s = o.init();
    assert_ne!(s.emitters[0].mean, s.emitters[1].mean);
    let genomes = o.ask(&s, 0);
    assert_eq!(genomes.len(), 8);
    // Every genome has the same descriptor and fitness: emitter 0's first fills the cell,
    // nothing else enters; emitter 1 adds nothing and restarts at the one elite.
    let fitness = vec![1.0; 8];
    let descriptors = vec![vec![0.1]; 8];
    let t = o.tell_described(s.clone(), 0, &genomes, &fitness, &descriptors);
    assert_eq!(t.archive.elites.len(), 1);
    assert_eq!(t.emitters[0].restart, 0);
    assert_eq!(t.emitters[1].restart, 1);
    assert_eq!(t.emitters[1].sigma, o.params().sigma);
    let back = o.emitters[1].genome_of(&t.emitters[1].mean);
    for (a, b) in back.iter().zip(&genomes[0]) {
        assert!((a - b).abs() < 1e-12, "{back:?} {:?}", genomes[0]);
    }
    assert!(o.check_state(&t).is_ok());
}
