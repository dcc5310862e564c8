#!/usr/bin/env python3
"""The layers' dependency direction (docs/ARCHITECTURE.md, Layers).

Every source file belongs to the library of its folder (the deepest folder that has one). Every
#include "path" of a project file must name a file of the same library or of a library that it
links, directly or through others; the links themselves come from CMake (layers.txt, written by
tendril_layer() at configure time). Also: no source file outside a library's folder, and no
cycle. Usage: structure_test.py SOURCE_DIR LAYERS_FILE [--unbuilt ROOT ...]

A root named after --unbuilt is a folder this build leaves out by option (python/ with
-DTENDRIL_PYTHON=OFF, as the sanitizer builds do): its files are not checked, since no library of
this configuration owns them.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE_ROOTS = ("core", "devices", "render", "platform", "app", "python")


def load_layers(path):
    layers = {}  # name -> (folder, [deps])
    with open(path) as f:
        for line in f:
            if not line.strip():
                continue
            head, _, deps = line.partition(":")
            name, folder = head.split()
            layers[name] = (folder, deps.split())
    return layers


def closure(layers):
    reach = {}

    def visit(name, stack):
        if name in reach:
            return reach[name]
        if name in stack:
            raise SystemExit("cycle: " + " -> ".join(stack + [name]))
        out = set()
        for d in layers[name][1]:
            if d in layers:
                out |= {d} | visit(d, stack + [name])
        reach[name] = out
        return out

    for n in layers:
        visit(n, [])
    return reach


def owner(path, by_folder):
    best = None
    for folder, name in by_folder.items():
        if path.startswith(folder + "/") and (best is None or len(folder) > len(best[0])):
            best = (folder, name)
    return best[1] if best else None


def main():
    src, layers_file = sys.argv[1], sys.argv[2]
    rest = sys.argv[3:]
    unbuilt = set()
    if rest:
        if rest[0] != "--unbuilt" or len(rest) < 2:
            print("usage: structure_test.py SOURCE_DIR LAYERS_FILE [--unbuilt ROOT ...]")
            return 2
        unbuilt = set(rest[1:])
    layers = load_layers(layers_file)
    if len(layers) < 5:
        print("structure: only %d layers in %s" % (len(layers), layers_file))
        return 1
    reach = closure(layers)
    by_folder = {folder: name for name, (folder, _) in layers.items()}
    errors = []
    checked = 0
    for root in SOURCE_ROOTS:
        if root in unbuilt:
            print("structure: %s/ not built in this configuration, not checked" % root)
            continue
        for dirpath, _, files in os.walk(os.path.join(src, root)):
            for fn in files:
                if not fn.endswith((".h", ".cc")):
                    continue
                rel = os.path.relpath(os.path.join(dirpath, fn), src)
                lib = owner(rel, by_folder)
                if lib is None:
                    errors.append("%s: in no library's folder" % rel)
                    continue
                with open(os.path.join(src, rel), encoding="utf-8") as f:
                    text = f.read()
                for inc in INCLUDE.findall(text):
                    if inc.split("/")[0] not in SOURCE_ROOTS:
                        continue
                    checked += 1
                    if not os.path.exists(os.path.join(src, inc)):
                        errors.append("%s: includes %s, which does not exist" % (rel, inc))
                        continue
                    dep = owner(inc, by_folder)
                    if dep != lib and dep not in reach[lib]:
                        errors.append("%s (%s) includes %s (%s), which %s does not link"
                                      % (rel, lib, inc, dep, lib))
    for e in errors:
        print("structure: " + e)
    print("structure: %d libraries, %d project includes checked, %d violations"
          % (len(layers), checked, len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
