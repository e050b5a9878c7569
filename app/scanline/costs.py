"""The operations per pixel the scan converter does, read off its code, beside the paper's.

The paper ("Performance Issues of Quadratic Normal Vector Interpolation"): linear
interpolation is "one vector addition, or three floating point additions per pixel",
quadratic "two vector additions, or six floating point additions"; against "a very simple
illumination model" of normalization (six multiplications and a square root), diffuse (a
dot product and three multiplications), specular (a dot product, an exponential and three
multiplications) and six additions, counting a multiplication as an addition and a square
root or an exponential as five: "the equivalent of 34 additions. So the three extra
additions are less than 10%".

Each row: (what, where in the code, counts per pixel). Counts are per pixel the span loop
visits (``all``) or per pixel that passes the depth test (``visible``) or is shaded
(``shaded``, beauty only); a division counts as a multiplication, ``pow`` as an
exponential. Three lights (the Rig), a perspective camera.
"""

from __future__ import annotations

OPS = ("add", "mul", "div", "sqrt", "pow", "compare")
#: the paper's weights in additions
WEIGHTS = {"add": 1, "mul": 1, "div": 1, "sqrt": 5, "pow": 5, "compare": 0}

#: (what, code, when, {op: count})
KERNEL = [
    ("linear: n += D1", "spans.fill_linear", "all", {"add": 3}),
    ("quadratic: n += D1; D1 += D2", "spans.fill_quadratic", "all", {"add": 6}),
    ("depth: z += dz, the z-buffer test", "spans.fill_*", "all", {"add": 1, "compare": 1}),
    ("view ray: eye += d_eye (perspective)", "spans.fill_*", "all", {"add": 3}),
    (
        "normalize n (unit: 3 squares, 2 sums, sqrt, 1 / |n|, 3 products)",
        "spans.write",
        "visible",
        {"add": 2, "mul": 6, "div": 1, "sqrt": 1},
    ),
    ("two-sided: side * n", "spans.write", "shaded", {"mul": 3}),
    ("normalize the view ray", "spans.write", "shaded", {"add": 2, "mul": 6, "div": 1, "sqrt": 1}),
    ("ambient * diffuse", "shading.shade", "shaded", {"mul": 3}),
    ("3 lights: n . l, max, d > 0", "shading.shade", "shaded", {"add": 6, "mul": 9, "compare": 6}),
    (
        "3 lights: half vector l + e, normalized",
        "shading.shade",
        "shaded",
        {"add": 9 + 6, "mul": 18, "div": 3, "sqrt": 3},
    ),
    (
        "3 lights: n . h, max, pow(., shininess)",
        "shading.shade",
        "shaded",
        {"add": 6, "mul": 9, "pow": 3, "compare": 3},
    ),
    ("3 lights: colour (d diffuse + s specular), accumulate", "shading.shade", "shaded", {"add": 18, "mul": 27}),
    ("exposure", "shading.shade", "shaded", {"mul": 3}),
    ("display encoding: clamp, pow(., 1 / 2.2)", "shading.shade", "shaded", {"pow": 3, "compare": 6}),
]

#: the paper's per-pixel estimate, in its own words
PAPER = [
    ("normal vector normalization: six multiplications plus a square root", {"mul": 6, "sqrt": 1}),
    ("diffuse: dot product plus three multiplications for red, green, blue", {"mul": 6}),
    ("specular: dot product, exponential plus three multiplications", {"mul": 6, "pow": 1}),
    ("six additions to accumulate all illumination components", {"add": 6}),
]


def equivalent(counts: dict) -> int:
    """Additions by the paper's rule: a multiplication as an addition, sqrt and exp as five."""
    return sum(WEIGHTS[op] * n for op, n in counts.items())


def per_pixel(mode: str, shaded: bool = True) -> dict:
    """{op: count} for one visible pixel in ``mode`` ("linear" or "quadratic")."""
    total = dict.fromkeys(OPS, 0)
    for what, _, when, counts in KERNEL:
        if what.startswith(("linear:", "quadratic:")) and not what.startswith(mode + ":"):
            continue
        if when == "shaded" and not shaded:
            continue
        for op, n in counts.items():
            total[op] += n
    return total


def table() -> dict:
    """The figures ``bench scanline`` prints: per pixel, in additions by the paper's rule."""
    paper_rest = sum(equivalent(c) for _, c in PAPER)
    out = {"paper": {"interpolation_linear": 3, "interpolation_quadratic": 6, "rest": paper_rest,
                     "extra_fraction": 3 / paper_rest}}  # fmt: skip
    for shaded in (True, False):
        lin, quad = per_pixel("linear", shaded), per_pixel("quadratic", shaded)
        key = "kernel_beauty" if shaded else "kernel_normal_only"
        out[key] = {
            "linear": {**lin, "equivalent": equivalent(lin)},
            "quadratic": {**quad, "equivalent": equivalent(quad)},
            "extra_fraction": (equivalent(quad) - equivalent(lin)) / equivalent(lin),
        }
    return out
