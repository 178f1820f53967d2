#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets, fuzz/corpus/<target>/ (docs/fuzzing.md).

Seeds are of three kinds, each file named by where it came from:
  data-*    small valid files from tests/data/scenes and scenes/ (under 50 KB);
  broken-*  the broken test files of tests/data/broken;
  case-*    validator-style cases written here: one feature or one edge each.
Run from anywhere; the corpus folders are rewritten whole. Only the Python standard library.
"""

import base64
import json
import pathlib
import shutil
import struct
import zlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"
DATA = ROOT / "tests" / "data"
MAX_SEED_BYTES = 50 * 1024


def write(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    assert len(data) <= MAX_SEED_BYTES, (target, name, len(data))
    (CORPUS / target / name).write_bytes(data)


def copy(target, prefix, path):
    if path.stat().st_size <= MAX_SEED_BYTES:
        write(target, prefix + path.name.lower(), path.read_bytes())


# ----------------------------------------------------------------------------- glTF and GLB

def data_uri(data):
    return "data:application/octet-stream;base64," + base64.b64encode(data).decode()


def floats(*v):
    return struct.pack("<%df" % len(v), *v)


QUAD = floats(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0)  # 4 VEC3 positions
QUAD_UV = floats(0, 0, 1, 0, 1, 1, 0, 1)
QUAD_INDICES = struct.pack("<6H", 0, 1, 2, 0, 2, 3)


def gltf(accessors, views, buffer, primitive, extra=None):
    """A one-node, one-mesh file with one buffer (embedded as a data: URI)."""
    doc = {
        "asset": {"version": "2.0", "generator": "penumbra fuzz/make_corpus.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [primitive]}],
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{"byteLength": len(buffer), "uri": data_uri(buffer)}],
    }
    for key, value in (extra or {}).items():
        doc[key] = value
    return doc


def view(offset, length, **kw):
    return dict(buffer=0, byteOffset=offset, byteLength=length, **kw)


def accessor(view_index, count, type_, component=5126, **kw):
    a = dict(componentType=component, count=count, type=type_, **kw)
    if view_index is not None:
        a["bufferView"] = view_index
    return a


def png_rgba(width, height, pixel):
    return png(width, height, 8, 6, [bytes(pixel) * width for _ in range(height)])


def gltf_cases():
    buffer = QUAD + QUAD_UV + QUAD_INDICES
    pos = accessor(0, 4, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
    uv = accessor(1, 4, "VEC2")
    idx = accessor(2, 6, "SCALAR", 5123)
    views = [view(0, 48), view(48, 32), view(80, 12)]
    base = dict(attributes={"POSITION": 0, "TEXCOORD_0": 1}, indices=2, material=0)
    emissive = [{"emissiveFactor": [1, 1, 1], "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.5, 0.5, 1]}}]
    cases = {}
    cases["indexed_quad"] = gltf([pos, uv, idx], views, buffer, base, {"materials": emissive})
    for mode, name in ((4, "triangles"), (5, "strip"), (6, "fan"), (0, "points")):
        cases["mode_" + name] = gltf([pos], [view(0, 48)], QUAD, {"attributes": {"POSITION": 0}, "mode": mode})
    # Strided positions: the buffer interleaves position and uv (20 bytes a vertex).
    inter = b"".join(QUAD[12 * i:12 * i + 12] + QUAD_UV[8 * i:8 * i + 8] for i in range(4))
    cases["interleaved"] = gltf([accessor(0, 4, "VEC3"), accessor(0, 4, "VEC2", byteOffset=12)],
                                [view(0, 80, byteStride=20)], inter,
                                {"attributes": {"POSITION": 0, "TEXCOORD_0": 1}})
    # KHR_mesh_quantization: SHORT normalized positions, UNSIGNED_BYTE texture coordinates.
    qpos = struct.pack("<12h", 0, 0, 0, 32767, 0, 0, 32767, 32767, 0, 0, 32767, 0)
    quv = bytes([0, 0, 255, 0, 255, 255, 0, 255])
    cases["quantized"] = gltf([accessor(0, 4, "VEC3", 5122, normalized=True), accessor(1, 4, "VEC2", 5121, normalized=True)],
                              [view(0, 24), view(24, 8)], qpos + quv,
                              {"attributes": {"POSITION": 0, "TEXCOORD_0": 1}},
                              {"extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"]})
    # Sparse: zeros (no bufferView) with three positions substituted.
    sparse = {"count": 3, "indices": {"bufferView": 0, "componentType": 5121},
              "values": {"bufferView": 1}}
    cases["sparse_without_view"] = gltf([accessor(None, 4, "VEC3", sparse=sparse)],
                                        [view(0, 3), view(4, 36)], bytes([1, 2, 3, 0]) + QUAD[12:],
                                        {"attributes": {"POSITION": 0}})
    cases["zeros_without_view"] = gltf([accessor(None, 3, "VEC3")], [view(0, 48)], QUAD, {"attributes": {"POSITION": 0}})
    # Materials: textures (an embedded PNG), KHR_texture_transform, specular, emissive strength.
    image = png_rgba(2, 2, (200, 100, 50, 255))
    tex_buffer = buffer + image
    transform = {"KHR_texture_transform": {"offset": [0, 1], "rotation": 1.5707963, "scale": [0.5, 0.5], "texCoord": 0}}
    material = {
        "pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "extensions": transform},
                                 "metallicRoughnessTexture": {"index": 0}, "metallicFactor": 0.5, "roughnessFactor": 0.25},
        "normalTexture": {"index": 0, "scale": 0.5},
        "emissiveTexture": {"index": 0},
        "emissiveFactor": [1, 1, 1],
        "doubleSided": True,
        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4},
                       "KHR_materials_specular": {"specularFactor": 0.5, "specularColorFactor": [1, 0.5, 0.25]}},
    }
    cases["textured"] = gltf([pos, uv, idx], views + [view(92, len(image))], tex_buffer, base, {
        "materials": [material],
        "textures": [{"source": 0, "sampler": 0}],
        "samplers": [{"magFilter": 9728, "wrapS": 33071, "wrapT": 33648}],
        "images": [{"bufferView": 3, "mimeType": "image/png"}],
        "extensionsUsed": ["KHR_texture_transform", "KHR_materials_emissive_strength", "KHR_materials_specular"],
    })
    cases["webp_fallback"] = gltf([pos, uv, idx], views, buffer, base, {
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "textures": [{"source": 0, "extensions": {"EXT_texture_webp": {"source": 1}}}],
        "images": [{"uri": "data:image/png;base64," + base64.b64encode(image).decode()},
                   {"uri": "data:image/webp;base64,UklGRg=="}],
        "extensionsUsed": ["EXT_texture_webp"],
    })
    cases["unknown_optional_extension"] = gltf([pos], [view(0, 48)], QUAD, {"attributes": {"POSITION": 0}, "material": 0}, {
        "materials": [{"extensions": {"KHR_materials_clearcoat": {"clearcoatFactor": 1}}}],
        "extensionsUsed": ["KHR_materials_clearcoat"],
    })
    # Hierarchy: TRS, matrix, a camera, no "scenes" (every parentless node is a root).
    h = gltf([pos], [view(0, 48)], QUAD, {"attributes": {"POSITION": 0}}, {
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 1.5, "znear": 0.1}},
                    {"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}}],
    })
    del h["scene"], h["scenes"]
    h["nodes"] = [{"children": [1, 2], "translation": [0, 1, 0], "rotation": [0, 0.7071068, 0, 0.7071068], "scale": [2, 2, 2]},
                  {"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -3, 1]},
                  {"camera": 0, "translation": [0, 0, 5]}, {"camera": 1}]
    cases["hierarchy_cameras"] = h
    return cases


def glb(doc, binary):
    """A GLB container: 12-byte header, JSON chunk, BIN chunk (each padded to 4 bytes)."""
    doc = json.loads(json.dumps(doc))
    if binary is not None:
        doc["buffers"] = [{"byteLength": len(binary)}]
    text = json.dumps(doc, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if binary is not None:
        binary += b"\0" * (-len(binary) % 4)
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def glb_from_gltf(doc):
    """The same file with its one embedded buffer moved into the BIN chunk."""
    uri = doc["buffers"][0]["uri"]
    return glb(doc, base64.b64decode(uri.split(",", 1)[1]))


# --------------------------------------------------------------------------------- images

def png_chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(width, height, depth, color, rows, extra=b"", interlace=0):
    raw = b"".join(b"\0" + r for r in rows)
    return (b"\x89PNG\r\n\x1a\n" + png_chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, color, 0, 0, interlace)) +
            extra + png_chunk(b"IDAT", zlib.compress(raw)) + png_chunk(b"IEND", b""))


def png_cases():
    cases = {}
    cases["rgb8"] = png(3, 2, 8, 2, [bytes([10, 20, 30, 40, 50, 60, 250, 128, 0])] * 2)
    cases["rgba8"] = png_rgba(2, 2, (1, 2, 3, 128))
    cases["rgb16"] = png(2, 1, 16, 2, [bytes(range(12))])
    cases["grey1"] = png(8, 2, 1, 0, [b"\xaa", b"\x55"])
    cases["grey_alpha16"] = png(1, 2, 16, 4, [b"\x12\x34\xff\xff", b"\xab\xcd\x00\x00"])
    plte = png_chunk(b"PLTE", bytes([255, 0, 0, 0, 255, 0, 0, 0, 255, 9, 9, 9]))
    trns = png_chunk(b"tRNS", bytes([255, 128]))
    cases["palette2_trns"] = png(4, 1, 2, 3, [bytes([0b00011011])], plte + trns)
    cases["gama_srgb_iccp_text"] = png(1, 1, 8, 2, [b"\x80\x80\x80"],
                                       png_chunk(b"gAMA", struct.pack(">I", 45455)) + png_chunk(b"sRGB", b"\0") +
                                       png_chunk(b"tEXt", b"Comment\0penumbra"))
    # Adam7 of a 1x1 image: one pass holds the only pixel, as a non-interlaced file.
    cases["interlaced_1x1"] = png(1, 1, 8, 0, [b"\x40"], interlace=1)
    return cases


EXR_CHANNEL_TYPES = {"uint": 0, "half": 1, "float": 2}


def exr_attr(name, kind, data):
    return name.encode() + b"\0" + kind.encode() + b"\0" + struct.pack("<i", len(data)) + data


def exr(width, height, channels, values, box_min=(0, 0)):
    """An uncompressed scanline EXR; channels: [(name, type)] (sorted, as the format wants);
    values(x, y, c) gives each sample."""
    channels = sorted(channels)
    chlist = b"".join(n.encode() + b"\0" + struct.pack("<iBxxxii", EXR_CHANNEL_TYPES[t], 0, 1, 1) for n, t in channels) + b"\0"
    x0, y0 = box_min
    box = struct.pack("<iiii", x0, y0, x0 + width - 1, y0 + height - 1)
    header = (exr_attr("channels", "chlist", chlist) + exr_attr("compression", "compression", b"\0") +
              exr_attr("dataWindow", "box2i", box) + exr_attr("displayWindow", "box2i", box) +
              exr_attr("lineOrder", "lineOrder", b"\0") + exr_attr("pixelAspectRatio", "float", struct.pack("<f", 1)) +
              exr_attr("screenWindowCenter", "v2f", struct.pack("<ff", 0, 0)) +
              exr_attr("screenWindowWidth", "float", struct.pack("<f", 1)) + b"\0")
    pack = {"uint": "<I", "half": "<e", "float": "<f"}
    lines = []
    for y in range(height):
        data = b""
        for c, (_, t) in enumerate(channels):
            for x in range(width):
                v = values(x, y, c)
                data += struct.pack(pack[t], int(v) if t == "uint" else v)
        lines.append(struct.pack("<ii", y0 + y, len(data)) + data)
    start = 8 + len(header) + 8 * height
    offsets, at = [], start
    for line in lines:
        offsets.append(at)
        at += len(line)
    return (struct.pack("<ii", 20000630, 2) + header + b"".join(struct.pack("<Q", o) for o in offsets) + b"".join(lines))


def exr_cases():
    ramp = lambda x, y, c: 0.25 * x + 0.5 * y + c
    return {
        "rgb_float": exr(2, 2, [("R", "float"), ("G", "float"), ("B", "float")], ramp),
        "rgba_half": exr(3, 1, [("R", "half"), ("G", "half"), ("B", "half"), ("A", "half")], ramp),
        "y_only": exr(2, 1, [("Y", "float")], ramp),
        "layer_prefix": exr(1, 2, [("View.Combined.R", "half"), ("View.Combined.G", "half"), ("View.Combined.B", "half")], ramp),
        "uint_offset_window": exr(2, 2, [("R", "uint"), ("G", "uint"), ("B", "uint")], lambda x, y, c: x + y, box_min=(-3, 5)),
        "no_rgb": exr(1, 1, [("Z", "float")], ramp),
    }


# ------------------------------------------------------------------------------ OBJ and JSON

OBJ_CASES = {
    # The input is its own material library (fuzz/fuzz_obj.cpp).
    "self_mtllib": "mtllib input.obj\nnewmtl lamp\nKd 0 0 0\nKe 5 5 5\nnewmtl metal\nKd 0.9 0.8 0.7\nPr 0.2\nPm 1\n"
                   "newmtl classic\nKa 0 0 0\nKd 0.5 0.5 0.5\nKs 0.5 0.5 0.5\nNs 50\nd 1\nillum 2\n"
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nvt 0 0\nvt 1 1\nvn 0 0 1\n"
                   "o a\nusemtl lamp\nf 1/1/1 2/2/1 3/1/1 4/2/1\no b\nusemtl metal\nf 1//1 2//1 5//1\n"
                   "g c\nusemtl classic\nf -1 -2 -3\n",
    "negative_indices": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n",
    "polygon_lines_points": "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nf 1 2 3 4 5\nl 1 2\np 3\ns 1\n",
    "vertex_colors_w": "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nvt 0 0 0\nf 1/1 2/1 3/1\n",
    "missing_usemtl": "mtllib input.obj\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl nothing\nf 1 2 3\n",
    "continuation_comment": "# comment\nv 0 0 \\\n 0\nv 1 0 0 # trailing\nv 0 1 0\nf 1 2 3\n",
    "crlf": "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",
}

JSON_CASES = {
    "mesh_lights": {"mesh": "mesh.obj", "lights": [
        {"type": "quad", "center": [0, 1.5, 0], "edge_u": [0.5, 0, 0], "edge_v": [0, 0, 0.5], "radiance": [1, 2, 3]},
        {"type": "polygon", "vertices": [[0, 1, 0], [1, 1, 0], [0.5, 1, 1]], "radiance": [5, 5, 5], "two_sided": True,
         "name": "tri"}]},
    "replace_lights": {"mesh": "mesh.obj", "replace_lights": True,
                       "lights": [{"type": "quad", "corner": [0, 1, 0], "edge_u": [0, 0, 1], "edge_v": [1, 0, 0],
                                   "radiance": [1, 1, 1]}]},
    "camera_resolution": {"comment": "no mesh", "camera": {"name": "c", "eye": [0, 1, 3], "target": [0, 1, 0],
                                                           "up": [0, 1, 0], "yfov": 0.7},
                          "resolution": [16, 9], "lights": [{"type": "quad", "corner": [0, 0, 0], "edge_u": [1, 0, 0],
                                                             "edge_v": [0, 1, 0], "radiance": [1, 1, 1]}]},
    "sixteen_gon": {"lights": [{"type": "polygon", "radiance": [1, 1, 1], "vertices": [
        [round(__import__("math").cos(a * 0.3927), 6), 2, round(-__import__("math").sin(a * 0.3927), 6)] for a in range(16)]}]},
    "mesh_gltf": {"mesh": "missing.gltf"},
    "light_shapes": {"mesh": "mesh.obj", "lights": [
        {"type": "quad", "corner": [-0.5, 1.5, -0.5], "edge_u": [1, 0, 0], "edge_v": [0, 0, 1], "radiance": [2, 2, 2],
         "texture": "checker.png"},
        {"type": "disk", "center": [0, 1.8, 0], "normal": [0, -1, 0], "radius": 0.3, "radiance": [4, 4, 4],
         "two_sided": True},
        {"type": "sphere", "center": [0.5, 1, 0], "radius": 0.2, "radiance": [8, 8, 8]},
        {"type": "tube", "p0": [-0.5, 1.2, 0.5], "p1": [0.5, 1.2, 0.5], "radius": 0.05, "radiance": [9, 9, 9]}]},
}


def obj_with_own_mtl(path):
    """An OBJ file with its mtllib appended and named as itself (fuzz/fuzz_obj.cpp)."""
    lines, mtl = [], ""
    for line in path.read_text().splitlines(keepends=True):
        if line.startswith("mtllib ") and (path.parent / line.split()[1]).exists():
            mtl += (path.parent / line.split()[1]).read_text()
            line = "mtllib input.obj\n"
        lines.append(line)
    return "".join(lines) + mtl


def main():
    for target in ("fuzz_gltf", "fuzz_glb", "fuzz_obj", "fuzz_json_scene", "fuzz_exr", "fuzz_png"):
        shutil.rmtree(CORPUS / target, ignore_errors=True)
        (CORPUS / target).mkdir(parents=True)
    broken = sorted((DATA / "broken").iterdir())

    cases = gltf_cases()
    for path in [DATA / "scenes" / "hierarchy.gltf", ROOT / "scenes" / "cornell" / "cornell.gltf"]:
        copy("fuzz_gltf", "data-", path)
    for name, doc in cases.items():
        write("fuzz_gltf", "case-%s.gltf" % name, json.dumps(doc, indent=1))
        write("fuzz_glb", "case-%s.glb" % name, glb_from_gltf(doc))
    write("fuzz_glb", "case-json_only.glb", glb({"asset": {"version": "2.0"}}, None))
    for path in [DATA / "scenes" / "hierarchy.glb"]:
        copy("fuzz_glb", "data-", path)
    for path in broken:
        suffix = path.suffix.lower()
        target = {".gltf": "fuzz_gltf", ".glb": "fuzz_glb", ".obj": "fuzz_obj", ".json": "fuzz_json_scene",
                  ".exr": "fuzz_exr", ".png": "fuzz_png"}.get(suffix)
        if target == "fuzz_obj":
            write(target, "broken-" + path.name.lower(), obj_with_own_mtl(path))
        elif target:
            copy(target, "broken-", path)

    write("fuzz_obj", "data-room.obj", obj_with_own_mtl(DATA / "scenes" / "room.obj"))
    for name, text in OBJ_CASES.items():
        write("fuzz_obj", "case-%s.obj" % name, text)

    for path in [DATA / "scenes" / "override.json", DATA / "scenes" / "replace_lights.json"]:
        doc = json.loads(path.read_text())
        doc["mesh"] = "mesh.obj"
        write("fuzz_json_scene", "data-" + path.name, json.dumps(doc, indent=1))
    for name, doc in JSON_CASES.items():
        write("fuzz_json_scene", "case-%s.json" % name, json.dumps(doc, indent=1))

    write("fuzz_png", "data-checker.png", (DATA / "scenes" / "checker.png").read_bytes())
    for name, data in png_cases().items():
        write("fuzz_png", "case-%s.png" % name, data)
    for path in sorted((DATA / "validation").glob("*/emission_256.exr")):
        write("fuzz_exr", "data-%s-%s" % (path.parent.name, path.name), path.read_bytes())
    for name, data in exr_cases().items():
        write("fuzz_exr", "case-%s.exr" % name, data)


if __name__ == "__main__":
    main()
