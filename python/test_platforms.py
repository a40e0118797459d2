"""The FMU's binaries for every platform, checked here where they cannot run (the Windows
DLL also runs under wine: tests/c_host.rs). The macOS dylib: a universal x86_64 + arm64
library whose slices each export the same fmi2* functions as the Linux binary, link only
libSystem, carry the @rpath install name and the minimum macOS version, and (arm64, where
macOS requires it) an ad-hoc code signature whose page hashes match the code. The
Windows DLL: the same exports, and imports from system DLLs only. A platform missing
from the FMU fails only where FMU_REQUIRE_PLATFORMS names it (scripts/test)."""

import hashlib
import os
import shutil
import struct
import subprocess
import zipfile
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU = ROOT / "target" / "fmu" / "SelfRegulatedVessel.fmu"
FMU3 = ROOT / "target" / "fmu" / "fmi3" / "SelfRegulatedVessel.fmu"
REQUIRED = set(filter(None, os.environ.get("FMU_REQUIRE_PLATFORMS", "").split(",")))
BINARIES = {"linux64": "so", "win64": "dll", "darwin64": "dylib"}
CPU = {0x01000007: "x86_64", 0x0100000C: "arm64"}
MIN_OS = {"x86_64": (10, 12), "arm64": (11, 0)}
SYSTEM_DLLS = {"kernel32.dll", "msvcrt.dll", "ntdll.dll", "userenv.dll", "ws2_32.dll",
               "bcryptprimitives.dll", "advapi32.dll", "api-ms-win-core-synch-l1-2-0.dll"}


def tool(*names):
    for n in names:
        if shutil.which(n):
            return n
    pytest.skip(f"none of {names} installed (Debian: llvm)")


def binary(platform):
    with zipfile.ZipFile(FMU) as z:
        name = f"binaries/{platform}/SelfRegulatedVessel.{BINARIES[platform]}"
        if name not in z.namelist():
            assert platform not in REQUIRED, f"{name} missing from the FMU"
            pytest.skip(f"the FMU carries no {platform} binary")
        return z.read(name)


def exports(path, *args, prefix="fmi2"):
    out = subprocess.run([tool("llvm-nm", "llvm-nm-14"), "--defined-only", "-g", *args, path],
                         capture_output=True, text=True, check=True).stdout
    names = {line.split()[-1] for line in out.splitlines() if line.strip()}
    return {n.lstrip("_") for n in names if n.lstrip("_").startswith(prefix)}


def linux_exports(tmp_path):
    so = tmp_path / "linux.so"
    so.write_bytes(binary("linux64"))
    names = exports(so, "-D")
    assert len(names) == 34, names
    return names


def slices(data):
    """Thin Mach-O slices of a universal binary: {arch: bytes}."""
    magic, n = struct.unpack(">II", data[:8])
    assert magic == 0xCAFEBABE, "not a universal (fat) Mach-O"
    out = {}
    for i in range(n):
        cputype, _, offset, size, _ = struct.unpack(">5I", data[8 + 20 * i: 28 + 20 * i])
        out[CPU.get(cputype, hex(cputype))] = data[offset:offset + size]
    return out


def load_commands(macho):
    magic, cputype, _, filetype, ncmds, _, _, _ = struct.unpack("<8I", macho[:32])
    assert magic == 0xFEEDFACF and filetype == 6, "not a 64-bit Mach-O dylib"
    pos, cmds = 32, []
    for _ in range(ncmds):
        cmd, size = struct.unpack("<II", macho[pos:pos + 8])
        cmds.append((cmd, macho[pos:pos + size]))
        pos += size
    return cmds


def dylib_name(body):
    offset = struct.unpack("<I", body[8:12])[0]
    return body[offset:].split(b"\0")[0].decode()


def version(v):
    return (v >> 16, (v >> 8) & 0xFF)


def verify_code_signature(macho, dataoff, datasize):
    """Checks the embedded signature's CodeDirectory: ad-hoc, and every page hash."""
    blob = macho[dataoff:dataoff + datasize]
    magic, _, count = struct.unpack(">III", blob[:12])
    assert magic == 0xFADE0CC0, "no embedded signature superblob"
    cds = [struct.unpack(">II", blob[12 + 8 * i: 20 + 8 * i]) for i in range(count)]
    cd_offset = next(off for typ, off in cds if typ == 0)  # CSSLOT_CODEDIRECTORY
    cd = blob[cd_offset:]
    (cd_magic, _, _, flags, hash_offset, _, _, n_code, code_limit,
     hash_size, hash_type, _, page_log2) = struct.unpack(">9I4B", cd[:40])
    assert cd_magic == 0xFADE0C02
    assert flags & 0x2, "not an ad-hoc signature"
    assert hash_type == 2 and hash_size == 32, "not SHA-256"
    page = 1 << page_log2
    assert n_code == (code_limit + page - 1) // page
    for i in range(n_code):
        chunk = macho[i * page: min((i + 1) * page, code_limit)]
        want = cd[hash_offset + i * hash_size: hash_offset + (i + 1) * hash_size]
        assert hashlib.sha256(chunk).digest() == want, f"page {i} hash mismatch"
    return n_code


