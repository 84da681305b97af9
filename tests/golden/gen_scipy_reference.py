"""Regenerates butter_9_20_1000_scipy.txt (needs scipy; CI only reads the committed file).

    python3 tests/golden/gen_scipy_reference.py > tests/golden/butter_9_20_1000_scipy.txt
"""
import numpy as np
import scipy
from scipy import signal

sos = signal.butter(9, 20, fs=1000, output="sos")
print(f"# scipy {scipy.__version__}: signal.butter(9, 20, fs=1000, output='sos')")
print("# rows: b0 b1 b2 a0 a1 a2 (scipy signs); then sosfilt(sos, unit impulse), 400 samples")
for row in sos:
    print(" ".join(repr(float(v)) for v in row))
x = np.zeros(400)
x[0] = 1.0
for v in signal.sosfilt(sos, x):
    print(repr(float(v)))
