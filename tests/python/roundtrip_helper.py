"""FMU-state round trip of the coupled seed-003 pair through fmpy's FMU2Slave.

Used in-process by test_protocol.py and as a separate process:

    python3 roundtrip_helper.py OUTDIR [T_SAVE] [T_END]

runs the pair from 0 to T_SAVE, serializes both FMU states to OUTDIR/{mech,drive}.state,
continues to T_END and writes the outputs after every step to OUTDIR/reference.npz.
"""

from __future__ import annotations

import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "python"))

import cranemaster  # noqa: E402

STEP = 1e-3
MECH = os.path.join(ROOT, "dist", "AugerLuffingMechanics.fmu")
DRIVE = os.path.join(ROOT, "dist", "AugerLuffingDrive.fmu")
STOP = 20.0  # stopTime of setupExperiment (the run never passes it)


class Pair:
    def __init__(self):
        self.mech = cranemaster.Slave(MECH)
        self.drive = cranemaster.Slave(DRIVE)
        con = cranemaster.connections(self.mech, self.drive)
        self.m2d = [n for (s, d, n) in con if s is self.mech]
        self.d2m = [n for (s, d, n) in con if s is self.drive]
        self.rec_m = self.mech.outputs
        self.rec_d = [n for n in self.drive.outputs if self.drive.vars[n].type == "Real"]
        for s in (self.mech, self.drive):
            s.fmu.setupExperiment(startTime=0.0, stopTime=STOP)

    def initialize(self):
        """Same initial exchange as cranemaster.cosimulate."""
        m, d = self.mech, self.drive
        m.fmu.enterInitializationMode()
        d.fmu.enterInitializationMode()
        for _ in range(3):
            m.set_by_name(d.get(self.d2m))
            d.set_by_name(m.get(self.m2d))
        m.fmu.exitInitializationMode()
        d.fmu.exitInitializationMode()
        m.set_by_name(d.get(self.d2m))
        d.set_by_name(m.get(self.m2d))

    def initialize_empty(self):
        """A new instance only brought to stepping mode (its state is then replaced)."""
        for s in (self.mech, self.drive):
            s.fmu.enterInitializationMode()
            s.fmu.exitInitializationMode()

    def outputs(self) -> np.ndarray:
        m = self.mech.fmu.getReal([self.mech.vr[n] for n in self.rec_m])
        d = self.drive.fmu.getReal([self.drive.vr[n] for n in self.rec_d])
        return np.array(list(m) + list(d), dtype=float)

    def run(self, k0: int, k1: int, record: bool = False) -> np.ndarray | None:
        """Gauss-Seidel steps k0..k1-1 (t = k*STEP, the same float expression in every run)."""
        rows = []
        m, d = self.mech, self.drive
        for k in range(k0, k1):
            t = k * STEP
            m.set_by_name(d.get(self.d2m))
            m.fmu.doStep(t, STEP)
            d.set_by_name(m.get(self.m2d))
            d.fmu.doStep(t, STEP)
            if record:
                rows.append(self.outputs())
        return np.array(rows) if record else None

    def save(self) -> tuple[bytes, bytes]:
        out = []
        for s in (self.mech, self.drive):
            st = s.fmu.getFMUstate()
            out.append(s.fmu.serializeFMUstate(st))
            s.fmu.freeFMUstate(st)
        return out[0], out[1]

    def restore(self, mech_bytes: bytes, drive_bytes: bytes):
        for s, b in ((self.mech, mech_bytes), (self.drive, drive_bytes)):
            st = s.fmu.deSerializeFMUstate(b)
            s.fmu.setFMUstate(st)
            s.fmu.freeFMUstate(st)

    def free(self):
        self.mech.free()
        self.drive.free()


def reference(t_save: float, t_end: float):
    """Run 0 -> t_save, save both states, continue to t_end recording every step."""
    k_save, k_end = int(round(t_save / STEP)), int(round(t_end / STEP))
    p = Pair()
    try:
        p.initialize()
        p.run(0, k_save)
        mb, db = p.save()
        at_save = p.outputs()
        rows = p.run(k_save, k_end, record=True)
    finally:
        p.free()
    return mb, db, at_save, rows


def restored(mb: bytes, db: bytes, t_save: float, t_end: float):
    """New instances (instantiate, setup, enter/exit init), restore the states, continue."""
    k_save, k_end = int(round(t_save / STEP)), int(round(t_end / STEP))
    p = Pair()
    try:
        p.initialize_empty()
        p.restore(mb, db)
        at_save = p.outputs()
        rows = p.run(k_save, k_end, record=True)
    finally:
        p.free()
    return at_save, rows


def main(argv):
    out = argv[1]
    t_save = float(argv[2]) if len(argv) > 2 else 5.0
    t_end = float(argv[3]) if len(argv) > 3 else 10.0
    mb, db, at_save, rows = reference(t_save, t_end)
    with open(os.path.join(out, "mech.state"), "wb") as f:
        f.write(mb)
    with open(os.path.join(out, "drive.state"), "wb") as f:
        f.write(db)
    np.savez(os.path.join(out, "reference.npz"), at_save=at_save, rows=rows)
    print(f"saved states at t = {t_save} s ({len(mb)} + {len(db)} bytes); reference {rows.shape}")


if __name__ == "__main__":
    main(sys.argv)
