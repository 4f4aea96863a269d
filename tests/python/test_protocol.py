"""FMI 2.0 protocol behaviour of the seed-003 FMUs, through ctypes on the shared libraries
extracted from the FMUs (fmi2_ctypes.py) and, for the state round trip, through fmpy FMU2Slave
(roundtrip_helper.py). The last section replays the defects of issue 17 on every FMU the crate
builds (one per modelDescription/*.xml), and runs fmpy.validate_fmu on each."""

from __future__ import annotations

import ctypes as C
import math
import subprocess
import sys

import numpy as np
import pytest

import roundtrip_helper as rt
from conftest import DRIVE, MECH, ROOT, fmu_path
from fmi2_ctypes import VR, Instance, Library, Recorder, fmi2ModelExchange, make_callbacks

OK, WARNING, DISCARD, ERROR, FATAL = 0, 1, 2, 3, 4
H = 1e-3


@pytest.fixture(scope="module")
def mech_lib(fmus):
    return Library(fmu_path(MECH))


@pytest.fixture(scope="module")
def drive_lib(fmus):
    return Library(fmu_path(DRIVE))


@pytest.fixture(params=[MECH, DRIVE])
def lib(request, mech_lib, drive_lib):
    return mech_lib if request.param == MECH else drive_lib


@pytest.fixture
def make(request):
    """Factory of instances that are freed after the test."""
    made = []

    def _make(lib, **kw):
        i = Instance(lib, **kw)
        made.append(i)
        return i

    yield _make
    for i in made:
        i.free()


def initialized(make, lib, **kw):
    i = make(lib, **kw)
    assert i.ok, i.log.text()
    assert i.init(0.0, 10.0) == OK, i.log.text()
    return i


def errors(i):
    return [r for r in i.log.records if r.status >= ERROR]


# ---------------------------------------------------------------------------------------------
# fmi2Instantiate


def test_library_reports_fmi2(lib):
    assert lib.fmi2GetVersion() == b"2.0"
    assert lib.fmi2GetTypesPlatform() == b"default"


def test_wrong_guid_is_refused_with_message(make, lib):
    i = make(lib, guid=b"{00000000-0000-0000-0000-000000000000}")
    assert not i.ok
    assert any("GUID" in m for m in i.log.messages(ERROR)), i.log.text()


def test_guid_of_the_other_fmu_is_refused(make, mech_lib, drive_lib):
    i = make(mech_lib, guid=drive_lib.guid.encode())
    assert not i.ok
    assert any("GUID" in m for m in i.log.messages(ERROR))


def test_null_logger_is_refused(make, lib):
    i = make(lib, with_logger=False)
    assert not i.ok


def test_null_callbacks_and_null_guid_are_refused(lib):
    assert lib.fmi2Instantiate(b"x", 1, lib.guid.encode(), lib.resources, None, 0, 0) is None
    rec = Recorder()
    cb = make_callbacks(rec)
    assert lib.fmi2Instantiate(b"x", 1, None, lib.resources, C.byref(cb), 0, 0) is None
    assert any("GUID" in m for m in rec.messages(ERROR)), rec.text()
    assert lib.fmi2Instantiate(None, 1, lib.guid.encode(), lib.resources, C.byref(cb), 0, 0) is None
    assert any("instanceName" in m for m in rec.messages(ERROR)), rec.text()


def test_model_exchange_is_refused(make, lib):
    i = make(lib, fmu_type=fmi2ModelExchange)
    assert not i.ok
    assert any("fmuType" in m for m in i.log.messages(ERROR)), i.log.text()


def test_two_instances_are_independent(make, mech_lib):
    a = initialized(make, mech_lib)
    b = initialized(make, mech_lib)
    assert a.set_real({"cylinder.force": 4e5}) == OK
    for k in range(50):
        assert a.step(k * H, H) == OK
        assert b.step(k * H, H) == OK
    sa, (ang_a,) = a.get_real(["boom.angle"])
    sb, (ang_b,) = b.get_real(["boom.angle"])
    assert sa == sb == OK
    assert ang_a > 1e-4 and abs(ang_b) < 1e-4  # a is lifted by 400 kN, b stays on the rest


