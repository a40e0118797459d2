//! The Windows and macOS binaries, cross-built on Linux from the registries' toolchains:
//!
//! - win64 (`x86_64-pc-windows-gnu`): Debian's Rust toolchain (`rustc-web`, `cargo-web`)
//!   with its standard library's sources (`rust-web-src`) builds std for the target
//!   (`-Zbuild-std`, enabled by `RUSTC_BOOTSTRAP=1`), linked by `gcc-mingw-w64-x86-64`;
//!   the DLL imports only system DLLs.
//! - darwin64 (`x86_64-apple-darwin` and `aarch64-apple-darwin`, joined into one universal
//!   dylib by `llvm-lipo`): the same std-from-source build, linked by zig (cargo-zigbuild)
//!   against zig's libSystem stubs, no SDK needed; minimum macOS 10.12 (x86_64) and 11.0
//!   (arm64), install name `@rpath/SelfRegulatedVessel.dylib` (build.rs).
//!
//! Each is built when its tools are there; otherwise the reason is returned and the FMU
//! carries the other binaries. The rustup toolchain comes first on PATH and has no std
//! sources, so the Debian toolchain is called explicitly (`FMU_CROSS_RUSTC`,
//! `FMU_CROSS_CARGO`, default `/usr/bin/rustc`, `/usr/bin/cargo`).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The toolchain that can build std from source.
struct Toolchain {
    rustc: PathBuf,
    cargo: PathBuf,
}

fn env_path(var: &str, default: &str) -> PathBuf {
    std::env::var_os(var).map_or_else(|| PathBuf::from(default), PathBuf::from)
}

/// An executable named `name` on PATH.
fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn toolchain() -> Result<Toolchain, String> {
    let rustc = env_path("FMU_CROSS_RUSTC", "/usr/bin/rustc");
    let cargo = env_path("FMU_CROSS_CARGO", "/usr/bin/cargo");
    if !rustc.is_file() || !cargo.is_file() {
        return Err(format!(
            "no Rust toolchain with the standard library's sources at {} / {} (Debian: rustc-web cargo-web rust-web-src)",
            rustc.display(),
            cargo.display()
        ));
    }
    let out = Command::new(&rustc)
        .args(["--print", "sysroot"])
        .output()
        .map_err(|e| format!("{}: {e}", rustc.display()))?;
    let sysroot = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let src = sysroot.join("lib/rustlib/src/rust/library");
    if !src.is_dir() {
        return Err(format!(
            "{} has no standard library sources ({} missing; Debian: rust-web-src)",
            rustc.display(),
            src.display()
        ));
    }
    Ok(Toolchain { rustc, cargo })
}

/// libclang's resource dir (its own headers), which bindgen in fmi-sys needs for a
/// cross target: the newest /usr/lib/llvm-*/lib/clang/<version>.
fn clang_resource_dir() -> Option<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir("/usr/lib")
        .ok()?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with("llvm-"))
        })
        .flat_map(|p| std::fs::read_dir(p.join("lib/clang")).into_iter().flatten())
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("include").is_dir())
        .collect();
    dirs.sort();
    dirs.pop()
}

/// PATH with `first` in front.
fn path_with(first: &[&Path]) -> std::ffi::OsString {
    let mut paths: Vec<PathBuf> = first.iter().map(|p| p.to_path_buf()).collect();
    if let Some(p) = std::env::var_os("PATH") {
        paths.extend(std::env::split_paths(&p));
    }
    std::env::join_paths(paths).expect("PATH entries")
}

/// A cargo build of the model's cdylib for `target` with std from source.
fn build_std_command(
    tc: &Toolchain,
    runner: &Path,
    zig: bool,
    target: &str,
    workspace: &Path,
    target_dir: &Path,
) -> Command {
    let bin = tc.rustc.parent().expect("rustc's folder");
    let mut cmd = Command::new(runner);
    if zig {
        cmd.arg("zigbuild");
    } else {
        cmd.arg("build");
    }
    cmd.arg("--manifest-path")
        .arg(workspace.join("Cargo.toml"))
        .args(["-Zbuild-std=std,panic_unwind", "--release", "--lib"])
        .args(["-p", "self-regulated-vessel", "--target", target])
        .arg("--target-dir")
        .arg(target_dir)
        .env("RUSTC", &tc.rustc)
        .env("CARGO", &tc.cargo)
        .env("RUSTC_BOOTSTRAP", "1")
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("CARGO_TARGET_DIR");
    if let Some(dir) = clang_resource_dir() {
        let var = format!("BINDGEN_EXTRA_CLANG_ARGS_{}", target.replace('-', "_"));
        cmd.env(var, format!("-resource-dir={}", dir.display()));
    }
    cmd.env("PATH", path_with(&[bin]));
    cmd
}