def test_the_fmu_carries_each_required_platform():
    with zipfile.ZipFile(FMU) as z:
        names = set(z.namelist())
    for platform, ext in BINARIES.items():
        name = f"binaries/{platform}/SelfRegulatedVessel.{ext}"
        assert name in names or platform not in REQUIRED, f"{name} missing"
    # one modelDescription.xml for every binary: the same variables everywhere
    assert sum(n.endswith("modelDescription.xml") for n in names) == 1


def test_the_macos_dylib_is_universal_with_the_linux_exports(tmp_path):
    want = linux_exports(tmp_path)
    thin = slices(binary("darwin64"))
    assert set(thin) == {"x86_64", "arm64"}, set(thin)
    for arch, macho in thin.items():
        path = tmp_path / f"{arch}.dylib"
        path.write_bytes(macho)
        assert exports(path) == want, arch


def test_the_fmi3_fmu_carries_the_macos_slices_apart_with_the_fmi3_exports(tmp_path):
    """FMI 3.0 has no universal binary: binaries/x86_64-darwin and aarch64-darwin are the
    slices of the FMI 2.0 FMU's universal dylib, byte for byte, and export every fmi3*
    function the Linux binary does."""
    thin = slices(binary("darwin64"))
    so = tmp_path / "linux.so"
    so.write_bytes(binary("linux64"))
    want = exports(so, "-D", prefix="fmi3")
    assert len(want) == 75, want
    with zipfile.ZipFile(FMU3) as z:
        for arch, folder in [("x86_64", "x86_64-darwin"), ("arm64", "aarch64-darwin")]:
            data = z.read(f"binaries/{folder}/SelfRegulatedVessel.dylib")
            assert data == thin[arch], folder
            path = tmp_path / f"{folder}.dylib"
            path.write_bytes(data)
            assert exports(path, prefix="fmi3") == want, folder


def test_the_macos_slices_link_only_libsystem_with_rpath_name_and_minimum_os():
    for arch, macho in slices(binary("darwin64")).items():
        cmds = load_commands(macho)
        libs = [dylib_name(b) for c, b in cmds if c in (0xC, 0x80000018, 0x8000001F)]
        assert libs == ["/usr/lib/libSystem.B.dylib"], (arch, libs)
        ident = [dylib_name(b) for c, b in cmds if c == 0xD]
        assert ident == ["@rpath/SelfRegulatedVessel.dylib"], (arch, ident)
        mins = [version(struct.unpack("<I", b[8:12])[0]) for c, b in cmds if c == 0x24]
        mins += [version(struct.unpack("<I", b[12:16])[0]) for c, b in cmds if c == 0x32]
        assert mins == [MIN_OS[arch]], (arch, mins)


def test_the_arm64_slice_carries_a_valid_ad_hoc_signature():
    macho = slices(binary("darwin64"))["arm64"]
    sig = [struct.unpack("<II", b[8:16]) for c, b in load_commands(macho) if c == 0x1D]
    assert len(sig) == 1, "arm64 macOS loads only signed code"
    assert verify_code_signature(macho, *sig[0]) > 100


def test_the_windows_dll_exports_the_same_functions_and_imports_system_dlls(tmp_path):
    want = linux_exports(tmp_path)
    dll = tmp_path / "vessel.dll"
    dll.write_bytes(binary("win64"))
    readobj = tool("llvm-readobj", "llvm-readobj-14")
    out = subprocess.run([readobj, "--coff-exports", "--coff-imports", str(dll)],
                         capture_output=True, text=True, check=True).stdout
    names = [line.split(":", 1)[1].strip() for line in out.splitlines()
             if line.strip().startswith("Name:")]
    assert {n for n in names if n.startswith("fmi2")} == want
    imports = {n.lower() for n in names if n.lower().endswith(".dll")}
    assert imports and imports <= SYSTEM_DLLS, imports - SYSTEM_DLLS
