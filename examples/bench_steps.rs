//! A fixed workload for instruction counts (repeatable where wall time is not):
//! 5 000 steps of the thesis's transient (60 → 80 mmHg ramp, Δt = 5·10⁻⁴ s, 10 elements)
//! from the steady state, library only (outputs are not evaluated: the FMU does that in
//! fmi2GetReal, not in fmi2DoStep). Prints a checksum of the inlet flows. The first
//! argument is the wall: `active` (default), `passive`, or the active wall with an option
//! of issue 19, `shear` (the fitted shear signal) or `tissue` (the metabolic signal with
//! its tissue compartment, a cortical bed of 400 vessels); then, optionally, the number of
//! elements and of steps (the cost against the vessel's size).
//!
//! ```sh
//! cargo build --release --example bench_steps
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps active
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps passive
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps active 1000 500
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps shear
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/examples/bench_steps tissue
//! ```

use self_regulated_vessel::params::Params;
use self_regulated_vessel::scenario;
use self_regulated_vessel::signals::metabolic::{MetabolicParams, Pathway, TissueParams};
use self_regulated_vessel::signals::shear::ShearParams;
use self_regulated_vessel::units::mmhg;
use self_regulated_vessel::vessel::Vessel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let wall = args.get(1).map_or("active", String::as_str);
    let elements: u32 = args.get(2).map_or(Ok(10), |s| s.parse())?;
    let steps: usize = args.get(3).map_or(Ok(5000), |s| s.parse())?;
    let mut params = Params {
        active: wall != "passive",
        ..Params::default()
    };
    match wall {
        "active" | "passive" => {}
        // the fit of docs/model-card-shear.md §3
        "shear" => {
            params.shear = ShearParams {
                enabled: true,
                k_shear: 16.064,
                gain: 1.0,
                ..ShearParams::default()
            }
        }
        // the fit of docs/model-card-metabolic.md §7 on 400 vessels perfusing 50 µL of
        // cortex at 3.5 mL O2/100 g/min
        "tissue" => {
            params.n_parallel = 400.0;
            params.metabolic = MetabolicParams {
                enabled: true,
                pathway: Pathway::Actin,
                k_po2: mmhg(30.72),
                n: 8.0,
                gain: 1.0,
                tau: 366.9,
            };
            params.tissue = TissueParams {
                enabled: true,
                cmro2: 3.5 / 100.0 / 60.0 * 0.05,
                volume: 0.05,
                blood_volume: 0.0015,
                ..TissueParams::default()
            };
        }
        other => return Err(format!("wall {other:?}: active, passive, shear or tissue").into()),
    }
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
        "{wall} wall, {elements} elements, {steps} steps, sum of q_in = {checksum:.17e} cm³/s"
    );
    Ok(())
}
