"""penumbra from Python: Heitz, Hill & McGuire 2018's ratio estimator and its references.

    import penumbra
    scene = penumbra.load_scene("scenes/cornell/cornell.gltf")
    image = penumbra.render(scene, "ratio", width=320, height=240)        # float32 H x W x 3
    truth = penumbra.render(scene, "reference", width=320, height=240, spp=1024)
    print(penumbra.compare(image, truth)["relmse"]["mean"])

Images are float32 NumPy arrays, H x W x 3 (H x W for one channel), row 0 at the top,
linear Rec.709 radiance; every array returned is a copy that Python owns. Renders release
the GIL. Bad files raise penumbra.InputError (a RuntimeError), bad option values ValueError,
each with penumbra's message. The same options give the same images as `penumbra render`,
bit for bit, and compare() gives the figures of `penumbra compare --json`. docs/python.md.
"""

import os as _os

from ._core import (
    Camera,
    InputError,
    Renderer,
    Scene,
    TemporalRenderer,
    __version__,
    load_camera_path,
    load_scene,
    read_image,
    write_image,
)

__all__ = [
    "Camera", "InputError", "Renderer", "Scene", "TemporalRenderer", "METHODS",
    "load_scene", "load_camera_path", "render", "compare", "read_image", "write_image",
]

#: The methods of Renderer (and `penumbra render --method`); TemporalRenderer takes the last four.
METHODS = ("reference", "analytic", "ratio", "stochastic", "average-visibility", "hard-shadow")


def render(scene, method="ratio", *, frames=0, camera=None, history_limit=None, jitter=True, **options):
    """Renders one image of scene and returns it (float32 H x W x 3, linear radiance).

    The same as `penumbra render SCENE --method METHOD ...` with the same options (see
    Renderer for them: width, height, spp, seed, denoise, sampler, ...). frames=K > 0
    accumulates K jittered frames from one camera (TemporalRenderer; `--frames K`) and
    returns the last; history_limit and jitter are then TemporalRenderer's (default: no
    limit, jittered). For the buffers of the ratio (U, U_N, S_N, the denoised ratio), make a
    Renderer with aovs=True and call its aovs() after render().
    """
    if isinstance(scene, (str, _os.PathLike)):
        scene = load_scene(scene)
    if not isinstance(frames, int) or frames < 0:
        raise ValueError(f"frames must be a non-negative integer, not {frames!r}")
    if frames == 0:
        if history_limit is not None or jitter is not True:
            raise ValueError("history_limit and jitter are options of frames=K")
        return Renderer(scene, method, camera=camera, **options).render()
    temporal = TemporalRenderer(scene, method, camera=camera, history_limit=history_limit or 0,
                                jitter=jitter, **options)
    for _ in range(frames):
        image = temporal.render()
    return image


def compare(candidate, reference, *, emission=None, flip="auto", pixels_per_degree=None, error_map=False):
    """Measures candidate against reference: the dict `penumbra compare --json` writes.

    candidate, reference (and emission): arrays (H x W x 3 or H x W) or image file paths.
    Keys: candidate, reference (the paths, or "<array>"), width, height, pixels,
    mean_candidate, mean_reference, rmse, mse, relmse, mrae, ssim (each {R, G, B, overall}
    as in docs/compare.md) and flip ({variant, mean, weighted_median, ...}).
    emission: leave out the pixels where this image is non-zero (`--mask-emission`).
    flip: 'hdr', 'ldr' or 'auto' (HDR-FLIP unless the reference is a .png file; arrays: HDR).
    error_map=True returns (metrics, flip_map), the per-pixel FLIP error as an H x W array.
    """
    kwargs = {} if pixels_per_degree is None else {"pixels_per_degree": float(pixels_per_degree)}
    return _core._compare(candidate, reference, emission=emission, flip=flip, error_map=error_map, **kwargs)


from . import _core  # noqa: E402  (after the public names, for compare())
