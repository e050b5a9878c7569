"""The renderer: programs, GPU buffers and one pass that writes beauty, normal and position.

``Renderer`` owns the programs; ``Scene`` owns a mesh's buffers; ``Renderer.draw`` draws a
scene into whatever framebuffer is bound (the offscreen one here, the window's in the
viewer), and ``Renderer.render`` does it offscreen and reads the images back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.errors import PhongError
from app.render import AOVS, MODES
from app.render.camera import Camera, gl_bytes
from app.render.geometry import ShadingGeometry
from app.render.lights import Rig
from app.render.shaders import program, set_uniforms

PIPELINES = ("phong", "plain")
OCCLUDED = ("field", "linear")  # what a curved mode shows where its field faces away (shaders/phong.frag)


@dataclass
class Frame:
    """Rendered images, top row first; an AOV that was not asked for is None.

    beauty : (H, W, 4) float32, sRGB-encoded colour with straight alpha, over the background
    normal : (H, W, 3) float32, world-space unit normal as the mesh orients it, 0 off the mesh
    position : (H, W, 3) float32, world-space position, 0 off the mesh (inf where a coordinate
        exceeds float32)
    coverage : (H, W) float32, the fraction of each pixel the mesh covers
    """

    beauty: np.ndarray | None
    normal: np.ndarray | None
    position: np.ndarray | None
    coverage: np.ndarray


class Scene:
    """A mesh's vertex buffers, and a vertex array per program that has drawn it."""

    def __init__(self, renderer: Renderer, geometry: ShadingGeometry):
        ctx = renderer.ctx
        self.geometry = geometry
        self.buffers = {}  # primitive -> vbo
        for primitive, data in (
            ("tri", geometry.triangles),
            ("pair", geometry.pairs),
            ("quad", geometry.quads),
            ("plain", geometry.plain),
        ):
            if len(data):
                self.buffers[primitive] = ctx.buffer(data.tobytes())
        self.uv_buffers = {k: ctx.buffer(v.tobytes()) for k, v in (geometry.uv or {}).items() if len(v)}
        self._vaos = {}

    def vertex_array(self, primitive: str, prog):
        key = (primitive, id(prog))
        if key not in self._vaos:
            names = ["in_position", "in_normal"]
            if primitive != "plain":
                names += ["in_edge"]
            # attributes a program does not use (flat shading needs no edges) are skipped
            layout = " ".join("3f" if n in prog else "3x4" for n in names)
            content = [(self.buffers[primitive], layout, *[n for n in names if n in prog])]
            if "in_uv" in prog:  # a textured program (app/render/materials.py)
                if primitive not in self.uv_buffers:
                    raise PhongError("a textured draw needs texture coordinates, and the mesh has none")
                content.append((self.uv_buffers[primitive], "2f", "in_uv"))
            self._vaos[key] = prog.ctx.vertex_array(prog, content)
        return self._vaos[key]

    def release(self):
        for vao in self._vaos.values():
            vao.release()
        for b in (*self.buffers.values(), *self.uv_buffers.values()):
            b.release()


