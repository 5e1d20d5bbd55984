"""`pip install --no-build-isolation .` builds the C++ extension with CMake (Debian packages from
scripts/install-deps.sh) and installs the `edgebench` package. --no-build-isolation keeps pip
from fetching setuptools from PyPI."""
import os
import subprocess
import sys
from pathlib import Path

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = Path(__file__).resolve().parent


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = ROOT / "build-python"
        subprocess.run(["cmake", "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                        f"-DPython3_EXECUTABLE={sys.executable}", "-DEDGEBENCH_TESTS=OFF", "-DEDGEBENCH_BENCH=OFF"],
                       check=True)
        subprocess.run(["cmake", "--build", str(build), "--target", "edgebench_python", "-j", str(os.cpu_count())],
                       check=True)
        built = next((build / "python" / "edgebench").glob("_core*.so"))
        target = Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(built.read_bytes())
        # load_mesh runs assimp in this helper, found beside _core*.so
        worker = target.parent / "edgebench-load-worker"
        worker.write_bytes((build / "python" / "edgebench" / "edgebench-load-worker").read_bytes())
        worker.chmod(0o755)


setup(packages=["edgebench"], package_dir={"": "python"}, ext_modules=[Extension("edgebench._core", sources=[])],
      cmdclass={"build_ext": CMakeBuild})
