//! A fixed workload for instruction counts (repeatable where wall time is not):
//! 5 000 steps of the thesis's transient (60 → 80 mmHg ramp, Δt = 5·10⁻⁴ s, 10 elements)
//! from the steady state, library only (outputs are not evaluated: the FMU does that in
//! fmi2GetReal, not in fmi2DoStep). Prints a checksum of the inlet flows. Optional
//! arguments: the number of elements and of steps (the cost against the vessel's size).
//!
//! ```sh
//! cargo build --release --example bench_steps
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps active
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps passive
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps active 1000 500
//! ```

use self_regulated_vessel::params::Params;
use self_regulated_vessel::scenario;
use self_regulated_vessel::vessel::Vessel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let active = args.get(1).map(String::as_str) != Some("passive");
    let elements: u32 = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let steps: usize = args.get(3).map_or(Ok(5000), |s| s.parse())?;
    let mut params = Params {
        active,
        ..Params::default()
    };
    params.numerics.n_elements = elements;
    let mut v = Vessel::new(params)?;
    v.initialize(&scenario::inputs(0.0))?;
    let mut checksum = 0.0;
    for k in 0..steps {
        let t = k as f64 * scenario::DT;
        let (a, rate) = scenario::start_and_rate(t, scenario::DT);
        v.step(scenario::DT, &a, &rate)?;
        checksum += v.state().q[0];
    }
    println!(
        "{} wall, {elements} elements, {steps} steps, sum of q_in = {checksum:.12e} cm³/s",
        if active { "active" } else { "passive" }
    );
    Ok(())
}
