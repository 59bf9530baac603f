//! Decisions allocate nothing: after the first decision (which sizes every scratch buffer), a
//! caller that keeps one `Decision` and calls `act_into` / `act_after_into` makes no heap
//! allocation per decision — model-free, model-based, iLQR and emotion-modulated, on the f32
//! planning path and the f64 one. Counted by this test binary's global allocator.

use limbic::agent::{Agent, Decision, Method, Precision};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

mod common;
use common::{small_task, world};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is passed on to the system allocator unchanged; only a counter is added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's contract, passed on.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract, passed on.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations made by 40 decisions of a trained agent (its buffers warmed by one decision).
fn allocations_per_40_decisions(method: Method, precision: Precision, delayed: bool) -> usize {
    let mut task = small_task();
    task.controller.planning_precision = precision;
    let mut agent = Agent::new(&task, method, 4).unwrap();
    let mut x = vec![0.0, 0.0, 0.0, -1.0, 0.0];
    // Two episodes: the random warm-up, one learned.
    for t in 0..60 {
        if t == 30 {
            agent.end_episode().unwrap();
            agent.start_episode();
        }
        let d = agent.act(&x, true).unwrap();
        let next = world(&x, d.action[0]);
        agent.record(&x, &d.action, &next, t / 30).unwrap();
        x = next;
    }
    agent.end_episode().unwrap();
    agent.start_episode();
    let mut d = Decision::default();
    let pending = [0.2];
    let decide = |agent: &mut Agent, x: &[f64], d: &mut Decision| {
        if delayed {
            agent.act_after_into(x, &pending, true, d).unwrap();
        } else {
            agent.act_into(x, true, d).unwrap();
        }
    };
    decide(&mut agent, &x, &mut d);
    let mut made = 0;
    for _ in 0..40 {
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        decide(&mut agent, &x, &mut d);
        made += ALLOCATIONS.load(Ordering::Relaxed) - before;
        x = world(&x, d.action[0]);
    }
    made
}

#[test]
fn decisions_allocate_nothing() {
    let mut found = Vec::new();
    for method in [
        Method::Mb { horizon: 0 },
        Method::Mb { horizon: 6 },
        Method::Ilqr { horizon: 6 },
        Method::Emotion,
    ] {
        for precision in [Precision::F32, Precision::F64] {
            for delayed in [false, true] {
                let n = allocations_per_40_decisions(method, precision, delayed);
                found.push(format!("{method:?} {precision:?} delayed={delayed}: {n}"));
            }
        }
    }
    let any = found.iter().any(|f| !f.ends_with(": 0"));
    assert!(!any, "allocations in 40 decisions:\n{}", found.join("\n"));
}
