#!/usr/bin/env python3
"""Writes penumbra's bundled glTF 2.0 scenes (run from anywhere; outputs beside this file).

  cornell/cornell.gltf       the measured Cornell box, one ceiling quad light (the default scene)
  glossy/glossy.gltf         rough GGX metal floor, sphere and box occluders, one large tilted light
  two-lights/two_lights.gltf a room with mixed materials and two coloured quad lights
  many-lights/many_lights.gltf a hall lit by 16 small coloured quads (for `penumbra bench`)
  many-lights/many_lights_64.gltf, many_lights_256.gltf the same hall under 8 x 8 and 16 x 16
                             grids of smaller lights of the same total power (the reference's
                             light selection, docs/methods.md)

Buffers are embedded as base64 data URIs, so each scene is one file. Every quad is
fan-triangulated (0,1,2),(0,2,3); lights emit along their counter-clockwise normal.
"""
import base64
import json
import math
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))


def sub(a, b): return [a[i] - b[i] for i in range(3)]
def add(a, b): return [a[i] + b[i] for i in range(3)]
def scale(a, s): return [x * s for x in a]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def dot(a, b): return sum(a[i] * b[i] for i in range(3))
def normalize(a):
    n = math.sqrt(dot(a, a))
    return [x / n for x in a]


