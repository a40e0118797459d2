//! The thesis's transient scenario (ch. 5.3.1) as a benchmark: 12.5 s at Δt = 5·10⁻⁴ s
//! (25 000 steps), 10 elements, inlet ramp 60 → 80 mmHg over 0.5 s, ΔP = 1 mmHg, from
//! the steady state. Passive and active wall side by side; prints steps per second.
//! Then the cost against the vessel's size: the initialisation and 200 active steps of
//! the same scenario at 10 to 1000 elements, with the time per step and per node printed
//! (linear in the nodes if the per-node figure stays flat).
//!
//! `cargo bench --bench transient`

use criterion::{criterion_group, criterion_main, Criterion};
use self_regulated_vessel::params::Params;
use self_regulated_vessel::scenario;
use self_regulated_vessel::vessel::Vessel;
use std::hint::black_box;
use std::time::Instant;

/// The scenario with communication steps of Δt (inputs interpolated within each).
fn run(params: Params) -> f64 {
    let mut v = Vessel::new(params).expect("valid parameters");
    v.initialize(&scenario::inputs(0.0)).expect("steady state");
    let n = (scenario::DURATION / scenario::DT).round() as usize;
    let mut q = 0.0;
    for k in 0..n {
        let t = k as f64 * scenario::DT;
        let (a, rate) = scenario::start_and_rate(t, scenario::DT);
        v.step(scenario::DT, &a, &rate).expect("step");
        q += v.outputs().q_in;
    }
    q
}

fn params(active: bool) -> Params {
    Params {
        active,
        ..Params::default()
    }
}

fn transient(c: &mut Criterion) {
    let steps = scenario::DURATION / scenario::DT;
    for (label, active) in [("passive", false), ("active", true)] {
        // one timed run for the headline figure
        let t0 = Instant::now();
        black_box(run(params(active)));
        let secs = t0.elapsed().as_secs_f64();
        println!(
            "transient 12.5 s, {label}: {:.3} s wall, {:.0} steps/s",
            secs,
            steps / secs
        );
    }
    let mut g = c.benchmark_group("transient_12_5s");
    g.sample_size(10);
    for (label, active) in [("passive", false), ("active", true)] {
        g.bench_function(label, |b| b.iter(|| black_box(run(params(active)))));
    }
    g.finish();
}

/// A vessel of `n` elements at its steady state (and the seconds the initialisation took).
fn initialised(n: u32) -> (Vessel, f64) {
    let mut p = params(true);
    p.numerics.n_elements = n;
    let mut v = Vessel::new(p).expect("valid parameters");
    let t0 = Instant::now();
    v.initialize(&scenario::inputs(0.0)).expect("steady state");
    (v, t0.elapsed().as_secs_f64())
}

/// `steps` steps of the scenario from the vessel's current state.
fn steps(v: &mut Vessel, steps: usize) {
    for k in 0..steps {
        let t = k as f64 * scenario::DT;
        let (a, rate) = scenario::start_and_rate(t, scenario::DT);
        v.step(scenario::DT, &a, &rate).expect("step");
    }
}

fn size(c: &mut Criterion) {
    const STEPS: usize = 200;
    let sizes = [10u32, 30, 100, 300, 1000];
    println!("elements  initialisation [s]  step [µs]  per node [ns]");
    for &n in &sizes {
        let (mut v, init) = initialised(n);
        let t0 = Instant::now();
        steps(&mut v, STEPS);
        let step = t0.elapsed().as_secs_f64() / STEPS as f64;
        let per_node = step / (n as f64 + 1.0);
        println!(
            "{n:>8}  {init:>18.4}  {:>9.2}  {:>13.1}",
            step * 1e6,
            per_node * 1e9
        );
    }
    let mut g = c.benchmark_group("active_200_steps_by_elements");
    g.sample_size(10);
    for &n in &sizes {
        let (v, _) = initialised(n);
        let start = v.state().clone();
        g.bench_function(n.to_string(), |b| {
            b.iter_batched(
                || {
                    let mut w = Vessel::new(*v.params()).expect("valid parameters");
                    w.set_state(start.clone());
                    w
                },
                |mut w| steps(&mut w, STEPS),
                criterion::BatchSize::LargeInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, transient, size);
criterion_main!(benches);