# ---------------------------------------------------------------------------------------------
# State machine


def test_do_step_before_initialization_is_illegal(make, lib):
    i = make(lib)
    assert i.ok
    assert i.step(0.0, H) == ERROR
    assert any("illegal call sequence" in m for m in i.log.messages(ERROR)), i.log.text()
    assert errors(i)[-1].category == "logStatusError"


def test_get_before_initialization_is_illegal(make, lib):
    i = make(lib)
    s, _ = i.get_real([1])
    assert s == ERROR
    assert any("illegal call sequence" in m for m in i.log.messages(ERROR))


def test_exit_without_enter_is_illegal(make, lib):
    i = make(lib)
    assert i.setup(0.0, 1.0) == OK
    assert i.exit() == ERROR
    assert any("illegal call sequence" in m for m in i.log.messages(ERROR))


def test_setup_after_initialization_is_illegal(make, lib):
    i = initialized(make, lib)
    assert i.setup(0.0, 1.0) == ERROR
    assert any("illegal call sequence" in m for m in i.log.messages(ERROR))


def test_terminate_then_step_is_illegal(make, lib):
    i = initialized(make, lib)
    assert i.step(0.0, H) == OK
    assert i.terminate() == OK
    assert i.step(H, H) == ERROR
    s, _ = i.get_real([1])
    assert s == OK  # get is allowed after terminate


# ---------------------------------------------------------------------------------------------
# Arguments


def test_get_real_null_vr_pointer(make, lib):
    i = initialized(make, lib)
    out = (C.c_double * 2)()
    assert lib.fmi2GetReal(i.c, None, 2, out) == ERROR
    assert any("null pointer" in m for m in i.log.messages(ERROR)), i.log.text()


def test_get_real_null_value_pointer(make, lib):
    i = initialized(make, lib)
    vrs = (VR * 2)(1, 2)
    assert lib.fmi2GetReal(i.c, vrs, 2, None) == ERROR
    assert any("null pointer" in m for m in i.log.messages(ERROR))


def test_zero_length_calls_with_null_arrays_are_fine(make, lib):
    i = initialized(make, lib)
    assert lib.fmi2GetReal(i.c, None, 0, None) == OK
    assert lib.fmi2SetReal(i.c, None, 0, None) == OK


def test_nan_input_is_refused_and_value_kept(make, mech_lib):
    i = initialized(make, mech_lib)
    assert i.set_real({"cylinder.force": 1.5e5}) == OK
    assert i.set_real({"cylinder.force": float("nan")}) == ERROR
    assert any("cylinder.force" in m for m in i.log.messages(ERROR)), i.log.text()
    s, (f,) = i.get_real(["cylinder.force"])
    assert s == OK and f == 1.5e5  # a rejected call changes nothing


@pytest.mark.parametrize("x", [float("inf"), float("-inf")])
def test_infinite_input_is_refused(make, mech_lib, x):
    i = initialized(make, mech_lib)
    assert i.set_real({"cylinder.force": x}) == ERROR
    assert any("cylinder.force" in m for m in i.log.messages(ERROR))


def test_nonpositive_mass_is_refused(make, mech_lib):
    i = make(mech_lib)
    assert i.setup(0.0, 1.0) == OK
    assert i.set_real({"boom.mass": 0.0}) == ERROR
    assert any("boom.mass" in m for m in i.log.messages(ERROR)), i.log.text()


def test_negative_bulk_modulus_is_refused(make, drive_lib):
    i = make(drive_lib)
    assert i.set_real({"oil.bulk_modulus": -7e8}) == ERROR
    assert any("oil.bulk_modulus" in m for m in i.log.messages(ERROR))


