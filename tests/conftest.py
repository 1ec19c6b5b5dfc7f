import atexit
import os
import shutil
import tempfile

import matplotlib

# The suite meets lvctl as a newcomer does: an empty kernel cache (a fresh folder per
# run, unless LVCTL_CACHE_DIR is set) and compilation on. The first ascent solve of the
# run compiles the optimiser kernels once (they do not depend on the vehicle or the
# wind); every later solve loads them. The virtual-machine path is tested explicitly
# (compile=False / compile_kernels=False).
if "LVCTL_CACHE_DIR" not in os.environ:
    _CACHE = tempfile.mkdtemp(prefix="lvctl-test-cache-")
    os.environ["LVCTL_CACHE_DIR"] = _CACHE
    atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)

matplotlib.use("Agg")
