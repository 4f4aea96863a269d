"""Every shell and Python code block of README.md and docs/*.md runs as written.

Each fenced block tagged ``sh``/``bash``/``shell`` or ``python``/``py`` is written to a file and
run verbatim, in a fresh process, from the repository root, after the README's two commands
(``./run-demo.sh``, ``./run-tests.sh``) have built ``dist/``: the FMUs (the session fixture
``fmus`` of conftest.py rebuilds them when stale) and the SSP packages (built here if missing).
A block fails the test on a non-zero exit status (shell blocks run under ``bash -e -o pipefail``).

The environment is the user's with two additions: ``PYTHONPATH`` starts with this checkout's
``python/`` (what ``pip install -e python/`` of scripts/setup.sh gives, but for the checkout
under test rather than the one installed), and ``MPLBACKEND=Agg``.

A block that is only an illustration is preceded by the line
``<!-- docs-test: skip (reason) -->``; such blocks are counted and kept few (MAX_SKIPPED).
Fences must carry a language tag (``text`` for output and listings), so that no command hides
in an untagged block.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / "README.md"] + sorted((ROOT / "docs").glob("*.md"))
SHELL = {"sh", "bash", "shell"}
PYTHON = {"python", "py"}
SKIP = re.compile(r"<!--\s*docs-test:\s*skip\s*\((.+?)\)\s*-->")
MAX_SKIPPED = 3
TIMEOUT = 900  # s, per block (the longest documented example runs well under a minute)

FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>```+|~~~+)(?P<info>[^\n`]*)$")


def extract(path: Path):
    """[(line number, language, code, skip reason or None)] of the fenced blocks of a Markdown
    file (CommonMark fences: ``` or ~~~, the closing fence at least as long as the opening)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    out, i = [], 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence, lang = m.group("fence"), m.group("info").strip().split(" ")[0].lower()
        start, body = i + 1, []
        i += 1
        while i < len(lines) and not (lines[i].strip().startswith(fence[0] * len(fence))
                                      and set(lines[i].strip()) == {fence[0]}):
            body.append(lines[i][len(m.group("indent")):] if lines[i].startswith(m.group("indent")) else lines[i])
            i += 1
        i += 1
        prev = next((lines[j] for j in range(start - 2, -1, -1) if lines[j].strip()), "")
        skip = SKIP.search(prev)
        out.append((start, lang, "\n".join(body) + "\n", skip.group(1) if skip else None))
    return out


ALL = [(p, *b) for p in DOCS for b in extract(p)]
RUN = [b for b in ALL if b[2] in SHELL | PYTHON and b[4] is None]


def _id(b):
    return f"{b[0].relative_to(ROOT)}:{b[1]}"


def test_every_fence_has_a_language_tag():
    untagged = [_id(b) for b in ALL if not b[2]]
    assert not untagged, f"tag these fences (```sh, ```python, or ```text for listings): {untagged}"


def test_illustration_blocks_are_few_and_say_why():
    skipped = [(_id(b), b[4]) for b in ALL if b[4] is not None]
    assert len(skipped) <= MAX_SKIPPED, f"too many blocks marked as illustrations: {skipped}"
    assert all(reason.strip() for _, reason in skipped)


def test_there_are_blocks_to_run():
    # the README's snippet and the tools examples at least: an extractor that finds nothing
    # would make the test below vacuous
    assert sum(1 for b in RUN if b[0].name == "README.md") >= 1
    assert sum(1 for b in RUN if b[0].name == "tools.md") >= 3


@pytest.fixture(scope="module")
def built(fmus):
    """dist/ as the README's two commands leave it: FMUs (conftest) and SSP packages."""
    if not list((ROOT / "dist").glob("*.ssp")):
        r = subprocess.run(["cargo", "run", "--release", "--bin", "ssp"], cwd=ROOT, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr[-3000:]
    return ROOT / "dist"


@pytest.mark.parametrize("block", RUN, ids=[_id(b) for b in RUN])
def test_block_runs_as_written(block, built, tmp_path):
    path, line, lang, code, _ = block
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "python")] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env["MPLBACKEND"] = "Agg"
    if lang in PYTHON:
        f = tmp_path / "block.py"
        cmd = [sys.executable, str(f)]
    else:
        f = tmp_path / "block.sh"
        cmd = ["bash", "-e", "-o", "pipefail", str(f)]
    f.write_text(code)
    r = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    print(f"--- {_id(block)} ({lang}) exit {r.returncode}\n{r.stdout[-2000:]}")
    assert r.returncode == 0, (f"{_id(block)} failed (exit {r.returncode}):\n{code}\n--- stdout\n{r.stdout[-3000:]}"
                               f"\n--- stderr\n{r.stderr[-3000:]}")