def test_fixed_parameter_cannot_change_after_initialization(make, mech_lib):
    i = initialized(make, mech_lib)
    assert i.set_real({"boom.mass": 9000.0}) == ERROR
    assert any("boom.mass" in m for m in i.log.messages(ERROR))


def test_output_cannot_be_set(make, mech_lib):
    i = initialized(make, mech_lib)
    assert i.set_real({"boom.angle": 0.5}) == ERROR
    assert any("boom.angle" in m for m in i.log.messages(ERROR))


@pytest.mark.parametrize("op", ["get", "set"])
def test_unknown_value_reference(make, lib, op):
    i = initialized(make, lib)
    if op == "get":
        s, _ = i.get_real([9999])
    else:
        s = i.set_real({9999: 1.0})
    assert s == ERROR
    assert any("9999" in m for m in i.log.messages(ERROR)), i.log.text()


def test_boolean_vr_through_get_real_is_refused(make, drive_lib):
    i = initialized(make, drive_lib)
    s, _ = i.get_real(["valve.closed"])
    assert s == ERROR
    assert any("valve.closed" in m for m in i.log.messages(ERROR)), i.log.text()
    j = initialized(make, drive_lib)
    s2, (closed,) = j.get_bool(["valve.closed"])
    assert s2 == OK and closed is False


def test_valve_command_is_saturated_with_warning(make, drive_lib):
    i = initialized(make, drive_lib)
    assert i.set_real({"valve.command": 1.5}) == WARNING
    assert any("valve.command" in r.message and r.category == "logStatusWarning" for r in i.log.records), i.log.text()
    s, (u,) = i.get_real(["valve.command"])
    assert s == OK and u == 1.0
    assert i.set_real({"valve.command": -3.0}) == WARNING
    assert i.get_real(["valve.command"])[1] == [-1.0]
    # a warning is not an error: stepping goes on
    assert i.step(0.0, H) == OK


def test_null_instance_never_crashes(lib):
    vrs = (VR * 1)(1)
    val = (C.c_double * 1)()
    ints = (C.c_int * 1)()
    st = C.c_void_p()
    size = C.c_size_t()
    calls = [
        lib.fmi2SetupExperiment(None, 0, 0.0, 0.0, 0, 0.0),
        lib.fmi2EnterInitializationMode(None),
        lib.fmi2ExitInitializationMode(None),
        lib.fmi2Terminate(None),
        lib.fmi2Reset(None),
        lib.fmi2DoStep(None, 0.0, H, 1),
        lib.fmi2CancelStep(None),
        lib.fmi2GetReal(None, vrs, 1, val),
        lib.fmi2SetReal(None, vrs, 1, val),
        lib.fmi2GetBoolean(None, vrs, 1, ints),
        lib.fmi2SetBoolean(None, vrs, 1, ints),
        lib.fmi2GetInteger(None, vrs, 1, ints),
        lib.fmi2SetDebugLogging(None, 1, 0, None),
        lib.fmi2GetFMUstate(None, C.byref(st)),
        lib.fmi2SetFMUstate(None, None),
        lib.fmi2FreeFMUstate(None, C.byref(st)),
        lib.fmi2SerializedFMUstateSize(None, None, C.byref(size)),
        lib.fmi2DeSerializeFMUstate(None, b"x", 1, C.byref(st)),
        lib.fmi2GetStatus(None, 0, ints),
        lib.fmi2GetRealStatus(None, 2, val),
        lib.fmi2GetBooleanStatus(None, 3, ints),
    ]
    assert calls == [ERROR] * len(calls)
    lib.fmi2FreeInstance(None)  # void; must simply return


