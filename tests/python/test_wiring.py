"""The wiring rule and the port tables of docs/tools.md are what the masters do.

docs/tools.md, "Ports per seed": each input is connected to the output of the same name of the
other FMU, except the TLM wave ports tlm.*, which only a TLM master connects. The rows whose
"from → to" column is exactly "drive → mechanics" or "mechanics → drive" (optionally followed by
"(and ...)") are the connections; this test reads them from the page and compares them with the
name-matched connections cranefmu.master makes from the FMUs' XML, and with the rule applied by
hand to the XML (so neither the page nor the master can drift alone)."""

from __future__ import annotations

import re

import pytest
from fmpy import read_model_description

import cranemaster
from conftest import ROOT, fmu_path

PAIRS = {"003": ("AugerLuffingMechanics", "AugerLuffingDrive"), "000": ("CraneLuffingMechanics", "CraneLuffingDrive"),
         "002": ("SlewingCraneMechanics", "SlewingCraneDrive"), "001": ("PileLuffingMechanics", "PileLuffingDrive")}
DIRECTION = re.compile(r"^(drive|mechanics) → (drive|mechanics)(\s*\(and [^)]*\))?$")


def documented() -> dict[str, set]:
    """{seed: {(source, variable)}} from the per-seed tables of docs/tools.md."""
    text = (ROOT / "docs" / "tools.md").read_text(encoding="utf-8")
    sec = text[text.index("## Ports per seed"):]
    sec = sec[:sec.index("\n## ", 1)]
    out, seed = {}, None
    for line in sec.splitlines():
        m = re.match(r"\*\*Seed (\d{3})\*\*", line)
        if m:
            seed = m.group(1)
            out[seed] = set()
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if seed is None or len(cells) < 2 or not cells[0].startswith("`"):
            continue
        d = DIRECTION.match(cells[1])
        if d:
            for name in re.findall(r"`([^`]+)`", cells[0]):
                out[seed].add((d.group(1), name))
    return out


def by_hand(mech: str, drive: str) -> set:
    """The rule applied to the XML: inputs fed by a same-named output of the other FMU, no tlm.*."""
    md = {"mechanics": read_model_description(str(fmu_path(mech))), "drive": read_model_description(str(fmu_path(drive)))}
    io = {k: ({v.name for v in m.modelVariables if v.causality == "input"},
              {v.name for v in m.modelVariables if v.causality == "output"}) for k, m in md.items()}
    out = set()
    for src, dst in (("mechanics", "drive"), ("drive", "mechanics")):
        out |= {(src, n) for n in io[dst][0] & io[src][1] if not n.startswith("tlm.")}
    return out


def test_every_seed_has_a_port_table():
    assert set(documented()) == set(PAIRS)


@pytest.mark.parametrize("seed", sorted(PAIRS))
def test_port_table_is_the_name_matched_wiring(seed):
    mech, drive = PAIRS[seed]
    doc = documented()[seed]
    assert doc == by_hand(mech, drive), f"seed {seed}: docs/tools.md table vs the XML"
    with cranemaster.Slave(str(fmu_path(mech)), "mechanics") as m, cranemaster.Slave(str(fmu_path(drive)), "drive") as d:
        made = {("mechanics" if s is m else "drive", n) for s, _d, n in cranemaster.connections(m, d)}
        system = {(s, n) for s, _d, n in cranemaster.system_connections({"mechanics": m, "drive": d})}
    assert made == doc
    assert system == doc


def test_tlm_ports_exist_but_are_never_name_matched():
    """Seed 003 has the TLM wave ports as same-named output/input pairs (a plain rule would make
    6 connections); the documented and the made wiring have 4."""
    mech, drive = PAIRS["003"]
    with cranemaster.Slave(str(fmu_path(mech))) as m, cranemaster.Slave(str(fmu_path(drive))) as d:
        plain = [n for x, y in ((m, d), (d, m)) for n in x.outputs if n in y.inputs]
        made = cranemaster.connections(m, d)
    assert len(plain) == 6 and sum(n.startswith("tlm.") for n in plain) == 2
    assert len(made) == 4 and not any(n.startswith("tlm.") for _s, _d, n in made)
