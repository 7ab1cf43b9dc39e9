"""Our stand-in for the old `gym` package (the API of gym <= 0.25), enough for the authors' code.

The authors' code calls `gym.make(id)`, reads and overwrites `env._max_episode_steps`, calls
`env.seed(s)`, `env.reset() -> obs` and `env.step(a) -> (obs, reward, done, info)`, and reads
`action_space` / `observation_space`. Here each environment is Gymnasium's own classic-control
class (`gymnasium.make(id).unwrapped`, no wrappers), and this class gives it the old API:

- `seed(s)`: the next `reset()` is `reset(seed=s)` (Gymnasium seeds `np_random` from s there);
  later resets continue that generator, as an old-API env did after `seed(s)`.
- `step(a)`: done = terminated or truncated, where truncated means `_max_episode_steps` steps
  since the last reset (the old `TimeLimit`); `info["TimeLimit.truncated"]` as old gym set it.
  The authors set `_max_episode_steps = inf` and count the horizon themselves.

Everything here is plain data (Gymnasium's env, its generator, counters), so it pickles: the
harness checkpoints the environment, its state and its random generator with it.
"""
import math

import gymnasium

__version__ = "0.0-standin"


class OldApiEnv:
    def __init__(self, env_id):
        spec = gymnasium.spec(env_id)
        self.env_id = env_id
        self.env = gymnasium.make(env_id).unwrapped
        self._max_episode_steps = spec.max_episode_steps
        self._elapsed_steps = 0
        self._pending_seed = None
        self.action_space = self.env.action_space
        self.observation_space = self.env.observation_space

    @property
    def unwrapped(self):
        return self.env

    def seed(self, seed=None):
        self._pending_seed = seed
        return [seed]

    def reset(self):
        self._elapsed_steps = 0
        seed, self._pending_seed = self._pending_seed, None
        obs, _info = self.env.reset(seed=seed)
        return obs

    def step(self, action):
        obs, reward, terminated, truncated, info = self.env.step(action)
        self._elapsed_steps += 1
        done = bool(terminated or truncated)
        if self._max_episode_steps is not None and not math.isinf(self._max_episode_steps) \
                and self._elapsed_steps >= self._max_episode_steps:
            info = dict(info)
            info["TimeLimit.truncated"] = not done
            done = True
        return obs, reward, done, info

    def render(self, *args, **kwargs):
        return None

    def close(self):
        self.env.close()


def make(env_id, **kwargs):
    if kwargs:
        raise TypeError(f"gym stand-in: make({env_id!r}) takes no options, got {sorted(kwargs)}")
    return OldApiEnv(env_id)