def test_percent_in_instance_name_guid_and_categories(make, lib):
    """Messages are passed as the argument of "%s", never as the format: '%' in user text is safe."""
    evil = b"name%s%n%x%p"
    i = make(lib, name=evil, logging_on=True)
    assert i.ok
    n = (C.c_char_p * 1)(b"cat%s%n%s%n")
    assert lib.fmi2SetDebugLogging(i.c, 1, 1, n) == WARNING  # unknown category: ignored with a warning
    rec = [r for r in i.log.records if "cat%s%n%s%n" in r.message]
    assert rec, i.log.text()
    assert all(r.fmt == b"%s" for r in i.log.records)
    assert all(r.instance == evil for r in i.log.records)
    # reset, then a full run with logAll on: every call is logged through the same path
    assert i.reset() == OK
    assert lib.fmi2SetDebugLogging(i.c, 1, 0, None) == OK
    assert i.init(0.0, 1.0) == OK
    for k in range(5):
        assert i.step(k * H, H) == OK
    assert len(i.log.records) > 5 and all(r.fmt == b"%s" for r in i.log.records)
    j = make(lib, name=evil, guid=b"{%s%n%s%n}")
    assert not j.ok
    assert any("{%s%n%s%n}" in m for m in j.log.messages(ERROR)), j.log.text()


# ---------------------------------------------------------------------------------------------
# fmi2DoStep arguments


def test_do_step_wrong_communication_point(make, lib):
    i = initialized(make, lib)
    assert i.step(0.0, H) == OK
    assert i.step(0.5, H) == ERROR  # the FMU is at t = 0.001
    assert any("currentCommunicationPoint" in m for m in i.log.messages(ERROR)), i.log.text()


@pytest.mark.parametrize("h", [-1e-3, 0.0, float("nan"), float("inf")])
def test_do_step_bad_step_size(make, lib, h):
    i = initialized(make, lib)
    assert i.step(0.0, h) == ERROR
    assert any("communicationStepSize" in m for m in i.log.messages(ERROR)), i.log.text()


def test_do_step_past_stop_time(make, lib):
    i = make(lib)
    assert i.init(0.0, 0.002) == OK
    assert i.step(0.0, H) == OK
    assert i.step(H, H) == OK
    assert i.step(2 * H, H) == ERROR
    assert any("stopTime" in m for m in i.log.messages(ERROR))


def test_last_successful_time(make, lib):
    i = initialized(make, lib)
    for k in range(3):
        assert i.step(k * H, H) == OK
    t = C.c_double()
    assert lib.fmi2GetRealStatus(i.c, 2, C.byref(t)) == OK  # fmi2LastSuccessfulTime
    assert t.value == pytest.approx(3 * H, abs=1e-15)


# ---------------------------------------------------------------------------------------------
# Error state and reset

MECH_NAMES = ["cylinder.velocity", "cylinder.position", "boom.angle", "boom.angular_velocity", "jointA.force",
              "boom.stop_moment", "cylinder.lever_arm"]


def _mech_sequence(i, n=200):
    """A fixed init/step sequence with non-default parameters; returns outputs after each step."""
    assert i.setup(0.0, 10.0) == OK
    assert i.set_real({"boom.mass": 8000.0}) == OK
    assert i.enter() == OK
    assert i.set_real({"cylinder.force": 2.8e5}) == OK
    assert i.exit() == OK
    rows = []
    for k in range(n):
        assert i.set_real({"cylinder.force": 2.8e5 + 100.0 * k}) == OK
        assert i.step(k * H, H) == OK
        s, y = i.get_real(MECH_NAMES)
        assert s == OK
        rows.append(y)
    return np.array(rows)


def test_error_state_allows_only_get_reset_and_free(make, mech_lib):
    i = initialized(make, mech_lib)
    for k in range(10):
        assert i.step(k * H, H) == OK
    assert i.set_real({"cylinder.force": float("nan")}) == ERROR  # -> error state
    n_err = len(errors(i))
    assert i.step(10 * H, H) == ERROR
    assert i.set_real({"cylinder.force": 1.0}) == ERROR
    assert i.setup(0.0, 1.0) == ERROR
    assert i.enter() == ERROR
    assert i.exit() == ERROR
    assert i.terminate() == ERROR
    assert len(errors(i)) == n_err + 6
    assert all("illegal call sequence" in r.message for r in errors(i)[n_err:])
    s, (ang,) = i.get_real(["boom.angle"])  # diagnostics still work
    assert s == OK and math.isfinite(ang)
    assert i.reset() == OK
    assert i.init(0.0, 1.0) == OK
    assert i.step(0.0, H) == OK


