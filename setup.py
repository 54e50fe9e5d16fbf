"""The kernels compiled ahead into the wheel's modules (see build_backend/structface_build.py);
everything else about the package is in pyproject.toml."""

import os
import subprocess
import sys

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildWithKernels(build_py):
    def run(self):
        super().run()
        if os.environ.get("STRUCTFACE_BUILD_PRECOMPILE") == "1" and not self.editable_mode:
            self._precompile()

    def _precompile(self):
        env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
        # before the build environment's own path (pip's isolation puts its packages there)
        path = [os.path.abspath(self.build_lib), *filter(None, [env.get("PYTHONPATH")])]
        env.update(PYTHONPATH=os.pathsep.join(path), PYTHONDONTWRITEBYTECODE="1")
        done = subprocess.run([sys.executable, "-m", "structface.precompile"], env=env,
                              check=False)
        if done.returncode != 0:
            print("structface: some kernels were not compiled ahead; they compile on first use",
                  file=sys.stderr)


setup(cmdclass={"build_py": BuildWithKernels})
