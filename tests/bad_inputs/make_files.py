#!/usr/bin/env python3
"""Writes the bad-input corpus's files (tests/bad_inputs/files/) from one small valid ObjectNav
dataset of the golden house (valid.json.gz, 2 episodes). Run once; the outputs are committed."""
import copy, gzip, json, os, sys, zipfile

here = os.path.dirname(os.path.abspath(__file__))
out = os.path.join(here, "files")
os.makedirs(out, exist_ok=True)
src = sys.argv[1]  # a generated content file (beyond gen-episodes ... content/house_00.json.gz)
d = json.load(gzip.open(src))
eps = d["episodes"][:2]
cats = {e["object_category"] for e in eps}
goals = {}
for k, v in d["goals_by_category"].items():
    if v[0]["object_category"] in cats:
        g = copy.deepcopy(v[:2])
        for o in g:
            o["view_points"] = o["view_points"][:6]
        goals[k] = g
valid = {"episodes": eps, "goals_by_category": goals,
         "category_to_task_category_id": d["category_to_task_category_id"],
         "category_to_scene_annotation_category_id": d["category_to_scene_annotation_category_id"]}

def gz(name, obj=None, raw=None):
    data = raw if raw is not None else json.dumps(obj).encode()
    with gzip.GzipFile(os.path.join(out, name), "wb", mtime=0) as f:
        f.write(data)

def text(name, s):
    with open(os.path.join(out, name), "w") as f:
        f.write(s)

def mutate(fn):
    v = copy.deepcopy(valid)
    fn(v)
    return v