fn run(mut cmd: Command, what: &str) -> Result<(), String> {
    let status = cmd
        .status()
        .map_err(|e| format!("{what}: cannot run: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what}: the build failed ({status})"))
    }
}

/// binaries/win64/SelfRegulatedVessel.dll, or why it cannot be built here.
pub fn win64(workspace: &Path, target_dir: &Path) -> Result<PathBuf, String> {
    win64_in(workspace, &target_dir.join("cross"), &[])
}

/// The win64 DLL built with `features` in `dir`.
pub fn win64_in(workspace: &Path, dir: &Path, features: &[&str]) -> Result<PathBuf, String> {
    let tc = toolchain()?;
    if on_path("x86_64-w64-mingw32-gcc").is_none() {
        return Err("no x86_64-w64-mingw32-gcc (Debian: gcc-mingw-w64-x86-64)".into());
    }
    let target = "x86_64-pc-windows-gnu";
    let mut cmd = build_std_command(&tc, &tc.cargo, false, target, workspace, dir);
    if !features.is_empty() {
        cmd.arg("--features").arg(features.join(","));
    }
    run(cmd, "win64")?;
    let dll = dir.join(target).join("release/self_regulated_vessel.dll");
    dll.is_file()
        .then_some(dll.clone())
        .ok_or_else(|| format!("{} was not produced", dll.display()))
}

/// The two macOS slices (x86_64, arm64) as (Rust target, dylib), or why not. FMI 3.0
/// packs them as they are (`x86_64-darwin`, `aarch64-darwin`); FMI 2.0 joins them
/// ([`universal`]).
pub fn darwin_slices(
    workspace: &Path,
    target_dir: &Path,
    tools_bin: &Path,
) -> Result<Vec<(&'static str, PathBuf)>, String> {
    let tc = toolchain()?;
    let zigbuild = tools_bin.join("cargo-zigbuild");
    if !zigbuild.is_file() || !tools_bin.join("zig").exists() {
        return Err("no cargo-zigbuild and zig in target/tools (run scripts/setup)".into());
    }
    let dir = target_dir.join("cross");
    let mut slices = Vec::new();
    for (target, min_os) in [
        ("x86_64-apple-darwin", "10.12"),
        ("aarch64-apple-darwin", "11.0"),
    ] {
        let mut cmd = build_std_command(&tc, &zigbuild, true, target, workspace, &dir);
        // zig's lib dir must not lie below the working directory (see build_library)
        cmd.current_dir(tools_bin.parent().expect("tools folder"))
            .env("MACOSX_DEPLOYMENT_TARGET", min_os)
            .env(
                "PATH",
                path_with(&[tools_bin, tc.rustc.parent().expect("bin")]),
            );
        run(cmd, target)?;
        let lib = dir
            .join(target)
            .join("release/libself_regulated_vessel.dylib");
        if !lib.is_file() {
            return Err(format!("{} was not produced", lib.display()));
        }
        slices.push((target, lib));
    }
    Ok(slices)
}

/// binaries/darwin64/SelfRegulatedVessel.dylib (universal x86_64 + arm64) from the
/// slices, or why not.
pub fn universal(slices: &[(&str, PathBuf)], target_dir: &Path) -> Result<PathBuf, String> {
    let lipo = on_path("llvm-lipo")
        .or_else(|| on_path("llvm-lipo-14"))
        .ok_or("no llvm-lipo (Debian: llvm)")?;
    let universal = target_dir.join("cross").join("SelfRegulatedVessel.dylib");
    let status = Command::new(&lipo)
        .arg("-create")
        .args(slices.iter().map(|(_, lib)| lib))
        .arg("-output")
        .arg(&universal)
        .status()
        .map_err(|e| format!("{}: {e}", lipo.display()))?;
    if !status.success() {
        return Err("llvm-lipo failed".into());
    }
    Ok(universal)
}
