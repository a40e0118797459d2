//! The named vessels of the thesis (`src/presets.rs`): each is admissible, matches what
//! the thesis states for it, has a monotone, solvable passive pressure-diameter curve over
//! the pressures it was fitted over, keeps the baseline's active-tone parameters, and its
//! committed SSV file is the generated one.

use self_regulated_vessel::params::Params;
use self_regulated_vessel::presets::{self, PRESETS};
use self_regulated_vessel::units::mmhg;
use self_regulated_vessel::vessel::{Inputs, Vessel};
use self_regulated_vessel::wall::{Passive, Wall};
use std::path::PathBuf;

fn committed(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("presets/{name}.ssv"))
}

#[test]
fn committed_ssv_files_are_the_generated_ones() {
    for p in PRESETS {
        let text = std::fs::read_to_string(committed(p.name)).unwrap_or_default();
        assert!(
            text == presets::ssv(p),
            "presets/{}.ssv is stale: run `cargo run -p fmu-build -- --write-xml`",
            p.name
        );
    }
}

#[test]
fn every_preset_is_admissible_and_keeps_the_baseline_tone() {
    let d = Params::default();
    for p in PRESETS {
        let q = (p.params)();
        q.validate().unwrap_or_else(|e| panic!("{}: {e}", p.name));
        assert_eq!(q.signalling, d.signalling, "{}", p.name);
        assert_eq!(q.chemo, d.chemo, "{}", p.name);
        assert_eq!((q.blood, q.numerics), (d.blood, d.numerics), "{}", p.name);
    }
}

#[test]
fn stress_free_radii_are_those_of_eq_2_78_and_of_the_thesis() {
    for p in PRESETS {
        let g = (p.params)().geometry;
        let Some(stated) = p.stated_r_inner_sf else {
            continue;
        };
        let ri = g.r_inner_sf();
        let dev = (ri - stated) / stated;
        match p.name {
            // Table 2.1 → eq 2.78: R_i = 0.0556 cm, printed rounded as 0.056
            "rabbit_basilar" => assert!(dev.abs() < 0.01, "{}: {ri}", p.name),
            // the thesis's 0.04 cm solves eqs 2.87-2.88 with λθ,0 = 1.05 and a SF thickness
            // of 0.015 cm; eq 2.78 with H = η (this model) gives 0.0454 cm (model card §4b)
            "human_a2" => assert!((0.10..0.16).contains(&dev), "{}: {ri}", p.name),
            other => panic!("{other}: no check for its stated radius"),
        }
    }
}

#[test]
fn passive_curves_are_monotone_and_solvable_over_the_fitted_range() {
    for p in PRESETS {
        let q = (p.params)();
        let wall = Wall::new(&q.geometry, &q.material, q.numerics.rule());
        let (lo, hi) = presets::fitted_range(p);
        let mut last: Option<(f64, f64)> = None;
        let mut guess = q.geometry.r_inner_lf();
        for k in 0..=40 {
            let pr = lo + (hi - lo) * k as f64 / 40.0;
            let s = wall
                .solve(pr, guess, &Passive)
                .unwrap_or_else(|e| panic!("{} at {pr} dyn/cm²: {e}", p.name));
            assert!(s.compliance() > 0.0, "{}: C_A at {pr}", p.name);
            if let Some((_, r)) = last {
                assert!(s.r_inner > r, "{}: not monotone at {pr}", p.name);
            }
            last = Some((pr, s.r_inner));
            guess = s.r_inner;
        }
    }
}

#[test]
fn every_preset_initialises_passive_and_active_at_60_mmhg() {
    for p in PRESETS {
        for active in [false, true] {
            let q = Params {
                active,
                ..(p.params)()
            };
            let mut v = Vessel::new(q).unwrap();
            let inp = Inputs {
                p_in: mmhg(60.0),
                p_out: mmhg(59.9),
                ..Inputs::default()
            };
            v.initialize(&inp)
                .unwrap_or_else(|e| panic!("{} active = {active}: {e}", p.name));
            let o = v.outputs();
            assert!(o.q_in > 0.0 && o.d_inner_mean > 0.0, "{}", p.name);
        }
    }
}
