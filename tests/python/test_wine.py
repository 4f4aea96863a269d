"""The win64 binaries inside the packaged .fmu files, run under Wine (Debian's wine64).

A Windows build of the crate's native master (src/bin/native_master.rs, the `fmi` crate's
importer: its own unzip, XML parser and LoadLibrary) runs every mechanics/drive pair for 10 s on
the binaries/win64 DLLs, and its outputs are compared with the same master built for Linux on the
binaries/linux64 libraries: with one pure-Rust math library (libm) in the models the two platforms
give the same bits. A Windows build of examples/dll_protocol.rs checks the FMI 2.0 protocol of the
generic C-API layer on every DLL (state machine, NaN refusal, FMU state round trip).

Cost: the Windows executables are built once (cargo reuses target/x86_64-pc-windows-gnu, which
`cargo run --release --bin package` has filled already), the Wine prefix target/wine-prefix is
created once and reused. Debian's Wine 8 has no bcryptprimitives.dll (ProcessPrng, imported by
Rust >= 1.78 programs; Windows 10 and later have it): a shim built from tests/wine/ with MinGW goes
into the prefix's system32. Outside CI the tests are skipped with the reason when Wine or the
MinGW toolchain is missing (scripts/setup.sh installs both); under CI (CI=true) they fail.
"""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description

from conftest import ROOT, fmu_path

TARGET = "x86_64-pc-windows-gnu"
PAIRS = {  # system: (mechanics, drive, recommended Gauss-Seidel step of its SSP)
    "AugerLuffingSystem": ("AugerLuffingMechanics", "AugerLuffingDrive", 1e-3),
    "CraneLuffingSystem": ("CraneLuffingMechanics", "CraneLuffingDrive", 5e-4),
    "SlewingCraneSystem": ("SlewingCraneMechanics", "SlewingCraneDrive", 2e-3),
    "PileLuffingSystem": ("PileLuffingMechanics", "PileLuffingDrive", 5e-3),
}
ALL_FMUS = [n for m, d, _ in PAIRS.values() for n in (m, d)] + ["PassThrough"]
STOP = 10.0


def _wine() -> str | None:
    for c in ("wine64", "wine", "/usr/lib/wine/wine64"):
        p = shutil.which(c) or (c if os.path.isfile(c) and os.access(c, os.X_OK) else None)
        if p:
            return p
    return None


def _missing() -> str | None:
    if _wine() is None:
        return "Wine is not installed (Debian: apt-get install wine64; scripts/setup.sh does it)"
    if shutil.which("x86_64-w64-mingw32-gcc") is None:
        return "MinGW-w64 is not installed (Debian: apt-get install gcc-mingw-w64-x86-64)"
    return None


