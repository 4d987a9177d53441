"""Fixtures for the ltmc module's tests: the command-line tools to compare with, the bundled sample
and the conformance vectors, and files made from them once per session.

Run by ctest (tests/CMakeLists.txt: python_module), which sets PYTHONPATH to BUILD/python and
LTMC_TOOLS (the folder of ltmc-dec, ltmc-enc and ltmc-cat), LTMC_SAMPLE (the sample's OBJ frames)
and LTMC_VECTORS (tests/vectors).
"""
import os
import re
import subprocess

import numpy as np
import pytest


def _env_path(name):
    value = os.environ.get(name)
    if not value or not os.path.exists(value):
        pytest.exit("%s must name an existing path (ctest's python_module sets it)" % name, returncode=2)
    return value


def natural_key(name):
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", name)]


def read_obj(path):
    """An OBJ file's vertices ((V, 3) float64) and triangles ((M, 3) int64, 0-based; polygons as
    fans v0, vi, vi+1, as ltmc-enc reads them)."""
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                vertices.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                corners = [int(token.split("/")[0]) - 1 for token in line.split()[1:]]
                faces.extend([corners[0], corners[i], corners[i + 1]] for i in range(1, len(corners) - 1))
    return np.array(vertices), np.array(faces, dtype=np.int64)


class Tools:
    """The command-line tools, run with their output captured."""

    def __init__(self, folder):
        self.folder = folder

    def path(self, tool):
        return os.path.join(self.folder, tool)

    def run(self, tool, *args, input=None, check=True):
        return subprocess.run([self.path(tool), *map(str, args)], input=input, capture_output=True, check=check)

    def stream(self, ltmc_path, check=True):
        """ltmc-dec --stream's output for a file: float32 x y z per vertex, frames back to back."""
        return self.run("ltmc-dec", "--stream", ltmc_path, check=check)

    def encode_live(self, rest_obj, frames, out, *options):
        """`ltmc-enc - --rest REST -o OUT OPTIONS` fed `frames` ((F, V, 3)) as raw float32."""
        raw = np.ascontiguousarray(frames, dtype="<f4").tobytes()
        self.run("ltmc-enc", "-", "--rest", rest_obj, "-o", out, "-y", *options, input=raw)
        with open(out, "rb") as f:
            return f.read()


@pytest.fixture(scope="session")
def tools():
    return Tools(_env_path("LTMC_TOOLS"))


@pytest.fixture(scope="session")
def sample_dir():
    return _env_path("LTMC_SAMPLE")


@pytest.fixture(scope="session")
def vectors_dir():
    return _env_path("LTMC_VECTORS")


@pytest.fixture(scope="session")
def sample(sample_dir):
    """The bundled sample's frames ((40, 2904, 3) float32, as `ltmc-enc -` would be fed them), its
    faces ((M, 3) int64) and the path of its first frame (the rest mesh for `ltmc-enc -`)."""
    names = sorted((n for n in os.listdir(sample_dir) if n.endswith(".obj")), key=natural_key)
    frames, faces = [], None
    for name in names:
        vertices, frame_faces = read_obj(os.path.join(sample_dir, name))
        frames.append(vertices.astype(np.float32))
        if faces is None:
            faces = frame_faces
    return {"frames": np.stack(frames), "faces": faces, "rest": os.path.join(sample_dir, names[0])}


@pytest.fixture(scope="session")
def files(tools, sample_dir, tmp_path_factory):
    """.ltmc files made once by the tools: the sample at the defaults (`default`), with --gop 10
    (`gop10`, four GOPs) and --keep-face-order (`input_order`), and `long`: gop10 joined five
    times by ltmc-cat (200 frames)."""
    folder = tmp_path_factory.mktemp("files")
    made = {}
    for name, options in (("default", []), ("gop10", ["--gop", "10"]), ("input_order", ["--keep-face-order"])):
        made[name] = str(folder / (name + ".ltmc"))
        tools.run("ltmc-enc", sample_dir, "-o", made[name], *options)
    made["long"] = str(folder / "long.ltmc")
    tools.run("ltmc-cat", *([made["gop10"]] * 5), "-o", made["long"])
    return made


@pytest.fixture(scope="session")
def segmented(tools, sample_dir, tmp_path_factory):
    """A file whose topology changes (format 1.8), joined by ltmc-cat from three files of other
    meshes: frames 1-4 of the sample textured with a seam (tests/uv/make_textured.py), frames 5-7
    as they are (no texture coordinates), and frames 8-9 with a vertex and a face more (2905
    vertices); all at --gop 2. Its segments start at frames 0, 4 and 7. Returns the path, and
    `obj`: ltmc-dec's OBJ frames of it (each with its segment's faces and texture coordinates)."""
    import sys
    folder = tmp_path_factory.mktemp("segmented")
    make_textured = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "tests", "uv",
                                 "make_textured.py")
    textured, plain, grown = (folder / name for name in ("textured", "plain", "grown"))
    subprocess.run([sys.executable, make_textured, sample_dir, str(textured), "--frames", "4"], check=True,
                   capture_output=True)
    plain.mkdir()
    grown.mkdir()
    for i in (5, 6, 7):
        with open(os.path.join(sample_dir, "%d.obj" % i)) as f, open(plain / ("%d.obj" % i), "w") as out:
            out.write(f.read())
    for i in (8, 9):
        with open(os.path.join(sample_dir, "%d.obj" % i)) as f, open(grown / ("%d.obj" % i), "w") as out:
            out.write(f.read() + "v 0.1 0.2 0.3\nf 1 2 2905\n")
    pieces = []
    for piece in (textured, plain, grown):
        pieces.append(str(piece) + ".ltmc")
        tools.run("ltmc-enc", piece, "-o", pieces[-1], "--gop", "2", "--clusters", "8")
    path = str(folder / "segmented.ltmc")
    tools.run("ltmc-cat", *pieces, "-o", path)
    obj = str(folder / "obj")
    tools.run("ltmc-dec", path, "-o", obj)
    return {"path": path, "obj": obj}
