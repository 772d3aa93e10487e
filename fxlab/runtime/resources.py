"""GPU resources of a compiled plan: pooled targets, ping-pong pairs, inputs from files and generators.

`ResourceSet` owns every texture and framebuffer of one plan at one output size. Transient
targets that the compiler put in one pool slot share a texture; the set remembers which
resource last wrote each shared texture, so reading a resource whose texture has since been
reused by another is refused instead of returning the other's pixels.
"""

from __future__ import annotations

import functools
import hashlib
from collections.abc import Callable, Mapping
from dataclasses import astuple, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from fxlab import imageio, limits
from fxlab.gl.context import GL_EXCEPTIONS
from fxlab.gl.formats import get_format
from fxlab.gl.multisample import MultisampleBuffer, create_multisample, multisample_target, resolve
from fxlab.gl.targets import Clear, RenderTarget, clear_attachments, copy_target, create_target
from fxlab.gl.textures import GpuTexture, create_texture
from fxlab.graph.plan import Plan
from fxlab.graph.spec import MAX_SIDE, MeshSpec, ResourceSpec
from fxlab.runtime.generated import generated_mesh, generated_texture
from fxlab.runtime.lod import lod_args
from fxlab.runtime.texture_pool import TexturePool
from fxlab.scene.hdri import equirect_generator
from fxlab.scene.loaders import load_mesh
from fxlab.scene.mesh import MeshData
from fxlab.scene.primitives import generate
from fxlab.scene.textures import DATA_TEXTURE_GENERATORS, GENERATOR_FILE_ARGS, TEXTURE_GENERATORS, generate_texture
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


def _digest(path: Path) -> str | None:
    """The content hash of a file a generator reads, or None when it cannot be read (the generator says why)."""
    try:
        with path.open("rb") as f:
            return hashlib.file_digest(f, "sha256").hexdigest()
    except OSError:
        return None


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



def _with_files(args: dict[str, object], root: Path, names: list[str]) -> dict[str, object] | None:
    """`args` plus the content of the files of the effect folder named in `names`: the store's key."""
    contents = {}
    for name in names:
        digest = _digest(root / name)
        if digest is None:
            return None
        contents[name] = digest
    return {**args, "fxlab:files": contents} if contents else args


def _input_data(res: ResourceSpec, root: Path, components: int) -> np.ndarray:
    """Texel data of an input in GL order (row 0 = v = 0); .npy files are taken as they are.

    Generator output is a function of the arguments and the files they name, so it is built once
    per process (fxlab.runtime.generated) and every later Renderer (each preset in `fxlab snapshot`,
    each rebuild in the workbench) takes it from there; an edited file is a new key.
    """
    if res.generator == "distmap" and res.kind == "3d":  # a distance volume, cached beside the effect
        from fxlab.distmap.resource import distance_input, height_files

        key = _with_files({**res.args, "fxlab:wrap": res.wrap}, root, height_files(res.args))
        if key is None:
            return distance_input(res.args, root, res.wrap)
        return generated_texture("distmap", key, lambda: distance_input(res.args, root, res.wrap))
    if res.generator:
        args = {**res.args, "channels": components}
        name = res.generator
        if name in TEXTURE_GENERATORS or name in DATA_TEXTURE_GENERATORS:
            named = [v for a in GENERATOR_FILE_ARGS.get(name, ()) if isinstance(v := args.get(a), str)]
            key = _with_files(args, root, named)
            if key is not None:
                return generated_texture(name, key, lambda: generate_texture(name, args, root))
        return generate_texture(name, args, root)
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
        imageio.require_regular_file(path, "array")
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


def _file_stamps(value: object, root: Path, out: list[tuple[str, int, int]]) -> None:
    """(path, mtime, size) of every file of the effect folder a resource names (files, generator arguments)."""
    if isinstance(value, str):
        path = root / value
        try:
            st = path.stat()
        except (OSError, ValueError):
            return
        out.append((str(path), st.st_mtime_ns, st.st_size))
    elif isinstance(value, Mapping):
        for v in value.values():
            _file_stamps(v, root, out)
    elif isinstance(value, list | tuple):
        for v in value:
            _file_stamps(v, root, out)


def input_key(res: ResourceSpec, root: Path) -> tuple[Any, ...]:
    """What an input texture is made of: its spec (not where it is written) and the files it reads as they are now.

    A rebuild whose input has the same key keeps the texture already uploaded (a shader edit does
    not touch textures); an edited file has a new modification time, so it is read again.
    """
    stamps: list[tuple[str, int, int]] = []
    _file_stamps([res.file or (), res.args], root, stamps)
    return (replace(res, line=0), str(root), tuple(stamps))


