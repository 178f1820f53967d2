#!/usr/bin/env python3
"""Writes the loader test data (run from anywhere; outputs go beside this file).

  scenes/checker.png        2x2 RGBA texture (exact texel values asserted by the tests)
  scenes/hierarchy.gltf     node hierarchy (TRS + matrix, nested), indexed / non-indexed
                            primitives, one without normals, camera under a transformed
                            node, Lambert (specularFactor 0), emissive quad with
                            KHR_materials_emissive_strength, textured material (external
                            checker.png), doubleSided true and false; base64 data: buffer
  scenes/hierarchy.glb      the same model as a GLB: BIN chunk, PNG embedded in a bufferView
  scenes/upper_case_ext.GLB a copy of hierarchy.glb (extensions are case-insensitive)
  scenes/room.obj/.mtl      OBJ + MTL: Kd (+ map_Kd), Ke emissive quad, Pr/Pm, classic Ks/Ns
  scenes/override.json      penumbra JSON scene on hierarchy.gltf: camera, resolution,
                            quad lights (corner and center forms) and a polygon light
  scenes/replace_lights.json  the same with replace_lights true and one quad light
  broken/...                one file per kind of bad input (see BROKEN below)

The numbers the C++ tests check (tests/scene/loaders_test.cpp) are worked out in the
comments here. Output is deterministic: re-running rewrites identical files.
"""
import base64
import copy
import json
import math
import os
import re
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, "scenes")
BROKEN = os.path.join(HERE, "broken")

ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
S45 = math.sqrt(0.5)  # sin(45 deg) = cos(45 deg): quaternion of a 90 degree rotation


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    mode = "wb" if isinstance(data, (bytes, bytearray)) else "w"
    with open(path, mode) as f:
        f.write(data)


def dump_json(obj):
    """Indented JSON with arrays of numbers kept on one line."""
    text = json.dumps(obj, indent=1)
    return re.sub(r"\[\s+([-+0-9.eE,\s]+?)\s+\]",
                  lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text) + "\n"


# ---------------------------------------------------------------------------- PNG

def png_rgba(width, height, pixels):
    """pixels: rows top to bottom of (r, g, b, a) tuples. Filter type 0 on every row."""
    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload))
    raw = b"".join(b"\x00" + bytes(c for px in row for c in px) for row in pixels)
    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)  # 8-bit RGBA
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


# Texel (x, y) with y = 0 the top row (glTF v = 0).
CHECKER = [[(255, 128, 0, 255), (0, 64, 255, 255)],
           [(10, 200, 30, 255), (255, 255, 255, 128)]]
CHECKER_PNG = png_rgba(2, 2, CHECKER)


# ---------------------------------------------------------------------------- glTF

