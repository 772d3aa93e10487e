"""GPU resources of a compiled plan: pooled targets, ping-pong pairs, inputs from files and generators.

`ResourceSet` owns every texture and framebuffer of one plan at one output size. Transient
targets that the compiler put in one pool slot share a texture; the set remembers which
resource last wrote each shared texture, so reading a resource whose texture has since been
reused by another is refused instead of returning the other's pixels.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio, limits
from fxlab.gl.context import GL_EXCEPTIONS
from fxlab.gl.formats import get_format
from fxlab.gl.targets import RenderTarget, clear_attachments, copy_target, create_target
from fxlab.gl.textures import GpuTexture, create_texture
from fxlab.graph.plan import Plan
from fxlab.graph.spec import MAX_SIDE, MeshSpec, ResourceSpec
from fxlab.runtime.generated import generated_mesh, generated_texture
from fxlab.scene.hdri import equirect_generator
from fxlab.scene.loaders import load_mesh
from fxlab.scene.mesh import MeshData
from fxlab.scene.primitives import generate
from fxlab.scene.textures import TEXTURE_GENERATORS, generate_texture
from fxlab.scene.transforms import model_matrix

MAX_TARGET_SIDE = MAX_SIDE
_FAILURES: tuple[type[Exception], ...] = (ValueError, *GL_EXCEPTIONS)
_FILE_FAILURES: tuple[type[Exception], ...] = (OSError, *_FAILURES)


class ResourceError(Exception):
    """Resources that cannot be created (bad file, impossible size); each message names the resource."""

    def __init__(self, messages: list[str] | str) -> None:
        self.messages = [messages] if isinstance(messages, str) else list(messages)
        super().__init__("\n".join(self.messages))


def texture_size(res: ResourceSpec, output: tuple[int, int]) -> tuple[int, ...]:
    """Pixel size of a render target: (w, h), or (w, h, layers/depth) for 2d_array and 3d."""
    w, h, d = res.dims(output)
    size: tuple[int, ...] = (w, h, d) if res.kind in ("3d", "2d_array") else (w, h)
    if res.is_cube and w != h:
        raise ResourceError(f"resource '{res.name}': cube faces must be square, got {w}x{h}")
    if any(s < 1 or s > MAX_TARGET_SIDE for s in size):
        raise ResourceError(f"resource '{res.name}': size {'x'.join(map(str, size))} is outside "
                            f"1..{MAX_TARGET_SIDE}")  # fmt: skip
    return size


def allocate(ctx: Any, res: ResourceSpec, size: tuple[int, ...]) -> GpuTexture:
    return create_texture(
        ctx, res.kind, res.format, size, filter=res.filter, wrap=res.wrap,
        mipmaps=res.mipmaps, compare=res.compare, label=res.name,
    )  # fmt: skip


def _fit_components(data: np.ndarray, components: int) -> np.ndarray:
    """Pad (alpha = 1, others 0) or trim the last axis to the format's channel count."""
    have = data.shape[-1]
    if have == components:
        return data
    if have > components:
        return data[..., :components]
    pad = np.zeros((*data.shape[:-1], components - have), dtype=data.dtype)
    if components == 4:
        pad[..., -1] = 1.0
    return np.concatenate([data, pad], axis=-1)


def load_input(ctx: Any, res: ResourceSpec, root: Path) -> GpuTexture:
    """An input resource from its files or generator, uploaded once (mipmaps built if asked)."""
    fmt = get_format(res.format)
    where = f"resource '{res.name}' (effect.yaml:{res.line})"
    if res.generator == "equirect":
        return _load_environment(ctx, res, root, where)
    try:
        data = _input_data(res, root, fmt.components)
    except (OSError, ValueError) as exc:
        raise ResourceError(f"{where}: {exc}") from None
    data = _fit_components(np.asarray(data, dtype=np.float32), fmt.components)
    if res.is_cube:
        size: tuple[int, ...] = (data.shape[2], data.shape[1])
        if data.ndim != 4 or data.shape[0] != 6 or data.shape[1] != data.shape[2]:
            raise ResourceError(f"{where}: a cube needs six square faces, got shape {data.shape}")
    elif res.kind in ("3d", "2d_array"):
        if data.ndim != 4:
            raise ResourceError(f"{where}: a {res.kind} input needs [d][h][w](+channels) data, got {data.shape}")
        size = (data.shape[2], data.shape[1], data.shape[0])
    else:
        if data.ndim != 3:
            raise ResourceError(f"{where}: a 2d input needs [h][w](+channels) data, got shape {data.shape}")
        size = (data.shape[1], data.shape[0])
    try:
        tex = allocate(ctx, res, size)
        tex.write(data)
    except _FAILURES as exc:
        raise ResourceError(f"{where}: {exc}") from None
    return tex