_MULTI_FILE_MESHES = (".obj", ".gltf")
_MESH_SIDE_FILES = (".mtl", ".bin")


def mesh_key(spec: MeshSpec, root: Path, view: tuple[Any, tuple[int, int]]) -> tuple[Any, ...]:
    """What `build_mesh` makes a mesh of: its spec (not where it is written), the file it reads as it
    is now and, for a mesh with a level of detail, the camera and output size that choose it.

    A rebuild whose mesh has the same key keeps the one already uploaded; an edited mesh file
    has a new modification time or size, so it is read again.
    """
    stamps: list[tuple[str, int, int]] = []
    _file_stamps(spec.file or (), root, stamps)
    if spec.file and Path(spec.file).suffix.lower() in _MULTI_FILE_MESHES:
        try:  # the files beside it that the loader may read too: OBJ's materials, glTF's buffers
            beside = (root / spec.file).parent.iterdir()
            _file_stamps(sorted(str(f) for f in beside if f.suffix.lower() in _MESH_SIDE_FILES), root, stamps)
        except OSError:
            stamps.append(("(folder unreadable)", 0, 0))
    camera = astuple(view[0]) if spec.lod_error is not None else None
    return (replace(spec, line=0), str(root), tuple(stamps), camera, view[1] if camera is not None else None)


@dataclass(eq=False)
class SceneMesh:
    name: str
    data: MeshData
    model: np.ndarray
    geometry: Any  # fxlab.gl.draw.Geometry


def build_mesh(spec: MeshSpec, root: Path, view: tuple[Any, tuple[int, int]] | None = None,
               ) -> tuple[MeshData, np.ndarray]:  # fmt: skip
    """The mesh and its model matrix; with `view` (camera, output size) a mesh that asks for a
    level of detail (`lod_error`) is built at the detail its size on screen needs."""
    model = model_matrix(spec.translate, spec.rotate, spec.scale)
    model.setflags(write=False)  # shared by every draw of the mesh, never changed
    if spec.file:
        return load_mesh(root / spec.file), model
    name = spec.generator or ""
    data = generated_mesh(name, spec.args, lambda: generate(name, spec.args))
    if spec.lod_error is not None and view is not None:
        lowered = lod_args(spec.args, data, model, view[0], view[1], spec.lod_error)
        if lowered is not None:
            data = generated_mesh(name, lowered, lambda: generate(name, lowered))
    return data, model


Color = tuple[float, float, float, float]