class Gltf:
    """A small glTF builder: one buffer, tightly packed views."""

    def __init__(self):
        self.bin = bytearray()
        self.g = {"asset": {"version": "2.0", "generator": "penumbra tests/data/make_test_scenes.py"},
                  "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [], "accessors": [],
                  "bufferViews": [], "buffers": []}

    def view(self, data, target=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        v = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if target:
            v["target"] = target
        self.g["bufferViews"].append(v)
        self.bin += data
        return len(self.g["bufferViews"]) - 1

    def floats(self, values, kind):
        n = {"VEC2": 2, "VEC3": 3}[kind]
        data = b"".join(struct.pack("<%df" % n, *v) for v in values)
        acc = {"bufferView": self.view(data, ARRAY_BUFFER), "componentType": FLOAT, "count": len(values), "type": kind}
        if kind == "VEC3" and all(all(math.isfinite(c) for c in v) for v in values):
            acc["min"] = [min(v[i] for v in values) for i in range(3)]
            acc["max"] = [max(v[i] for v in values) for i in range(3)]
        self.g["accessors"].append(acc)
        return len(self.g["accessors"]) - 1

    def indices(self, values, component=UNSIGNED_INT):
        fmt = {UNSIGNED_BYTE: "<B", UNSIGNED_SHORT: "<H", UNSIGNED_INT: "<I"}[component]
        data = b"".join(struct.pack(fmt, i) for i in values)
        self.g["accessors"].append({"bufferView": self.view(data, ELEMENT_ARRAY_BUFFER), "componentType": component,
                                    "count": len(values), "type": "SCALAR"})
        return len(self.g["accessors"]) - 1

    def mesh(self, name, positions, indices=None, normals=None, uvs=None, material=None, component=UNSIGNED_INT):
        prim = {"attributes": {"POSITION": self.floats(positions, "VEC3")}}
        if normals is not None:
            prim["attributes"]["NORMAL"] = self.floats(normals, "VEC3")
        if uvs is not None:
            prim["attributes"]["TEXCOORD_0"] = self.floats(uvs, "VEC2")
        if indices is not None:
            prim["indices"] = self.indices(indices, component)
        if material is not None:
            prim["material"] = material
        self.g["meshes"].append({"name": name, "primitives": [prim]})
        return len(self.g["meshes"]) - 1

    def node(self, **fields):
        self.g["nodes"].append(fields)
        return len(self.g["nodes"]) - 1

    def as_gltf(self):
        g = copy.deepcopy(self.g)
        g["buffers"] = [{"byteLength": len(self.bin),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()}]
        return g

    def as_glb(self):
        g = copy.deepcopy(self.g)
        g["buffers"] = [{"byteLength": len(self.bin)}]
        return glb(g, bytes(self.bin))


def glb(gltf_json, bin_data):
    js = json.dumps(gltf_json, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    bn = bin_data + b"\x00" * (-len(bin_data) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(bn), 0x004E4942) + bn
    return struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body


def hierarchy():
    """The valid glTF test model. World-space values the tests check:

    node 0 'root'          T(1,0,0) S(2,2,2), children [1, 4]
      node 1 'child_matrix'  matrix: Rz(90 deg) then T(0,2,0): (x,y,z) -> (-y, x+2, z); mesh 0
        node 2 'grandchild'  T(0,0,-1) Rx(90 deg) S(3,1,1): (x,y,z) -> (3x, -z, y-1); mesh 1
      node 4 'camera_node'   T(0,0,5) Ry(90 deg); camera 0
    node 3 'light'         T(0,3,0); mesh 2

    mesh 0 'textured_quad' (uint16 indices, normals, uvs, material 'textured', double-sided):
      local (0,0,0) (1,0,0) (1,1,0) (0,1,0) -> world (1,4,0) (1,6,0) (-1,6,0) (-1,4,0), normal +Z
    mesh 1 'bare_triangle' (no indices, no normals, material 'lambert', one-sided):
      local -> after grandchild -> after child_matrix -> after root (world):
        (0,0,0) -> (0,0,-1) -> (0,2,-1) -> (1,4,-2)
        (1,0,0) -> (3,0,-1) -> (0,5,-1) -> (1,10,-2)
        (0,1,0) -> (0,0,0) -> (0,2,0) -> (1,4,0);  flat normal +X
    mesh 2 'emitter_quad' (uint8 indices, normals -Y, material 'emitter'):
      (-0.5,3,-0.5) (0.5,3,-0.5) (0.5,3,0.5) (-0.5,3,0.5), counter-clockwise seen from -Y
      -> one quad light, normal (0,-1,0), area 1, radiance (1,0.5,0.25) x 8 = (8,4,2)
    camera: position (1,0,0) + 2 (0,0,5) = (1,0,10), forward Ry(90)(0,0,-1) = (-1,0,0),
      up (0,1,0), right (0,0,-1), yfov 0.7, aspect 1.5
    """
    m = Gltf()
    m.g["extensionsUsed"] = ["KHR_materials_emissive_strength", "KHR_materials_specular"]
    m.g["materials"] = [
        {"name": "textured", "doubleSided": True,
         "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "baseColorTexture": {"index": 0},
                                  "metallicFactor": 0.0, "roughnessFactor": 0.5}},
        {"name": "lambert", "doubleSided": False,
         "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 0.125, 1], "metallicFactor": 0.0,
                                  "roughnessFactor": 1.0},
         "extensions": {"KHR_materials_specular": {"specularFactor": 0.0}}},
        {"name": "emitter", "doubleSided": False, "emissiveFactor": [1.0, 0.5, 0.25],
         "pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1], "metallicFactor": 0.0, "roughnessFactor": 1.0},
         "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 8.0}}},
    ]
    m.g["samplers"] = [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33071}]  # nearest, clamp
    m.g["textures"] = [{"sampler": 0, "source": 0}]
    m.g["cameras"] = [{"name": "main", "type": "perspective",
                       "perspective": {"yfov": 0.7, "aspectRatio": 1.5, "znear": 0.1, "zfar": 100.0}}]

    m.mesh("textured_quad", [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)], indices=[0, 1, 2, 0, 2, 3],
           normals=[(0, 0, 1)] * 4, uvs=[(0, 1), (1, 1), (1, 0), (0, 0)], material=0, component=UNSIGNED_SHORT)
    m.mesh("bare_triangle", [(0, 0, 0), (1, 0, 0), (0, 1, 0)], material=1)
    m.mesh("emitter_quad", [(-0.5, 0, -0.5), (0.5, 0, -0.5), (0.5, 0, 0.5), (-0.5, 0, 0.5)],
           indices=[0, 1, 2, 0, 2, 3], normals=[(0, -1, 0)] * 4, material=2, component=UNSIGNED_BYTE)

    m.node(name="root", translation=[1, 0, 0], scale=[2, 2, 2], children=[1, 4])
    m.node(name="child_matrix", mesh=0, children=[2],
           matrix=[0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 0, 2, 0, 1])  # column-major Rz(90), T(0,2,0)
    m.node(name="grandchild", mesh=1, translation=[0, 0, -1], rotation=[S45, 0, 0, S45], scale=[3, 1, 1])
    m.node(name="light", mesh=2, translation=[0, 3, 0])
    m.node(name="camera_node", camera=0, translation=[0, 0, 5], rotation=[0, S45, 0, S45])
    m.g["scenes"] = [{"nodes": [0, 3]}]
    return m