class GltfWriter:
    def __init__(self, note):
        self.bin = bytearray()
        self.g = {"asset": {"version": "2.0", "generator": "penumbra scenes/make_scenes.py", "extras": {"note": note}},
                  "extensionsUsed": ["KHR_materials_emissive_strength", "KHR_materials_specular"],
                  "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "materials": [],
                  "accessors": [], "bufferViews": [], "buffers": [], "cameras": []}

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.g["bufferViews"].append({"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.g["bufferViews"]) - 1

    def _accessor(self, values, kind):
        if kind == "VEC3":
            data = b"".join(struct.pack("<3f", *v) for v in values)
            view = self._view(data, 34962)
            lo = [min(v[i] for v in values) for i in range(3)]
            hi = [max(v[i] for v in values) for i in range(3)]
            self.g["accessors"].append({"bufferView": view, "componentType": 5126, "count": len(values),
                                        "type": "VEC3", "min": lo, "max": hi})
        else:
            data = b"".join(struct.pack("<I", i) for i in values)
            view = self._view(data, 34963)
            self.g["accessors"].append({"bufferView": view, "componentType": 5125, "count": len(values), "type": "SCALAR"})
        return len(self.g["accessors"]) - 1

    def material(self, name, base=(0.8, 0.8, 0.8), metallic=0.0, roughness=1.0, specular=None, emission=None,
                 double_sided=True):
        m = {"name": name, "doubleSided": double_sided,
             "pbrMetallicRoughness": {"baseColorFactor": list(base) + [1.0], "metallicFactor": metallic,
                                      "roughnessFactor": roughness}}
        ext = {}
        if specular is not None:
            ext["KHR_materials_specular"] = {"specularFactor": specular}
        if emission is not None:
            strength = max(emission)
            m["emissiveFactor"] = [c / strength for c in emission]
            ext["KHR_materials_emissive_strength"] = {"emissiveStrength": strength}
        if ext:
            m["extensions"] = ext
        self.g["materials"].append(m)
        return len(self.g["materials"]) - 1

    def mesh(self, name, polygons, material, smooth_normals=None, triangles=None):
        """polygons: list of vertex lists (fan-triangulated, flat shaded), or explicit triangles + normals."""
        positions, normals, indices = [], [], []
        if triangles is not None:
            positions, normals, indices = triangles[0], smooth_normals, triangles[1]
        else:
            for poly in polygons:
                n = normalize(cross(sub(poly[1], poly[0]), sub(poly[2], poly[0])))
                base = len(positions)
                positions += poly
                normals += [n] * len(poly)
                for k in range(1, len(poly) - 1):
                    indices += [base, base + k, base + k + 1]
        prim = {"attributes": {"POSITION": self._accessor(positions, "VEC3"), "NORMAL": self._accessor(normals, "VEC3")},
                "indices": self._accessor(indices, "SCALAR"), "material": material}
        self.g["meshes"].append({"name": name, "primitives": [prim]})
        self.g["nodes"].append({"name": name, "mesh": len(self.g["meshes"]) - 1})
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def camera(self, name, eye, target, yfov_deg, aspect):
        f = normalize(sub(target, eye))
        r = normalize(cross(f, [0, 1, 0]))
        u = cross(r, f)
        # Rotation whose columns are (right, up, -forward): the glTF camera looks down -Z.
        m = [[r[0], u[0], -f[0]], [r[1], u[1], -f[1]], [r[2], u[2], -f[2]]]
        tr = m[0][0] + m[1][1] + m[2][2]
        if tr > 0:
            s = math.sqrt(tr + 1) * 2
            q = [(m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s, s / 4]
        elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
            s = math.sqrt(1 + m[0][0] - m[1][1] - m[2][2]) * 2
            q = [s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s, (m[2][1] - m[1][2]) / s]
        elif m[1][1] > m[2][2]:
            s = math.sqrt(1 + m[1][1] - m[0][0] - m[2][2]) * 2
            q = [(m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s, (m[0][2] - m[2][0]) / s]
        else:
            s = math.sqrt(1 + m[2][2] - m[0][0] - m[1][1]) * 2
            q = [(m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4, (m[1][0] - m[0][1]) / s]
        self.g["cameras"].append({"name": name, "type": "perspective",
                                  "perspective": {"yfov": math.radians(yfov_deg), "aspectRatio": aspect,
                                                  "znear": 0.001, "zfar": 1000}})
        self.g["nodes"].append({"name": name, "camera": len(self.g["cameras"]) - 1, "translation": eye, "rotation": q})
        self.g["scenes"][0]["nodes"].append(len(self.g["nodes"]) - 1)

    def write(self, path):
        self.g["buffers"] = [{"byteLength": len(self.bin),
                              "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            json.dump(self.g, f, indent=1)
            f.write("\n")


def quad_light(w, name, centre, edge_u, edge_v, radiance):
    """A one-sided rectangle emitting along edge_u x edge_v."""
    c0 = sub(centre, scale(add(edge_u, edge_v), 0.5))
    poly = [c0, add(c0, edge_u), add(add(c0, edge_u), edge_v), add(c0, edge_v)]
    m = w.material("emitter_" + name, base=(0, 0, 0), specular=0.0, emission=radiance, double_sided=False)
    w.mesh(name, [poly], m)


def box(centre, size, yaw_deg):
    """Closed box polygons (outward normals, CCW seen from outside)."""
    cx, cy, cz = centre
    hx, hy, hz = [s / 2 for s in size]
    a = math.radians(yaw_deg)
    ca, sa = math.cos(a), math.sin(a)
    def p(x, y, z):
        return [cx + ca * x + sa * z, cy + y, cz - sa * x + ca * z]
    v = {(i, j, k): p(i * hx, j * hy, k * hz) for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)}
    faces = [[(-1, 1, -1), (-1, 1, 1), (1, 1, 1), (1, 1, -1)],      # top (+y)
             [(-1, -1, -1), (1, -1, -1), (1, -1, 1), (-1, -1, 1)],  # bottom (-y)
             [(1, -1, -1), (1, 1, -1), (1, 1, 1), (1, -1, 1)],      # +x
             [(-1, -1, -1), (-1, -1, 1), (-1, 1, 1), (-1, 1, -1)],  # -x
             [(-1, -1, 1), (1, -1, 1), (1, 1, 1), (-1, 1, 1)],      # +z
             [(-1, -1, -1), (-1, 1, -1), (1, 1, -1), (1, -1, -1)]]  # -z
    return [[v[k] for k in f] for f in faces]


def sphere(centre, radius, rings=24, segments=48):
    positions, normals, indices = [], [], []
    for i in range(rings + 1):
        th = math.pi * i / rings
        for j in range(segments + 1):
            ph = 2 * math.pi * j / segments
            n = [math.sin(th) * math.cos(ph), math.cos(th), -math.sin(th) * math.sin(ph)]
            positions.append(add(centre, scale(n, radius)))
            normals.append(n)
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            if i > 0:
                indices += [a, b, a + 1]
            if i < rings - 1:
                indices += [a + 1, b, b + 1]
    return positions, normals, indices


def cornell():
    w = GltfWriter("penumbra's Cornell box: the measured geometry (mm to m), direct light only")
    white = w.material("white", base=(0.725, 0.71, 0.68), specular=0.0)
    red = w.material("red", base=(0.63, 0.065, 0.05), specular=0.0)
    green = w.material("green", base=(0.14, 0.45, 0.091), specular=0.0)
    mm = lambda *v: [x / 1000 for x in v]
    # Corners in glTF axes: x = left-right (mirrored), y up, z depth (camera at -z looking +z).
    w.mesh("floor", [[mm(552.8, 0, 0), mm(0, 0, 0), mm(0, 0, 559.2), mm(549.6, 0, 559.2)]], white)
    w.mesh("ceiling", [[mm(556, 548.8, 0), mm(556, 548.8, 559.2), mm(0, 548.8, 559.2), mm(0, 548.8, 0)]], white)
    w.mesh("back_wall", [[mm(549.6, 0, 559.2), mm(0, 0, 559.2), mm(0, 548.8, 559.2), mm(556, 548.8, 559.2)]], white)
    w.mesh("right_wall", [[mm(0, 0, 559.2), mm(0, 0, 0), mm(0, 548.8, 0), mm(0, 548.8, 559.2)]], green)
    w.mesh("left_wall", [[mm(552.8, 0, 0), mm(549.6, 0, 559.2), mm(556, 548.8, 559.2), mm(556, 548.8, 0)]], red)
    short = [[mm(130, 165, 65), mm(82, 165, 225), mm(240, 165, 272), mm(290, 165, 114)],
             [mm(290, 0, 114), mm(290, 165, 114), mm(240, 165, 272), mm(240, 0, 272)],
             [mm(130, 0, 65), mm(130, 165, 65), mm(290, 165, 114), mm(290, 0, 114)],
             [mm(82, 0, 225), mm(82, 165, 225), mm(130, 165, 65), mm(130, 0, 65)],
             [mm(240, 0, 272), mm(240, 165, 272), mm(82, 165, 225), mm(82, 0, 225)]]
    tall = [[mm(423, 330, 247), mm(265, 330, 296), mm(314, 330, 456), mm(472, 330, 406)],
            [mm(423, 0, 247), mm(423, 330, 247), mm(472, 330, 406), mm(472, 0, 406)],
            [mm(472, 0, 406), mm(472, 330, 406), mm(314, 330, 456), mm(314, 0, 456)],
            [mm(314, 0, 456), mm(314, 330, 456), mm(265, 330, 296), mm(265, 0, 296)],
            [mm(265, 0, 296), mm(265, 330, 296), mm(423, 330, 247), mm(423, 0, 247)]]
    w.mesh("short_block", short, white)
    w.mesh("tall_block", tall, white)
    # The light, 0.5 mm below the ceiling, facing down.
    quad_light(w, "ceiling_light", mm(278, 548.3, 279.5), mm(130, 0, 0), mm(0, 0, 105), (17, 12, 4))
    w.camera("camera", [0.278, 0.273, -0.8], [0.278, 0.273, 0.0], 39.3077, 1.0)
    w.write(os.path.join(HERE, "cornell", "cornell.gltf"))


def glossy():
    w = GltfWriter("penumbra's glossy scene: shadows inside a glossy highlight")
    floor = w.material("floor_ggx", base=(1, 1, 1), metallic=1.0, roughness=0.3)
    grey = w.material("sphere_diffuse", base=(0.7, 0.7, 0.7), specular=0.0)
    tan = w.material("box_diffuse", base=(0.6, 0.55, 0.5), specular=0.0)
    w.mesh("floor", [[[-3, 0, 3], [3, 0, 3], [3, 0, -3], [-3, 0, -3]]], floor)
    w.mesh("sphere", None, grey, *(lambda s: (s[1], (s[0], s[2])))(sphere([-0.35, 0.3, 0.2], 0.3)))
    w.mesh("box", box([0.45, 0.2, 0.4], [0.4, 0.4, 0.4], 25), tan)
    tilt = math.radians(36.4)
    quad_light(w, "key_light", [0, 1.4, -1.3], [1.2, 0, 0], [0, 0.6 * math.cos(tilt), 0.6 * math.sin(tilt)], (5, 5, 5))
    w.camera("camera", [0, 1.1, 2.6], [0, 0.15, -0.2], 38.0, 1.0)
    w.write(os.path.join(HERE, "glossy", "glossy.gltf"))


def two_lights():
    w = GltfWriter("penumbra's two-light room: mixed materials, a warm and a cool light")
    wall = w.material("plaster", base=(0.75, 0.75, 0.72), specular=0.0)
    floor = w.material("varnished_wood", base=(0.45, 0.3, 0.18), roughness=0.35)
    gold = w.material("rough_gold", base=(1.0, 0.78, 0.34), metallic=1.0, roughness=0.45)
    plastic = w.material("blue_plastic", base=(0.1, 0.25, 0.7), roughness=0.2)
    chalk = w.material("chalk", base=(0.85, 0.85, 0.85), specular=0.0)
    s = 2.0
    w.mesh("floor", [[[-s, 0, s], [s, 0, s], [s, 0, -s], [-s, 0, -s]]], floor)
    w.mesh("walls", [[[-s, 0, -s], [s, 0, -s], [s, 2.5, -s], [-s, 2.5, -s]],
                     [[-s, 0, s], [-s, 0, -s], [-s, 2.5, -s], [-s, 2.5, s]],
                     [[s, 0, -s], [s, 0, s], [s, 2.5, s], [s, 2.5, -s]],
                     [[-s, 2.5, -s], [s, 2.5, -s], [s, 2.5, s], [-s, 2.5, s]]], wall)
    w.mesh("gold_box", box([-0.7, 0.35, -0.4], [0.7, 0.7, 0.7], 20), gold)
    w.mesh("plastic_sphere", None, plastic, *(lambda q: (q[1], (q[0], q[2])))(sphere([0.6, 0.45, -0.1], 0.45)))
    w.mesh("pillar", box([0.1, 0.8, -1.3], [0.3, 1.6, 0.3], 0), chalk)
    quad_light(w, "warm_light", [-1.0, 2.45, 0.2], [0.8, 0, 0], [0, 0, 0.5], (12, 8, 4))
    # A cool light on the right wall, tilted towards the room.
    quad_light(w, "cool_light", [1.95, 1.5, -0.5], [0, 0, 0.9], [0, 0.5, 0], (3, 6, 12))
    w.camera("camera", [0.0, 1.3, 3.4], [0.0, 0.6, -0.5], 45.0, 16 / 9)
    w.write(os.path.join(HERE, "two-lights", "two_lights.gltf"))


def many_lights_hall(w):
    """The hall's geometry (walls, floor, pillars, copper), without lights; returns its height."""
    wall = w.material("plaster", base=(0.7, 0.7, 0.68), specular=0.0)
    floor = w.material("polished_stone", base=(0.35, 0.35, 0.38), roughness=0.25)
    copper = w.material("copper", base=(0.95, 0.64, 0.54), metallic=1.0, roughness=0.35)
    chalk = w.material("chalk", base=(0.85, 0.85, 0.85), specular=0.0)
    sx, sz, h = 4.0, 3.0, 3.0
    w.mesh("floor", [[[-sx, 0, sz], [sx, 0, sz], [sx, 0, -sz], [-sx, 0, -sz]]], floor)
    w.mesh("walls", [[[-sx, 0, -sz], [sx, 0, -sz], [sx, h, -sz], [-sx, h, -sz]],
                     [[-sx, 0, sz], [-sx, 0, -sz], [-sx, h, -sz], [-sx, h, sz]],
                     [[sx, 0, -sz], [sx, 0, sz], [sx, h, sz], [sx, h, -sz]],
                     [[-sx, h, -sz], [sx, h, -sz], [sx, h, sz], [-sx, h, sz]]], wall)
    for i, x in enumerate([-2.4, -0.8, 0.8, 2.4]):
        w.mesh("pillar_%d" % i, box([x, 0.9, -0.9], [0.35, 1.8, 0.35], 15 * i), chalk)
    w.mesh("copper_sphere", None, copper, *(lambda q: (q[1], (q[0], q[2])))(sphere([0.0, 0.5, 0.6], 0.5)))
    w.mesh("copper_box", box([-1.7, 0.3, 0.9], [0.6, 0.6, 0.6], 30), copper)
    return h


def many_lights():
    w = GltfWriter("penumbra's many-light hall: 16 small coloured quad lights over glossy and diffuse objects")
    h = many_lights_hall(w)
    # 16 lights in a 4 x 4 grid under the ceiling, facing down, in a cycle of colours; the
    # first k of them light the hall for the bench's k-light rows.
    colours = [(10, 8, 6), (5, 8, 12), (12, 6, 5), (7, 11, 7)]
    order = [(0, 0), (3, 3), (0, 3), (3, 0), (1, 1), (2, 2), (1, 2), (2, 1),
             (0, 1), (3, 2), (1, 0), (2, 3), (0, 2), (3, 1), (2, 0), (1, 3)]
    for n, (i, j) in enumerate(order):
        x, z = -3.0 + 2.0 * i, -2.25 + 1.5 * j
        quad_light(w, "light_%02d" % n, [x, h - 0.01, z], [0.5, 0, 0], [0, 0, 0.35], colours[n % 4])
    w.camera("camera", [0.0, 1.7, 5.4], [0.0, 0.8, -0.5], 50.0, 16 / 9)
    w.write(os.path.join(HERE, "many-lights", "many_lights.gltf"))


def many_lights_grid(k):
    """The hall under a k x k grid of lights, each 4 / k the side of the 16-light hall's, so that
    the total emitted power is the same; colours cycle as there."""
    w = GltfWriter("penumbra's many-light hall: %d small coloured quad lights over glossy and diffuse objects" % (k * k))
    h = many_lights_hall(w)
    colours = [(10, 8, 6), (5, 8, 12), (12, 6, 5), (7, 11, 7)]
    s = 4.0 / k
    for i in range(k):
        for j in range(k):
            x, z = -3.0 + 6.0 * i / (k - 1), -2.25 + 4.5 * j / (k - 1)
            quad_light(w, "light_%03d" % (i * k + j), [x, h - 0.01, z], [0.5 * s, 0, 0], [0, 0, 0.35 * s],
                       colours[(i + 3 * j) % 4])
    w.camera("camera", [0.0, 1.7, 5.4], [0.0, 0.8, -0.5], 50.0, 16 / 9)
    w.write(os.path.join(HERE, "many-lights", "many_lights_%d.gltf" % (k * k)))


if __name__ == "__main__":
    cornell()
    glossy()
    two_lights()
    many_lights()
    many_lights_grid(8)
    many_lights_grid(16)
