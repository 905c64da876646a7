#!/usr/bin/env python3
"""Writes a copy of a glTF scene in which every object label names surfaces of one material.

A path key's vertex kinds carry object labels (node extras.lpe_label, inherited by children, the
nearest one wins) and material labels, not colours: in examples/cornell the label `walls` covers
the white back wall and ceiling, the red left wall and the green right one, and every unlabelled
diffuse object (the blue and yellow boxes among them) is the one kind `R:D`. channel_study.py
asks what predicting G and B from R per key would save if a key did fix the path's colours; this
gives it such a scene to render. Each mesh node that has no label of its own gets its node name
as its label when it has no label at all, or when the label it inherits also covers meshes of
another material; nothing else changes (geometry, materials, lights, camera, the buffer).
Standard library only.

    python3 bench/log_size/relabel_scene.py examples/cornell/cornell.gltf OUT.gltf
"""

import json
import sys


def materials_of(gltf, node):
    """The materials of a node's own mesh."""
    mesh = gltf["nodes"][node].get("mesh")
    if mesh is None:
        return set()
    return {p.get("material") for p in gltf["meshes"][mesh]["primitives"]}


def relabel(gltf):
    nodes = gltf["nodes"]
    parent = {c: i for i, n in enumerate(nodes) for c in n.get("children", [])}

    def own_label(i):
        return nodes[i].get("extras", {}).get("lpe_label")

    def label_holder(i):
        """The node whose label node i inherits (itself included), or None."""
        while i is not None and own_label(i) is None:
            i = parent.get(i)
        return i

    def covered(holder):
        """The materials of every mesh node that takes its label from `holder`."""
        return set().union(*(materials_of(gltf, i) for i in range(len(nodes))
                             if label_holder(i) == holder))

    changed = []
    holders = [label_holder(i) for i in range(len(nodes))]
    for i, node in enumerate(nodes):
        if node.get("mesh") is None or own_label(i) is not None:
            continue
        if holders[i] is None or len(covered(holders[i])) > 1:
            changed.append((i, node.get("name", f"node{i}")))
    for i, name in changed:
        nodes[i].setdefault("extras", {})["lpe_label"] = name
    return [name for _, name in changed]


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: relabel_scene.py IN.gltf OUT.gltf")
    with open(sys.argv[1]) as f:
        gltf = json.load(f)
    names = relabel(gltf)
    with open(sys.argv[2], "w") as f:
        json.dump(gltf, f, separators=(",", ":"))
    print(f"relabel_scene: labelled {len(names)} nodes: {' '.join(names)}")


if __name__ == "__main__":
    main()