class Renderer:
    """The shading programs on one GL context (the headless one unless given).

    Each mode of each primitive kind is its own program (``#define MODE``), compiled on
    first use, so every mode interpolates only what it needs. ``occluded``: what a curved
    mode shows where its field faces away from the viewer: "field" (the default, the paper's
    formula as it is) or "linear" (the fold remedy of issue 10); see shaders/phong.frag.
    """

    def __init__(self, ctx=None, occluded: str = "field"):
        if occluded not in OCCLUDED:
            raise PhongError(f"--occluded {occluded!r}: expected one of {', '.join(OCCLUDED)}")
        self.occluded = occluded
        if ctx is None:
            from app.render.context import gl_context

            ctx = gl_context()
        self.ctx = ctx
        self._programs = {}
        self._targets = {}

    def program(self, primitive: str, mode: str, aovs: tuple[str, ...] = AOVS, extra: dict | None = None):
        """The program drawing ``primitive`` ("tri", "pair", "quad" or "plain") in ``mode``,
        writing ``aovs`` to attachments 0, 1, ... in that order; ``extra``: more defines
        (a Material's TEXTURED, ENVIRONMENT)."""
        extra = extra or {}
        key = (primitive, mode if primitive != "plain" else "linear", self.occluded, aovs, tuple(sorted(extra.items())))
        if key not in self._programs:
            outputs = {f"OUT_{name.upper()}": str(i) for i, name in enumerate(aovs)}
            if primitive == "plain":
                prog = program(self.ctx, "plain.vert", "plain.frag", defines=outputs)
            else:
                defines = {"MODE": str(MODES.index(mode)), **outputs, **extra}
                if primitive == "quad":
                    defines["QUAD"] = "1"
                if self.occluded == "linear":
                    defines["OCCLUDED_LINEAR"] = "1"
                prog = program(self.ctx, "phong.vert", "phong.frag", f"phong_{primitive}.geom", defines=defines)
            self._programs[key] = prog
        return self._programs[key]

    def scene(self, geometry: ShadingGeometry) -> Scene:
        return Scene(self, geometry)

    # ------------------------------------------------------------------ drawing
    def draw(
        self,
        scene: Scene,
        camera: Camera,
        mode: str,
        rig: Rig,
        pipeline: str = "phong",
        aovs: tuple[str, ...] = AOVS,
        material=None,
    ) -> None:
        """Draw into the bound framebuffer (depth test on, no culling: both sides are lit),
        writing ``aovs`` to its attachments 0, 1, ... in that order.

        pipeline "phong" draws triangles, triangle pairs and quads through the geometry
        shaders; "plain" draws every face fanned into triangles with the cheapest
        per-fragment linear Phong (no geometry shader), the baseline of the render benchmark.
        ``material`` (app/render/materials.py Material): a texture and an environment map.
        """
        import moderngl

        if mode not in MODES:
            raise PhongError(f"unknown mode {mode!r}, expected one of {', '.join(MODES)}")
        if pipeline not in PIPELINES:
            raise PhongError(f"unknown pipeline {pipeline!r}, expected one of {', '.join(PIPELINES)}")
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.provoking_vertex = moderngl.LAST_VERTEX_CONVENTION  # flat mode: phong_tri/pair.geom
        lights = rig.world_directions(camera.basis())
        # Drawing and shading happen in the geometry's object space (the world moved to the
        # bounding sphere's centre and scaled by its radius; no rotation, so normals and light
        # directions are the world's), with the camera moved there too.
        camera = scene.geometry.object_camera(camera)
        uniforms = {
            "u_mvp": gl_bytes(camera.view_projection),
            "u_model": gl_bytes(np.eye(4)),
            "u_normal_matrix": gl_bytes(np.eye(3)),
            "u_eye": tuple(camera.shading_eye),  # the eye; far back along the axis in orthographic
            "u_light_dir": [tuple(v) for v in lights],
            "u_light_color": [tuple(c) for c in rig.colors],
            "u_ambient": tuple(rig.ambient),
            "u_diffuse": tuple(rig.diffuse),
            "u_specular": tuple(rig.specular),
            "u_shininess": float(rig.shininess),
            "u_exposure": float(rig.exposure),
        }
        extra = material.defines() if material is not None else {}
        if extra:
            if pipeline == "plain":
                raise PhongError("the plain pipeline draws no textures or environments")
            uniforms.update(material.bind(ctx))
        kinds = ["plain"] if pipeline == "plain" else ["tri", "pair", "quad"]
        for primitive in kinds:
            if primitive not in scene.buffers:
                continue
            prog = self.program(primitive, mode, aovs, extra)
            set_uniforms(prog, uniforms)
            vao = scene.vertex_array(primitive, prog)
            vao.render(moderngl.LINES_ADJACENCY if primitive in ("pair", "quad") else moderngl.TRIANGLES)

    def limits(self) -> dict:
        """What this context can draw into: the largest side, the sample counts it takes."""
        info = self.ctx.info
        sides = [info.get("GL_MAX_TEXTURE_SIZE"), info.get("GL_MAX_RENDERBUFFER_SIZE")]
        sides += list(info.get("GL_MAX_VIEWPORT_DIMS") or ())
        max_side = min(int(x) for x in sides if x)
        counts = [1]
        while counts[-1] * 2 <= self.ctx.max_samples:
            counts.append(counts[-1] * 2)
        return {"max_side": max_side, "samples": counts}

    def check_target(self, size: tuple[int, int], samples: int, aovs: tuple[str, ...] = AOVS) -> None:
        """Raise PhongError, before any drawing, for a size or sample count this context
        cannot take, or whose framebuffers and read-back would not fit in memory."""
        limits = self.limits()
        if samples not in limits["samples"]:
            allowed = ", ".join(map(str, limits["samples"]))
            raise PhongError(f"--samples {samples}: this renderer takes {allowed}")
        w, h = size
        if max(w, h) > limits["max_side"]:
            raise PhongError(f"--size {w}x{h}: this renderer draws at most {limits['max_side']} pixels a side")
        need = target_bytes(size, samples, aovs)
        available = available_memory()
        if available is not None and need > 0.8 * available:
            raise PhongError(
                f"--size {w}x{h} with --samples {samples} needs about {need / 2**30:.1f} GiB for its framebuffers and "
                f"read-back; {available / 2**30:.1f} GiB of memory is available: use a smaller size or fewer samples"
            )

    def target(self, size: tuple[int, int], samples: int, tag: str = "", aovs: tuple[str, ...] = AOVS):
        """(framebuffer to draw in, single-sample framebuffer to read, resolve pairs),
        cached per size, sample count and AOVs: one attachment per AOV, in the format it is
        kept in (AOV_FORMATS). With MSAA each attachment is resolved through a pair of
        one-attachment framebuffers, so the blit is unambiguous. A size or sample count the
        context cannot take is a PhongError (:meth:`check_target`)."""
        import moderngl

        key = (size, samples, tag, aovs)
        if key not in self._targets:
            self.check_target(size, samples, aovs)
            try:
                self._targets[key] = self._new_target(size, samples, aovs)
            except moderngl.Error as exc:  # GL_OUT_OF_MEMORY and the like
                w, h = size
                raise PhongError(f"cannot make a {w}x{h} framebuffer with {samples} samples: {exc}") from None
        return self._targets[key]

    def _new_target(self, size, samples, aovs):
        ctx = self.ctx
        textures = [ctx.texture(size, 4, dtype=AOV_FORMATS[a]) for a in aovs]
        resolve = ctx.framebuffer(color_attachments=textures, depth_attachment=ctx.depth_renderbuffer(size))
        draw, pairs = resolve, []
        if samples > 1:
            buffers = [ctx.renderbuffer(size, 4, samples=samples, dtype=AOV_FORMATS[a]) for a in aovs]
            draw = ctx.framebuffer(
                color_attachments=buffers, depth_attachment=ctx.depth_renderbuffer(size, samples=samples)
            )
            pairs = [
                (ctx.framebuffer(color_attachments=[t]), ctx.framebuffer(color_attachments=[b]))
                for t, b in zip(textures, buffers, strict=True)
            ]
        return draw, resolve, pairs

    def render(
        self,
        scene: Scene,
        camera: Camera,
        mode: str,
        size: tuple[int, int],
        rig: Rig | None = None,
        samples: int = 1,
        pipeline: str = "phong",
        aovs: tuple[str, ...] = AOVS,
        material=None,
    ) -> Frame:
        """Render offscreen and read the images of ``aovs`` back (the others are None)."""
        rig = rig or Rig()
        aovs = check_aovs(aovs)
        resolve = self.render_to(scene, camera, mode, size, rig, samples, pipeline, aovs=aovs, material=material)
        return self._read(resolve, size, rig, scene.geometry, aovs)

    def render_to(self, scene, camera, mode, size, rig, samples=1, pipeline="phong", tag="", overlay=None, aovs=AOVS,
                  material=None):  # fmt: skip
        """Render into the cached offscreen target ``tag`` and resolve it on the GPU; the
        single-sample framebuffer with one attachment per AOV in ``aovs`` (beauty
        premultiplied by coverage; normal; position), in that order.
        ``overlay(camera)``, if given, draws more (the viewer's lines) before the resolve."""
        draw, resolve, pairs = self.target(tuple(size), samples, tag, aovs)
        draw.use()
        draw.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        if overlay is not None:
            # Overlay lines lie on the surface, so their depth equals its depth up to how
            # each rasterizes: push the surface back by its own depth slope plus a few units
            # (glPolygonOffset, filled primitives only), or lines break into dashes where
            # the surface is seen at a grazing angle.
            self.ctx.polygon_offset = OVERLAY_POLYGON_OFFSET
        try:
            self.draw(scene, camera, mode, rig, pipeline, aovs, material)
        finally:
            self.ctx.polygon_offset = (0.0, 0.0)
        if overlay is not None:
            overlay(camera)
        for dst, src in pairs:
            self.ctx.copy_framebuffer(dst, src)
        return resolve

    def _read(self, fbo, size, rig: Rig, geometry: ShadingGeometry, aovs: tuple[str, ...]) -> Frame:
        w, h = size
        images = {}
        for i, name in enumerate(aovs):
            data = fbo.read(components=4, attachment=i, dtype="f4")
            images[name] = np.frombuffer(data, dtype=np.float32).reshape(h, w, 4)[::-1]
        coverage = images[aovs[0]][..., 3].copy()  # every output carries it in its alpha
        covered = coverage > 0
        inv = np.divide(1.0, coverage, out=np.zeros_like(coverage), where=covered)[..., None]
        frame = Frame(None, None, None, coverage)
        if "beauty" in images:
            rgb = images["beauty"][..., :3] * inv  # un-premultiply the resolved edge pixels
            bg = np.asarray(rig.background, dtype=np.float32)
            alpha = coverage + bg[3] * (1 - coverage)
            mixed = rgb * coverage[..., None] + bg[:3] * bg[3] * (1 - coverage[..., None])
            rgb = np.divide(mixed, alpha[..., None], out=np.zeros_like(mixed), where=alpha[..., None] > 0)
            frame.beauty = np.concatenate([rgb, alpha[..., None]], axis=2)
        if "normal" in images:
            n = images["normal"][..., :3]
            length = np.linalg.norm(n, axis=2, keepdims=True)
            frame.normal = np.divide(n, length, out=np.zeros_like(n), where=length > 0)
        if "position" in images:
            world = np.where(covered[..., None], geometry.to_world(images["position"][..., :3] * inv), 0.0)
            with np.errstate(over="ignore"):  # beyond float32 (a mesh in 1e100 units): inf, as float32 says
                frame.position = world.astype(np.float32)
        return frame


