"""A self-contained HTML page of a recorded meshcat scene: meshcat's bundled viewer script
inlined, then every recorded command replayed into it, so the page opens offline from disk
(meshcat 0.3.2's ``static_html()`` needs a running server). With an animation, the page
exposes ``window.fingerflowSeek(t)``, which plays, pauses and seeks the animator (its
``seek`` acts only after ``play(); pause()``); clip time is trial time [s]."""

from __future__ import annotations

import base64
import json
from pathlib import Path

import meshcat

VIEWER_JS = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"

_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{ margin: 0; }} #meshcat-pane {{ width: 100vw; height: 100vh; overflow: hidden; }}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{viewer}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
window.viewer = viewer;
(function () {{
  const commands = {commands};
  for (const c of commands) {{
    const raw = atob(c);
    const bytes = new Uint8Array(raw.length);
    for (let i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
    viewer.handle_command_bytearray(bytes);
  }}
}})();
window.fingerflowSeek = function (t) {{
  const a = viewer.animator;
  a.play(); a.pause(); a.seek(t);
  viewer.set_dirty();
}};
window.fingerflowReady = true;
</script>
</body>
</html>
"""


def page(commands: list[bytes], title: str = "fingerflow") -> str:
    """The page's text."""
    encoded = json.dumps([base64.b64encode(c).decode("ascii") for c in commands])
    return _PAGE.format(title=title, viewer=VIEWER_JS.read_text(), commands=encoded)


def write(path: Path, commands: list[bytes], title: str = "fingerflow") -> Path:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(page(commands, title))
    except OSError as error:
        raise ValueError(f"--html {path}: cannot write the page there ({error.strerror or error})") from error
    return path
