//! Shared helpers of the integration tests (the packed FMU, value references, time
//! integrals of outputs).
#![allow(dead_code)]

pub mod budget;
pub mod fmu;
pub mod fmu3;
pub mod harness;
pub mod layer;
pub mod model_harness;
pub mod network_harness;
pub mod xml_tree;

use std::path::PathBuf;

/// The packed FMU; built by `cargo run --release -p fmu-build` (the README's test
/// command does it first).
pub fn fmu_path() -> PathBuf {
    packed_fmu("target/fmu/SelfRegulatedVessel.fmu")
}

/// The second model's FMUs (FMI 2.0, FMI 3.0), packed beside the vessel's.
pub fn windkessel_path() -> PathBuf {
    packed_fmu("target/fmu/Windkessel3.fmu")
}

pub fn windkessel3_path() -> PathBuf {
    packed_fmu("target/fmu/fmi3/Windkessel3.fmu")
}

fn packed_fmu(relative: &str) -> PathBuf {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(relative);
    assert!(
        p.is_file(),
        "{} is missing: run `cargo run --release -p fmu-build` first (scripts/test does)",
        p.display()
    );
    p
}

/// The packed FMI 3.0 FMU, built beside the FMI 2.0 one.
pub fn fmu3_path() -> PathBuf {
    packed_fmu("target/fmu/fmi3/SelfRegulatedVessel.fmu")
}

/// Value reference of a variable, from the crate's own table.
pub fn vr(name: &str) -> u32 {
    self_regulated_vessel::variables::by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .0
}

/// Trapezoidal time integral of `f(outputs)` over communication points spaced `h`.
pub fn trapezoid(
    out: &[self_regulated_vessel::vessel::Outputs],
    h: f64,
    f: impl Fn(&self_regulated_vessel::vessel::Outputs) -> f64,
) -> f64 {
    out.windows(2)
        .map(|w| 0.5 * h * (f(&w[0]) + f(&w[1])))
        .sum()
}

/// Relative difference.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// A reproducible byte string (xorshift): seeded inputs for the fuzz drivers.
pub fn random_bytes(seed: u64, n: usize) -> Vec<u8> {
    let mut x = seed.wrapping_mul(0x9E3779B97F4A7C15) | 1;
    (0..n)
        .map(|_| {
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            (x.wrapping_mul(0x2545F4914F6CDD1D) >> 56) as u8
        })
        .collect()
}

/// Inputs the fuzzer found, in `fuzz/regressions/<target>/` (one file each).
pub fn regressions(target: &str) -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/regressions")
        .join(target);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    let input = |p: &PathBuf| {
        let name = p
            .file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned());
        p.is_file() && !name.starts_with('.') && name != "README.md"
    };
    files.retain(input);
    files.sort();
    files
}
