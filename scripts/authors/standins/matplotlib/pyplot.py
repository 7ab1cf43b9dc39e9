"""Our stand-in for `matplotlib.pyplot`: importable, and any use of it is an error, so that a run
that started to plot would stop rather than go on without its figure."""


def __getattr__(name):
    raise RuntimeError(f"matplotlib.pyplot.{name}: the harness's stand-in (scripts/authors/standins/matplotlib) "
                       "does not plot; a run of the authors' code does not use it")