def _run(cmd, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert r.returncode == 0, f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n{r.stdout[-3000:]}\n{r.stderr[-4000:]}"
    return r


@pytest.fixture(scope="module")
def wine(fmus):
    why = _missing()
    if why:
        if os.environ.get("CI"):
            pytest.fail(f"CI must run the Wine tests: {why}")
        pytest.skip(why)
    for n in ALL_FMUS:
        ident = read_model_description(str(fmu_path(n))).coSimulation.modelIdentifier
        with zipfile.ZipFile(fmu_path(n)) as z:
            names = z.namelist()
        assert f"binaries/win64/{ident}.dll" in names and f"binaries/linux64/{ident}.so" in names, f"{n}.fmu: {names}"
    env = dict(os.environ)
    var = "BINDGEN_EXTRA_CLANG_ARGS_" + TARGET.replace("-", "_")
    if var not in env:
        dirs = sorted(Path("/usr/lib").glob("llvm-*/lib/clang/*/include/stddef.h"))
        if dirs:
            env[var] = f"-resource-dir={dirs[-1].parent.parent}"
    _run(["cargo", "build", "--release", "--target", TARGET, "--bin", "native_master", "--example", "dll_protocol"], cwd=ROOT, env=env)
    _run(["cargo", "build", "--release", "--bin", "native_master"], cwd=ROOT)
    exe_dir = ROOT / "target" / TARGET / "release"
    prefix = ROOT / "target" / "wine-prefix"
    wenv = dict(os.environ, WINEPREFIX=str(prefix), WINEDEBUG="-all", WINEARCH="win64",
                WINEDLLOVERRIDES="mscoree,mshtml=")  # no Mono/Gecko installer prompts
    if not (prefix / "system.reg").exists():
        _run([_wine(), "wineboot", "--init"], env=wenv, timeout=600)
    shim = prefix / "drive_c" / "windows" / "system32" / "bcryptprimitives.dll"
    src = ROOT / "tests" / "wine" / "bcryptprimitives.c"
    if not shim.exists() or shim.stat().st_mtime < src.stat().st_mtime:
        _run(["x86_64-w64-mingw32-gcc", "-O2", "-shared", "-s", "-o", str(shim), str(src), "-ladvapi32"])
    return {"wine": _wine(), "env": wenv, "native_master": exe_dir / "native_master.exe",
            "dll_protocol": exe_dir / "examples" / "dll_protocol.exe"}


def _read(path: Path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("system", list(PAIRS))
def test_win64_dlls_under_wine_equal_linux64(wine, tmp_path, system):
    mech, drive, step = PAIRS[system]
    args = [str(fmu_path(mech)), str(fmu_path(drive)), "--stop", str(STOP), "--step", repr(step), "--all"]
    lin, win = tmp_path / "linux64.csv", tmp_path / "win64.csv"
    _run([str(ROOT / "target" / "release" / "native_master"), *args, "--csv", str(lin)], cwd=ROOT)
    r = _run([wine["wine"], str(wine["native_master"]), *args, "--csv", str(win)], cwd=ROOT, env=wine["env"], timeout=900)
    print(f"\n[wine {system}] {r.stdout.strip()}")
    hl, rl = _read(lin)
    hw, rw = _read(win)
    assert hl == hw and len(hl) > 5, (hl, hw)
    assert len(rl) == len(rw) == int(round(STOP / 0.01)), (len(rl), len(rw))
    worst, where, differing = 0.0, "all equal", 0
    for j, name in enumerate(hl[1:], start=1):
        a = [float(x[j]) for x in rl]
        b = [float(x[j]) for x in rw]
        scale = max(max(abs(x) for x in a), 1e-300)
        e = max(abs(x - y) for x, y in zip(a, b)) / scale
        differing += sum(1 for x, y in zip(a, b) if x != y)
        if e > worst:
            worst, where = e, name
    print(f"[wine {system}] {len(hl) - 1} outputs x {len(rl)} samples, 0-{STOP:g} s at {step * 1e3:g} ms: "
          f"{differing} values differ, largest relative difference {worst:.3g} ({where})")
    # the same bits: the models use one pure-Rust math library (libm) on both platforms
    assert rl == rw, f"{system}: linux64 and win64 differ by up to {worst:.3g} relative ({where})"


def test_c_api_protocol_on_every_win64_dll(wine):
    fmus = [str(fmu_path(n)) for n in ALL_FMUS]
    r = subprocess.run([wine["wine"], str(wine["dll_protocol"]), *fmus], capture_output=True, text=True,
                       cwd=ROOT, env=wine["env"], timeout=900)
    print("\n" + r.stdout)
    assert r.returncode == 0, r.stdout[-4000:] + r.stderr[-2000:]
    lines = r.stdout.splitlines()
    assert lines[-1] == f"{3 * len(ALL_FMUS)} passed, 0 failed"
    for n in ALL_FMUS:
        for check in ("state machine", "NaN refusal", "state round trip"):
            assert any(ln.startswith(f"ok   {n} {check}:") for ln in lines), (n, check)


WINDOWS_SYSTEM_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll",
                       "advapi32.dll", "api-ms-win-core-synch-l1-2-0.dll"}


def test_win64_dll_imports_only_system_dlls_and_exports_exactly_fmi2(wine, tmp_path):
    """The import and export tables of the DLL inside each .fmu (objdump -p): Windows system DLLs
    only (no libgcc/libwinpthread beside the FMU), exactly the fmi2* functions of the FMI 2.0
    header (fmi2Functions.h: 34 for co-simulation + model exchange; nothing of fmi-sys)."""
    import re
    # the same list as the linux64 library's dynamic symbols (tests/exports.rs checks those)
    lin = subprocess.run(["nm", "-D", "--defined-only", str(ROOT / "target" / "release" / "libcrane_fmu.so")],
                         capture_output=True, text=True, check=True).stdout
    want = {ln.split()[-1] for ln in lin.splitlines() if ln.split()[-1].startswith("fmi2")}
    assert len(want) == 34
    for n in ALL_FMUS:
        ident = read_model_description(str(fmu_path(n))).coSimulation.modelIdentifier
        with zipfile.ZipFile(fmu_path(n)) as z:
            dll = tmp_path / f"{ident}.dll"
            dll.write_bytes(z.read(f"binaries/win64/{ident}.dll"))
        dump = _run(["x86_64-w64-mingw32-objdump", "-p", str(dll)]).stdout
        imports = {m.lower() for m in re.findall(r"DLL Name: (\S+)", dump)}
        exports = set(re.findall(r"^\s*\[\s*\d+\]\s+(\S+)\s*$", dump.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0], re.M))
        assert imports <= WINDOWS_SYSTEM_DLLS, (n, imports - WINDOWS_SYSTEM_DLLS)
        assert exports == want, (n, exports ^ want)
        assert "debug" not in " ".join(re.findall(r"^\s*\d+ (\S+)", _run(["x86_64-w64-mingw32-objdump", "-h", str(dll)]).stdout, re.M))
    print(f"\n[win64 DLLs] imports: {sorted(imports)}; exports: the {len(want)} fmi2* functions")


def test_every_fmu_is_at_most_1_5_MB_with_both_platforms(wine):
    """The size budget of the first-hour issue: each .fmu with binaries/linux64 and binaries/win64
    at most 1.5 MB (1.5e6 bytes). Shipped binaries carry no debug information, and the DLL is
    linked as the cdylib alone: built together with the rlib, MinGW's linker keeps the whole
    import side (zip, zstd, lzma) and the DLL alone is 5.1 MB, which this test catches."""
    sizes = {n: fmu_path(n).stat().st_size for n in ALL_FMUS}
    for n in ALL_FMUS:
        with zipfile.ZipFile(fmu_path(n)) as z:
            assert {i.filename.split("/")[1] for i in z.infolist() if i.filename.startswith("binaries/")} == {"linux64", "win64"}, n
    big = {n: s for n, s in sizes.items() if s > 1.5e6}
    assert not big, f"FMUs above 1.5 MB: {big}"
    print(f"\n[FMU sizes] {min(sizes.values()) / 1e6:.2f}-{max(sizes.values()) / 1e6:.2f} MB for {len(sizes)} FMUs")
