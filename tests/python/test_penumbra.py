"""Tests of the Python package penumbra (docs/python.md), run by CTest as Python.* with
PYTHONPATH=build/python, PENUMBRA_CLI (build/penumbra) and PENUMBRA_SOURCE_DIR set.

The package must render what `penumbra render` renders, bit for bit, for the same options;
give the figures of `penumbra compare --json`; raise penumbra's errors as exceptions; and
hand out arrays of the right shape and type that Python owns."""

import gc
import json
import os
import subprocess
import sys
import tempfile
import threading
import unittest

import numpy as np

import penumbra

SOURCE = os.environ.get("PENUMBRA_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("PENUMBRA_CLI", os.path.join(SOURCE, "build", "penumbra"))
CORNELL = os.path.join(SOURCE, "scenes", "cornell", "cornell.gltf")
GLOSSY = os.path.join(SOURCE, "scenes", "glossy", "glossy.gltf")
TWO_LIGHTS = os.path.join(SOURCE, "scenes", "two-lights", "two_lights.gltf")
W, H = 48, 36


def cli(*args):
    """Runs the CLI and returns its stdout; fails the test on a non-zero status."""
    result = subprocess.run([CLI, *args], capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError(f"penumbra {' '.join(args)}: status {result.returncode}: {result.stderr}")
    return result.stdout


class TempDir(unittest.TestCase):
    def setUp(self):
        self._dir = tempfile.TemporaryDirectory(prefix="penumbra_python_")
        self.dir = self._dir.name

    def tearDown(self):
        self._dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir, name)

    def cli_render(self, scene, *args):
        out = self.path("cli.exr")
        cli("render", scene, "-r", f"{W}x{H}", "-o", out, "--quiet", *args)
        return penumbra.read_image(out)

    def assertBitIdentical(self, a, b):
        self.assertEqual(a.shape, b.shape)
        self.assertEqual(a.dtype, b.dtype)
        # Bitwise, so that NaNs or -0 would count too.
        self.assertTrue(np.array_equal(a.view(np.uint32), b.view(np.uint32)),
                        f"max difference {np.max(np.abs(a - b))}")


class MatchesCli(TempDir):
    """The images of penumbra.render equal `penumbra render`'s EXR, bit for bit."""

    @classmethod
    def setUpClass(cls):
        cls.cornell = penumbra.load_scene(CORNELL)
        cls.glossy = penumbra.load_scene(GLOSSY)

    def test_ratio_default(self):
        ours = penumbra.render(self.cornell, "ratio", width=W, height=H)
        self.assertBitIdentical(ours, self.cli_render(CORNELL, "--method", "ratio"))

    def test_ratio_options(self):
        ours = penumbra.render(self.glossy, "ratio", width=W, height=H, spp=2, seed=7, sampler="sobol",
                               shadow_sampling="conditioned", edge_samples=2)
        theirs = self.cli_render(GLOSSY, "--method", "ratio", "--spp", "2", "--seed", "7", "--sampler", "sobol",
                                 "--shadow-sampling", "conditioned", "--edge-samples", "2")
        self.assertBitIdentical(ours, theirs)

    def test_ratio_undenoised_and_threads(self):
        ours = penumbra.render(self.glossy, "ratio", width=W, height=H, denoise=False, threads=1)
        self.assertBitIdentical(ours, self.cli_render(GLOSSY, "--method", "ratio", "--no-denoise"))

    def test_ratio_per_light_and_ray_budget(self):
        scene = penumbra.load_scene(TWO_LIGHTS)
        ours = penumbra.render(scene, "ratio", width=W, height=H, light_ratio="per-light")
        self.assertBitIdentical(ours, self.cli_render(TWO_LIGHTS, "--method", "ratio", "--light-ratio", "per-light"))
        ours = penumbra.render(scene, "ratio", width=W, height=H, ray_budget=3)
        self.assertBitIdentical(ours, self.cli_render(TWO_LIGHTS, "--method", "ratio", "--ray-budget", "3"))

    def test_reference(self):
        ours = penumbra.render(self.cornell, "reference", width=W, height=H, spp=8, seed=3)
        self.assertBitIdentical(ours, self.cli_render(CORNELL, "--method", "reference", "--spp", "8", "--seed", "3"))
        ours = penumbra.render(self.cornell, "reference", width=W, height=H, spp=4, shadows=False, pixel_center=True,
                               light_selection="power")
        theirs = self.cli_render(CORNELL, "--spp", "4", "--no-shadows", "--pixel-center", "--light-selection", "power")
        self.assertBitIdentical(ours, theirs)
        scene = penumbra.load_scene(TWO_LIGHTS)
        ours = penumbra.render(scene, "reference", width=W, height=H, spp=4, light_floor=0.3, lobe_selection="albedo",
                               mis="balance")
        theirs = self.cli_render(TWO_LIGHTS, "--spp", "4", "--light-floor", "0.3", "--lobe-selection", "albedo",
                                 "--mis", "balance")
        self.assertBitIdentical(ours, theirs)
        ours = penumbra.render(scene, "reference", width=W, height=H, spp=4, exact_lights=1)
        self.assertBitIdentical(ours, self.cli_render(TWO_LIGHTS, "--spp", "4", "--exact-lights", "1"))

    def test_other_methods(self):
        for method in ("analytic", "stochastic", "average-visibility", "hard-shadow"):
            with self.subTest(method=method):
                ours = penumbra.render(self.glossy, method, width=W, height=H)
                self.assertBitIdentical(ours, self.cli_render(GLOSSY, "--method", method))
        ours = penumbra.render(self.glossy, "stochastic", width=W, height=H, denoise=True)
        self.assertBitIdentical(ours, self.cli_render(GLOSSY, "--method", "stochastic", "--denoise"))

    def test_denoiser_options(self):
        ours = penumbra.render(self.glossy, width=W, height=H, denoiser={"radius": 2, "analytic_weight": 0.5})
        options = self.path("denoise.json")
        with open(options, "w") as f:
            json.dump({"radius": 2, "analytic_weight": 0.5}, f)
        self.assertBitIdentical(ours, self.cli_render(GLOSSY, "--method", "ratio", "--denoise-options", options))

    def test_temporal_frames(self):
        ours = penumbra.render(self.cornell, "ratio", width=W, height=H, frames=4)
        self.assertBitIdentical(ours, self.cli_render(CORNELL, "--method", "ratio", "--frames", "4"))
        # The same through a TemporalRenderer, one camera per call.
        temporal = penumbra.TemporalRenderer(self.cornell, width=W, height=H)
        for _ in range(4):
            frame = temporal.render(self.cornell.cameras[0])
        self.assertEqual(temporal.frames_rendered, 4)
        self.assertBitIdentical(frame, ours)
        ours = penumbra.render(self.cornell, "ratio", width=W, height=H, frames=3, jitter=False, history_limit=2, spp=2)
        theirs = self.cli_render(CORNELL, "--frames", "3", "--no-jitter", "--history-limit", "2", "--spp", "2",
                                 "--method", "ratio")
        self.assertBitIdentical(ours, theirs)

    def test_camera_path(self):
        keys = self.path("path.json")
        with open(keys, "w") as f:
            json.dump({"keys": [{"eye": [0.278, 0.273, -0.8], "target": [0.278, 0.273, 0.0]},
                                {"eye": [0.35, 0.3, -0.8], "target": [0.278, 0.273, 0.0]}]}, f)
        cameras = penumbra.load_camera_path(keys, 3, yfov=self.cornell.cameras[0].yfov)
        self.assertEqual(len(cameras), 3)
        temporal = penumbra.TemporalRenderer(self.cornell, width=W, height=H, history_limit=16)
        frames = [temporal.render(c) for c in cameras]
        cli("render", CORNELL, "-r", f"{W}x{H}", "--method", "ratio", "--frames", "3", "--camera-path", keys,
            "-o", self.path("f_%02d.exr"), "--quiet")
        for i, frame in enumerate(frames):
            self.assertBitIdentical(frame, penumbra.read_image(self.path(f"f_{i:02d}.exr")))

    def test_aovs_match_cli_layers(self):
        r = penumbra.Renderer(self.glossy, "ratio", width=W, height=H, aovs=True)
        r.render()
        aovs = r.aovs()
        for name in ("unshadowed", "unshadowed_estimate", "shadowed_estimate", "shadow_ratio",
                     "shadow_ratio_denoised", "albedo", "normal", "depth"):
            self.assertIn(name, aovs)
        out = self.path("aov.png")
        cli("render", GLOSSY, "-r", f"{W}x{H}", "--method", "ratio", "--aov", "-o", out, "--quiet")
        for name, array in aovs.items():
            if array.ndim == 2:
                continue  # one-channel side files (depth, noise, ...): read_image reads RGB or Y only
            with self.subTest(aov=name):
                self.assertBitIdentical(array, penumbra.read_image(self.path(f"aov.{name}.exr")))
        # The ratio's parts: the image is U times the denoised ratio (plus emission, none on
        # the glossy scene's visible surfaces but the light).
        self.assertEqual(aovs["unshadowed"].shape, (H, W, 3))
        self.assertEqual(aovs["depth"].shape, (H, W))


    def test_buffers_rebuild_the_raw_ratio(self):
        # U S_N / U_N from the buffers (1 where U_N <= 1e-4 U) plus the emission is the
        # undenoised ratio image at pixel centres.
        for scene in (self.cornell, self.glossy):
            with self.subTest(scene=scene.path):
                r = penumbra.Renderer(scene, "ratio", width=W, height=H, spp=2, edge_samples=0, aovs=True)
                r.render()
                b = r.aovs()
                u, s_n, u_n = b["unshadowed"], b["shadowed_estimate"], b["unshadowed_estimate"]
                emission = penumbra.render(scene, "analytic", width=W, height=H, edge_samples=0) - u
                safe = u_n > 1e-4 * u
                rebuilt = u * np.where(safe, s_n / np.where(safe, u_n, 1), 1) + emission
                raw = penumbra.render(scene, "ratio", width=W, height=H, spp=2, edge_samples=0, denoise=False)
                np.testing.assert_allclose(rebuilt, raw, rtol=1e-6, atol=1e-7)


class CompareMatchesCli(TempDir):
    """penumbra.compare returns the dict `penumbra compare --json` writes."""

    @classmethod
    def setUpClass(cls):
        cls.scene = penumbra.load_scene(CORNELL)

    def write(self, name, image):
        path = self.path(name)
        penumbra.write_image(path, image)
        return path

    def cli_json(self, *args):
        out = self.path("m.json")
        cli("compare", *args, "--json", out)
        with open(out) as f:
            return json.load(f)

    def test_files_and_arrays(self):
        candidate = penumbra.render(self.scene, "ratio", width=W, height=H)
        reference = penumbra.render(self.scene, "reference", width=W, height=H, spp=16)
        a, b = self.write("a.exr", candidate), self.write("b.exr", reference)
        theirs = self.cli_json(a, b)
        self.assertEqual(penumbra.compare(a, b), theirs)
        ours = penumbra.compare(candidate, reference)
        self.assertEqual(ours["candidate"], "<array>")
        for key in ("candidate", "reference"):
            del ours[key], theirs[key]
        self.assertEqual(ours, theirs)
        for metric in ("relmse", "mse", "rmse", "mrae", "ssim"):
            self.assertIn("overall", ours[metric])
        self.assertEqual(ours["flip"]["variant"], "hdr")

    def test_png_reference_ldr_and_mask(self):
        candidate = penumbra.render(self.scene, "stochastic", width=W, height=H)
        reference = penumbra.render(self.scene, "ratio", width=W, height=H, spp=4)
        a, b = self.write("a.png", candidate), self.write("b.png", reference)
        emission = self.write("e.exr", (reference > 0.9).astype(np.float32))
        theirs = self.cli_json(a, b, "--mask-emission", emission)
        ours = penumbra.compare(a, b, emission=emission)
        self.assertEqual(ours, theirs)
        self.assertEqual(ours["flip"]["variant"], "ldr")
        metrics, flip_map = penumbra.compare(candidate, reference, flip="ldr", error_map=True)
        self.assertEqual(flip_map.shape, (H, W))
        self.assertEqual(flip_map.dtype, np.float32)
        self.assertAlmostEqual(float(flip_map.mean()), metrics["flip"]["mean"], places=5)

    def test_grey_arrays_compare_as_rgb(self):
        image = penumbra.render(self.scene, "analytic", width=W, height=H)
        grey = image.mean(axis=2)
        truth = penumbra.render(self.scene, "reference", width=W, height=H, spp=4).mean(axis=2)
        rgb = penumbra.compare(np.repeat(grey[:, :, None], 3, axis=2), np.repeat(truth[:, :, None], 3, axis=2))
        self.assertEqual(penumbra.compare(grey, truth), rgb)
        self.assertEqual(penumbra.compare(grey[:, :, None], truth), rgb)

    def test_identical_images(self):
        image = penumbra.render(self.scene, "analytic", width=W, height=H)
        m = penumbra.compare(image, image.copy())
        self.assertEqual(m["mse"]["overall"], 0)
        self.assertEqual(m["flip"]["mean"], 0)


class Errors(TempDir):
    """Bad files raise penumbra.InputError, bad values ValueError, with penumbra's message."""

    @classmethod
    def setUpClass(cls):
        cls.scene = penumbra.load_scene(CORNELL)

    def test_bad_files(self):
        with self.assertRaisesRegex(penumbra.InputError, "missing.gltf"):
            penumbra.load_scene(self.path("missing.gltf"))
        broken = self.path("broken.gltf")
        with open(broken, "w") as f:
            f.write("{ not json")
        with self.assertRaisesRegex(penumbra.InputError, "broken.gltf"):
            penumbra.load_scene(broken)
        with self.assertRaises(penumbra.InputError):
            penumbra.load_scene(self.dir)  # a folder
        with self.assertRaisesRegex(penumbra.InputError, "missing.exr"):
            penumbra.read_image(self.path("missing.exr"))
        with self.assertRaisesRegex(penumbra.InputError, "no_folder"):
            penumbra.write_image(self.path("no_folder/x.exr"), np.zeros((2, 2, 3), np.float32))
        with self.assertRaises(penumbra.InputError):
            penumbra.load_camera_path(self.path("missing.json"), 4)
        self.assertTrue(issubclass(penumbra.InputError, RuntimeError))

    def test_bad_options(self):
        bad = [
            dict(method="nonsense"), dict(spp=0), dict(width=10), dict(width=0, height=10), dict(camera=3),
            dict(camera="front"), dict(sampler="pink"), dict(shadow_sampling="x"), dict(light_ratio="x"),
            dict(method="analytic", spp=4), dict(method="reference", denoise=True), dict(shadows=False),
            dict(method="reference", edge_samples=2), dict(ray_budget=2, spp=2), dict(threads=0),
            dict(denoiser={"radius": -1}), dict(method="reference", light_selection="x"), dict(frames=-1),
            dict(frames=2, method="reference"), dict(history_limit=4), dict(mis="balance"), dict(light_floor=0.2),
            dict(method="reference", light_selection="power", light_floor=0.2), dict(method="reference", mis="x"),
            dict(method="reference", light_floor=2.0), dict(method="reference", lobe_selection="x"),
            dict(exact_lights=4), dict(method="reference", exact_lights=0),
            dict(method="reference", light_selection="power", exact_lights=4),
        ]
        for options in bad:
            with self.subTest(options=options), self.assertRaises(ValueError):
                options = dict(options)
                method = options.pop("method", "ratio")
                if "width" not in options and "height" not in options:
                    options.update(width=W, height=H)
                penumbra.render(self.scene, method, **options)

    def test_bad_denoiser_key(self):
        with self.assertRaises(ValueError) as caught:
            penumbra.Renderer(self.scene, width=W, height=H, denoiser={"radiuss": 2})
        self.assertIn("radiuss", str(caught.exception))

    def test_bad_arrays(self):
        image = np.zeros((4, 4, 3), np.float32)
        with self.assertRaises(ValueError):
            penumbra.write_image(self.path("x.tiff"), image)
        with self.assertRaises(ValueError):
            penumbra.write_image(self.path("x.exr"), np.zeros((4, 4, 2), np.float32))
        with self.assertRaises(ValueError):
            penumbra.write_image(self.path("x.exr"), np.zeros(4, np.float32))
        with self.assertRaises(ValueError):
            penumbra.write_image(self.path("x.png"), image, layers={"u": image})
        with self.assertRaises(penumbra.InputError):
            penumbra.compare(image, np.zeros((5, 4, 3), np.float32))  # sizes differ
        with self.assertRaises(penumbra.InputError):
            nan = image.copy()
            nan[1, 2, 0] = np.nan
            penumbra.compare(nan, image)
        with self.assertRaises(ValueError):
            penumbra.compare(image, image, flip="sdr")

    def test_aovs_need_the_option_and_a_render(self):
        r = penumbra.Renderer(self.scene, width=W, height=H)
        with self.assertRaises(ValueError):
            r.aovs()
        self.assertIsNone(r.stats)
        r = penumbra.Renderer(self.scene, width=W, height=H, aovs=True)
        with self.assertRaises(ValueError):
            r.aovs()
        with self.assertRaises(ValueError):
            penumbra.TemporalRenderer(self.scene, "reference", width=W, height=H)


class Arrays(TempDir):
    """Arrays are float32 H x W x 3 copies that outlive their renderer and scene."""

    def test_shape_dtype_ownership(self):
        scene = penumbra.load_scene(CORNELL)
        r = penumbra.Renderer(scene, "ratio", width=W, height=H, aovs=True)
        first = r.render()
        self.assertEqual(first.shape, (H, W, 3))
        self.assertEqual(first.dtype, np.float32)
        self.assertTrue(first.flags.c_contiguous and first.flags.owndata and first.flags.writeable)
        saved = first.copy()
        aovs = r.aovs()
        second = r.render(penumbra.Camera.look_at((0.2, 0.3, -0.6), (0.278, 0.273, 0.3)))
        self.assertFalse(np.array_equal(first, second))
        self.assertTrue(np.array_equal(first, saved), "a later render changed an earlier array")
        first[:] = 0  # writing to a returned array touches nothing of penumbra's
        self.assertFalse(np.array_equal(aovs["unshadowed"], r.aovs()["unshadowed"]))  # aovs() of the second render
        del r, scene
        gc.collect()
        self.assertTrue(np.isfinite(second).all() and second.max() > 0)
        self.assertTrue(np.isfinite(aovs["shadow_ratio"]).all())

    def test_scene_properties(self):
        scene = penumbra.load_scene(CORNELL)
        self.assertEqual(scene.light_count, 1)
        light = scene.lights[0]
        self.assertEqual(len(light["vertices"]), 4)  # the Cornell box's quad
        self.assertGreater(light["area"], 0)
        self.assertTrue(all(c > 0 for c in light["radiance"]))
        self.assertGreater(scene.triangle_count, 10)
        self.assertEqual(len(scene.cameras), 1)
        lo, hi = scene.bounds
        self.assertTrue(all(l < h for l, h in zip(lo, hi)))
        c = scene.cameras[0]
        self.assertAlmostEqual(float(np.dot(c.forward, c.up)), 0, places=5)
        r = penumbra.Renderer(scene, "reference")
        self.assertEqual(r.spp, 64)
        self.assertEqual(r.size, (512, 512))

    def test_light_shapes_and_textures(self):
        scene = penumbra.load_scene(os.path.join(SOURCE, "scenes", "round-lights", "round_lights.json"))
        types = [light["type"] for light in scene.lights]
        self.assertEqual(types, ["polygon", "disk", "sphere", "tube"])
        quad = scene.lights[0]
        self.assertEqual(quad["texture_size"], (48, 32))  # stained_glass.png
        # The mean radiance is the scale times the texture's mean: dimmer than the scale.
        self.assertTrue(all(0 < m < r for m, r in zip(quad["mean_radiance"], quad["radiance"])))
        self.assertNotIn("texture_size", scene.lights[1])
        self.assertEqual(scene.lights[1]["mean_radiance"], scene.lights[1]["radiance"])

    def test_image_files(self):
        rng = np.random.default_rng(1)
        image = rng.random((5, 7, 3), dtype=np.float32) * 4
        path = self.path("x.exr")
        penumbra.write_image(path, image, layers={"depth": image[:, :, 0], "normal": image})
        back = penumbra.read_image(path)
        self.assertTrue(np.array_equal(back, image))
        # Any array that converts: float64, non-contiguous views.
        penumbra.write_image(path, image.astype(np.float64)[:, ::-1])
        self.assertTrue(np.array_equal(penumbra.read_image(path), image[:, ::-1]))
        png = self.path("x.png")
        penumbra.write_image(png, image / 4, exposure=0)
        self.assertLess(np.max(np.abs(penumbra.read_image(png) - image / 4)), 0.02)  # 8-bit sRGB

    def test_render_releases_the_gil(self):
        scene = penumbra.load_scene(GLOSSY)
        renderer = penumbra.Renderer(scene, "reference", width=96, height=72, spp=16, threads=1)
        renderer.render()  # the BVH is built
        worker = threading.Thread(target=renderer.render)
        count = 0
        worker.start()
        while worker.is_alive():
            count += 1
        worker.join()
        # With the GIL held through the render this loop would hardly run at all.
        self.assertGreater(count, 20000)


    def test_threads_render_what_one_thread_does(self):
        scene = penumbra.load_scene(GLOSSY)
        methods = ("ratio", "reference", "stochastic")
        alone = [penumbra.render(scene, m, width=W, height=H) for m in methods]
        renderers = [penumbra.Renderer(scene, m, width=W, height=H) for m in methods]
        shared = penumbra.Renderer(scene, "ratio", width=W, height=H)  # one renderer, two threads
        jobs = [r.render for r in renderers] + [shared.render, shared.render]
        out = [None] * len(jobs)
        threads = [threading.Thread(target=lambda i=i: out.__setitem__(i, jobs[i]())) for i in range(len(jobs))]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        for got, want in zip(out, alone + [alone[0], alone[0]]):
            self.assertTrue(np.array_equal(got, want))


class Example(unittest.TestCase):
    def test_equal_time_example(self):
        script = os.path.join(SOURCE, "examples", "python", "equal_time.py")
        result = subprocess.run([sys.executable, script, CORNELL, "--resolution", "48x36", "--reference-spp", "64"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("ratio", result.stdout)
        self.assertIn("relMSE", result.stdout)

    def test_ratio_buffers_example(self):
        script = os.path.join(SOURCE, "examples", "python", "ratio_buffers.py")
        result = subprocess.run([sys.executable, script, GLOSSY, "--resolution", "48x36", "--reference-spp", "32"],
                                capture_output=True, text=True)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("penumbra's denoiser", result.stdout)


if __name__ == "__main__":
    unittest.main()
