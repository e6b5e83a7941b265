#!/usr/bin/env python3
"""Writes the seed corpora fuzz/corpus/NAME/ from assets/ and the cases of issue 19 (1e999, deep
nesting, invalid UTF-8, huge weights, counts past the limits, /dev/zero-like runs of NUL bytes).
Run from the repository root; `build/apprentice` (when built) adds a learning result."""
import json, os, pathlib, shutil, struct, subprocess, zlib

ROOT = pathlib.Path(__file__).resolve().parent.parent
CORPUS = ROOT / "fuzz" / "corpus"


def put(name, file, data):
    d = CORPUS / name
    d.mkdir(parents=True, exist_ok=True)
    (d / file).write_bytes(data if isinstance(data, bytes) else data.encode())


def copy(name, *paths):
    for p in paths:
        put(name, p.name, p.read_bytes())


def common(name, sample):
    """The crashes of issue 19 in every JSON harness, around a valid `sample` document."""
    text = sample.decode()
    put(name, "issue19-1e999.json", text.replace("1", "1e999", 1) if "1" in text else "[1e999]")
    put(name, "issue19-deep.json", "[" * 300 + "]" * 300)
    put(name, "issue19-deep-member.json", '{"format":' + '{"a":' * 300 + "1" + "}" * 301)
    put(name, "issue19-utf8.json", sample.replace(b'"format"', b'"form\xff\xfeat"', 1))
    put(name, "issue19-utf8-value.json", sample.replace(b'"version"', b'"name": "bad \xc3\x28", "version"', 1))
    put(name, "issue19-nul.json", b"\0" * 4096)
    put(name, "issue19-empty.json", b"")


