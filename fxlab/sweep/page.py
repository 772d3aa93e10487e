"""The sweep's HTML page: every image with its values; clicking one copies its values as a preset.

The page is static (no server, no scripts from elsewhere): each figure carries the preset
YAML in a `data-preset` attribute, which a click puts on the clipboard (or, where the browser
refuses, into the text box under the grid) to paste into a preset file or the workbench.
"""

from __future__ import annotations

import html
from collections.abc import Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Entry:
    image: str  # path relative to the page
    values: dict[str, str]  # varied name -> value as shown
    preset: str  # preset YAML text
    error: str = ""


def sweep_page(title: str, entries: Sequence[Entry], columns: int, summary: str = "") -> str:
    esc = html.escape
    figures = []
    for n, e in enumerate(entries):
        rows = "".join(f"<tr><th>{esc(k)}</th><td>{esc(v)}</td></tr>" for k, v in e.values.items())
        picture = (f'<img src="{esc(e.image)}" alt="cell {n}">' if not e.error
                   else f'<pre class="error">{esc(e.error)}</pre>')
        figures.append(f'<figure data-cell="{n}" data-preset="{esc(e.preset)}" title="click: copy as a preset">'
                       f"{picture}<table>{rows}</table></figure>")
    return _PAGE.format(title=esc(title), summary=esc(summary), columns=max(1, columns),
                        figures="\n".join(figures))


_PAGE = """<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>
body {{ font: 13px system-ui, sans-serif; background: #1c1c1e; color: #eee; margin: 16px; }}
.grid {{ display: grid; grid-template-columns: repeat({columns}, max-content); gap: 8px; }}
figure {{ margin: 0; padding: 6px; background: #2a2a2e; cursor: copy; border: 2px solid transparent; }}
figure.copied {{ border-color: #6c6; }}
img {{ display: block; image-rendering: pixelated; min-width: 96px; }}
table {{ border-collapse: collapse; margin-top: 4px; }} th {{ text-align: left; padding-right: 6px; color: #aaa; }}
.error {{ color: #f88; white-space: pre-wrap; max-width: 24em; }}
textarea {{ width: 100%; height: 14em; margin-top: 12px; background: #111; color: #eee; }}
</style></head><body>
<h1>{title}</h1><p>{summary}</p>
<p>Click an image to copy its values as a preset (YAML): press Ctrl+V in the workbench to see it there
as unsaved edits, or paste it into a preset file and open it with <code>fxlab open EFFECT --preset FILE</code>.</p>
<div class="grid">
{figures}
</div>
<textarea id="preset" readonly placeholder="the preset of the image clicked last"></textarea>
<script>
for (const fig of document.querySelectorAll("figure[data-preset]")) {{
  fig.addEventListener("click", () => {{
    const text = fig.dataset.preset, box = document.getElementById("preset");
    box.value = text;
    const mark = () => {{ fig.classList.add("copied"); setTimeout(() => fig.classList.remove("copied"), 800); }};
    if (navigator.clipboard) {{ navigator.clipboard.writeText(text).then(mark, () => box.select()); }}
    else {{ box.select(); }}
  }});
}}
</script>
</body></html>
"""
