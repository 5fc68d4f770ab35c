//! Stepping and resetting a network allocates nothing: a counting global allocator sees zero
//! allocations across thousands of steps of every kind of network, including one read from
//! JSON.

// A global allocator can only be written with `unsafe impl`; it forwards to the system one.
#![allow(unsafe_code)]

use ares_brain::{Activation, Network, NetworkKind, NetworkSpec};
use ares_sim::{Brain, RngKey};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

thread_local! {
    /// Counting is switched on for the measuring thread only: the test harness's own threads
    /// may allocate at any time.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if COUNTING.with(Cell::get) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A network of `spec` with deterministic genes spread over the bounds.
fn network(spec: &NetworkSpec) -> Network {
    let genome: Vec<f64> = spec
        .bounds()
        .iter()
        .enumerate()
        .map(|(i, &(lo, hi))| lo + (hi - lo) * (0.5 + 0.5 * (i as f64 * 1.7).sin()))
        .collect();
    spec.decode(&genome).unwrap()
}

/// Allocations made while resetting and stepping `net` for 10 runs of 1000 steps.
fn allocations_while_stepping(net: &mut Network) -> usize {
    let readings = [0.1, f64::NAN, 0.7, -0.3, 2.0];
    let mut checksum = 0.0;
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    for trial in 0..10 {
        net.reset(&RngKey {
            trial,
            ..RngKey::default()
        });
        for step in 0..1000 {
            let n = readings.len() - step % 2;
            let [l, r] = net.step(&readings[..n], 0.01);
            checksum += l + r + net.activations()[0];
        }
    }
    COUNTING.with(|c| c.set(false));
    assert!(checksum.is_finite());
    ALLOCATIONS.load(Ordering::Relaxed)
}

// One test only: the counter is global, and tests in one binary run on parallel threads.
#[test]
fn stepping_and_resetting_allocate_nothing() {
    // The harness itself: a deliberate allocation is counted.
    ALLOCATIONS.store(0, Ordering::Relaxed);
    COUNTING.with(|c| c.set(true));
    drop(std::hint::black_box(vec![1u8; 16]));
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::Relaxed), 1);

    let specs = [
        NetworkSpec {
            inputs: 5,
            ..NetworkSpec::default()
        },
        NetworkSpec {
            inputs: 5,
            hidden: vec![8, 4],
            activation: Activation::Logistic,
            ..NetworkSpec::default()
        },
        NetworkSpec {
            kind: NetworkKind::Recurrent,
            inputs: 5,
            hidden: vec![6, 3],
            ..NetworkSpec::default()
        },
        NetworkSpec {
            kind: NetworkKind::Ctrnn,
            inputs: 5,
            hidden: vec![7],
            output_activation: Activation::Linear,
            ..NetworkSpec::default()
        },
    ];
    for spec in &specs {
        let mut net = network(spec);
        let n = allocations_while_stepping(&mut net);
        assert_eq!(n, 0, "{spec:?}: {n} allocations");
        let mut read: Network =
            serde_json::from_str(&serde_json::to_string(&net).unwrap()).unwrap();
        let n = allocations_while_stepping(&mut read);
        assert_eq!(n, 0, "{spec:?} read from JSON: {n} allocations");
    }
}
