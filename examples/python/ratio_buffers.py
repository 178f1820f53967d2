#!/usr/bin/env python3
"""The ratio estimator's buffers from Python: try your own shadow filter (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/ratio_buffers.py scenes/glossy/glossy.gltf

Renders one ratio frame with its buffers (U, U_N, S_N, the denoised ratio), rebuilds the
image U * filter(S_N) / filter(U_N) with a plain box filter written in NumPy, and prints
the error of the raw ratio, of the box-filtered one and of penumbra's denoiser against a
reference. Everything is at pixel centres (edge_samples=0, pixel_center=True), so that the
buffers and the reference see the same points.
"""

import argparse

import numpy as np

import penumbra


def box(image, radius):
    """The mean over a (2 radius + 1)^2 window, edges clamped."""
    padded = np.pad(image, ((radius, radius), (radius, radius), (0, 0)), mode="edge")
    out = np.zeros_like(image)
    h, w = image.shape[:2]
    for dy in range(2 * radius + 1):
        for dx in range(2 * radius + 1):
            out += padded[dy:dy + h, dx:dx + w]
    return out / (2 * radius + 1) ** 2


def ratio_image(u, s_n, u_n, emission):
    """U S_N / U_N per channel, 1 where U_N <= 1e-4 U (docs/design.md), plus emission."""
    safe = u_n > 1e-4 * u
    ratio = np.where(safe, s_n / np.where(safe, u_n, 1), 1)
    return (u * ratio + emission).astype(np.float32)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--resolution", default="320x240")
    parser.add_argument("--spp", type=int, default=2, help="shadow rays per light per pixel")
    parser.add_argument("--radius", type=int, default=3, help="the box filter's radius")
    parser.add_argument("--reference-spp", type=int, default=512)
    args = parser.parse_args()
    width, height = (int(v) for v in args.resolution.lower().split("x"))
    size = dict(width=width, height=height)

    scene = penumbra.load_scene(args.scene)
    renderer = penumbra.Renderer(scene, "ratio", spp=args.spp, edge_samples=0, aovs=True, **size)
    denoised = renderer.render()
    b = renderer.aovs()
    u, u_n, s_n = b["unshadowed"], b["unshadowed_estimate"], b["shadowed_estimate"]
    # The analytic method is U plus what the surfaces emit: the emission is the difference.
    emission = penumbra.render(scene, "analytic", edge_samples=0, **size) - u

    truth = penumbra.render(scene, "reference", spp=args.reference_spp, seed=1, pixel_center=True, **size)
    candidates = {
        "raw ratio": ratio_image(u, s_n, u_n, emission),
        f"box r={args.radius} ratio": ratio_image(u, box(s_n, args.radius), box(u_n, args.radius), emission),
        "penumbra's denoiser": denoised,
    }
    print(f"{scene.path} at {width}x{height}, {args.spp} shadow rays per light per pixel")
    print(f"{'image':<22} {'relMSE':>10} {'FLIP':>8}")
    for name, image in candidates.items():
        m = penumbra.compare(image, truth)
        print(f"{name:<22} {m['relmse']['overall']:10.5f} {m['flip']['mean']:8.4f}")


if __name__ == "__main__":
    main()