def test_reset_after_error_equals_fresh_instance(make, mech_lib):
    a = make(mech_lib)
    first = _mech_sequence(a, 50)
    assert a.step(50 * H, -1.0) == ERROR  # error state
    assert a.reset() == OK
    again = _mech_sequence(a, 200)
    fresh = _mech_sequence(make(mech_lib), 200)
    assert np.array_equal(again, fresh)
    assert np.array_equal(again[:50], first)
    # reset restored the defaults: without setting boom.mass, the mass is 9500 again
    assert a.reset() == OK
    assert a.init(0.0, 1.0) == OK
    assert a.get_real(["boom.mass"])[1] == [9500.0]


def test_reset_drive_equals_fresh_instance(make, drive_lib):
    def seq(i):
        assert i.init(0.0, 10.0) == OK
        rows = []
        for k in range(300):
            assert i.set_real({"cylinder.velocity": 0.0, "boom.angle": 0.0}) == OK
            assert i.step(k * H, H) == OK
            rows.append(i.get_real(["cylinder.cap_pressure", "pump.pressure", "cylinder.force"])[1])
        return np.array(rows)

    a = make(drive_lib)
    seq(a)
    assert a.step(0.0, H) == ERROR  # wrong communication point -> error state
    assert a.reset() == OK
    assert np.array_equal(seq(a), seq(make(drive_lib)))


# ---------------------------------------------------------------------------------------------
# FMU state


def test_state_of_the_other_fmu_is_refused(make, mech_lib, drive_lib):
    m = initialized(make, mech_lib)
    d = initialized(make, drive_lib)
    s, st = m.get_state()
    assert s == OK
    s, data = m.serialize(st)
    assert s == OK and len(data) > 100
    s, _ = d.deserialize(data)
    assert s == ERROR
    msg = " ".join(d.log.messages(ERROR))
    assert "another FMU" in msg and "GUID" in msg and mech_lib.guid in msg, msg
    assert m.free_state(st) == OK