def png16(width, height, pixels, text=b"apprentice.terrain\x000 1 0.05"):
    """A 16-bit grayscale PNG with the terrain's tEXt chunk."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + b"".join(struct.pack(">H", pixels(i, j)) for i in range(width)) for j in range(height))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)) +
            chunk(b"tEXt", text) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def clear_corpus():
    """Removes the generated seeds; inputs a fuzzer found (finding-*) stay, they are regression cases."""
    for f in CORPUS.glob("*/*"):
        if not f.name.startswith("finding-"):
            f.unlink()


def imitation(exe):
    """Data sets and saved policies of every kind, written by `apprentice imitate` on the gridworld,
    and hand-made hostile ones."""
    tmp = ROOT / "build" / "fuzz-seed-imitation"
    tmp.mkdir(parents=True, exist_ok=True)
    runs = [("bc", k, []) for k in ("tabular", "linear-softmax", "knn", "mlp")]
    runs.append(("ensemble-dagger", "tabular", ["--iterations", "1", "--members", "2"]))
    for algo, kind, extra in runs:
        ds, pol = tmp / f"dataset-{algo}-{kind}.json", tmp / f"policy-{algo}-{kind}.json"
        r = subprocess.run([str(exe), "imitate", "--task", "gridworld", "--algo", algo, "--policy", kind,
                            "--dataset-out", str(ds), "--policy-out", str(pol)] + extra, capture_output=True)
        if r.returncode == 0:
            put("imitation_policy", pol.name, pol.read_bytes())
            if kind in ("tabular", "knn") or algo != "bc":
                put("imitation_dataset", ds.name, ds.read_bytes())
    for name in ("imitation_dataset", "imitation_policy"):
        seeds = sorted((CORPUS / name).glob("*.json"))
        if seeds:
            common(name, seeds[0].read_bytes())
    head = {"format": "apprentice-policy", "version": 1, "actions": {"discrete": 2, "names": ["a", "b"]},
            "observation_size": 2, "trained": True}
    put("imitation_policy", "knn-k-past-samples.json", json.dumps(dict(head, kind="knn", k=1000, samples=[
        {"observation": [0, 0], "output": [1, 0]}])))
    put("imitation_policy", "mlp-wrong-layer.json", json.dumps(dict(head, kind="mlp", hidden=3, learning_rate=0.1,
        l2=0, epochs=1, standardize={"mean": [0, 0], "scale": [1, 1]}, layers=[{"weight": [[1, 2]], "bias": [0]}])))
    nested = dict(head, kind="tabular")
    for _ in range(40):
        nested = dict(head, kind="ensemble", members=[nested])
    put("imitation_policy", "ensemble-nested-40.json", json.dumps(nested))
    put("imitation_dataset", "huge-observation.json", json.dumps({"format": "apprentice-dataset", "version": 1,
        "actions": {"discrete": 2, "names": ["a", "b"]}, "observation_names": ["x"] * 70000, "samples": []}))


def osm(A):
    """OpenStreetMap XML for routes::ImportOsm: the shipped town, a one-way pair, a closed loop,
    bad tags, a way leaving the file, broken XML and no version."""
    copy("routes_osm", A / "routes/small-town.osm")
    nodes = '<node id="1" lat="47" lon="8"/><node id="2" lat="47.001" lon="8"/><node id="3" lat="47.001" lon="8.001"/>'
    put("routes_osm", "oneway.osm", '<osm version="0.6">' + nodes +
        '<way id="9"><nd ref="1"/><nd ref="2"/><nd ref="3"/><tag k="highway" v="primary"/><tag k="oneway" v="-1"/>'
        '<tag k="lanes" v="99"/><tag k="maxspeed" v="1e999 mph"/></way></osm>')
    put("routes_osm", "loop.osm", '<osm version="0.6">' + nodes +
        '<way id="9"><nd ref="1"/><nd ref="2"/><nd ref="3"/><nd ref="1"/><tag k="highway" v="tertiary"/>'
        '<tag k="junction" v="roundabout"/></way></osm>')
    put("routes_osm", "outside.osm", '<osm version="0.6">' + nodes +
        '<way id="9"><nd ref="1"/><nd ref="7"/><nd ref="2"/><nd ref="2"/><nd ref="3"/><tag k="highway" v="residential"/></way></osm>')
    put("routes_osm", "broken.osm", '<osm version="0.6"><node id="1" lat="47" lon="8">')
    put("routes_osm", "no-version.osm", '<osm>' + nodes + '</osm>')
    put("routes_osm", "issue19-nul.osm", b"\0" * 4096)


def autosave_info():
    """Markers of autosave generations (gui/recovery_info.h): as written, from before they named the
    task, of another task, and the issue 19 cases (1e999 made a start abort on every launch)."""
    info = {"format": "apprentice.recovery", "version": 1, "saved_at": 1766300000, "path": "/tmp/a.json",
            "task": "gridworld"}
    put("autosave_info", "info.json", json.dumps(info))
    put("autosave_info", "before-task.json", json.dumps({k: v for k, v in info.items() if k != "task"}))
    put("autosave_info", "other-task.json", json.dumps(dict(info, task="parking_lot")))
    put("autosave_info", "negative-time.json", json.dumps(dict(info, saved_at=-1)))
    put("autosave_info", "saved-at-1e999.json", json.dumps(info).replace("1766300000", "1e999"))
    common("autosave_info", json.dumps(info).encode())


def main():
    CORPUS.mkdir(parents=True, exist_ok=True)
    clear_corpus()
    A = ROOT / "assets"
    toy = (A / "gridworld/toy-navigation.json").read_bytes()

    # every JSON document kind, small ones
    copy("json_document", A / "gridworld/toy-navigation.json", A / "parking_lot/training.json",
         A / "parking_lot/demos-sloppy.json", A / "terrain/training-demo.json")
    common("json_document", toy)

    copy("gridworld_scenario", A / "gridworld/toy-navigation.json", A / "gridworld/abbeel-ng-32.json")
    common("gridworld_scenario", toy)
    huge = json.loads(toy)
    huge["world"]["true_weights"] = [1e308, -1e308, 1e308, -1e308]
    put("gridworld_scenario", "issue19-huge-weights.json", json.dumps(huge))
    big = json.loads(toy)
    big["world"]["width"] = big["world"]["height"] = 4096
    put("gridworld_scenario", "issue19-4096-short-rows.json", json.dumps(big))

    demos = {"format": "apprentice.demonstrations", "version": 1, "task": "gridworld", "source": "expert",
             "demonstrations": [{"cells": [[0, 3], [1, 3], [2, 3]], "actions": ["right", "right"]}]}
    put("gridworld_demonstrations", "toy.demos.json", json.dumps(demos))
    common("gridworld_demonstrations", json.dumps(demos).encode())
    many = dict(demos, demonstrations=[{"cells": [[0, 3]]}] * 10001)
    put("gridworld_demonstrations", "issue19-10001-demonstrations.json", json.dumps(many))

    lot = (A / "parking_lot/training.json").read_bytes()
    copy("parking_lot", A / "parking_lot/training.json", A / "parking_lot/training-2.json",
         A / "parking_lot/test-angled.json")
    common("parking_lot", lot)
    boxes = json.loads(lot)
    box = {"kind": "car", "box": {"center": [1000, 1000], "heading": 0, "length": 0.1, "width": 0.1}}
    boxes["lot"]["obstacles"] = [box] * 501
    put("parking_lot", "issue19-501-boxes.json", json.dumps(boxes))
    ring = json.loads(lot)
    import math
    ring["lot"]["boundary"] = [[20 + 30 * math.cos(2 * math.pi * k / 300), 15 + 30 * math.sin(2 * math.pi * k / 300)]
                               for k in range(300)]
    put("parking_lot", "issue19-300-vertex-boundary.json", json.dumps(ring))
    wide = json.loads(lot)
    wide["lot"]["boundary"] = [[-1e308, -1e308], [1e308, -1e308], [1e308, 1e308], [-1e308, 1e308]]
    put("parking_lot", "issue19-1e308-boundary.json", json.dumps(wide))

    copy("parking_demonstrations", A / "parking_lot/demos-sloppy.json", A / "parking_lot/demos-reverse.json")
    common("parking_demonstrations", (A / "parking_lot/demos-sloppy.json").read_bytes())

    copy("terrain", A / "terrain/training.json")
    small = {"format": "apprentice.terrain", "version": 1, "name": "tiny", "width": 3, "height": 2,
             "cell_size": 0.05, "height_quantum": 0.001, "heights": [[0, 1, 2], [3, 4, 5]]}
    put("terrain", "tiny.json", json.dumps(small))
    common("terrain", json.dumps(small).encode())

    copy("terrain_demonstration", A / "terrain/training-demo.json")
    copy("terrain_demonstration", A / "terrain/training-lecture-demo.json")  # with a label_path
    tdemo = (A / "terrain/training-demo.json").read_bytes()
    common("terrain_demonstration", tdemo)
    d = json.loads(tdemo)
    d["labels"][0]["step"] = 1e300
    put("terrain_demonstration", "issue19-step-1e300.json", json.dumps(d))

    put("terrain_png", "ramp-8.png", png16(8, 8, lambda i, j: (i + j) * 4000))
    put("terrain_png", "flat-2.png", png16(2, 2, lambda i, j: 0))
    put("terrain_png", "no-text.png", png16(4, 4, lambda i, j: i * 100, text=b"Comment\0none"))
    put("terrain_png", "truncated.png", png16(8, 8, lambda i, j: i * j * 500)[:60])
    put("terrain_png", "issue19-nul.png", b"\0" * 4096)

    osm(A)
    autosave_info()

    exe = ROOT / "build" / "apprentice"
    if exe.exists():
        out = ROOT / "build" / "fuzz-seed-result.json"
        r = subprocess.run([str(exe), "learn", "--scenario", str(A / "gridworld/toy-navigation.json"),
                            "--algorithm", "projection", "--iterations", "3", "--out", str(out)],
                           capture_output=True)
        if r.returncode == 0:
            put("learning_result", "toy-projection.json", out.read_bytes())
    result = {"format": "apprentice.learning_result", "version": 1, "algorithm": "projection", "options": {},
              "scenario": "toy", "scenario_digest": "0", "feature_names": ["a", "b"], "gamma": 0.9,
              "scaled": False, "mu_expert": [1, 2], "demonstrations": {}, "seconds": 0, "iterations": [],
              "final": {"weights": [0, 1], "lambda": [], "mu_mix": [1, 2], "closest_single": 0,
                        "converged": True, "policy_mu": [], "policies": []}}
    put("learning_result", "minimal.json", json.dumps(result))
    common("learning_result", json.dumps(result).encode())

    if exe.exists():
        imitation(exe)

    for p in list((A / "scripts").glob("*.txt")) + list((ROOT / "tests/gui/scripts").glob("*.txt")):
        put("script", p.name, p.read_bytes())
    put("script", "issue19-drag-steps.txt", "drag cell 0 0 cell 3 0 steps 2000000000\n")
    put("script", "issue19-1e300.txt", "frames 1e300\nweights 1e300 -1e300\nzoom 1e999\n")
    put("script", "issue19-utf8.txt", b'open scenario "bad\xff\xfe.json"\ntext "\xc3\x28"\n')
    put("script", "issue19-quote.txt", 'text "unclosed\n')
    put("script", "issue19-nul.txt", b"\0" * 4096)


if __name__ == "__main__":
    main()
