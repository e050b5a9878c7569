"""The renderer: programs, GPU buffers and one pass that writes beauty, normal and position.

``Renderer`` owns the programs; ``Scene`` owns a mesh's buffers; ``Renderer.draw`` draws a
scene into whatever framebuffer is bound (the offscreen one here, the window's in the
viewer), and ``Renderer.render`` does it offscreen and reads the images back.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.errors import PhongError
from app.render import MODES
from app.render.camera import Camera, gl_bytes
from app.render.geometry import ShadingGeometry
from app.render.lights import Rig
from app.render.shaders import program, set_uniforms

PIPELINES = ("phong", "plain")
OCCLUDED = ("field", "linear")  # what a curved mode shows where its field faces away (shaders/phong.frag)


@dataclass
class Frame:
    """Rendered images, top row first.

    beauty : (H, W, 4) float32, sRGB-encoded colour with straight alpha, over the background
    normal : (H, W, 3) float32, world-space unit normal as the mesh orients it, 0 off the mesh
    position : (H, W, 3) float32, world-space position, 0 off the mesh
    coverage : (H, W) float32, the fraction of each pixel the mesh covers
    """

    beauty: np.ndarray
    normal: np.ndarray
    position: np.ndarray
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
            self._vaos[key] = prog.ctx.vertex_array(prog, content)
        return self._vaos[key]

    def release(self):
        for vao in self._vaos.values():
            vao.release()
        for b in self.buffers.values():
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

    def program(self, primitive: str, mode: str):
        """The program drawing ``primitive`` ("tri", "pair", "quad" or "plain") in ``mode``."""
        key = (primitive, mode if primitive != "plain" else "linear", self.occluded)
        if key not in self._programs:
            if primitive == "plain":
                prog = program(self.ctx, "plain.vert", "plain.frag")
            else:
                defines = {"MODE": str(MODES.index(mode))}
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
    def draw(self, scene: Scene, camera: Camera, mode: str, rig: Rig, pipeline: str = "phong") -> None:
        """Draw into the bound framebuffer (depth test on, no culling: both sides are lit).

        pipeline "phong" draws triangles, triangle pairs and quads through the geometry
        shaders; "plain" draws every face fanned into triangles with the cheapest
        per-fragment linear Phong (no geometry shader), the baseline of the render benchmark.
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
        uniforms = {
            "u_mvp": gl_bytes(camera.view_projection),
            "u_model": gl_bytes(np.eye(4)),
            "u_normal_matrix": gl_bytes(np.eye(3)),
            "u_eye": tuple(camera.eye),
            "u_light_dir": [tuple(v) for v in lights],
            "u_light_color": [tuple(c) for c in rig.colors],
            "u_ambient": tuple(rig.ambient),
            "u_diffuse": tuple(rig.diffuse),
            "u_specular": tuple(rig.specular),
            "u_shininess": float(rig.shininess),
            "u_exposure": float(rig.exposure),
        }
        kinds = ["plain"] if pipeline == "plain" else ["tri", "pair", "quad"]
        for primitive in kinds:
            if primitive not in scene.buffers:
                continue
            prog = self.program(primitive, mode)
            set_uniforms(prog, uniforms)
            vao = scene.vertex_array(primitive, prog)
            vao.render(moderngl.LINES_ADJACENCY if primitive in ("pair", "quad") else moderngl.TRIANGLES)

    def target(self, size: tuple[int, int], samples: int, tag: str = ""):
        """(framebuffer to draw in, single-sample framebuffer to read, resolve pairs),
        cached per size and sample count. With MSAA each attachment is resolved through a
        pair of one-attachment framebuffers, so the blit is unambiguous."""
        key = (size, samples, tag)
        if key not in self._targets:
            ctx = self.ctx
            textures = [ctx.texture(size, 4, dtype="f4") for _ in range(3)]
            resolve = ctx.framebuffer(color_attachments=textures, depth_attachment=ctx.depth_renderbuffer(size))
            draw, pairs = resolve, []
            if samples > 1:
                buffers = [ctx.renderbuffer(size, 4, samples=samples, dtype="f4") for _ in range(3)]
                draw = ctx.framebuffer(
                    color_attachments=buffers, depth_attachment=ctx.depth_renderbuffer(size, samples=samples)
                )
                pairs = [
                    (ctx.framebuffer(color_attachments=[t]), ctx.framebuffer(color_attachments=[b]))
                    for t, b in zip(textures, buffers, strict=True)
                ]
            self._targets[key] = (draw, resolve, pairs)
        return self._targets[key]

    def render(
        self,
        scene: Scene,
        camera: Camera,
        mode: str,
        size: tuple[int, int],
        rig: Rig | None = None,
        samples: int = 1,
        pipeline: str = "phong",
    ) -> Frame:
        """Render offscreen and read the three images back."""
        rig = rig or Rig()
        resolve = self.render_to(scene, camera, mode, size, rig, samples, pipeline)
        return self._read(resolve, size, rig)

    def render_to(self, scene, camera, mode, size, rig, samples=1, pipeline="phong", tag="", overlay=None):
        """Render into the cached offscreen target ``tag`` and resolve it on the GPU; the
        single-sample framebuffer (beauty, premultiplied by coverage; normal; position).
        ``overlay(camera)``, if given, draws more (the viewer's lines) before the resolve."""
        max_samples = self.ctx.max_samples
        if samples < 1 or samples > max_samples:
            raise PhongError(f"--samples {samples}: expected 1..{max_samples} on this renderer")
        draw, resolve, pairs = self.target(tuple(size), samples, tag)
        draw.use()
        draw.clear(0.0, 0.0, 0.0, 0.0, depth=1.0)
        self.draw(scene, camera, mode, rig, pipeline)
        if overlay is not None:
            overlay(camera)
        for dst, src in pairs:
            self.ctx.copy_framebuffer(dst, src)
        return resolve

    def _read(self, fbo, size, rig: Rig) -> Frame:
        w, h = size
        images = []
        for i in range(3):
            data = fbo.read(components=4, attachment=i, dtype="f4")
            images.append(np.frombuffer(data, dtype=np.float32).reshape(h, w, 4)[::-1])
        beauty, normal, position = images
        coverage = beauty[..., 3].copy()
        covered = coverage > 0
        inv = np.divide(1.0, coverage, out=np.zeros_like(coverage), where=covered)[..., None]
        rgb = beauty[..., :3] * inv  # un-premultiply the resolved edge pixels
        bg = np.asarray(rig.background, dtype=np.float32)
        alpha = coverage + bg[3] * (1 - coverage)
        mixed = rgb * coverage[..., None] + bg[:3] * bg[3] * (1 - coverage[..., None])
        rgb = np.divide(mixed, alpha[..., None], out=np.zeros_like(mixed), where=alpha[..., None] > 0)
        n = normal[..., :3]
        length = np.linalg.norm(n, axis=2, keepdims=True)
        n = np.divide(n, length, out=np.zeros_like(n), where=length > 0)
        pos = position[..., :3] * inv
        return Frame(np.concatenate([rgb, alpha[..., None]], axis=2), n, pos, coverage)
