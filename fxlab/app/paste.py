"""Values pasted from the clipboard (a sweep page's cell, a preset's YAML or JSON) as an unsaved look.

The sweep page copies a cell as preset YAML; in the workbench, Ctrl+V or "Paste values" applies
it the way loading that preset would show it (parameters it does not name go to their
defaults, its camera if it has one), but as unsaved edits of whatever is open: one undo step
drops them, Save as keeps them under a new name. A bare mapping of parameter names to values
(`{"keyIntensity": 2}`) is taken as the values of such a preset.
"""

from __future__ import annotations

import json
from typing import TYPE_CHECKING

from fxlab import yamlio
from fxlab.presets.model import PresetError, parse_preset

if TYPE_CHECKING:
    from fxlab.app.session import Session

SOURCE = "clipboard"
HEADER_KEYS = ("effect", "version", "values", "uses", "camera", "snapshot", "description")


def _as_preset_text(text: str, effect: str) -> str:
    """The text as a preset: a mapping without any preset key becomes that preset's values."""
    try:
        doc = yamlio.loads(text, SOURCE)
    except yamlio.YamlError:
        return text  # parse_preset reports it with its line
    if isinstance(doc, dict) and doc and not any(k in doc for k in HEADER_KEYS):
        return json.dumps({"effect": effect, "version": 1, "values": doc})  # JSON is YAML too
    return text


def paste_values(session: Session, text: str | None) -> bool:
    """Apply preset text from the clipboard as one undo step; every problem is a log line."""
    log, model = session.log, session.model
    if text is None or not text.strip():
        log.add("error", "paste values: the clipboard holds no text (click a cell of a sweep page, "
                         "or copy a preset's YAML)")  # fmt: skip
        return False
    name = session.effect.name
    try:
        preset, issues = parse_preset(_as_preset_text(text, name), SOURCE, model.params, name, strict=False)
    except PresetError as exc:
        for issue in exc.issues:
            log.add("error", f"paste values: {issue}")
        return False
    for issue in issues:
        log.add("warning", f"paste values: {issue}")
    full = {p.name: p.default for p in model.params}
    full.update({k: v for k, v in preset.values.items() if k in full})
    what = preset.description or "values from the clipboard"
    changed = model.apply(full, f"paste values ({what})")
    if preset.camera:
        session.camera = session.camera.with_view(preset.camera)
    if not changed and not preset.camera:
        log.add("info", f"paste values: nothing changed ({what})")
        return True
    log.add("info", f"pasted {what} as unsaved edits; Undo (Ctrl+Z) drops them, Save as keeps them")
    return True
