#!/usr/bin/env python3
"""Side-by-side previews for docs/printable.md: strands | default method | voxel baseline.

For each input, the strands (dual-scattering hair render), the mesh of
`hairfab printable` with its defaults, and the strong voxel baseline
(Chen et al. Fig. 9b), all three from one camera framed on the strands,
written as one PNG per input into OUT_DIR.

    PYTHONPATH=build/python python3 scripts/printable_previews.py docs/images
"""
import os
import sys

import numpy as np
from PIL import Image

import hairfab

SHARED = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "shared", "data", "hair")
WIDTH, HEIGHT = 360, 420


def inputs():
    """(name, strands, head mesh or None): two shared files and a generated hairstyle."""
    out = []
    for hair, head in (("sintel.tfx", "sintel_head.obj"), ("Bangs_100.data", "Bangs_head.ply")):
        path = os.path.join(SHARED, hair)
        if os.path.exists(path):
            out.append((hair.split(".")[0], hairfab.read_strands(path),
                        hairfab.read_mesh(os.path.join(SHARED, head))))
    out.append(("curly-5k", hairfab.generate(style="curly", count=5000, seed=101), hairfab.head_mesh(64)))
    return out


def camera_for(strands):
    """A camera looking at the strands from the front-left, framing their bounding box."""
    points = np.asarray(strands.points)
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, size = (lo + hi) / 2, float(np.linalg.norm(hi - lo))
    direction = np.array([-0.5, 0.15, 1.0])
    eye = centre + direction / np.linalg.norm(direction) * size * 2.0
    return hairfab.Camera.look_at(eye.tolist(), centre.tolist(), fov=30.0, width=WIDTH, height=HEIGHT)


def to_srgb8(rgb):
    return (np.clip(hairfab.linear_to_srgb(rgb), 0, 1) * 255 + 0.5).astype(np.uint8)


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else "docs/images"
    os.makedirs(out_dir, exist_ok=True)
    hairfab.set_log_level("error")
    for name, strands, head in inputs():
        camera = camera_for(strands)
        # Fibres 1/2000 of the hairstyle's size: visible at this resolution
        # whatever the file's unit (Bangs_100's "cm" are not centimetres).
        points = np.asarray(strands.points)
        radius = float(np.linalg.norm(points.max(axis=0) - points.min(axis=0))) / 2000
        panels = [to_srgb8(hairfab.render(strands, camera=camera, scene={"radius": radius}))]
        for method in (None, "voxel"):
            kwargs = {"method": method} if method else {}
            mesh, report = hairfab.printable(strands, head, **kwargs)
            print(f"{name} {method or 'default'}: {mesh.num_faces} faces, "
                  f"mean {report['metrics']['mean_distance_mm']:.2f} mm", flush=True)
            panels.append(to_srgb8(hairfab.render(mesh, camera=camera)))
        path = os.path.join(out_dir, f"printable_{name}.png")
        Image.fromarray(np.concatenate(panels, axis=1)).save(path, optimize=True)
        print("wrote", path)


if __name__ == "__main__":
    main()
