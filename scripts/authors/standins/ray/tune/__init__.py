"""Our stand-in for `ray.tune`, for running the authors' `run(config)` directly (no Ray).

- `report(**metrics)`: called by their `run()` once per iteration, at its end. It hands the
  metrics and the caller's frame (their `run()`, whose locals hold the whole training state) to
  the hook the harness installed with `set_report_hook`; the harness writes its row and its
  checkpoint there. Without a hook it only prints the metrics.
- `checkpoint_dir(step)`: a temporary folder, deleted on exit (their code saves the network's
  state_dict there; the harness checkpoints on its own, more completely, in `report`).
- `grid_search`, `CLIReporter`, `run`: placeholders so that their module imports; their `main()`
  (the Ray grid) is not run through this stand-in.
"""
import contextlib
import sys
import tempfile

_report_hook = None


def set_report_hook(hook):
    global _report_hook
    _report_hook = hook


def report(**metrics):
    if _report_hook is None:
        print("tune.report", metrics)
        return
    _report_hook(metrics, sys._getframe(1))


@contextlib.contextmanager
def checkpoint_dir(step=None):
    with tempfile.TemporaryDirectory(prefix="authors-tune-checkpoint-") as d:
        yield d


def grid_search(values):
    return {"grid_search": list(values)}


class CLIReporter:
    def __init__(self, *args, **kwargs):
        pass


def run(*args, **kwargs):
    raise NotImplementedError("ray.tune stand-in: tune.run is not available; run scripts/authors/run.py")