def _load_environment(ctx: Any, res: ResourceSpec, root: Path, where: str) -> GpuTexture:
    """A cube from an HDRI file (fxlab.scene.hdri), its prefiltered chain uploaded as the mip levels."""
    if not res.is_cube or res.kind != "cube" or get_format(res.format).components != 4:
        raise ResourceError(f"{where}: generator 'equirect' makes an rgba cube; this resource is "
                            f"{res.kind} {res.format}")
    try:
        chain = equirect_generator(res.args, root)
        tex = allocate(ctx, res, (chain[0].shape[2], chain[0].shape[1]))
        if res.mipmaps:
            tex.write_cube_levels(chain)
        else:
            tex.write(chain[0])
    except _FILE_FAILURES as exc:
        raise ResourceError(f"{where}: {exc}") from None
    return tex


def _input_data(res: ResourceSpec, root: Path, components: int) -> np.ndarray:
    """Texel data of an input in GL order (row 0 = v = 0); .npy files are taken as they are."""
    if res.generator == "distmap" and res.kind == "3d":  # a distance volume, cached beside the effect
        from fxlab.distmap.resource import distance_input

        return distance_input(res.args, root, res.wrap)
    if res.generator:
        args = {**res.args, "channels": components}
        if res.generator in TEXTURE_GENERATORS:  # pure: built once per process (fxlab.runtime.generated)
            return generated_texture(res.generator, args, lambda: generate_texture(res.generator or "", args, root))
        return generate_texture(res.generator, args, root)
    files = [root / f for f in (res.file or ())]
    if res.is_cube:
        if len(files) == 6:
            faces = [imageio.load_cube_face(f, components) for f in files]
            if len({f.shape for f in faces}) != 1:
                raise ValueError("the six cube face images differ in size")
            return np.stack(faces)
        return imageio.load_cross(files[0], components)
    path = files[0]
    if path.suffix == ".npy":
        header = np.load(path, allow_pickle=False, mmap_mode="r")  # the shape first: refuse before reading
        limits.ARRAY_VALUES.check(str(path), int(header.size))
        del header  # no mapping may outlive this call: a file rewritten in place would fault it
        arr = np.load(path, allow_pickle=False)
        spatial = 3 if res.kind in ("3d", "2d_array") else 2
        if arr.ndim == spatial:
            arr = arr[..., None]
        if arr.ndim != spatial + 1:
            raise ValueError(f"{path.name}: expected a {spatial}-d array (+ channels), got shape {arr.shape}")
        return np.asarray(arr, dtype=np.float32)
    if res.kind in ("3d", "2d_array"):
        raise ValueError(f"{path.name}: a {res.kind} input is read from a .npy array [d][h][w](+channels)")
    return imageio.load_image(path, components)


@dataclass(eq=False)
class SceneMesh:
    name: str
    data: MeshData
    model: np.ndarray
    geometry: Any  # fxlab.gl.draw.Geometry


def build_mesh(spec: MeshSpec, root: Path) -> tuple[MeshData, np.ndarray]:
    if spec.file:
        data = load_mesh(root / spec.file)
    else:
        name = spec.generator or ""
        data = generated_mesh(name, spec.args, lambda: generate(name, spec.args))
    model = model_matrix(spec.translate, spec.rotate, spec.scale)
    model.setflags(write=False)  # shared by every draw of the mesh, never changed
    return data, model


Color = tuple[float, float, float, float]