gz("valid.json.gz", valid)
full = json.dumps(valid).encode()
with open(os.path.join(out, "truncated.json.gz"), "wb") as f:
    f.write(gzip.compress(full, mtime=0)[: len(gzip.compress(full, mtime=0)) // 2])
open(os.path.join(out, "empty.json.gz"), "wb").close()
with open(os.path.join(out, "not_gzip.json.gz"), "wb") as f:
    f.write(b"this is not gzip data at all\n")
gz("not_json.json.gz", raw=b"{\"episodes\": [ this is not json")
gz("episodes_string.json.gz", mutate(lambda v: v.__setitem__("episodes", "none")))
gz("position_string.json.gz", mutate(lambda v: v["episodes"][0].__setitem__("start_position", ["nan", 0, 0])))
gz("position_two.json.gz", mutate(lambda v: v["episodes"][0].__setitem__("start_position", [1.0, 2.0])))
gz("rotation_three.json.gz", mutate(lambda v: v["episodes"][0].__setitem__("start_rotation", [0, 0, 1])))
gz("no_category.json.gz", mutate(lambda v: v["episodes"][0].pop("object_category")))
gz("no_scene.json.gz", mutate(lambda v: v["episodes"][0].pop("scene_id")))
gz("huge_number.json.gz", raw=full.replace(b'"start_position": [', b'"start_position": [1e999, ', 1))
gz("inf_position.json.gz", mutate(lambda v: v["episodes"][0].__setitem__("start_position", [1.0e308, 0.1, 0.0])))
def no_such_scene(v):
    for e in v["episodes"]:
        e["scene_id"] = "demo/no_such_house.glb"
    v["goals_by_category"] = {k.replace("house_00.glb", "no_such_house.glb"): g
                              for k, g in v["goals_by_category"].items()}
gz("missing_scene_file.json.gz", mutate(no_such_scene))
gz("unknown_category.json.gz", mutate(lambda v: v["episodes"][0].__setitem__("object_category", "unicorn")))
gz("top_array.json.gz", [1, 2, 3])
gz("goals_not_object.json.gz", mutate(lambda v: v.__setitem__("goals_by_category", [1])))
gz("view_point_bad.json.gz", mutate(lambda v: list(v["goals_by_category"].values())[0][0]["view_points"][0].__setitem__("agent_state", {"position": "here"})))
# Presets, specs, thresholds, scenes.
text("preset_not_json.json", '{"agent": "modular", "params": {')
text("preset_empty.json", "")
text("preset_array.json", "[1, 2]")
text("preset_unknown_module.json", '{"agent": "frontier", "params": {"goal_selector": {"type": "no-such-selector"}}}')
text("preset_out_of_range.json", '{"agent": "frontier", "params": {"navigation": {"type": "planner", "inflation": 1.5}}}')
text("preset_wrong_type.json", '{"agent": "frontier", "params": {"navigation": {"type": "planner", "inflation": "wide"}}}')
text("preset_unknown_key.json", '{"agent": "frontier", "colour": "blue"}')
text("preset_unknown_agent.json", '{"agent": "no-such-agent"}')
text("preset_nan.json", '{"agent": "frontier", "params": {"navigation": {"type": "planner", "inflation": NaN}}}')
text("preset_missing_model.json", '{"agent": "beyond-potential", "privileged": true, "params": {"goal_selector": {"type": "potential", "model": "no-such-model-dir"}}}')
spec = json.load(open(os.path.join(here, "..", "fixtures", "golden", "spec.json")))
def spec_mut(name, fn):
    s = copy.deepcopy(spec); fn(s); text(name, json.dumps(s, indent=1))
spec_mut("spec_duplicate_bin_name.json", lambda s: s["bins"][1].__setitem__("name", s["bins"][0]["name"]))
spec_mut("spec_negative_count.json", lambda s: s.__setitem__("episodes_per_class", -3))
spec_mut("spec_min_above_max.json", lambda s: s["bins"][0].update({"geodesic_min": 5.0, "geodesic_max": 1.0}))
spec_mut("spec_unknown_key.json", lambda s: s.__setitem__("colour", "blue"))
spec_mut("spec_no_classes.json", lambda s: s.__setitem__("classes", []))
spec_mut("spec_huge_count.json", lambda s: s.__setitem__("episodes_per_class", 10**30))
text("spec_not_json.json", "{\"bins\": ")
text("name_patterns_bad_rule.json", '{"format": "beyond-name-patterns/1", "rules": [{"word": "x"}]}')
text("nothing.scene_dataset_config.json", '{"stages": {"paths": {".glb": ["no_such_folder/*.glb"]}}}')
text("no_stages.scene_dataset_config.json", '{"objects": {}}')
text("thresholds_not_json.json", "[{\"pipeline\": ")
text("thresholds_unknown_metric.json", '[{"pipeline": "*", "set": "*", "class": "all", "metric": "happiness", "min": 0.5}]')
text("thresholds_min_string.json", '[{"pipeline": "*", "set": "*", "class": "all", "metric": "success", "min": "high"}]')
text("thresholds_no_bound.json", '[{"pipeline": "*", "set": "*", "class": "all", "metric": "success"}]')
text("results_garbage.jsonl", "this is not a result line\n")
text("scene_truncated.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0\n")
text("scene_no_faces.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\n")
with open(os.path.join(out, "scene_garbage.glb"), "wb") as f:
    f.write(b"glTF\x02\x00\x00\x00garbage-not-a-real-glb" * 3)
def tiny_glb():
    """A valid binary glTF of one triangle."""
    import struct
    pos = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 0, 1)
    idx = struct.pack("<3I", 0, 1, 2)
    binc = pos + idx
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
           "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
           "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                          "min": [0, 0, 0], "max": [1, 0, 1]},
                         {"bufferView": 1, "componentType": 5125, "count": 3, "type": "SCALAR"}],
           "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                           {"buffer": 0, "byteOffset": 36, "byteLength": 12}],
           "buffers": [{"byteLength": 48}]}
    j = json.dumps(doc).encode()
    j += b" " * (-len(j) % 4)
    return (struct.pack("<4sII", b"glTF", 2, 12 + 8 + len(j) + 8 + len(binc)) +
            struct.pack("<I4s", len(j), b"JSON") + j + struct.pack("<I4s", len(binc), b"BIN\0") + binc)
glb = tiny_glb()
with open(os.path.join(out, "scene_truncated.glb"), "wb") as f:  # its first half
    f.write(glb[: len(glb) // 2])
text("scene_bad.ifc", "ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('IFC4'));\nENDSEC;\nDATA;\n#1=IFCWALL(garbage;\nENDSEC;\nEND-ISO-10303-21;\n")
text("sidecar_bad.semantic.json", '{"objects": "none"}')
text("catalogue_not_zip.sh3f", "this is not a zip archive\n")
with zipfile.ZipFile(os.path.join(out, "catalogue_no_properties.sh3f"), "w") as z:  # no catalogue
    z.writestr(zipfile.ZipInfo("README.txt", date_time=(2020, 1, 1, 0, 0, 0)), "no catalogue here\n")