def test_truncated_or_corrupted_state_is_refused(make, drive_lib):
    d = initialized(make, drive_lib)
    for k in range(20):
        assert d.step(k * H, H) == OK
    s, st = d.get_state()
    s, data = d.serialize(st)
    assert s == OK
    for bad, what in ((data[:-1], "truncated"), (data[: len(data) // 2], "truncated"), (b"", "bad header")):
        e = initialized(make, drive_lib)
        s, _ = e.deserialize(bad)
        assert s == ERROR, len(bad)
        assert any(what in m for m in e.log.messages(ERROR)), e.log.text()
    flipped = bytearray(data)
    flipped[len(data) // 2] ^= 0x01
    e = initialized(make, drive_lib)
    assert e.deserialize(bytes(flipped))[0] == ERROR
    assert any("corrupted" in m for m in e.log.messages(ERROR))
    # the intact bytes are accepted by a new instance and give the same outputs
    f = initialized(make, drive_lib)
    s, st2 = f.deserialize(data)
    assert s == OK and f.set_state(st2) == OK
    names = ["cylinder.cap_pressure", "pump.pressure", "cylinder.force"]
    assert f.get_real(names)[1] == d.get_real(names)[1]


def test_serialize_into_too_small_buffer_is_refused(make, mech_lib):
    m = initialized(make, mech_lib)
    s, st = m.get_state()
    n = C.c_size_t()
    assert mech_lib.fmi2SerializedFMUstateSize(m.c, st, C.byref(n)) == OK
    buf = C.create_string_buffer(n.value)
    assert mech_lib.fmi2SerializeFMUstate(m.c, st, buf, n.value - 1) == ERROR
    assert any("smaller" in x for x in m.log.messages(ERROR))


def test_get_set_state_rewinds_in_the_same_instance(make, mech_lib):
    m = initialized(make, mech_lib)
    assert m.set_real({"cylinder.force": 3.3e5}) == OK
    for k in range(100):
        assert m.step(k * H, H) == OK
    s, st = m.get_state()
    a = [m.step((100 + k) * H, H) for k in range(100)]
    ya = m.get_real(MECH_NAMES)[1]
    assert m.set_state(st) == OK
    b = [m.step((100 + k) * H, H) for k in range(100)]
    assert a == b == [OK] * 100
    assert m.get_real(MECH_NAMES)[1] == ya
    assert m.free_state(st) == OK


def test_coupled_state_round_trip_is_bit_identical():
    """fmpy FMU2Slave: run the pair to 5 s, get + serialize both states, continue to 10 s; then
    new instances (instantiate, setup, enter/exit init) de-serialize + set the states and
    continue 5 -> 10 s: every output after every step identical (==)."""
    mb, db, at_save, ref = rt.reference(5.0, 10.0)
    at_save2, rows = rt.restored(mb, db, 5.0, 10.0)
    assert ref.shape == (5000, at_save.size)
    assert np.array_equal(at_save, at_save2)
    assert np.array_equal(ref, rows)
    assert np.all(np.isfinite(ref))
    # and the boom did move in that interval (the comparison is not of constants)
    assert np.ptp(ref[:, 0]) > 0


def test_state_round_trip_across_processes(tmp_path):
    """The same round trip with the states written by another Python process."""
    r = subprocess.run([sys.executable, rt.__file__, str(tmp_path), "5.0", "10.0"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    mb = (tmp_path / "mech.state").read_bytes()
    db = (tmp_path / "drive.state").read_bytes()
    ref = np.load(tmp_path / "reference.npz")
    at_save, rows = rt.restored(mb, db, 5.0, 10.0)
    assert np.array_equal(ref["at_save"], at_save)
    assert np.array_equal(ref["rows"], rows)
    # the bytes do not depend on the process either
    mb2, db2, _, _ = rt.reference(5.0, 5.0)
    assert (mb2, db2) == (mb, db)


# ---------------------------------------------------------------------------------------------
# Issue 17, on every FMU the crate builds (the packaged shared libraries, through ctypes)

ALL_FMUS = sorted(p.stem for p in (ROOT / "modelDescription").glob("*.xml"))


@pytest.fixture(scope="module")
def every_lib(fmus):
    return {name: Library(fmu_path(name)) for name in ALL_FMUS}


def test_one_model_description_per_fmu_of_models_all():
    """The glob finds every FMU: as many XML files as entries in `models::ALL` (src/models/mod.rs;
    nine seed and benchmark FMUs plus the CylinderLift example of docs/adding_a_model.md)."""
    import re
    mods = (ROOT / "src" / "models" / "mod.rs").read_text(encoding="utf-8")
    entries = re.findall(r"&(\w+)::INFO", mods.split("pub static ALL")[1])
    assert len(entries) >= 10, entries
    assert len(ALL_FMUS) == len(entries), (ALL_FMUS, entries)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmpy_validate_fmu_on_every_fmu(fmus, name):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(fmu_path(name))) == [], name


@pytest.mark.parametrize("name", ALL_FMUS)
def test_unknown_log_category_is_a_warning_on_every_fmu(make, every_lib, name):
    """Issue 17 item 1: fmi2SetDebugLogging(["logDynamicStateSelection"]) used to break the instance."""
    lib = every_lib[name]
    i = initialized(make, lib)
    cats = (C.c_char_p * 2)(b"logEvents", b"logDynamicStateSelection")
    assert lib.fmi2SetDebugLogging(i.c, 1, 2, cats) == WARNING
    assert any('unknown log category "logDynamicStateSelection" ignored' in m for m in i.log.messages(WARNING)), i.log.text()
    assert i.step(0.0, H) <= WARNING, i.log.text()


@pytest.mark.parametrize("name", ALL_FMUS)
def test_step_below_the_time_resolution_is_refused_on_every_fmu(make, every_lib, name):
    """Issue 17 item 6: t = 0.001, h = 1e-300, and start 1e17, h = 1e-3, used to answer fmi2OK."""
    lib = every_lib[name]
    i = initialized(make, lib)
    assert i.step(0.0, H) <= WARNING
    assert i.step(H, 1e-300) == ERROR
    assert any("below the time resolution" in m for m in i.log.messages(ERROR)), i.log.text()
    j = make(lib)
    assert j.init(1e17) <= WARNING
    assert j.step(1e17, H) == ERROR


@pytest.mark.parametrize("name", ALL_FMUS)
def test_integer_ranges_are_in_the_xml_and_refused_in_the_set(make, every_lib, name):
    """Issue 17 item 7: boom.elements 65, strategy 4, interface.mode 2 used to pass fmi2SetInteger."""
    lib = every_lib[name]
    ints = [v for v in lib.md.modelVariables if v.type == "Integer" and v.causality == "parameter"]
    for v in ints:
        assert v.min is not None and v.max is not None, (name, v.name)
        i = make(lib)
        assert i.setup() == OK
        for x in (int(v.min) - 1, int(v.max) + 1):
            s = lib.fmi2SetInteger(i.c, (VR * 1)(v.valueReference), 1, (C.c_int * 1)(x))
            assert s == ERROR, (name, v.name, x)
            assert i.reset() == OK
    named = {"SlewingCraneMechanics": ("boom.elements", 1, 64), "PileLuffingDrive": ("strategy", 0, 3),
             "AugerLuffingMechanics": ("interface.mode", 0, 1)}
    if name in named:
        var, lo, hi = named[name]
        v = lib.var[var]
        assert (int(v.min), int(v.max)) == (lo, hi)


def _edit_and_rechecksum(data: bytes, field: str, value, vr: int = 0) -> bytes:
    import struct
    from fuzz_fmpy_worker import fnv128
    b = bytearray(data)
    mode = 12 + struct.unpack_from("<I", b, 8)[0]
    time = mode + 2
    reals = time + 37
    if field == "mode":
        b[mode] = value
    elif field == "time":
        struct.pack_into("<d", b, time, value)
    else:
        struct.pack_into("<d", b, reals + 8 * vr, value)
    body = bytes(b[:-16])
    return body + fnv128(body)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_edited_and_rechecksummed_states_are_refused_on_every_fmu(make, every_lib, name):
    """Issue 17 item 2: a mass of -1e4 kg, a bulk modulus of -1, a time of -1e300 or NaN, or the
    Fatal mode, written into a serialized state with its checksum recomputed, used to be restored."""
    lib = every_lib[name]
    i = initialized(make, lib)
    for k in range(5):
        assert i.step(k * H, H) <= WARNING
    s, st = i.get_state()
    s, data = i.serialize(st)
    assert s == OK
    edits = [("mode", 6, 0), ("time", -1e300, 0), ("time", math.nan, 0)]
    for v in lib.md.modelVariables:
        if v.type == "Real" and v.causality == "parameter" and v.min is not None and float(v.min) > 0:
            edits.append(("real", -1e4, v.valueReference))
    for field, x, vr in edits:
        j = make(lib)
        assert j.init() <= WARNING
        j.log.clear()
        s, _ = j.deserialize(_edit_and_rechecksum(data, field, x, vr))
        assert s == ERROR, (name, field, x, vr)
        assert any("restored state" in m for m in j.log.messages(ERROR)), j.log.text()
    # the unedited state still restores
    j = make(lib)
    assert j.init() <= WARNING
    s, st2 = j.deserialize(data)
    assert s == OK and j.set_state(st2) == OK
