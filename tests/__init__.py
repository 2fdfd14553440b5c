import os
import platform
import sys

# One instruction set for the numerical code on every x86-64 machine: OpenBLAS, numpy and
# numba otherwise pick their kernels by CPU (AVX-512 where there is one), and a contact trial
# grows the rounding difference into other rows (tests/scenarios/golden.py). Set before numpy
# and numba are imported, for pytest and for ``python -m tests.scenarios.golden`` alike.
if platform.machine() in ("x86_64", "AMD64") and "numpy" not in sys.modules:
    os.environ["OPENBLAS_CORETYPE"] = "Haswell"
    os.environ["NPY_DISABLE_CPU_FEATURES"] = "X86_V4 AVX512_ICL AVX512_SPR"  # numpy 2.4 names
    os.environ["NUMBA_CPU_NAME"] = "haswell"
