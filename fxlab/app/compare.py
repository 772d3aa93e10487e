"""A/B shown together: the look of the other slot rendered beside the one being edited.

The A/B buttons flip between two looks; a wipe or a side-by-side view shows both at once. The
session renders the other slot's values first and keeps a copy of that output here, then renders
the current look as usual, so probes and resource views still show the look being edited. Both
use the same camera, time and switched-off passes; only the values differ.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from fxlab.app.params_model import ParamModel
from fxlab.gl.textures import GpuTexture, create_texture
from fxlab.params.spec import Value

MODES = ("off", "wipe", "side by side")


@dataclass
class Compare:
    mode: str = "off"  # MODES
    wipe: float = 0.5  # the wipe's split, 0..1 across the image: slot A left of it, slot B right
    texture: GpuTexture | None = field(default=None, repr=False)  # the other slot's output, as rendered

    def other_slot(self, model: ParamModel) -> str:
        return "B" if model.active_slot == "A" else "A"

    def other_values(self, model: ParamModel) -> dict[str, Value] | None:
        """The other slot's values while a compare view is on and the slot holds a look, else None."""
        if self.mode == "off":
            return None
        values = model.slots.get(self.other_slot(model))
        if values is None:
            return None
        return {**model.values, **values}  # a parameter new since the slot was filled keeps its value

    def key(self, model: ParamModel) -> tuple[Any, ...]:
        """What the other picture depends on beyond the session's own render key."""
        other = self.other_values(model)
        return (self.mode, model.active_slot, None if other is None else repr(sorted(other.items())))

    def keep(self, ctx: Any, image: np.ndarray) -> None:
        """Copy the other slot's output (GL order) into a texture of the same format."""
        data = image[0] if image.ndim == 4 else image
        h, w = data.shape[:2]
        fmt = "rgba8" if data.dtype == np.uint8 else "rgba32f"
        if self.texture is None or self.texture.size != (w, h) or self.texture.fmt.name != fmt:
            self.release()
            self.texture = create_texture(ctx, "2d", fmt, (w, h), filter="nearest", label="compare")
        if data.shape[-1] < 4:
            alpha = np.full(data.shape[:2] + (1,), 255 if data.dtype == np.uint8 else 1.0, data.dtype)
            data = np.concatenate([data[..., :3] if data.shape[-1] >= 3 else np.repeat(data[..., :1], 3, -1), alpha],
                                  axis=-1)
        self.texture.write(data.astype(np.float32) if fmt == "rgba32f" else data)

    def showing(self, model: ParamModel) -> bool:
        return self.mode != "off" and self.texture is not None and self.other_values(model) is not None

    def release(self) -> None:
        if self.texture is not None:
            self.texture.handle.release()
            self.texture = None