def hierarchy_gltf():
    """hierarchy() as .gltf JSON: buffer as a data: URI, image as the external checker.png."""
    g = hierarchy().as_gltf()
    g["images"] = [{"uri": "checker.png"}]
    return g


def hierarchy_glb_model():
    """hierarchy() for a GLB: the PNG travels in the BIN chunk."""
    m = hierarchy()
    m.g["images"] = [{"bufferView": m.view(CHECKER_PNG), "mimeType": "image/png"}]
    return m


def write_hierarchy():
    write(os.path.join(SCENES, "hierarchy.gltf"), dump_json(hierarchy_gltf()))
    write(os.path.join(SCENES, "hierarchy.glb"), hierarchy_glb_model().as_glb())
    # The same GLB with an upper-case extension (LoadScene and LoadGltf ignore case).
    write(os.path.join(SCENES, "upper_case_ext.GLB"), hierarchy_glb_model().as_glb())
    write(os.path.join(SCENES, "checker.png"), CHECKER_PNG)


# ---------------------------------------------------------------------------- OBJ, JSON

ROOM_OBJ = """\
# penumbra loader test: a textured floor quad, a classic-material triangle, a ceiling lamp quad.
mtllib room.mtl
v -1 0 -1
v 1 0 -1
v 1 0 1
v -1 0 1
v 0 0.5 0
v 1 0.5 0
v 0 1.5 0
v -0.25 2 -0.25
v 0.25 2 -0.25
v 0.25 2 0.25
v -0.25 2 0.25
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 1 0
o floor
usemtl floor
f 4/1/1 3/2/1 2/3/1 1/4/1
o panel
usemtl classic
f 5 6 7
o lamp
usemtl lamp
f 8 9 10 11
"""
# The lamp (8 9 10 11) is counter-clockwise seen from below: its light faces -Y.
# floor uv: vertex 4 (-1,0,1) has vt (0,0) -> glTF v = 1 - 0 = 1 (bottom-left of the image).

