"""Stand-in for trimesh: load() of an ASCII PLY (vertices, triangles), Scene for an isinstance
check, util.wrap_as_stream. Nothing else."""
import numpy as np

from stand_in_error import StandInError

from . import util  # noqa: F401


class Scene:
    pass


class Trimesh:
    def __init__(self, vertices=None, faces=None, process=False, **_):
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.faces = np.asarray(faces, dtype=np.int64)


def load(file_obj=None, file_type=None, **_):
    if file_type != "ply":
        raise StandInError("trimesh stand-in loads ASCII PLY only, not %r" % file_type)
    lines = file_obj.read().decode("ascii").splitlines()
    if not lines or lines[0] != "ply" or "format ascii 1.0" not in lines[1]:
        raise StandInError("trimesh stand-in loads ASCII PLY only")
    counts, at = {}, 2
    while lines[at] != "end_header":
        words = lines[at].split()
        if words[0] == "element":
            counts[words[1]] = int(words[2])
        at += 1
    at += 1
    v = np.array([[float(x) for x in lines[at + i].split()[:3]] for i in range(counts["vertex"])])
    at += counts["vertex"]
    f = np.array([[int(x) for x in lines[at + i].split()[1:4]] for i in range(counts["face"])])
    return Trimesh(v, f)
