"""Writes sosfiltfilt.txt, the fixture of studies/src/highpass.rs: scipy's
zero-phase Butterworth high-pass on fixed signals.

    python3 studies/tests/data/sosfiltfilt.py > studies/tests/data/sosfiltfilt.txt

Each case is a line `case <dt> <cutoff_hz> <samples>`, the design's
second-order sections (`sos b0 b1 b2 a0 a1 a2`), then one `x y` line per
sample, y = sosfiltfilt(butter(4, cutoff, 'highpass', fs=1/dt,
output='sos'), x) with scipy's defaults (odd extension, padlen 15,
sosfilt_zi initial conditions). Floats are written with repr, which
round-trips exactly.
"""
import numpy as np
import scipy
from scipy.signal import butter, sosfiltfilt


def signal(n, dt, rng):
    """Gravity, 1 Hz and 7 Hz sines, a ramp, an impulse and noise."""
    t = np.arange(n) * dt
    x = 9.81 + np.sin(2 * np.pi * t) + 0.3 * np.sin(2 * np.pi * 7.0 * t) + 0.01 * np.arange(n)
    x[n // 2] += 0.5
    return x + 0.05 * rng.standard_normal(n)


def main():
    rng = np.random.default_rng(20261223)
    print(f"# scipy {scipy.__version__}, numpy {np.__version__}; written by sosfiltfilt.py")
    # (dt, cutoff, samples): the metric's three rates at 3 Hz, the shortest
    # signal the extension allows (16 samples), and another cutoff.
    for dt, cutoff, n in [(0.01, 3.0, 600), (0.02, 3.0, 40), (0.05, 3.0, 200),
                          (0.05, 3.0, 16), (0.01, 7.5, 300)]:
        sos = butter(4, cutoff, "highpass", fs=1.0 / dt, output="sos")
        x = signal(n, dt, rng)
        y = sosfiltfilt(sos, x)
        print(f"case {dt!r} {cutoff!r} {n}")
        for row in sos:
            print("sos " + " ".join(repr(float(v)) for v in row))
        for a, b in zip(x, y):
            print(f"{float(a)!r} {float(b)!r}")


main()
