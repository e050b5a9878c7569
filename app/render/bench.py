"""``phong-revisited bench render``: the cost of quadratic interpolation per pixel.

One scene (an icosphere of 20,480 faces filling the frame, the default three lights),
drawn with the cheapest per-fragment Phong pipeline (no geometry shader, normals
interpolated by the rasterizer), with ``linear`` and with ``quadratic``, interleaved
round by round; the median milliseconds per frame of each and the ratios.

A ratio is the median over rounds of the ratio within each round (a round draws one frame
of each mode, back to back): on a shared machine the speed drifts by more than the
difference measured, and a drift between rounds cancels in a round's ratio but not in a
ratio of medians (which is printed too). The spread is the interquartile range of the
rounds' ratios.
"""

from __future__ import annotations

import gc
import json
import statistics
import time

import numpy as np

from app.cliargs import count, subdivisions

ROUNDS = 60


def add_parser(bsub) -> None:
    p = bsub.add_parser("render", help="frame time of quadratic vs linear shading")
    p.add_argument("--size", default="1280x960", metavar="WxH", help="frame size (default 1280x960)")
    p.add_argument(
        "--rounds",
        type=count,
        default=ROUNDS,
        help=f"rounds of one frame per mode, the order rotating each round (default {ROUNDS})",
    )
    p.add_argument(
        "--subdivisions", type=subdivisions, default=5, help="icosphere subdivisions (default 5: 20,480 faces)"
    )
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(run=run)


def run(args) -> int:
    import trimesh

    from app.mesh import PolygonMesh
    from app.normals import compute_normals
    from app.render.camera import orbit
    from app.render.command import parse_size
    from app.render.context import renderer_name
    from app.render.geometry import shading_geometry
    from app.render.lights import Rig
    from app.render.renderer import Renderer

    size = parse_size(args.size)
    sphere = trimesh.creation.icosphere(subdivisions=args.subdivisions)
    mesh = PolygonMesh.from_faces(np.array(sphere.vertices), np.array(sphere.faces))
    r = compute_normals(mesh)
    renderer = Renderer()
    scene = renderer.scene(shading_geometry(mesh, r.corner_normal, r.face_sign))
    g = scene.geometry
    camera = orbit(g.centre, g.radius, 30, 20, size[0] / size[1])
    rig = Rig()
    ctx = renderer.ctx
    fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(size, 4)], depth_attachment=ctx.depth_renderbuffer(size))
    modes = {"plain_linear": ("plain", "linear"), "linear": ("phong", "linear"), "quadratic": ("phong", "quadratic")}

    def frame_ms(pipeline, mode):
        fbo.use()
        ctx.finish()
        t0 = time.perf_counter()
        fbo.clear(0, 0, 0, 0, depth=1.0)
        renderer.draw(scene, camera, mode, rig, pipeline)
        ctx.finish()
        return (time.perf_counter() - t0) * 1000

    for pipeline, mode in modes.values():  # warm: compile every variant first
        frame_ms(pipeline, mode)
    # One frame per mode per round, the order rotating, so that the machine's drifts (this
    # is a shared machine) fall on every mode alike.
    samples = {name: [] for name in modes}
    names = list(modes)
    gc.collect()
    gc.disable()  # no collector pauses inside a frame
    try:
        for r in range(args.rounds):
            for name in names[r % 3 :] + names[: r % 3]:
                samples[name].append(frame_ms(*modes[name]))
    finally:
        gc.enable()
    medians = {name: statistics.median(v) for name, v in samples.items()}
    coverage = float(np.mean(renderer.render(scene, camera, "linear", size, rig).coverage))
    q_plain = paired_ratio(samples["quadratic"], samples["plain_linear"])
    q_linear = paired_ratio(samples["quadratic"], samples["linear"])
    result = {
        "renderer": renderer_name(ctx),
        "size": f"{size[0]}x{size[1]}",
        "faces": mesh.n_faces,
        "primitives": {"pairs": len(g.pairs) // 4, "triangles": len(g.triangles) // 3, "quads": len(g.quads) // 4},
        "coverage": coverage,
        "rounds": args.rounds,
        "modes": {k: round(v, 3) for k, v in medians.items()},
        "ratio_quadratic_to_plain_linear": q_plain[0],
        "ratio_quadratic_to_plain_linear_iqr": q_plain[1],
        "ratio_quadratic_to_linear": q_linear[0],
        "ratio_of_medians_quadratic_to_plain_linear": medians["quadratic"] / medians["plain_linear"],
    }
    from app.render.bench_shading import print_rows, shading_rows

    result["shading"] = shading_rows(renderer, mesh, camera, rig, size, args.rounds)  # issue 13
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(
            f"renderer {result['renderer']}, {result['size']}, {mesh.n_faces} faces, {coverage:.0%} of pixels covered"
        )
        for k, v in medians.items():
            print(f"  {k:>13}: {v:8.2f} ms/frame")
        lo, hi = result["ratio_quadratic_to_plain_linear_iqr"]
        print(
            f"  quadratic / plain linear: {result['ratio_quadratic_to_plain_linear']:.3f} "
            f"(rounds' interquartile range {lo:.3f}-{hi:.3f}; ratio of medians "
            f"{result['ratio_of_medians_quadratic_to_plain_linear']:.3f})"
        )
        print(f"  quadratic / linear (same pipeline): {result['ratio_quadratic_to_linear']:.3f}")
        print_rows(result["shading"])
    return 0


def paired_ratio(a: list[float], b: list[float]) -> tuple[float, list[float]]:
    """(median of a[i] / b[i], [first, third quartile]) over rounds i."""
    r = np.asarray(a) / np.asarray(b)
    return float(np.median(r)), [float(np.percentile(r, 25)), float(np.percentile(r, 75))]
