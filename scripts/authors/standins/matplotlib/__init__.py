"""Our stand-in for `matplotlib`: only `matplotlib.pyplot`, which the authors' `cascade_nn.py`
imports at its top and uses only in its own demonstration, never in a run. With it the harness
needs no plotting library (a fresh machine has none), and a call into it fails loudly."""
