//! The closed loop's per-tick path allocates nothing once warmed up: MuJoCo state
//! extraction, reference, footholds, contact schedule, MPC (Riccati or Clarabel) and RQL,
//! leg stack.
//!
//! The test binary's global allocator counts allocations per thread, so tests running in
//! parallel do not disturb each other.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use quadlab::scenario::Scenario;
use quadlab::sim::{SimOptions, Simulation};

struct PerThreadCounting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards every call to the system allocator; it only counts, in a
// const-initialised thread-local without destructor (no allocation, usable at any time).
unsafe impl GlobalAlloc for PerThreadCounting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's contract is passed on unchanged.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: PerThreadCounting = PerThreadCounting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// Allocations and planner ticks during 3 s of `scenario` after 2 s of warm-up (every
/// contact pattern met, every buffer grown), with no telemetry.
fn allocations_after_warm_up(scenario: &str, overrides: &[&str]) -> (u64, usize) {
    let mut all: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    all.push("duration=6".into());
    let s = Scenario::locate(scenario, &all).expect("shipped scenario");
    let mut sink = ();
    let mut sim = Simulation::new(&s, &SimOptions::default(), &mut sink).expect("builds");
    let warm = (2.0 / 0.002) as usize;
    for _ in 0..warm {
        assert!(sim.step().expect("steps").running());
    }
    let (before, ticks_before) = (allocations(), sim.metrics().ticks());
    let steps = (3.0 / 0.002) as usize;
    for _ in 0..steps {
        assert!(sim.step().expect("steps").running());
    }
    (allocations() - before, sim.metrics().ticks() - ticks_before)
}

#[test]
fn mpc_ticks_allocate_nothing() {
    for (scenario, overrides) in [
        ("trot", &["controller.horizon=10"][..]),
        ("trot", &["controller.horizon=20"]),
        ("turn", &[]),
        // Under a push measured contact meets new horizon contact patterns (late and early
        // feet), each of whose QP layouts is built once (3 allocations in these 3 s);
        // on the clock the push meets none.
        ("push", &["gait.contact=\"schedule\""]),
        ("trot_randomized", &[]),
    ] {
        let (n, ticks) = allocations_after_warm_up(scenario, overrides);
        assert!(ticks >= 99, "{scenario}: only {ticks} planner ticks");
        assert_eq!(n, 0, "{scenario} {overrides:?}: {n} allocations in 3 s");
    }
}

/// With Clarabel (the cone, or asked for) the only allocation is the one inside
/// `clarabel::…::Solver::solve` itself (404 bytes per solve): one per tick at most.
#[test]
fn clarabel_ticks_allocate_only_inside_clarabel() {
    for overrides in [
        &["controller.friction=\"cone\""][..],
        &["controller.solver=\"clarabel\""],
    ] {
        let (n, ticks) = allocations_after_warm_up("trot", overrides);
        assert!(
            n <= ticks as u64,
            "{overrides:?}: {n} allocations in {ticks} ticks"
        );
    }
}

#[test]
fn rql_ticks_allocate_nothing() {
    for model in ["diagonal", "full", "mlp"] {
        let m = format!("controller.critic.model=\"{model}\"");
        let (n, _) = allocations_after_warm_up("trot", &["controller.kind=\"rql\"", &m]);
        assert_eq!(n, 0, "RQL with the {model} critic: {n} allocations in 3 s");
    }
}

/// The counter itself works: a `Vec` on this thread is counted.
#[test]
fn the_counter_sees_an_allocation() {
    let before = allocations();
    let v: Vec<u64> = std::hint::black_box(vec![1, 2, 3]);
    assert_eq!(allocations() - before, 1);
    drop(v);
}
