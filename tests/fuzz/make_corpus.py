#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora (tests/fuzz/corpus/<target>/) from the tests' fixtures,
the bad-input corpus and the committed presets, specs, thresholds and model cards. Small files
only (each under 8 KB); deterministic. Run from anywhere: python3 tests/fuzz/make_corpus.py.
Inputs of crashes the fuzzers found are kept in corpus/<target>/regression-* (not written here)."""
import glob
import gzip
import hashlib
import json
import os
import random
import struct
import zipfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
OUT = os.path.join(ROOT, "tests", "fuzz", "corpus")
BAD = os.path.join(ROOT, "tests", "bad_inputs", "files")
FIX = os.path.join(ROOT, "tests", "fixtures")
LIMIT = 8192


def put(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    if len(data) > LIMIT:
        raise SystemExit(f"{target}/{name}: {len(data)} bytes, over {LIMIT}")
    os.makedirs(os.path.join(OUT, target), exist_ok=True)
    with open(os.path.join(OUT, target, name), "wb") as f:
        f.write(data)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def gz(data):
    return gzip.compress(data, mtime=0)


def ungz(data):
    try:
        return gzip.decompress(data)
    except (OSError, EOFError):
        return data  # not gzip, or a truncated stream: the bytes as they are


def compact(doc):
    return json.dumps(doc, separators=(",", ":")).encode()


def clear():
    for path in glob.glob(os.path.join(OUT, "*", "seed-*")):
        os.remove(path)


def habitat():
    # Real files: the MP3D ObjectNav val_mini (trimmed to 2 episodes and their goals) and the
    # Gibson PointNav content file (trimmed to 4 episodes).
    mp3d = json.loads(gzip.open(os.path.join(
        FIX, "habitat", "objectnav_mp3d_2020_val_mini", "val_mini.json.gz")).read())
    episodes = mp3d["episodes"][:2]
    for e in episodes:
        e["shortest_paths"] = [e["shortest_paths"][0][:3]] if e.get("shortest_paths") else None
    keys = {e["scene_id"].split("/")[-1] + "_" + e["object_category"] for e in episodes}
    goals = {}
    for k in sorted(keys):
        goals[k] = mp3d["goals_by_category"][k][:1]
        for g in goals[k]:
            g["view_points"] = g["view_points"][:2]
    small = {"goals_by_category": goals, "episodes": episodes,
             "category_to_task_category_id": mp3d["category_to_task_category_id"],
             "category_to_mp3d_category_id": mp3d["category_to_mp3d_category_id"]}
    gibson = json.loads(gzip.open(os.path.join(
        FIX, "habitat", "pointnav_gibson_v2_val_mini", "content", "Pablo.json.gz")).read())
    gibson["episodes"] = gibson["episodes"][:4]
    for name, doc in (("mp3d-objectnav", small), ("gibson-pointnav", gibson)):
        put("habitat_json", f"seed-{name}.json", compact(doc))
        put("habitat_json_gz", f"seed-{name}.json.gz", gz(compact(doc)))
    for path in sorted(glob.glob(os.path.join(BAD, "*.json.gz"))):
        name = os.path.basename(path)[: -len(".json.gz")]
        put("habitat_json", f"seed-bad-{name}.json", ungz(read(path)))
        put("habitat_json_gz", f"seed-bad-{name}.json.gz", read(path))


def sidecars():
    side = read(os.path.join(FIX, "scenes", "two_boxes.semantic.json"))
    put("sidecar", "seed-two_boxes.json", side)
    doc = json.loads(side)
    doc["up"] = "y"
    doc.pop("mesh_objects")
    put("sidecar", "seed-y-up-runs-only.json", compact(doc))
    doc.pop("triangle_objects")
    doc["mesh_objects"] = {"floor": 5, "box": 9}
    put("sidecar", "seed-mesh-objects-only.json", compact(doc))
    put("sidecar", "seed-bad.json", read(os.path.join(BAD, "sidecar_bad.semantic.json")))


def plys():
    put("ply", "seed-quads_colored.ply", read(os.path.join(FIX, "scenes", "quads_colored.ply")))
    put("ply", "seed-truncated.ply", read(os.path.join(BAD, "scene_truncated.ply")))
    # Replica's binary layout: float xyz + uchar rgb vertices, quads with an int object_id.
    verts = [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1), (0, 1, 0), (1, 1, 0)]
    faces = [((0, 1, 2, 3), 4), ((0, 1, 5, 4), 6)]
    header = ("ply\nformat binary_little_endian 1.0\n"
              f"element vertex {len(verts)}\nproperty float x\nproperty float y\n"
              "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
              f"element face {len(faces)}\nproperty list uchar int vertex_indices\n"
              "property int object_id\nend_header\n").encode()
    body = b"".join(struct.pack("<fffBBB", *v, 200, 100, 50) for v in verts)
    body += b"".join(struct.pack("<B4ii", 4, *f, oid) for f, oid in faces)
    put("ply", "seed-replica-binary.ply", header + body)
    ascii_ply = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                 "property int object_id\nend_header\n0 0 0\n1 0 0\n0 0 1\n3 0 1 2 7\n")
    put("ply", "seed-ascii-object-id.ply", ascii_ply)


def hm3d():
    # The layout habitat-sim reads for HM3D: a header, then id,RRGGBB,"category",region.
    head = "HM3D Semantic Annotations\n"
    rows = [(1, "9A5EA3", "wall", 0), (2, "F2C9D4", "chair", 0), (3, "1B7F3A", "bed", 1),
            (4, "00A0FF", "toilet", 2), (5, "777777", "kitchen cabinet, lower", 3),
            (6, "ABCDEF", "tv", -1)]
    put("hm3d_semantic_txt", "seed-objects.txt",
        head + "".join(f'{i},{c},"{n}",{r}\n' for i, c, n, r in rows))
    put("hm3d_semantic_txt", "seed-crlf-blanks.txt",
        head.replace("\n", "\r\n") + '7,000007,"bed",-1 \r\n\r\n3,00000a,"chair",1\t\r\n')
    put("hm3d_semantic_txt", "seed-bad-duplicate-colour.txt",
        head + '1,0000FF,"chair",0\n2,0000ff,"bed",0\n')
    put("hm3d_semantic_txt", "seed-bad-no-header.txt", '1,0000FF,"chair",0\n')


def mp3d():
    # A house file (ASCII 1.1) with every record kind habitat-sim knows: H L R P S V C O E; the
    # fuzz target's semantic mesh names objects 0, 1 and 2.
    z = " 0 0 0 0 0"
    lines = ["ASCII 1.1",
             "H scan beyond 0 0 0 0 4 4 3 3 1 2 0 0 0 0 0 -1 -1 0 5 5 6" + z,
             "L 0 2 - 2 2 0.1 -1 -1 0 5 5 3" + z,
             "L 1 1 - 2 2 3.1 -1 -1 3 5 5 6" + z,
             "R 0 0 0 0 b 1 1 0.1 0 0 0 2 2 2.7 2.6" + z,
             "R 1 0 0 0 a 3 1 0.1 2 0 0 4 2 2.7 2.6" + z,
             "R 2 1 0 0 l 2 2 3.1 0 0 3 4 4 5.7 2.6" + z,
             "P 0 0 1 door 2 0.5 0 2 1.5 2" + z[:-2],
             "S 0 0 0 floor 1 1 0.1 0 0 1 0 0 0 2 2 0.1" + z,
             "V 0 0 floor 1 1 0.1 0 0 1 0 0 0",
             "C 0 3 chair 3 chair" + z,
             "C 1 4 bed 11 bed" + z,
             "C 2 7 toilet 18 toilet" + z,
             "O 0 0 0 1 1 0.5 1 0 0 0 1 0 0.3 0.3 0.5" + z + " 0 0 0",
             "O 1 0 1 1.5 1.5 0.4 1 0 0 0 1 0 1 0.8 0.4" + z + " 0 0 0",
             "O 2 1 2 3 1 0.4 1 0 0 0 1 0 0.2 0.3 0.4" + z + " 0 0 0",
             "O 3 2 -1 2 2 3.5 1 0 0 0 1 0 0.2 0.2 0.2" + z + " 0 0 0",
             "E 0 0 1 0.2 1 1 0.5 0.7 0.7 0 1.3 1.3 1" + z,
             "E 1 1 2 0.8 1.5 1.5 0.4 0.5 0.7 0 2 2 0.8" + z]
    put("mp3d_house", "seed-house.house", "\n".join(lines) + "\n")
    put("mp3d_house", "seed-crlf-hashed-names.house",
        "\r\n".join(lines[:5] + ["C 0 5 kitchen#cabinet 7 cabinet" + z, "C 1 3 chair 3 chair" + z,
                                  "O 0 0 0 1 1 0.5 1 0 0 0 1 0 0.3 0.3 0.5" + z + " 0 0 0",
                                  "O 1 0 1 1 1 0.5 1 0 0 0 1 0 0.3 0.3 0.5" + z + " 0 0 0",
                                  "O 2 -1 1 1 1 0.5 1 0 0 0 1 0 0.3 0.3 0.5" + z + " 0 0 0"]) +
        "\r\n")
    put("mp3d_house", "seed-bad-out-of-order.house", "ASCII 1.1\nC 1 3 chair 3 chair" + z + "\n")
    put("mp3d_house", "seed-bad-short.house", "ASCII 1.1\nO 0 5 0 1 2 3\n")


def glb():
    rng = random.Random(1)
    for i in range(8):
        put("glb_roundtrip", f"seed-random-{i}", bytes(rng.randrange(256) for _ in range(512)))


def json_files(target, patterns):
    for pattern in patterns:
        for path in sorted(glob.glob(os.path.join(ROOT, pattern))):
            put(target, "seed-" + os.path.basename(path), read(path))


def results():
    run_manifest = {"pipeline_name": "oracle", "episodes": "episodes/demo/set0",
                    "scenes_dir": "datasets",
                    "fingerprint": {"pipeline": {"agent": "oracle", "privileged": True},
                                    "episodes_hash": "c757308f99aead99", "shard": "0/1"}}
    for name in ("oracle", "forward-only", "exchangeable"):
        lines = read(os.path.join(FIX, "golden", f"{name}.jsonl")).split(b"\n")
        body = b"\n".join(lines[:3]) + b"\n"
        put("results", f"seed-{name}.jsonl", body)
        put("results", f"seed-{name}-with-manifest",
            compact(run_manifest) + b"\n#results\n" + body)
    put("results", "seed-garbage.jsonl", read(os.path.join(BAD, "results_garbage.jsonl")))


def model_cards():
    weights = b"beyond fuzz weights\n"  # model_card.cpp's fixed model.pt
    sha = hashlib.sha256(weights).hexdigest()
    for path in sorted(glob.glob(os.path.join(ROOT, "models", "*", "model.pt.json"))):
        card = json.loads(read(path))
        card["sha256"] = sha
        card.pop("log", None)
        put("model_card", "seed-" + os.path.basename(os.path.dirname(path)) + ".json",
            json.dumps(card, indent=1).encode())


def name_patterns():
    # The built-in table in two halves (the whole is over the size limit), and the unit tests'
    # bad rule files.
    table = json.loads(read(os.path.join(ROOT, "lib", "scene", "data", "name_patterns.json")))
    table.pop("description", None)
    rules = table["rules"]
    for i, part in enumerate((rules[: len(rules) // 2], rules[len(rules) // 2:])):
        put("name_patterns", f"seed-builtin-{i}.json", compact(dict(table, rules=part)))
    fmt = {"format": "beyond-name-patterns/1"}
    bad = [
        {"format": "beyond-name-patterns/2", "rules": []},
        dict(fmt, rules={}),
        dict(fmt, rules=[{"word": "x"}]),
        dict(fmt, rules=[{"word": "x", "contains": "y", "category": "c"}]),
        dict(fmt, rules=[{"word": "x", "kind": "wall"}]),
        dict(fmt, rules=[{"word": "", "category": "c"}]),
        dict(fmt, rules=[{"word": "x", "kind": "door", "category": "c"}]),
        dict(fmt, rules=[{"contains": "tisch", "category": "dining table"},
                         {"word": "gartenzwerg", "kind": "ignore"}]),
    ]
    for i, doc in enumerate(bad):
        put("name_patterns", f"seed-rules-{i}.json", compact(doc))


def furniture_catalogs():
    # A small catalogue (two entries, one OBJ with its MTL, a rotation and a \\u escape), its
    # properties alone, and the bad-input corpus's catalogues.
    props = ("id=Seed#Catalogue\nname=Seed\nlicense=Public domain\n"
             "id#1=Seed#toilet\nname#1=Toilets unit\nmodel#1=/seed/t/m.obj\nmultiPartModel#1=true\n"
             "width#1=40\ndepth#1=70\nheight#1=80\ncreator#1=Caf\\u00e9\n"
             "id#2=Seed#stand\nname#2=TV stand\nmodel#2=seed/t/m.obj\nwidth#2=120\ndepth#2=50\n"
             "height#2=60\nelevation#2=10\nmodelRotation#2=0 0 1 0 1 0 -1 0 0\n")
    obj = "mtllib m.mtl\nv 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 4\nusemtl w\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
    files = [("PluginFurnitureCatalog.properties", props), ("seed/t/m.obj", obj),
             ("seed/t/m.mtl", "newmtl w\nKd 0.6 0.4 0.2\n")]
    import io
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as z:
        for name, text in files:
            z.writestr(zipfile.ZipInfo(name, date_time=(2020, 1, 1, 0, 0, 0)), text)
    put("furniture_catalog", "seed-catalogue.sh3f", buf.getvalue())
    put("furniture_catalog", "seed-properties.txt", props)
    for path in sorted(glob.glob(os.path.join(BAD, "catalogue_*.sh3f"))):
        put("furniture_catalog", "seed-" + os.path.basename(path), read(path))


def main():
    clear()
    habitat()
    sidecars()
    plys()
    hm3d()
    mp3d()
    glb()
    json_files("preset", ["lib/agents/presets/*.json", "lib/learn/presets/*.json",
                          "tests/fixtures/golden/*-*.json", "tests/bad_inputs/files/preset_*.json"])
    json_files("episode_spec", ["episodes/specs/*.json", "tests/fixtures/golden/spec.json",
                                "tests/bad_inputs/files/spec_*.json"])
    json_files("thresholds", [".ci/thresholds.json", "reports/demo-thresholds.json",
                              "tests/bad_inputs/files/thresholds_*.json"])
    results()
    model_cards()
    name_patterns()
    furniture_catalogs()


if __name__ == "__main__":
    main()
