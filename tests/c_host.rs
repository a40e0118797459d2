//! The packed FMU driven by a C master: `tests/c_host/host.c` is compiled with the system
//! C compiler and run on the unpacked FMU (dlopen of binaries/linux64, the GUID and value
//! references read from modelDescription.xml, a variadic printf-style logger). The host
//! checks every status itself; this test asserts on its exit code and output.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;

/// A fresh folder under the target directory.
fn work_dir(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("work folder");
    dir
}

/// The FMU unzipped into `dir/unpacked`.
fn unpack(fmu: &Path, dir: &Path) -> PathBuf {
    let out = dir.join("unpacked");
    let file = std::fs::File::open(fmu).expect("open the FMU");
    let mut zip = zip::ZipArchive::new(file).expect("the FMU is a zip archive");
    zip.extract(&out).expect("unzip the FMU");
    out
}

/// `source` (under tests/c_host/) compiled by `cc` into `out` (warnings are errors).
fn compile_with(cc: &str, source: &str, out: &Path, flags: &[&str], libs: &[&str]) {
    let source = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/c_host")
        .join(source);
    let result = Command::new(cc)
        .args(["-std=c11", "-O1", "-Wall", "-Wextra", "-Werror"])
        .args(flags)
        .arg(&source)
        .arg("-o")
        .arg(out)
        .args(libs)
        .output()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{cc}`: {e}"));
    assert!(
        result.status.success(),
        "compiling {} failed:\n{}",
        source.display(),
        String::from_utf8_lossy(&result.stderr)
    );
}

/// `host.c` compiled into `dir/host` with the system C compiler.
fn compile(dir: &Path) -> PathBuf {
    let exe = dir.join("host");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    compile_with(&cc, "host.c", &exe, &["-g"], &["-ldl", "-lm"]);
    exe
}

/// The RESULT lines of a host run (line endings normalised).
fn results(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .map(|l| l.trim_end_matches('\r'))
        .filter(|l| l.starts_with("RESULT "))
        .map(str::to_string)
        .collect()
}

/// Runs the Linux host on the packed FMU; its stdout.
fn run_linux_host(name: &str) -> String {
    let dir = work_dir(name);
    let unpacked = unpack(&support::fmu_path(), &dir);
    let out = Command::new(compile(&dir))
        .arg(&unpacked)
        .output()
        .expect("run the C host");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stdout)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Whether a platform the FMU lacks must fail the test (`FMU_REQUIRE_PLATFORMS`, set by
/// scripts/test once scripts/setup has installed the cross toolchains) or may be skipped.
fn required(platform: &str) -> bool {
    std::env::var("FMU_REQUIRE_PLATFORMS").is_ok_and(|v| v.split(',').any(|p| p == platform))
}

/// The Windows C host (and, next to it, the test-only stand-in for Windows 10's
/// ProcessPrng) compiled into `dir`, and wine64; None if mingw or wine is missing.
fn windows_host(dir: &Path) -> Option<(PathBuf, PathBuf)> {
    let wine = ["/usr/lib/wine/wine64", "/usr/bin/wine64"]
        .into_iter()
        .map(PathBuf::from)
        .find(|p| p.is_file())?;
    let mingw = "x86_64-w64-mingw32-gcc";
    Command::new(mingw).arg("--version").output().ok()?;
    let exe = dir.join("host.exe");
    compile_with(mingw, "host.c", &exe, &[], &["-lm"]);
    let prng = dir.join("bcryptprimitives.dll");
    compile_with(
        mingw,
        "bcryptprimitives.c",
        &prng,
        &["-shared"],
        &["-ladvapi32"],
    );
    Some((wine, exe))
}

/// One wine prefix for the tests (about 700 MB), used by one run at a time: a prefix per
/// test, created at once, doubled the disk this file takes (a CI machine ran out).
static WINE: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs the Windows host under wine on `unpacked` with `args`; (success, stdout).
fn run_under_wine(wine: &Path, exe: &Path, unpacked: &Path, args: &[&str]) -> (bool, String) {
    let _one_at_a_time = WINE.lock().unwrap_or_else(|e| e.into_inner());
    let out = Command::new(wine)
        .arg(exe)
        .arg(unpacked)
        .args(args)
        .env(
            "WINEPREFIX",
            Path::new(env!("CARGO_TARGET_TMPDIR")).join("wineprefix"),
        )
        .env("WINEDEBUG", "-all")
        .output()
        .expect("run wine64");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let ok = out.status.success() && stdout.contains("SUMMARY failures=0 ");
    if !ok {
        eprintln!(
            "wine ({}):\n{stdout}\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        );
    }
    (ok, stdout)
}

#[test]
fn the_windows_binary_runs_the_c_master_under_wine_with_the_linux_results() {
    let dir = work_dir("c_host_win64");
    let unpacked = unpack(&support::fmu_path(), &dir);
    let dll = unpacked.join("binaries/win64/SelfRegulatedVessel.dll");
    let host = windows_host(&dir);
    let (Some((wine, exe)), true) = (host, dll.is_file()) else {
        assert!(
            !required("win64"),
            "win64 required, but the DLL, wine64 or mingw is missing"
        );
        eprintln!("skipped: no win64 binary in the FMU, or no wine64 / mingw here");
        return;
    };
    let (ok, stdout) = run_under_wine(&wine, &exe, &unpacked, &[]);
    assert!(ok, "the Windows host failed under wine");
    // the whole life cycle as on Linux: state round trips, bad inputs logged, and the same
    // outputs as the Linux binary, digit for digit
    for needle in [
        "RESULT restore_bitexact 1",
        "RESULT deserialize_bitexact 1",
        "LOG fmi2Error [logStatusError] host: fmi2SetReal: `p_in` = NaN",
        "checksum mismatch",
    ] {
        assert!(stdout.contains(needle), "`{needle}` missing:\n{stdout}");
    }
    assert_eq!(
        results(&stdout),
        results(&run_linux_host("c_host_linux_ref"))
    );
}

#[test]
fn a_panic_inside_the_windows_binary_is_caught_and_reported_as_fatal() {
    // the test-only DLL of `cargo run --release -p fmu-build -- --panic-probe`
    let probe = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("target/cross-probe/x86_64-pc-windows-gnu/release/self_regulated_vessel.dll");
    let dir = work_dir("c_host_win64_probe");
    let host = windows_host(&dir);
    let (Some((wine, exe)), true) = (host, probe.is_file()) else {
        assert!(
            !required("win64"),
            "win64 required, but {} is missing",
            probe.display()
        );
        eprintln!("skipped: no win64 panic-probe DLL (fmu-build --panic-probe) or no wine here");
        return;
    };
    let unpacked = dir.join("unpacked");
    std::fs::create_dir_all(unpacked.join("binaries/win64")).unwrap();
    let md = Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription/modelDescription.xml");
    std::fs::copy(md, unpacked.join("modelDescription.xml")).unwrap();
    std::fs::copy(
        &probe,
        unpacked.join("binaries/win64/SelfRegulatedVessel.dll"),
    )
    .unwrap();
    let (ok, stdout) = run_under_wine(&wine, &exe, &unpacked, &["--panic-probe"]);
    assert!(ok, "the panic was not caught as fmi2Fatal:\n{stdout}");
    assert!(stdout.contains("RESULT panic_caught 1"), "{stdout}");
    assert!(
        stdout.contains("LOG fmi2Fatal [logStatusFatal] probe: internal error: panic probe"),
        "{stdout}"
    );
}

#[test]
fn a_c_master_runs_the_packed_fmu() {
    let dir = work_dir("c_host");
    let unpacked = unpack(&support::fmu_path(), &dir);
    let so = unpacked.join("binaries/linux64/SelfRegulatedVessel.so");
    assert!(so.is_file(), "{} missing from the FMU", so.display());
    let exe = compile(&dir);
    let out = Command::new(&exe)
        .arg(&unpacked)
        .output()
        .expect("run the C host");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "the C host failed ({}):\n{stdout}\n{stderr}",
        out.status
    );
    let has = |line: &str| stdout.lines().any(|l| l == line);
    assert!(stdout.contains("SUMMARY failures=0 "), "{stdout}");
    assert!(!stdout.contains("FAIL"), "{stdout}");
    // the FMU is this build's (rebuild with `cargo run --release -p fmu-build` if not)
    let guid = self_regulated_vessel::models::vessel::guid();
    assert!(has(&format!("RESULT guid {guid}")), "stale FMU?\n{stdout}");
    for line in [
        "RESULT functions 34",
        "RESULT restore_bitexact 1",
        "RESULT deserialize_bitexact 1",
        "RESULT reset_bitexact 1",
        "RESULT silenced 1",
    ] {
        assert!(has(line), "`{line}` missing:\n{stdout}");
    }
    // the logger received printf-style messages with the reasons
    for needle in [
        "LOG fmi2Error [logStatusError] host: fmi2Instantiate: GUID \"{not-this-fmu}\"",
        "LOG fmi2Error [logStatusError] host: fmi2SetReal: `p_in` = NaN",
        "value reference 1000000 does not exist",
        "LOG fmi2Error [logStatusError] host: fmi2DeSerializeFMUstate: FMU state is truncated",
        "checksum mismatch",
        "unknown log category \"logBogus\"",
        "LOG fmi2OK [logEvents] host: initialised",
        "LOG fmi2Error [logStatusError] second: fmi2DoStep: the step from t = 0.03 s by 2 s",
    ] {
        assert!(stdout.contains(needle), "`{needle}` not logged:\n{stdout}");
    }
    // outputs are printed with full precision and are physical
    let initial = stdout
        .lines()
        .find(|l| l.starts_with("RESULT initial "))
        .expect("initial outputs");
    let q_in: f64 = initial
        .split_whitespace()
        .find_map(|w| w.strip_prefix("q_in="))
        .and_then(|v| v.parse().ok())
        .expect("q_in");
    assert!(q_in > 0.0 && q_in < 1e-6, "q_in = {q_in} m3/s");
}

#[test]
fn a_c_master_runs_the_packed_fmi3_fmu() {
    let dir = work_dir("c_host3");
    let unpacked = unpack(&support::fmu3_path(), &dir);
    let exe = dir.join("host3");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    compile_with(&cc, "host3.c", &exe, &["-g"], &["-ldl"]);
    let out = Command::new(&exe)
        .arg(&unpacked)
        .output()
        .expect("run the FMI 3.0 C host");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "the FMI 3.0 C host failed:\n{stdout}");
    assert!(
        stdout.contains("SUMMARY failures=0 ") && !stdout.contains("FAIL"),
        "{stdout}"
    );
    let token = self_regulated_vessel::models::vessel::instantiation_token();
    let has = |line: &str| stdout.lines().any(|l| l == line);
    assert!(
        has(&format!("RESULT token {token}")),
        "stale FMU?\n{stdout}"
    );
    for line in [
        "RESULT restore_bitexact 1",
        "RESULT deserialize_bitexact 1",
        "RESULT reset_bitexact 1",
    ] {
        assert!(has(line), "`{line}` missing:\n{stdout}");
    }
    // the FMI 3.0 logger (status, category, message) received the reasons
    for needle in [
        "LOG 3 logStatusError fmi3InstantiateCoSimulation: instantiationToken \"{not-the-token}\"",
        "fmi3InstantiateModelExchange: this FMU supports Co-Simulation only",
        "fmi3GetFloat64: nValues = 45, but the 6 variables hold 46 values",
        "fmi3SetUInt64: `n_nodes` is a structural parameter",
    ] {
        assert!(stdout.contains(needle), "`{needle}` not logged:\n{stdout}");
    }
}

#[test]
fn the_generic_host_runs_the_other_models_and_a_network_bit_for_bit() {
    // any_fmu.c: what scripts/memcheck runs under valgrind on every FMU but the vessel
    let dir = work_dir("any_fmu");
    let exe = dir.join("any_fmu");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    compile_with(&cc, "any_fmu.c", &exe, &["-g"], &["-ldl", "-lm"]);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmu");
    for name in ["Windkessel3", "Circulation", "bifurcation", "cerebral_bed"] {
        let fmu = root.join(format!("{name}.fmu"));
        assert!(fmu.is_file(), "{} is missing: run fmu-build", fmu.display());
        let unpacked = unpack(&fmu, &dir.join(name));
        let out = Command::new(&exe)
            .arg(&unpacked)
            .args(["0.2", "0.01"])
            .output()
            .expect("run the generic C host");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{name}:\n{stdout}");
        let got = results(&stdout);
        for want in [
            format!("RESULT model {name}"),
            "RESULT steps 20".into(),
            "RESULT restore_bitexact 1".into(),
            "RESULT deserialize_bitexact 1".into(),
            "RESULT reset_bitexact 1".into(),
        ] {
            assert!(got.contains(&want), "{name}: no `{want}` in\n{stdout}");
        }
        assert!(stdout.contains("SUMMARY failures=0"), "{name}:\n{stdout}");
    }
}