ROOM_MTL = """\
newmtl floor
Kd 0.8 0.7 0.6
Pr 0.3
Pm 0.1
map_Kd checker.png

newmtl classic
Kd 0.2 0.4 0.6
Ks 0 0 0
Ns 10

newmtl lamp
Kd 0 0 0
Ke 4 3 2
"""

OVERRIDE_JSON = {
    "comment": "loader test: hierarchy.gltf plus three lights, a camera and a resolution",
    "mesh": "hierarchy.gltf",
    "camera": {"name": "json-cam", "eye": [0, 3, 12], "target": [0, 3, 0], "up": [0, 1, 0], "yfov_deg": 45},
    "resolution": [32, 24],
    "lights": [
        # corner form: (-1,5,-1) + u, v; emits along edge_u x edge_v = (0,-4,0) -> -Y
        {"type": "quad", "corner": [-1, 5, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2], "radiance": [1, 2, 3]},
        # center form: corner = (3,2,0) - (u+v)/2 = (3,1.5,-0.5); normal (0,1,0)x(0,0,1) = +X
        {"type": "quad", "name": "side", "center": [3, 2, 0], "edge_u": [0, 1, 0], "edge_v": [0, 0, 1],
         "radiance": [4, 4, 4], "two_sided": True},
        # convex pentagon at y = 6, counter-clockwise seen from below: normal -Y
        {"type": "polygon", "vertices": [[0, 6, 0], [1, 6, 0], [1.5, 6, 1], [0.5, 6, 1.5], [-0.5, 6, 1]],
         "radiance": [0.5, 0.5, 0.5]},
    ],
}

REPLACE_JSON = {
    "mesh": "hierarchy.gltf",
    "replace_lights": True,
    "lights": [{"type": "quad", "corner": [-1, 5, -1], "edge_u": [2, 0, 0], "edge_v": [0, 0, 2],
                "radiance": [1, 1, 1]}],
}


# ---------------------------------------------------------------------------- EXR

def exr_header(x_min, y_min, x_max, y_max, compression, offsets=0):
    """An OpenEXR scan-line file of half R, G, B channels with the given data window and
    compression (3 = ZIP): its header, then 'offsets' zero entries of the chunk offset
    table, and no pixels."""
    def attribute(name, type_name, value):
        return name.encode() + b"\0" + type_name.encode() + b"\0" + struct.pack("<i", len(value)) + value
    channels = b"".join(c + b"\0" + struct.pack("<iB3xii", 1, 0, 1, 1) for c in (b"B", b"G", b"R")) + b"\0"
    window = struct.pack("<iiii", x_min, y_min, x_max, y_max)
    return (struct.pack("<ii", 20000630, 2)
            + attribute("channels", "chlist", channels)
            + attribute("compression", "compression", bytes([compression]))
            + attribute("dataWindow", "box2i", window)
            + attribute("displayWindow", "box2i", window)
            + attribute("lineOrder", "lineOrder", b"\0")
            + attribute("pixelAspectRatio", "float", struct.pack("<f", 1))
            + attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0))
            + attribute("screenWindowWidth", "float", struct.pack("<f", 1))
            + b"\0" + bytes(8 * offsets))


# ---------------------------------------------------------------------------- broken input

def one_triangle(positions=((0, 0, 0), (1, 0, 0), (0, 1, 0)), indices=None, material=None):
    m = Gltf()
    m.mesh("tri", list(positions), indices=indices, material=material)
    m.node(name="n", mesh=0)
    m.g["scenes"] = [{"nodes": [0]}]
    return m


