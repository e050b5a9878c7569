"""Benchmarks, each comparing implementations side by side in one run, as ratios.

``phong-revisited bench normals``: the three passes and the whole command (read OBJ,
compute, write OBJ, in a fresh process) against trimesh's load + fix_winding +
vertex_normals + export, on icospheres with 30% of the faces flipped.
``bench render`` (app/render/bench.py), ``bench scanline`` (app/scanline/bench.py).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from app.cliargs import count, fraction, subdivision_list


def add_parser(sub) -> None:
    p = sub.add_parser("bench", help="benchmarks (timings as ratios, measured in one run)")
    bsub = p.add_subparsers(dest="bench", required=True, metavar="BENCH")
    n = bsub.add_parser("normals", help="the normals engine against trimesh")
    n.add_argument(
        "--subdivisions",
        type=subdivision_list,
        default=[7, 8],
        help="icosphere subdivisions, comma separated (default 7,8: 327,680 and 1,310,720 faces)",
    )
    n.add_argument("--flip", type=fraction, default=0.3, help="fraction of faces flipped (default 0.3)")
    n.add_argument("--repeat", type=count, default=5, help="runs of the passes per size (median; default 5)")
    n.add_argument(
        "--command-repeat", type=count, default=3, help="runs of the whole command per size (median; default 3)"
    )
    n.add_argument(
        "--trimesh-repeat", type=count, default=1, help="runs of trimesh per size (median; 20-90 s each; default 1)"
    )
    n.add_argument("--no-trimesh", action="store_true", help="skip trimesh (slow on 1.3 M faces)")
    n.add_argument("--json", action="store_true", help="print JSON instead of a table")
    n.set_defaults(run=_run_bench_normals)
    from app.render import bench as render_bench

    render_bench.add_parser(bsub)
    from app.scanline import bench as scanline_bench

    scanline_bench.add_parser(bsub)


def flipped_sphere(subdivisions: int, flip: float, seed: int = 0):
    """An icosphere with a seeded random fraction of its faces reversed.

    Returns (vertices (V, 3), faces (F, 3), flipped (F,) bool).
    """
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=subdivisions)
    faces = np.array(sphere.faces)
    flipped = np.random.default_rng(seed).random(len(faces)) < flip
    faces[flipped] = faces[flipped][:, ::-1]
    return np.array(sphere.vertices), faces, flipped


def _write_plain_obj(path: Path, vertices, faces) -> None:
    text = ("v %.9g %.9g %.9g\n" * len(vertices)) % tuple(vertices.ravel().tolist())
    text += ("f %d %d %d\n" * len(faces)) % tuple((faces + 1).ravel().tolist())
    path.write_text(text)


_TRIMESH_SCRIPT = """
import sys, time, trimesh
t = time.perf_counter()
m = trimesh.load(sys.argv[1], process=True)
trimesh.repair.fix_winding(m)
n = m.vertex_normals
m.export(sys.argv[2])
print(time.perf_counter() - t)
"""


def _timed_process(cmd: list[str]) -> tuple[float, float]:
    """Wall seconds and peak resident memory (MiB) of a child process."""
    import os

    t0 = time.perf_counter()
    with tempfile.TemporaryFile() as err:
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            err.seek(0)
            raise RuntimeError(f"{' '.join(cmd)} failed:\n{err.read().decode(errors='replace')}")
    return wall, usage.ru_maxrss / 1024.0


def _run_bench_normals(args) -> int:
    from app.mesh import PolygonMesh
    from app.normals import compute_normals

    rows = []
    subdivisions = args.subdivisions
    with tempfile.TemporaryDirectory(prefix="phong-bench-") as tmp:
        tmp = Path(tmp)
        for sub in sorted(subdivisions):
            vertices, faces, flipped = flipped_sphere(sub, args.flip)
            mesh = PolygonMesh.from_faces(vertices, faces)
            compute_normals(mesh)  # warm-up: compiled kernels load from their cache
            times = []
            for _ in range(args.repeat):
                t0 = time.perf_counter()
                result = compute_normals(mesh)
                times.append(time.perf_counter() - t0)
            passes = statistics.median(times)
            radial = vertices[mesh.corner_vertices]
            radial /= np.linalg.norm(radial, axis=1)[:, None]
            cos = np.clip(np.einsum("ij,ij->i", result.corner_normal, radial), -1, 1)
            worst_deg = float(np.degrees(np.arccos(cos)).max())
            src = tmp / f"sphere{sub}.obj"
            _write_plain_obj(src, vertices, faces)
            runs = [
                _timed_process([sys.executable, "-m", "app", "normals", str(src), "-o", str(tmp / f"ours{sub}.obj")])
                for _ in range(args.command_repeat)
            ]
            ours = statistics.median(r[0] for r in runs)
            ours_peak = max(r[1] for r in runs)
            row = {
                "faces": len(faces),
                "passes_seconds": passes,
                "faces_per_second": len(faces) / passes,
                "command_seconds": ours,
                "command_peak_mib": ours_peak,
                "worst_normal_error_deg": worst_deg,
                "flipped_back": bool(np.array_equal(result.flipped, flipped)),
            }
            if not args.no_trimesh:
                runs = [
                    _timed_process([sys.executable, "-c", _TRIMESH_SCRIPT, str(src), str(tmp / f"trimesh{sub}.obj")])
                    for _ in range(args.trimesh_repeat)
                ]
                theirs = statistics.median(r[0] for r in runs)
                theirs_peak = max(r[1] for r in runs)
                row["trimesh_seconds"] = theirs
                row["trimesh_peak_mib"] = theirs_peak
                row["ratio_trimesh_to_command"] = theirs / ours
            rows.append(row)
            if not args.json:
                print(_row_text(row), flush=True)
    if args.json:
        print(json.dumps({"bench": "normals", "rows": rows}, indent=2))
    return 0


def _row_text(r: dict) -> str:
    text = (
        f"{r['faces']:>9,} faces  passes {r['passes_seconds']:.3f} s "
        f"({r['faces_per_second'] / 1e6:.2f} M faces/s)  command {r['command_seconds']:.2f} s "
        f"(peak {r['command_peak_mib']:.0f} MiB)  worst {r['worst_normal_error_deg']:.4f} deg"
    )
    if "trimesh_seconds" in r:
        text += f"  trimesh {r['trimesh_seconds']:.2f} s  ratio {r['ratio_trimesh_to_command']:.1f}x"
    return text
