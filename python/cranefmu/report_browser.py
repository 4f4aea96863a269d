"""Headless-Chromium checks of a static report page (used by the tests and ``cranefmu.report --screenshot``).

``check_page(html)`` copies the page into a temporary directory beside its image folder (symlinks), injects
a small probe script at the very start of ``<head>`` of that copy (the published page carries no script)
and loads it with Debian's ``chromium --headless --dump-dom``. The probe

* records every ``error`` event in the capture phase: uncaught script errors and resources
  (``<img>``, ``<link>``) that fail to load;
* wraps ``console.error`` and ``console.warn``;
* on ``load`` writes, as JSON into ``<pre id="__report_probe">``, its errors and, for every ``<img>``,
  its ``src``, ``complete`` and ``naturalWidth``.

Independently, Chromium runs with ``--enable-logging=stderr --v=0``, which prints every console message
as ``INFO:CONSOLE``; those lines are returned as ``console``. A page is clean when the probe was written,
``errors`` and ``console`` are empty and every image has ``naturalWidth > 0``.
"""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

PROBE_ID = "__report_probe"

PROBE = """<script>(function(){var E=[];window.__reportErrors=E;
window.addEventListener('error',function(e){var t=e.target;
if(t&&t!==window&&t.tagName){E.push('resource '+t.tagName+' '+(t.currentSrc||t.src||t.href||''));}
else{E.push('script '+e.message+' at '+e.filename+':'+e.lineno);}},true);
window.addEventListener('unhandledrejection',function(e){E.push('promise '+e.reason);});
['error','warn'].forEach(function(k){var f=console[k];console[k]=function(){
E.push('console.'+k+' '+Array.prototype.join.call(arguments,' '));return f.apply(console,arguments);};});
window.addEventListener('load',function(){var im=Array.prototype.map.call(document.images,function(i){
return {src:i.getAttribute('src'),complete:i.complete,naturalWidth:i.naturalWidth,naturalHeight:i.naturalHeight};});
var p=document.createElement('pre');p.id='%s';p.style.display='none';
p.textContent=JSON.stringify({errors:E,images:im});document.body.appendChild(p);});})();</script>""" % PROBE_ID

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-extensions", "--disable-default-apps", "--mute-audio",
]


def chromium_binary() -> str | None:
    for name in ("chromium", "chromium-browser"):
        p = shutil.which(name)
        if p:
            return p
    return None


def _run_chromium(args: list[str], user_dir: Path, timeout: float = 120.0) -> subprocess.CompletedProcess:
    exe = chromium_binary()
    if exe is None:
        raise FileNotFoundError("chromium not found (Debian package 'chromium')")
    cmd = [exe, *CHROMIUM_FLAGS, f"--user-data-dir={user_dir}", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def inject_probe(html: str) -> str:
    m = re.search(r"<head[^>]*>", html, re.I)
    if not m:
        raise ValueError("page has no <head>")
    return html[:m.end()] + PROBE + html[m.end():]


def check_page(html_path: str | Path) -> dict:
    """Load ``html_path`` in headless Chromium; return {"probe": bool, "errors": [...], "console": [...],
    "images": [{src, complete, naturalWidth, naturalHeight}], "ok": bool}."""
    html_path = Path(html_path).resolve()
    with tempfile.TemporaryDirectory(prefix="report_check_") as tmp:
        tmp = Path(tmp)
        # the copy sits in its own folder; every sibling of the page is linked so relative srcs resolve
        site = tmp / "site"
        site.mkdir()
        for entry in html_path.parent.iterdir():
            if entry.name != html_path.name:
                (site / entry.name).symlink_to(entry)
        page = site / html_path.name
        page.write_text(inject_probe(html_path.read_text(encoding="utf-8")), encoding="utf-8")
        r = _run_chromium(["--enable-logging=stderr", "--v=0", "--virtual-time-budget=10000",
                           "--dump-dom", page.as_uri()], tmp / "profile")
    m = re.search(r'<pre id="%s"[^>]*>(.*?)</pre>' % PROBE_ID, r.stdout, re.S)
    console = [ln for ln in r.stderr.splitlines() if ":CONSOLE" in ln]
    if not m:
        return {"probe": False, "errors": [f"probe not written (chromium rc={r.returncode})"],
                "console": console, "images": [], "ok": False, "stderr": r.stderr[-2000:]}
    import html as _html
    data = json.loads(_html.unescape(m.group(1)))
    imgs = data["images"]
    ok = (not data["errors"] and not console and all(i["complete"] and i["naturalWidth"] > 0 for i in imgs))
    return {"probe": True, "errors": data["errors"], "console": console, "images": imgs, "ok": ok}


def screenshot(html_path: str | Path, png_path: str | Path, width: int = 1280, height: int = 2400) -> Path:
    """Full-width screenshot of the page's first ``height`` pixels (chromium --screenshot)."""
    html_path = Path(html_path).resolve()
    png_path = Path(png_path).resolve()
    png_path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="report_shot_") as tmp:
        r = _run_chromium(["--hide-scrollbars", f"--window-size={width},{height}", "--virtual-time-budget=10000",
                           f"--screenshot={png_path}", html_path.as_uri()], Path(tmp) / "profile")
    if not png_path.exists():
        raise RuntimeError(f"chromium wrote no screenshot (rc={r.returncode}): {r.stderr[-1000:]}")
    return png_path