class ResourceSet:
    """Every texture and framebuffer of a plan at one output size."""

    def __init__(self, ctx: Any, plan: Plan, root: Path, output_size: tuple[int, int],
                 reuse: ResourceSet | None = None, pool: TexturePool | None = None) -> None:  # fmt: skip
        """`reuse`: the set this one replaces; its input textures whose `input_key` is unchanged are
        borrowed instead of loaded again, and so are its render targets allocated for the same
        resources, formats and sizes (`target_key`); they become this set's with `adopt_inputs`
        (until then, a failed build or `release` leaves them to `reuse`). `pool` lends input
        textures kept from earlier sets (fxlab.runtime.texture_pool); they stay the pool's."""
        self.ctx = ctx
        self.plan = plan
        self.output_size = output_size
        self.textures: dict[str, GpuTexture] = {}  # resource -> its current texture
        self.spares: dict[str, GpuTexture] = {}  # second textures of ping-pong resources
        self.inputs: dict[str, GpuTexture] = {}
        self.multisample: dict[str, MultisampleBuffer] = {}  # MSAA renderbuffers of resources with `samples`
        self.input_keys: dict[str, tuple[Any, ...]] = {}
        self.target_keys: dict[str, tuple[Any, ...]] = {}  # render target -> what its texture was made for
        self._borrowed: dict[str, ResourceSet] = {}  # inputs still owned by the set they came from
        self.pool = pool
        self.pooled_inputs: set[str] = set()  # inputs the pool owns
        self._borrowed_targets: set[str] = set()  # render targets still owned by the set they came from
        self._lender: ResourceSet | None = None
        self._targets: dict[tuple[Any, ...], RenderTarget] = {}
        self._owner: dict[int, str] = {}  # id(shared texture) -> the pooled resource it holds now
        self._pooled = frozenset(plan.pool_slots)
        try:
            self._allocate(root, reuse)
        except ResourceError:
            self.release()
            raise

    def adopt_inputs(self) -> None:
        """Take over the borrowed input textures: the set they came from no longer releases them."""
        for name, lender in self._borrowed.items():
            tex = self.inputs[name]
            for other, t in list(lender.inputs.items()):
                if t is tex:
                    del lender.inputs[other]
                    lender.textures.pop(other, None)
        self._borrowed.clear()
        owner = self._lender
        if owner is not None:  # every name the lender holds them under (pooled resources share a texture)
            lent = self._borrowed_targets
            taken = {id(t) for n in lent for t in (self.textures[n], self.spares.get(n)) if t is not None}
            buffers = {id(self.multisample[n]) for n in lent if n in self.multisample}
            for table, ids in ((owner.textures, taken), (owner.spares, taken), (owner.multisample, buffers)):
                for other in [k for k, v in table.items() if id(v) in ids]:
                    del table[other]
        self._borrowed_targets.clear()
        self._lender = None

    def _allocate(self, root: Path, reuse: ResourceSet | None) -> None:
        errors: list[str] = []
        slots: dict[int, GpuTexture] = {}
        msaa_slots: dict[int, MultisampleBuffer] = {}
        pingpong = self.plan.pingpong
        kept = [] if reuse is None else [(k, n) for n, k in reuse.input_keys.items()]  # specs hold dicts: no hash
        written = {x for p in self.plan.passes for x in p.spec.writes}  # never pooled: a pass changes them
        for name, res in self.plan.resources.items():
            try:
                if res.is_input:
                    key = self.input_keys[name] = input_key(res, root)
                    lent = next((n for k, n in kept if k == key), None)
                    if reuse is not None and lent is not None:
                        kept.remove((key, lent))
                        self.inputs[name] = self.textures[name] = reuse.inputs[lent]
                        if lent in reuse.pooled_inputs:
                            self.pooled_inputs.add(name)
                        else:
                            self._borrowed[name] = reuse
                    elif self.pool is not None and name not in written:
                        self.inputs[name] = self.textures[name] = self.pool.get(
                            key, str(root), functools.partial(load_input, self.ctx, res, root))
                        self.pooled_inputs.add(name)
                    else:
                        self.inputs[name] = self.textures[name] = load_input(self.ctx, res, root)
                    continue
                slot = self.plan.pool_slots.get(name)
                if slot is not None and slot in slots:
                    self.textures[name] = slots[slot]
                    if slot in msaa_slots:
                        self.multisample[name] = msaa_slots[slot]
                    continue
                size = texture_size(res, self.output_size)
                key = self.target_keys[name] = self._target_key(name, slot, size)
                if reuse is not None and reuse.target_keys.get(name) == key and self._borrow_target(reuse, name):
                    if slot is not None:
                        slots[slot] = self.textures[name]
                        if name in self.multisample:
                            msaa_slots[slot] = self.multisample[name]
                    if res.persistent:  # a rebuild starts persistent state afresh, as a new texture would
                        for t in (self.textures[name], self.spares.get(name)):
                            if t is not None:
                                self.fill(t, res.initial_clear)
                    continue
                if res.multisampled:
                    where = f"resource '{name}' (effect.yaml:{res.line_of('samples')})"
                    try:
                        buf = create_multisample(self.ctx, res.format, (size[0], size[1]), res.samples, name)
                    except _FAILURES as exc:
                        raise ResourceError(f"{where}: {exc}") from None
                    self.multisample[name] = buf
                    if slot is not None:
                        msaa_slots[slot] = buf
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

    def _target_key(self, name: str, slot: int | None, size: tuple[int, ...]) -> tuple[Any, ...]:
        """What the texture(s) of render target `name` are made for: its spec (not where it is
        written), size, ping-pong pair and, for a pooled one, every resource sharing its slot."""
        res = self.plan.resources[name]
        members: tuple[Any, ...] = ()
        if slot is not None:  # a shared texture is right only for the same sharers
            members = tuple((n, replace(self.plan.resources[n], line=0)) for n, s in self.plan.pool_slots.items()
                            if s == slot)  # fmt: skip
        return (replace(res, line=0), size, name in self.plan.pingpong, members)

    def _borrow_target(self, lender: ResourceSet, name: str) -> bool:
        """Take render target `name` (texture, spare, MSAA buffer) from `lender`, which keeps owning it until
        `adopt_inputs`; False when `lender` no longer has it whole."""
        if self._lender is not None and self._lender is not lender:
            return False
        tex = lender.textures.get(name)
        if tex is None or (name in lender.plan.pingpong and name not in lender.spares):
            return False
        self.textures[name] = tex
        if name in lender.spares:
            self.spares[name] = lender.spares[name]
        if name in lender.multisample:
            self.multisample[name] = lender.multisample[name]
        self._borrowed_targets.add(name)
        self._lender = lender
        return True

    # -- framebuffers ---------------------------------------------------------------------

    def target(self, colors: list[GpuTexture], depth: GpuTexture | None, index: int | None) -> RenderTarget:
        """A cached framebuffer; `index` is the cube face or layer drawn (None: whole/layered)."""
        key = (tuple(map(id, colors)), id(depth) if depth else None, index)
        target = self._targets.get(key)
        if target is None:

            def at(t: GpuTexture) -> int | None:
                return index if t.faces == 6 or t.kind in ("3d", "2d_array") else None

            target = create_target(self.ctx, [(c, at(c)) for c in colors], (depth, at(depth)) if depth else None)
            self._targets[key] = target
        return target

    def multisample_target(self, colors: list[str], depth: str | None) -> RenderTarget:
        """The cached framebuffer over the MSAA renderbuffers of these resources."""
        bufs = [self.multisample[c] for c in colors]
        dbuf = self.multisample[depth] if depth is not None else None
        key = ("msaa", tuple(id(b) for b in bufs), id(dbuf) if dbuf is not None else None)
        target = self._targets.get(key)
        if target is None:
            target = self._targets[key] = multisample_target(self.ctx, bufs, dbuf)
        return target

    def resolve(self, name: str) -> None:
        """Resolve the MSAA renderbuffer of `name` into its texture (colour averaged, depth copied)."""
        tex, buf = self.textures[name], self.multisample[name]
        if buf.fmt.depth:
            resolve(self.multisample_target([], name), self.target([], tex, None))
        else:
            resolve(self.multisample_target([name], None), self.target([tex], None, None))

    def fill_resource(self, name: str, value: tuple[float, ...]) -> None:
        """`fill` the texture of `name` and, if it has one, its MSAA renderbuffer."""
        self.fill(self.textures[name], value)
        buf = self.multisample.get(name)
        if buf is not None:
            if buf.fmt.depth:
                clear_attachments(self.multisample_target([], name), {}, float(value[0]))
            else:
                rgba = tuple(value) if len(value) == 4 else (float(value[0]),) * 4
                clear_attachments(self.multisample_target([name], None), {0: rgba}, None)  # type: ignore[dict-item]

    def fill(self, tex: GpuTexture, value: tuple[float, ...]) -> None:
        """Set every texel of every face/layer: colour textures to an RGBA value, depth to value[0]."""
        self.filler(tex, value)()

    def filler(self, tex: GpuTexture, value: tuple[float, ...]) -> Clear:
        """`fill` prepared as a call to make (a pass fills the same texture every frame)."""
        if tex.fmt.depth:
            return Clear(self.target([], tex, None), {}, float(value[0]))
        rgba = tuple(value) if len(value) == 4 else (float(value[0]),) * 4
        return Clear(self.target([tex], None, None), {0: rgba}, None)  # type: ignore[dict-item]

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

    def owners(self, names: list[str]) -> dict[int, str]:
        """What `written` notes for these pooled resources, in order (pooled textures never ping-pong)."""
        return {id(self.textures[n]): n for n in names if n in self._pooled}

    def owners_noter(self, owners: dict[int, str]) -> Callable[[], None]:
        """`written` for a frame's pooled resources at once, as a prepared call with no Python frame
        (the last op of a replayed frame; nothing reads the owners before its end)."""
        return functools.partial(self._owner.update, owners)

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
        seen: set[int] = {id(self.inputs[name]) for name in (*self._borrowed, *self.pooled_inputs)}  # not ours
        lent = self._borrowed_targets
        seen |= {id(t) for n in lent for t in (self.textures.get(n), self.spares.get(n)) if t is not None}
        kept_buffers = {id(self.multisample[n]) for n in lent if n in self.multisample}
        self._borrowed.clear()
        self.pooled_inputs = set()
        self._borrowed_targets = set()
        self._lender = None
        for tex in [*self.textures.values(), *self.spares.values(), *self.inputs.values()]:
            if id(tex) not in seen:
                seen.add(id(tex))
                tex.release()
        for buf in {id(b): b for b in self.multisample.values()}.values():
            if id(buf) not in kept_buffers:
                buf.release()
        self.textures.clear()
        self.spares.clear()
        self.inputs.clear()
        self.multisample.clear()
