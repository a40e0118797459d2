//! Fuzz target: `support::model_harness::model_calls`, call sequences on Windkessel3,
//! Circulation and network FMUs (replayed by `tests/model_attack.rs`).
#![no_main]

#[path = "../../tests/support/budget.rs"]
mod budget;
#[path = "../../tests/support/fmu.rs"]
#[allow(dead_code)]
mod fmu;
#[path = "../../tests/support/fmu3.rs"]
#[allow(dead_code)]
mod fmu3;
#[path = "../../tests/support/harness.rs"]
#[allow(dead_code)]
mod harness;
#[path = "../../tests/support/layer.rs"]
mod layer;
#[path = "../../tests/support/model_harness.rs"]
mod model_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| model_harness::model_calls(data));
