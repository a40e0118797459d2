//! The other models under attack (issue 30 §4): arbitrary fmi2 call sequences on
//! `Windkessel3`, `Circulation` and network FMUs (`support::model_harness`), on seeded
//! random inputs and on every input the fuzzer found (`fuzz/regressions/model_calls/`).
//! Each call must return a sane status within its budget, log a reason with every
//! refusal, and never give a non-finite output.

mod support;

use support::fmu::OK;
use support::model_harness::{model_calls, subjects};
use support::{random_bytes, regressions};

#[test]
fn random_call_sequences_on_every_subject_return_sane_statuses() {
    let n = subjects().len();
    for seed in 0..(6 * n as u64) {
        let mut data = random_bytes(20_000 + seed, 200);
        // every subject in turn, whatever the random first byte
        data[0] = (seed % n as u64) as u8;
        model_calls(&data);
    }
}

#[test]
fn a_plain_run_of_every_subject_initialises_steps_and_reads_finite_outputs() {
    // what the driver's attacks are measured against: a master's plain use succeeds
    for subject in subjects() {
        let fmu = subject.open(false);
        fmu.init();
        let outputs = subject.real_outputs();
        for k in 0..10 {
            assert_eq!(fmu.do_step(k as f64 * 5e-3, 5e-3), OK, "{}", subject.name);
        }
        let (s, v) = fmu.get_real(&outputs);
        assert_eq!(s, OK, "{}", subject.name);
        assert!(v.iter().all(|x| x.is_finite()), "{}: {v:?}", subject.name);
        let state = fmu.get_state();
        assert_eq!(fmu.do_step(0.05, 5e-3), OK);
        assert_eq!(fmu.set_state(state), OK);
        assert_eq!(
            fmu.get_real(&outputs),
            (OK, v),
            "{}: restored",
            subject.name
        );
        fmu.free_state(state);
    }
}

#[test]
fn the_fuzzers_findings_still_return() {
    for path in regressions("model_calls") {
        model_calls(&std::fs::read(&path).unwrap());
    }
}
