import os

import matplotlib

# Ascent kernels run in CasADi's virtual machine in the tests (same results): a fresh
# machine would otherwise compile one C library per test vehicle and wind. The
# compiled path is tested explicitly (tests/test_trajectory_kernels.py).
os.environ.setdefault("LVCTL_COMPILE_KERNELS", "0")

matplotlib.use("Agg")