def check_aovs(aovs) -> tuple[str, ...]:
    """``aovs`` as a tuple of known, distinct AOV names (PhongError otherwise)."""
    aovs = tuple(aovs)
    if not aovs or len(set(aovs)) < len(aovs) or any(a not in AOVS for a in aovs):
        raise PhongError(f"AOVs {', '.join(aovs) or 'none'}: expected one or more of {', '.join(AOVS)}, each once")
    return aovs


#: glPolygonOffset (factor, units) for the surface under overlay lines.
OVERLAY_POLYGON_OFFSET = (1.0, 2.0)

#: What each AOV is kept in on the GPU: display-encoded colour needs no more than half
#: floats (11 bits of mantissa against PNG's 8), normals and positions are float data.
AOV_FORMATS = {"beauty": "f2", "normal": "f4", "position": "f4"}
_FORMAT_BYTES = {"f1": 4, "f2": 8, "f4": 16}
#: Bytes per pixel the read-back allocates per AOV (the image and its temporaries).
READBACK_BYTES = 96


def target_bytes(size: tuple[int, int], samples: int, aovs: tuple[str, ...] = AOVS) -> int:
    """An upper estimate of the memory one offscreen target and its read-back take."""
    colour = sum(_FORMAT_BYTES[AOV_FORMATS[a]] for a in aovs)
    per_sample = colour + 4  # and a depth buffer
    stored = per_sample * (1 + (samples if samples > 1 else 0))
    return size[0] * size[1] * (stored + READBACK_BYTES * len(aovs))


def available_memory() -> int | None:
    """MemAvailable from /proc/meminfo in bytes (None where there is none)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None
