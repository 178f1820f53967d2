#!/usr/bin/env python3
"""The ratio estimator against plain Monte Carlo at equal time, from Python (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/equal_time.py scenes/cornell/cornell.gltf

Renders a Monte Carlo reference (--reference-spp samples, its own seed), then the ratio
estimator (1 shadow ray per light per pixel, denoised) and plain Monte Carlo with as many
samples per pixel as fit in the ratio's time, and prints each one's time and error against
the reference (relMSE and FLIP, as `penumbra compare`). --write DIR also writes the images.
"""

import argparse
import os
import time

import penumbra


def timed(renderer, repeats):
    """The image and the fastest of `repeats` renders' wall time in ms (the first render,
    which builds the scene's BVH, is not timed)."""
    image = renderer.render()
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        image = renderer.render()
        best = min(best, (time.perf_counter() - start) * 1000)
    return image, best


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--resolution", default="320x240", help="WxH (default 320x240)")
    parser.add_argument("--reference-spp", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=3, help="timed renders per method (the fastest counts)")
    parser.add_argument("--write", metavar="DIR", help="also write reference.exr, ratio.exr, monte_carlo.exr")
    args = parser.parse_args()
    width, height = (int(v) for v in args.resolution.lower().split("x"))

    scene = penumbra.load_scene(args.scene)
    print(f"{scene.path}: {scene.triangle_count} triangles, {scene.light_count} lights, {width}x{height}")
    size = dict(width=width, height=height)
    reference = penumbra.render(scene, "reference", spp=args.reference_spp, seed=1, **size)

    ratio, ratio_ms = timed(penumbra.Renderer(scene, "ratio", **size), args.repeats)
    _, one_sample_ms = timed(penumbra.Renderer(scene, "reference", spp=1, **size), args.repeats)
    spp = max(1, round(ratio_ms / one_sample_ms))
    monte_carlo, monte_carlo_ms = timed(penumbra.Renderer(scene, "reference", spp=spp, **size), args.repeats)

    print(f"{'method':<24} {'ms':>8} {'relMSE':>10} {'FLIP':>8}")
    for name, image, ms in ((f"ratio, 1 ray, denoised", ratio, ratio_ms),
                            (f"Monte Carlo, {spp} spp", monte_carlo, monte_carlo_ms)):
        metrics = penumbra.compare(image, reference)
        print(f"{name:<24} {ms:8.1f} {metrics['relmse']['overall']:10.5f} {metrics['flip']['mean']:8.4f}")
    if args.write:
        os.makedirs(args.write, exist_ok=True)
        for name, image in (("reference", reference), ("ratio", ratio), ("monte_carlo", monte_carlo)):
            penumbra.write_image(os.path.join(args.write, name + ".exr"), image)


if __name__ == "__main__":
    main()
