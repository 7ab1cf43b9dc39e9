"""Our stand-in for `ray`: only `ray.tune`, as far as the authors' `run()` uses it."""
