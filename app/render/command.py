"""``phong-revisited render``: one mesh, one image, headless."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from app.errors import PhongError
from app.render import MODES

AOVS = ("beauty", "normal", "position")


def add_parser(sub) -> None:
    p = sub.add_parser(
        "render",
        help="render a mesh offscreen (EGL) with flat, gouraud, linear or quadratic shading",
        description="Render a mesh headless. The quadratic mode is the paper's section 4: along every edge "
        "n(s) = n0 + a s + b s^2 with b = 3 ((n0+n1).D / D^2) D.",
    )
    p.add_argument("mesh", metavar="MESH", help="OBJ, OFF, PLY or STL file")
    p.add_argument("-o", "--output", required=True, metavar="OUT", help="image file: .png or .exr")
    p.add_argument("--mode", default="quadratic", help=f"shading: {', '.join(MODES)} (default quadratic)")
    p.add_argument("--size", default="800x600", metavar="WxH", help="image size in pixels (default 800x600)")
    p.add_argument("--view", default="30,20", metavar="AZ,EL", help="orbit angles in degrees (default 30,20)")
    p.add_argument("--zoom", type=float, default=1.0, help="magnification of the automatic framing")
    p.add_argument(
        "--normals",
        choices=("file", "compute"),
        default=None,
        help="use the file's normals (default when it has them) or compute them (the normals engine)",
    )
    p.add_argument(
        "--weights", choices=("uniform", "area", "angle"), default="angle", help="face weights when computing normals"
    )
    p.add_argument("--crease", type=float, default=None, metavar="DEG", help="crease angle when computing normals")
    p.add_argument(
        "--aov",
        choices=AOVS,
        default="beauty",
        help="beauty (PNG or EXR, with alpha), or the world-space normal or position (float EXR)",
    )
    p.add_argument("--samples", type=int, default=4, help="MSAA samples (default 4; 1 disables)")
    p.add_argument(
        "--occluded",
        choices=("field", "linear"),
        default="field",
        help="where the quadratic normal faces away from the viewer on a visible face: show the field as the "
        "paper defines it (default) or the linear normal (removes the fold on grazing walls; shaders/phong.frag)",
    )
    p.add_argument(
        "--light",
        action="append",
        metavar="X,Y,Z:R,G,B",
        help="a directional light in camera space (x right, y up, z to the viewer); up to three, "
        "replacing the default rig",
    )
    p.add_argument("--diffuse", metavar="R,G,B", help="material albedo")
    p.add_argument("--specular", metavar="R,G,B", help="specular colour")
    p.add_argument("--shininess", type=float, help="Blinn-Phong exponent")
    p.add_argument("--ambient", metavar="R,G,B", help="ambient light")
    p.add_argument("--background", metavar="R,G,B,A", help="background colour (default transparent)")
    p.add_argument("--exposure", type=float, help="multiplier before display encoding")
    p.set_defaults(run=run)


def parse_size(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.lower().split("x"))
    except ValueError:
        raise PhongError(f"--size {text!r}: expected WIDTHxHEIGHT, e.g. 800x600") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise PhongError(f"--size {text!r}: expected each side between 1 and 16384 pixels")
    return w, h


def rig_from_args(args):
    from app.render.lights import Rig, parse_light, parse_vector

    rig = Rig()
    if args.light:
        if len(args.light) > 3:
            raise PhongError(f"--light given {len(args.light)} times, expected at most three")
        lights = [parse_light(t) for t in args.light]
        while len(lights) < 3:
            lights.append((np.array([0.0, 0.0, 1.0]), (0.0, 0.0, 0.0)))
        rig.directions = [d for d, _ in lights]
        rig.colors = [c for _, c in lights]
    for name, n in (("diffuse", 3), ("specular", 3), ("ambient", 3), ("background", 4)):
        value = getattr(args, name)
        if value is not None:
            setattr(rig, name, parse_vector(value, n, f"--{name}"))
    for name in ("shininess", "exposure"):
        value = getattr(args, name)
        if value is not None:
            if not np.isfinite(value) or value < 0:
                raise PhongError(f"--{name} {value}: expected a finite number >= 0")
            setattr(rig, name, value)
    return rig


def mesh_normals(mesh, source: str | None, weights="angle", crease=None):
    """(corner normals (C, 3), face signs (F,)) from the file or from the normals engine."""
    from app.normals import compute_normals

    if source is None:
        source = "file" if mesh.corner_normals is not None else "compute"
    if source == "file":
        if mesh.corner_normals is None:
            raise PhongError(f"{mesh.source}: --normals file, but the file has no normals")
        n = mesh.corner_normals
        length = np.linalg.norm(n, axis=1)
        if not np.isfinite(n).all() or (length == 0).any():
            raise PhongError(f"{mesh.source}: the file's normals include zero or non-finite vectors")
        return n / length[:, None], np.ones(mesh.n_faces, dtype=np.int8)
    r = compute_normals(mesh, weights, crease)
    return r.corner_normal, r.face_sign


def run(args) -> int:
    from app.meshio import load_mesh_reporting
    from app.render.camera import orbit
    from app.render.geometry import shading_geometry
    from app.render.images import write_image
    from app.render.lights import parse_vector
    from app.render.renderer import Renderer

    if args.mode not in MODES:
        raise PhongError(f"--mode {args.mode!r}: expected one of {', '.join(MODES)}")
    size = parse_size(args.size)
    az, el = parse_vector(args.view, 2, "--view")
    out = Path(args.output)
    if out.suffix.lower() not in (".png", ".exr"):
        raise PhongError(f"{out}: unknown image extension {out.suffix!r}, expected .png or .exr")
    if args.aov != "beauty" and out.suffix.lower() != ".exr":
        raise PhongError(f"{out}: the {args.aov} AOV is float data, expected an .exr file")
    if not out.parent.is_dir() and str(out.parent):
        raise PhongError(f"{out}: cannot write: folder {out.parent} does not exist")
    rig = rig_from_args(args)
    mesh = load_mesh_reporting(args.mesh)
    normals, signs = mesh_normals(mesh, args.normals, args.weights, args.crease)
    renderer = Renderer(occluded=args.occluded)
    geometry = shading_geometry(mesh, normals, signs)
    camera = orbit(geometry.centre, geometry.radius, az, el, size[0] / size[1], zoom=args.zoom)
    frame = renderer.render(renderer.scene(geometry), camera, args.mode, size, rig, samples=args.samples)
    image = {"beauty": frame.beauty, "normal": frame.normal, "position": frame.position}[args.aov]
    write_image(out, image)
    print(f"{out}: {args.aov}, {args.mode}, {size[0]}x{size[1]}, {mesh.n_faces} faces")
    return 0