class ResourceSet:
    """Every texture and framebuffer of a plan at one output size."""

    def __init__(self, ctx: Any, plan: Plan, root: Path, output_size: tuple[int, int]) -> None:
        self.ctx = ctx
        self.plan = plan
        self.output_size = output_size
        self.textures: dict[str, GpuTexture] = {}  # resource -> its current texture
        self.spares: dict[str, GpuTexture] = {}  # second textures of ping-pong resources
        self.inputs: dict[str, GpuTexture] = {}
        self._targets: dict[tuple[Any, ...], RenderTarget] = {}
        self._owner: dict[int, str] = {}  # id(shared texture) -> the pooled resource it holds now
        self._pooled = frozenset(plan.pool_slots)
        try:
            self._allocate(root)
        except ResourceError:
            self.release()
            raise

    def _allocate(self, root: Path) -> None:
        errors: list[str] = []
        slots: dict[int, GpuTexture] = {}
        pingpong = self.plan.pingpong
        for name, res in self.plan.resources.items():
            try:
                if res.is_input:
                    self.inputs[name] = self.textures[name] = load_input(self.ctx, res, root)
                    continue
                slot = self.plan.pool_slots.get(name)
                if slot is not None and slot in slots:
                    self.textures[name] = slots[slot]
                    continue
                size = texture_size(res, self.output_size)
                tex = self.textures[name] = allocate(self.ctx, res, size)
                if slot is not None:
                    slots[slot] = tex
                if name in pingpong:
                    self.spares[name] = allocate(self.ctx, res, size)
                if res.persistent:
                    for t in (tex, self.spares.get(name)):
                        if t is not None:
                            self.fill(t, res.initial_clear)
            except ResourceError as exc:
                errors += exc.messages
            except _FAILURES as exc:
                errors.append(f"resource '{name}' (effect.yaml:{res.line}): {exc}")
        if errors:
            raise ResourceError(errors)

    # -- framebuffers ---------------------------------------------------------------------

    def target(self, colors: list[GpuTexture], depth: GpuTexture | None, index: int | None) -> RenderTarget:
        """A cached framebuffer; `index` is the cube face or layer drawn (None: whole/layered)."""
        key = (tuple(id(c) for c in colors), id(depth) if depth else None, index)
        target = self._targets.get(key)
        if target is None:

            def at(t: GpuTexture) -> int | None:
                return index if t.faces == 6 or t.kind in ("3d", "2d_array") else None

            target = create_target(self.ctx, [(c, at(c)) for c in colors], (depth, at(depth)) if depth else None)
            self._targets[key] = target
        return target

    def fill(self, tex: GpuTexture, value: tuple[float, ...]) -> None:
        """Set every texel of every face/layer: colour textures to an RGBA value, depth to value[0]."""
        if tex.fmt.depth:
            clear_attachments(self.target([], tex, None), {}, float(value[0]))
        else:
            rgba = tuple(value) if len(value) == 4 else (float(value[0]),) * 4
            clear_attachments(self.target([tex], None, None), {0: rgba}, None)  # type: ignore[dict-item]

    # -- per-frame bookkeeping ------------------------------------------------------------

    def write_texture(self, name: str, pingpong: bool) -> GpuTexture:
        """The texture a pass draws `name` into: the spare of a ping-pong pair, else the resource's own."""
        return self.spares[name] if pingpong else self.textures[name]

    def refresh_spare(self, name: str) -> None:
        """Make the spare of a ping-pong pair a copy of the resource, every face and layer.

        A pass that does not write every texel (a viewport, meshes, some faces, blending) must
        leave the rest as the resource held it, not as the spare held it two iterations ago.
        """
        src, dst = self.textures[name], self.spares[name]
        layered = src.faces == 6 or src.kind in ("3d", "2d_array")
        for index in range(max(src.faces, src.layers)) if layered else (None,):
            if src.fmt.depth:
                copy_target(self.target([], src, index), self.target([], dst, index))
            else:
                copy_target(self.target([src], None, index), self.target([dst], None, index))

    def swap(self, name: str) -> None:
        """After a ping-pong iteration the texture just written becomes the resource."""
        self.textures[name], self.spares[name] = self.spares[name], self.textures[name]

    def written(self, name: str) -> None:
        if name in self._pooled:
            self._owner[id(self.textures[name])] = name

    def readable(self, name: str) -> GpuTexture:
        """The texture of `name` after a frame; refused when a pooled texture now holds another resource."""
        tex = self.textures[name]
        holder = self._owner.get(id(tex), name) if name in self._pooled else name
        if holder != name:
            raise ResourceError(f"resource '{name}' shares its texture with '{holder}' (transient targets are "
                                f"pooled), which wrote it later in the frame; capture the pass that writes "
                                f"'{name}', or keep '{name}' (fxlab render --pass) to read it")  # fmt: skip
        return tex

    def release(self) -> None:
        for t in self._targets.values():
            t.release()
        self._targets.clear()
        seen: set[int] = set()
        for tex in [*self.textures.values(), *self.spares.values(), *self.inputs.values()]:
            if id(tex) not in seen:
                seen.add(id(tex))
                tex.release()
        self.textures.clear()
        self.spares.clear()
        self.inputs.clear()
