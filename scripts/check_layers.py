#!/usr/bin/env python3
"""Checks that every folder includes only the layers below it (README, "Layout").

Usage: scripts/check_layers.py [ROOT]     checks the tree at ROOT (default: this repository)
       scripts/check_layers.py --self-test  shows that a violation is caught

Each folder may include the project headers of the folders it lists, and the external
libraries it lists. A file's folder is its deepest listed folder. Exit code 1 and one line
per violation (file:line: what) when a lower layer includes a higher one.
"""
import os
import re
import sys
import tempfile

SRC = ["src/core", "src/math", "src/master", "src/fkm", "src/slave", "src/teleop", "src/sensors", "src/trajectory", "src/calibration"]

# folder -> (project folders it may include, external libraries it may use)
LAYERS = {
    "src/core": (["src/core"], ["std"]),
    "src/math": (["src/core", "src/math"], ["std", "eigen"]),
    "src/master": (["src/core", "src/math", "src/master"], ["std", "eigen"]),
    "src/fkm": (["src/core", "src/math", "src/master", "src/fkm"], ["std", "eigen"]),
    "src/slave": (["src/core", "src/math", "src/slave"], ["std", "eigen"]),
    "src/teleop": (["src/core", "src/math", "src/slave", "src/teleop"], ["std", "eigen"]),
    "src/sensors": (["src/core", "src/math", "src/master", "src/sensors"], ["std", "eigen"]),
    "src/trajectory": (["src/core", "src/math", "src/master", "src/trajectory"], ["std", "eigen"]),
    "src/calibration": (["src/core", "src/math", "src/master", "src/fkm", "src/sensors", "src/calibration"],
                        ["std", "eigen"]),
    # render/render_quality.h is plain data (a scenario's render.quality and what it sets),
    # header only: the scenario reader and the runner name a quality without the module.
    "io": (SRC + ["io", "render/render_quality.h"], ["std", "eigen", "yaml", "fmt", "posix"]),
    "render": (["render"], ["std", "mujoco", "osmesa", "png", "fmt"]),
    "sim/mjcf": (SRC + ["sim/mjcf"], ["std", "eigen", "fmt"]),
    "sim": (SRC + ["sim/mjcf", "sim"], ["std", "eigen", "mujoco", "fmt"]),
    "sim/controllers": (SRC + ["sim/mjcf", "sim", "sim/controllers"], ["std", "eigen", "mujoco", "fmt"]),
    # The runner sees the rendering module's interface only; it loads the library with dlopen.
    "sim/runner": (SRC + ["io", "sim/mjcf", "sim", "sim/controllers", "sim/runner", "render/render_module.h",
                          "render/rgb_image.h", "render/render_quality.h"],
                   ["std", "eigen", "mujoco", "fmt", "yaml", "json", "posix"]),
    "studies": (SRC + ["io", "sim/mjcf", "sim", "sim/controllers", "sim/runner", "render/render_module.h",
                       "render/rgb_image.h", "render/render_quality.h", "studies"], ["std", "eigen", "mujoco", "fmt", "yaml", "json", "posix"]),
    "apps": (SRC + ["io", "sim/mjcf", "sim", "sim/controllers", "sim/runner", "render/render_module.h",
                    "render/rgb_image.h", "render/render_quality.h", "studies", "apps"],
             ["std", "eigen", "mujoco", "fmt", "yaml", "json", "cli", "posix"]),
    # A plugin is built against the controller API and the kinematics only.
    "examples": (SRC + ["sim/controller.h"], ["std", "eigen", "mujoco"]),
}

EXTERNAL = {
    "eigen": re.compile(r"^(unsupported/)?Eigen/"),  # Eigen and its unsupported modules (Polynomials, NonLinearOptimization)
    "mujoco": re.compile(r"^mujoco/"),
    "yaml": re.compile(r"^yaml-cpp/"),
    "fmt": re.compile(r"^fmt/"),
    "json": re.compile(r"^nlohmann/"),
    "cli": re.compile(r"^CLI/"),
    "osmesa": re.compile(r"^GL/"),
    "png": re.compile(r"^png\.h$"),
    # The operating system: files, locks, signals, dynamic loading.
    "posix": re.compile(r"^(unistd|fcntl|dlfcn|signal|spawn|time)\.h$|^sys/[a-z_]+\.h$"),
    # The C++ standard library: <vector>, <cmath>, ...
    "std": re.compile(r"^[a-z_]+$"),
}

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def layer_of(path):
    """The deepest listed folder holding `path` (relative, with /), or None."""
    best = None
    for folder in LAYERS:
        if path.startswith(folder + "/") and (best is None or len(folder) > len(best)):
            best = folder
    return best


def allowed_project(header, allowed):
    """Whether `header` (a path from the root) is an allowed file, or lies in an allowed layer."""
    return header in allowed or layer_of(header) in allowed


def check(root):
    problems = []
    for directory, _, files in os.walk(root):
        rel_dir = os.path.relpath(directory, root).replace(os.sep, "/")
        if rel_dir.startswith(("build", ".git")):
            continue
        for name in sorted(files):
            if not name.endswith((".h", ".cc")):
                continue
            rel = (rel_dir + "/" + name) if rel_dir != "." else name
            layer = layer_of(rel)
            if layer is None:
                continue  # tests, bench: they may use every layer
            projects, externals = LAYERS[layer]
            with open(os.path.join(directory, name), encoding="utf-8") as source:
                for number, line in enumerate(source, 1):
                    match = INCLUDE.match(line)
                    if not match:
                        continue
                    kind, header = match.groups()
                    if kind == '"':
                        if not allowed_project(header, projects):
                            problems.append(f"{rel}:{number}: {layer}/ may not include \"{header}\" "
                                            f"(it may include: {', '.join(projects)})")
                    elif not any(EXTERNAL[e].match(header) for e in externals):
                        problems.append(f"{rel}:{number}: {layer}/ may not use <{header}> "
                                        f"(its libraries: {', '.join(externals)})")
    return problems


def self_test():
    """A tree with one violation of each kind must fail; the same tree without them must pass."""
    with tempfile.TemporaryDirectory() as root:
        def write(path, text):
            os.makedirs(os.path.join(root, os.path.dirname(path)), exist_ok=True)
            with open(os.path.join(root, path), "w", encoding="utf-8") as f:
                f.write(text)
        write("src/core/status.h", "#include <string_view>\n")
        write("sim/control_loop.h", '#include <mujoco/mujoco.h>\n#include "src/core/status.h"\n')
        clean = check(root)
        write("src/math/rotation.h", '#include <Eigen/Core>\n#include "sim/control_loop.h"\n')
        write("io/csv_table.cc", "#include <mujoco/mujoco.h>\n")
        dirty = check(root)
    ok = clean == [] and len(dirty) == 2 and "src/math/rotation.h:2" in dirty[0] and "io/csv_table.cc:1" in dirty[1]
    print("self-test:", "ok" if ok else f"FAILED: clean {clean}, dirty {dirty}")
    return 0 if ok else 1


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    problems = check(root)
    for problem in problems:
        print(problem)
    print(f"layers: {len(problems)} violation(s)" if problems else "layers: every include is from a layer below")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
