"""Our stand-in for `ray.tune.schedulers`: a placeholder so that the authors' module imports."""


class ASHAScheduler:
    def __init__(self, *args, **kwargs):
        pass
