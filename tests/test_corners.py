"""The corners pipeline (no geometry shader: each corner carries its triangle's field as
linear pieces, shaders/phong_corner.vert) against the geometry shader pipeline, the
reference; and the footnote-9 split (triangles whose curved field provably stays within
``linear_below`` degrees of the linear one are drawn linear)."""

import numpy as np
import pytest
from conftest import REAL_MESHES
from render_helpers import angle_deg, render, unit
from test_render import bumpy_quad_sheet, bumpy_sphere_with_a_crease

from app.errors import PhongError
from app.interpolation import triangle_lattice, triangle_normal
from app.meshio import load_mesh
from app.normals import compute_normals
from app.render.geometry import curvature_bound, edge_bulges, shading_geometry
from app.render.renderer import Renderer


@pytest.fixture(scope="module")
def exact(renderer):
    """A renderer on the same context that draws every triangle curved (linear_below 0)."""
    return Renderer(renderer.ctx, linear_below=0.0)


def suzanne():
    mesh = load_mesh(REAL_MESHES / "suzanne.obj")
    r = compute_normals(mesh)
    return mesh, r.corner_normal, r.face_sign


def crease_sphere():
    mesh, n = bumpy_sphere_with_a_crease()
    return mesh, n, None


def quad_sheet():
    mesh, n = bumpy_quad_sheet()
    return mesh, n, None


def two_triangles():
    """A pair (two triangles sharing an edge with one normal per corner) and a single."""
    p = np.array([[0, 0, 0], [1, 0, 0.2], [0, 1, 0.1], [1, 1, 0.4], [2, 0, 0.0]], dtype=float)
    from app.mesh import PolygonMesh

    mesh = PolygonMesh.from_faces(p, [[0, 1, 2], [2, 1, 3], [1, 4, 3]])
    rng = np.random.default_rng(3)
    n = unit(np.array([0.0, 0.0, 1.0]) + 0.5 * rng.normal(size=(5, 3)))[mesh.corner_vertices]
    return mesh, n, None


SURFACES = {"suzanne": suzanne, "crease_sphere": crease_sphere, "quads": quad_sheet, "pair_and_single": two_triangles}


@pytest.mark.parametrize("mode", ["linear", "quadratic", "pn"])
@pytest.mark.parametrize("surface", list(SURFACES))
def test_the_corners_pipeline_draws_what_the_geometry_shaders_draw(exact, mode, surface):
    mesh, n, signs = SURFACES[surface]()
    g = shading_geometry(mesh, n, signs)
    if surface == "pair_and_single":
        assert len(g.pairs) == 4 and len(g.triangles) == 3  # the reference draws one pair, one single
    view = (20, 50) if surface == "quads" else (25, 15)
    for samples in (1, 4):
        ref = render(exact, mesh, n, mode, view=view, face_sign=signs, samples=samples, pipeline="phong")
        new = render(exact, mesh, n, mode, view=view, face_sign=signs, samples=samples, pipeline="corners")
        np.testing.assert_array_equal(new.coverage, ref.coverage)
        m = ref.coverage == 1
        assert m.sum() > 3000
        angle = angle_deg(new.normal[m], ref.normal[m])
        colour = np.abs(new.beauty[m] - ref.beauty[m]).max(axis=1)
        if mesh.face_sizes.max() == 4:
            # quads: the host forms each quad's plane coordinates in float64, the geometry
            # shader in float32, and the inverse bilinear map is ill-conditioned on strongly
            # tapered quads (Suzanne has some): a few pixels in a thousand differ more
            assert (angle < 0.01).mean() > 0.998 and angle.max() < 0.25
            assert (colour < 2e-3).mean() > 0.998 and colour.max() < 2 / 255
        else:
            assert angle.max() < 0.01 and colour.max() < 2e-3


