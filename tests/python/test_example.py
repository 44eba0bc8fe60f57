"""examples/strand_stats_and_render.py runs and writes a real picture (ctest `python_example`)."""
import pathlib
import subprocess
import sys

import numpy as np

import hairfab

EXAMPLE = pathlib.Path(__file__).parents[2] / "examples" / "strand_stats_and_render.py"


def test_example_writes_a_nontrivial_png(tmp_path):
    out = tmp_path / "stats.png"
    run = subprocess.run([sys.executable, str(EXAMPLE), "--count", "300", "--width", "96", "--height", "96",
                          "-o", str(out)], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, f"stdout:\n{run.stdout}\nstderr:\n{run.stderr}"
    assert out.is_file() and out.stat().st_size > 20_000  # three panels, not an empty canvas
    image = hairfab.read_image(out)
    assert image.shape[0] == 420 and image.shape[1] == 1300  # figsize (13, 4.2) at 100 dpi
    rgb = image[..., :3]
    # Not one flat colour: histograms, axes and the render put many colours on the canvas.
    assert rgb.std() > 0.05
    assert len(np.unique((rgb * 255).astype(np.uint8).reshape(-1, 3), axis=0)) > 200
