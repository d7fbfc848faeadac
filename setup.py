"""pip install . (docs/python.md "Installing"): the package from the CMake build.

The Python files come from python/granpack; the compiled module _granpack
and the granpack binary from the CMake build tree (GRANPACK_BUILD_DIR,
default ./build), which is configured (Release) when it does not exist and
brought up to date otherwise, so an install after `make` compiles nothing.
The binary ships inside the package (granpack/bin/granpack), with the
scripts it draws its figures with (granpack/scripts), and the `granpack`
console script runs it (granpack/_command.py).
"""
import os
import shutil
import subprocess

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

HERE = os.path.dirname(os.path.abspath(__file__))


def cmake_build():
    build = os.path.abspath(os.environ.get("GRANPACK_BUILD_DIR", os.path.join(HERE, "build")))
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        subprocess.check_call(["cmake", "-S", HERE, "-B", build, "-DCMAKE_BUILD_TYPE=Release"])
    subprocess.check_call(["cmake", "--build", build, "--target", "granpack", "granpack_python", "--parallel",
                           str(os.cpu_count() or 1)])
    return build


class BuildFromCMake(build_py):
    def run(self):
        super().run()
        build = cmake_build()
        package = os.path.join(self.build_lib, "granpack")
        modules = [n for n in os.listdir(os.path.join(build, "python", "granpack")) if n.startswith("_granpack.")]
        if not modules:
            raise SystemExit(f"setup.py: {build}/python/granpack has no _granpack module (configure with "
                             "GRANPACK_PYTHON_MODULE=ON)")
        for name in modules:
            shutil.copy2(os.path.join(build, "python", "granpack", name), package)
        os.makedirs(os.path.join(package, "bin"), exist_ok=True)
        shutil.copy2(os.path.join(build, "granpack"), os.path.join(package, "bin", "granpack"))
        # The scripts the commands draw their figures with (src/cli/python_scripts.h).
        scripts = os.path.join(package, "scripts")
        os.makedirs(scripts, exist_ok=True)
        for name in os.listdir(os.path.join(HERE, "python")):
            if name.endswith(".py"):
                shutil.copy2(os.path.join(HERE, "python", name), scripts)
        with open(os.path.join(package, "_build.py"), "w") as f:
            f.write("import os\n\n# The granpack command installed with this package.\n"
                    "BINARY = os.path.join(os.path.dirname(os.path.abspath(__file__)), \"bin\", \"granpack\")\n")


class BinaryDistribution(Distribution):
    """A wheel for this platform and interpreter: it carries a compiled module and binary."""

    def has_ext_modules(self):
        return True


setup(cmdclass={"build_py": BuildFromCMake}, distclass=BinaryDistribution)