def write_broken():
    b = lambda name: os.path.join(BROKEN, name)
    valid_gltf = dump_json(hierarchy_gltf())

    # Truncated JSON: the first half of a valid file.
    write(b("truncated.gltf"), valid_gltf[: len(valid_gltf) // 2])

    # GLB cut in the middle of its BIN chunk (the header still gives the full length).
    full = hierarchy_glb_model().as_glb()
    json_len = struct.unpack_from("<I", full, 12)[0]
    bin_start = 20 + json_len + 8
    bin_len = struct.unpack_from("<I", full, 20 + json_len)[0]
    write(b("truncated.glb"), full[: bin_start + bin_len // 2])

    # GLB whose BIN chunk (and buffer byteLength) claim 8 more bytes than the file holds,
    # with the header length equal to the real file size: tinygltf 2.7.0's own bound
    # check is 8 bytes short and would read past the end of the file data.
    m = hierarchy_glb_model()
    g = copy.deepcopy(m.g)
    data = bytes(m.bin) + b"\x00" * (-len(m.bin) % 4)
    g["buffers"] = [{"byteLength": len(data) + 8}]
    js = json.dumps(g, separators=(",", ":")).encode()
    js += b" " * (-len(js) % 4)
    body = struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data) + 8, 0x004E4942) + data
    write(b("overlong_bin_chunk.glb"), struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)

    # Buffer stored in a .bin file that does not exist.
    m = one_triangle().as_gltf()
    m["buffers"][0]["uri"] = "does_not_exist.bin"
    write(b("missing_bin.gltf"), dump_json(m))

    # Accessor needs 100 vertices (1200 bytes); the buffer holds 3 (36 bytes).
    m = one_triangle().as_gltf()
    m["accessors"][0]["count"] = 100
    write(b("short_buffer.gltf"), dump_json(m))

    # Accessor count so large that count * stride wraps around 2^64.
    m = one_triangle().as_gltf()
    m["accessors"][0]["count"] = 2 ** 62 + 1
    write(b("huge_count.gltf"), dump_json(m))

    # Index 7 into 3 vertices.
    write(b("bad_index.gltf"), dump_json(one_triangle(indices=[0, 1, 7]).as_gltf()))

    # POSITION names accessor 42 of 1.
    m = one_triangle().as_gltf()
    m["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 42
    write(b("bad_accessor.gltf"), dump_json(m))

    # Non-finite positions (binary floats in the buffer).
    write(b("nan_position.gltf"), dump_json(one_triangle(((0, 0, 0), (float("nan"), 0, 0), (0, 1, 0))).as_gltf()))
    write(b("inf_position.gltf"), dump_json(one_triangle(((0, 0, 0), (1, 0, 0), (0, float("inf"), 0))).as_gltf()))

    # An emissive triangle of exactly zero area (collinear) beside an ordinary triangle,
    # and one of area 5e-14 (kept as geometry, too small to be a light).
    for name, sliver in (("degenerate_emitter.gltf", (0.5, 0, 0)), ("sliver_emitter.gltf", (0.5, 1e-13, 0))):
        m = Gltf()
        m.g["materials"] = [{"name": "glow", "emissiveFactor": [1, 1, 1]}, {"name": "plain"}]
        m.mesh("zero", [(0, 0, 0), (1, 0, 0), sliver], material=0)
        m.mesh("ok", [(0, 0, 1), (1, 0, 1), (0, 1, 1)], material=1)
        m.node(name="zero", mesh=0)
        m.node(name="ok", mesh=1)
        m.g["scenes"] = [{"nodes": [0, 1]}]
        write(b(name), dump_json(m.as_gltf()))

    # Texture image file that does not exist (loads with a warning: the factor is used alone).
    m = one_triangle(material=0).as_gltf()
    m["materials"] = [{"name": "tex", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]
    m["textures"] = [{"source": 0}]
    m["images"] = [{"uri": "no_such_texture.png"}]
    write(b("missing_texture.gltf"), dump_json(m))

    # Requires an extension nobody implements.
    m = one_triangle().as_gltf()
    m["extensionsUsed"] = m["extensionsRequired"] = ["EXT_penumbra_made_up"]
    write(b("unknown_extension.gltf"), dump_json(m))

    # Node hierarchy cycle: 0 -> 1 -> 0.
    m = one_triangle().as_gltf()
    m["nodes"] = [{"name": "a", "mesh": 0, "children": [1]}, {"name": "b", "children": [0]}]
    write(b("cycle.gltf"), dump_json(m))

    # No cycle, but every node is the child of its predecessor twice: 2^40 paths.
    m = one_triangle().as_gltf()
    m["nodes"] = [{"name": "n%d" % i, "children": [i + 1, i + 1]} for i in range(40)] + [{"name": "leaf", "mesh": 0}]
    write(b("shared_child.gltf"), dump_json(m))

    # OBJ: a triangle and a quad face that name vertex 9 of 4.
    write(b("bad_face.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 9\n")
    write(b("bad_quad_face.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 1 2 4 9\n")
    # OBJ whose MTL names a texture that does not exist.
    write(b("missing_texture.obj"), "mtllib missing_texture.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl t\nf 1 2 3\n")
    write(b("missing_texture.mtl"), "newmtl t\nKd 1 1 1\nmap_Kd no_such_texture.png\n")

    # JSON scenes.
    write(b("not_json.json"), "this is { not JSON\n")
    write(b("unknown_key.json"), dump_json({"lihgts": []}))
    quad = {"type": "quad", "corner": [0, 1, 0], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": [1, 1, 1]}
    write(b("negative_radiance.json"), dump_json({"lights": [dict(quad, radiance=[1, -2, 1])]}))
    write(b("corner_and_center.json"), dump_json({"lights": [dict(quad, center=[0, 1, 0])]}))
    write(b("nonplanar_polygon.json"), dump_json({"lights": [{"type": "polygon", "radiance": [1, 1, 1],
                                                              "vertices": [[0, 0, 0], [1, 0, 0], [1, 0.5, 1], [0, 0, 1]]}]}))
    write(b("nonconvex_polygon.json"), dump_json({"lights": [{"type": "polygon", "radiance": [1, 1, 1],
                                                              "vertices": [[0, 0, 0], [2, 0, 0], [1, 0, 0.3],
                                                                           [2, 0, 2], [0, 0, 2]]}]}))
    write(b("missing_mesh.json"), dump_json({"mesh": "no_such_mesh.gltf"}))
    write(b("huge_resolution.json"), dump_json({"lights": [quad], "resolution": [2 ** 32 + 1, 10]}))
    # A scene that names itself as its mesh, with an upper-case extension.
    write(b("self_reference.JSON"), dump_json({"mesh": "self_reference.JSON"}))

    # EXR headers that declare 16000x16000 half RGB pixels (1.5 GB of samples, more than ZIP
    # can pack into the file; with its offset table of 1000 chunks, so that OpenEXR opens
    # it) and a data window 2^32 pixels on a side (whose pixel count, 2^64, wraps around to
    # 0 in 64 bits).
    write(b("huge_dimensions.exr"), exr_header(0, 0, 15999, 15999, 3, offsets=1000))
    write(b("overflow_dimensions.exr"), exr_header(-2 ** 31, -2 ** 31, 2 ** 31 - 1, 2 ** 31 - 1, 3))

    # Unknown extension and empty files.
    write(b("scene.fbx"), "Kaydara FBX Binary\n")
    for ext in ("gltf", "glb", "obj", "json"):
        write(b("empty." + ext), "")


def main():
    write_hierarchy()
    write(os.path.join(SCENES, "room.obj"), ROOM_OBJ)
    write(os.path.join(SCENES, "room.mtl"), ROOM_MTL)
    write(os.path.join(SCENES, "override.json"), dump_json(OVERRIDE_JSON))
    write(os.path.join(SCENES, "replace_lights.json"), dump_json(REPLACE_JSON))
    write_broken()


if __name__ == "__main__":
    main()
