#!/usr/bin/env python3
"""Strand statistics and a render of a hairstyle, side by side, in one PNG.

    PYTHONPATH=build/python /usr/bin/python3 examples/strand_stats_and_render.py -o stats.png
    ... examples/strand_stats_and_render.py ../shared/data/hair/sintel.tfx -o sintel.png

Without an input file a procedural hairstyle is generated on the built-in head
(hairfab.generate). Left: the histogram of strand lengths; middle: the
histogram of per-strand mean curvature (the discrete turning angle per unit
length, strands/strand_stats.h); right: the hairstyle rendered with flash
lighting (dual scattering, Zinke et al. 2008, with Marschner fibres).
"""
import argparse

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hairfab  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", nargs="?", help="strand file (any hairfab format); default: generate one")
    parser.add_argument("--style", default="wavy", help="style of the generated hairstyle")
    parser.add_argument("--count", type=int, default=3000, help="strands of the generated hairstyle")
    parser.add_argument("--width", type=int, default=320, help="render width in pixels")
    parser.add_argument("--height", type=int, default=320, help="render height in pixels")
    parser.add_argument("--view", default="front", help="front, back, left, right or top")
    parser.add_argument("-o", "--output", default="strand_stats.png", help="the PNG to write")
    args = parser.parse_args()

    if args.input:
        strands = hairfab.read_strands(args.input)
        head = None
        title = args.input
    else:
        strands = hairfab.generate(style=args.style, count=args.count, seed=1)
        head = hairfab.head_mesh(resolution=32)
        title = f"generated {args.style}, {args.count} strands"

    measures = hairfab.measure(strands)  # one entry per strand
    stats = hairfab.stats(strands)
    unit = strands.unit if strands.unit != "unknown" else "units"
    image = hairfab.render(strands, head=head, view=args.view, width=args.width, height=args.height)

    fig, (ax_len, ax_curv, ax_img) = plt.subplots(1, 3, figsize=(13, 4.2))
    ax_len.hist(measures["length"], bins=40, color="#8a5a2b")
    ax_len.axvline(stats["strand_length.median"], color="k", linestyle="--", label="median")
    ax_len.set(xlabel=f"strand length ({unit})", ylabel="strands", title="length")
    ax_len.legend()
    curvature = measures["mean_curvature"][measures["num_curvature_points"] > 0]
    ax_curv.hist(curvature, bins=40, color="#4d6f8f")
    ax_curv.set(xlabel=f"mean curvature (1/{unit})", ylabel="strands", title="curvature")
    # The render is linear radiance: encode it as sRGB for display.
    ax_img.imshow(hairfab.linear_to_srgb(image))
    ax_img.set(title=f"render ({args.view})")
    ax_img.axis("off")
    fig.suptitle(f"{title}: {stats['num_strands']:.0f} strands, {stats['num_points']:.0f} points")
    fig.tight_layout()
    fig.savefig(args.output, dpi=100)
    print(f"wrote {args.output}: median length {np.median(measures['length']):.3g} {unit}, "
          f"mean curvature {np.mean(curvature):.3g} 1/{unit}")


if __name__ == "__main__":
    main()
