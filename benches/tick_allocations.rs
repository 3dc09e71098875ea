//! Heap allocations per physics step and per planner tick of the closed loop (MuJoCo, the
//! shipped trot, no telemetry), counted by a global allocator after a warm-up: the
//! baseline for making the per-tick path allocation-free (issue 14).
//!
//!     cargo bench --bench tick_allocations

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use quadlab::scenario::Scenario;
use quadlab::sim::{SimOptions, Simulation};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static BYTES: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        BYTES.fetch_add(layout.size() as u64, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn main() {
    for horizon in [5, 10, 20] {
        let s = Scenario::locate(
            "trot",
            &[format!("controller.horizon={horizon}"), "duration=6".into()],
        )
        .expect("the shipped trot");
        let mut sink = ();
        let mut sim = Simulation::new(&s, &SimOptions::default(), &mut sink).expect("builds");
        // Warm-up: 2 s (solvers for every contact pattern built, buffers grown).
        for _ in 0..1000 {
            sim.step().expect("steps");
        }
        let (a0, b0) = (
            ALLOCATIONS.load(Ordering::Relaxed),
            BYTES.load(Ordering::Relaxed),
        );
        // The shipped scene steps at 2 ms.
        let steps = 1500;
        for _ in 0..steps {
            sim.step().expect("steps");
        }
        let (a, b) = (
            ALLOCATIONS.load(Ordering::Relaxed) - a0,
            BYTES.load(Ordering::Relaxed) - b0,
        );
        // The shipped scene steps at 2 ms.
        let ticks = (steps as f64 * 0.002 / s.controller.mpc.delta).round() as usize;
        println!(
            "N = {horizon:>2}: {:.1} allocations and {:.0} bytes per planner tick ({} physics steps, {ticks} ticks)",
            a as f64 / ticks as f64,
            b as f64 / ticks as f64,
            steps
        );
    }
}