def test_the_corners_pipeline_keeps_the_occluded_linear_rule(renderer):
    mesh, n, signs = suzanne()
    fold = Renderer(renderer.ctx, occluded="linear", linear_below=0.0)
    ref = render(fold, mesh, n, "quadratic", view=(25, 15), face_sign=signs, pipeline="phong")
    new = render(fold, mesh, n, "quadratic", view=(25, 15), face_sign=signs, pipeline="corners")
    m = ref.coverage == 1
    angle = angle_deg(new.normal[m], ref.normal[m])
    assert (angle < 0.01).mean() > 0.998 and angle.max() < 0.25  # Suzanne's quads: see above
    plain_field = render(renderer, mesh, n, "quadratic", view=(25, 15), face_sign=signs, pipeline="phong")
    assert angle_deg(plain_field.normal[m], ref.normal[m]).max() > 1  # the rule does change pixels here


def test_curvature_bound_bounds_the_angle_between_the_curved_and_linear_fields():
    """On random triangles, from nearly flat to strongly curved, the bound is never below
    the angle measured on a fine lattice, and not uselessly loose where it is small."""
    rng = np.random.default_rng(7)
    m = 4000
    p = rng.normal(size=(m, 3, 3)) * [1.0, 1.0, 0.0]  # triangles in the plane z = 0 ...
    spread = np.geomspace(1e-4, 0.8, m)[:, None, None]
    n = unit(np.array([0.0, 0.0, 1.0]) + spread * rng.normal(size=(m, 3, 3)))  # ... normals off z
    n[::7] *= rng.uniform(0.5, 2.0, size=(len(n[::7]), 3, 1))  # not unit: the bound must not assume it
    bary = triangle_lattice(24)
    for mode in ("quadratic", "pn"):
        bound = curvature_bound(edge_bulges(p, n, mode), n)
        measured = angle_deg(triangle_normal(bary, n, p, mode), triangle_normal(bary, n, p, "linear")).max(axis=1)
        assert (measured <= bound + 1e-9).all()
        small = bound < 1
        assert small.sum() > 500 and (measured[small] > bound[small] / 10).mean() > 0.5


def test_triangles_below_the_threshold_are_drawn_linear_and_stay_within_it(renderer, exact):
    """Spot, subdivided: many triangles are drawn linear at the default 0.1 degrees, and
    the normal AOV stays within 0.1 degrees of the fully curved field's everywhere."""
    import trimesh

    from app.mesh import PolygonMesh

    spot = load_mesh(REAL_MESHES / "spot.obj")
    v, f = trimesh.remesh.subdivide_loop(spot.vertices, spot.corner_vertices.reshape(-1, 3), iterations=2)
    mesh = PolygonMesh.from_faces(v, f)
    r = compute_normals(mesh)
    g = shading_geometry(mesh, r.corner_normal, r.face_sign)
    linear, curved = g.corner_arrays("quadratic", renderer.linear_below)
    assert renderer.linear_below == 0.1 and 0.1 < len(linear) / (len(linear) + len(curved)) < 0.9
    size, view = (640, 480), (30, 20)
    ref = render(exact, mesh, r.corner_normal, "quadratic", size=size, view=view, face_sign=r.face_sign)
    new = render(renderer, mesh, r.corner_normal, "quadratic", size=size, view=view, face_sign=r.face_sign)
    lin = render(renderer, mesh, r.corner_normal, "linear", size=size, view=view, face_sign=r.face_sign)
    m = (ref.coverage == 1) & (new.coverage == 1)
    assert m.sum() > 20000
    assert angle_deg(new.normal[m], ref.normal[m]).max() < 0.1
    assert angle_deg(lin.normal[m], ref.normal[m]).max() > 0.2  # what the curved triangles still show
    assert np.abs(new.beauty[m] - ref.beauty[m]).max() < 2 / 255


@pytest.mark.parametrize("bad", [-1.0, 181.0, float("nan"), float("inf")])
def test_bad_threshold_is_an_error(bad):
    with pytest.raises(PhongError, match="--linear-below"):
        Renderer(ctx=object(), linear_below=bad)
