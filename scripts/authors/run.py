#!/usr/bin/python3
"""Runs the AUTHORS' own code (their `run(config)` of `cascade_mirror_rl_fqi.py`, MirrorRL commit
0034aa6) at one setting, checkpointing after every iteration, and stores the run in this
package's CSV schema. Their code is not part of this package: it is run from --code DIR
(make variable AUTHORS_CODE), never copied. Our stand-ins for `gym` (old API over Gymnasium) and
`ray.tune` (and `matplotlib.pyplot`, imported and never used in a run) are in scripts/authors/standins/.

How it drives their code: their `run()` is called as is. It calls `tune.report(...)` once per
iteration, at the end of the iteration; our stand-in hands the metrics and their `run()`'s frame
to `on_report` below, which appends the row and writes the checkpoint. The state that lives
across iterations in their `run()` (read from its locals, never changed there) is:
  cascade_qfunc (the network; their Adam is created anew every epoch, so it carries nothing),
  data (the replay memory), total_ts, curr_cum_rwd (the return of the episode in progress),
  returns_list, env_sampler.env (the environment: Gymnasium's state, its np_random, their
  step counter done_steps) and env_sampler.curr_rollout (a generator suspended in the middle of
  the current episode: episodes continue across iterations), plus the random streams: torch's
  global generator (their action sampling, neuron initialisation, DataLoader shuffling),
  NumPy's global one and Python's `random` (unused by their code; saved anyway).
The generator cannot be pickled: we save the last transition it yielded (obs, act, rwd, done,
terminal, nobs, nact). On resume, if `done`, the episode was over (a new one starts, as
theirs would); otherwise their own `Sampler._rollout` is started with two one-shot overrides:
its `env.reset()` returns the saved `nobs` without touching the environment, and its first
`policy(...)` call returns the saved `nact` without drawing a random number. It then steps the
environment exactly as the suspended generator would have.
Resuming = calling their `run()` again with max_epoch = the iterations left, and at its start
(before any random number is drawn for the next iteration) putting the saved objects in place
of the fresh ones: `CascadeQ(...)` returns the saved network, `update_logging_stats` gets the
saved counters, and the first `rollouts()` call restores the environment, the episode, the
replay memory (filled into their `data` dict in place) and the random streams.

Files: OUT (the CSV; written only when the run is complete, by rename), OUT with .provenance,
OUT with .checkpoint and .progress (during the run, removed at the end: the network and streams,
and the rows so far in OUT's columns) and .lock. Every write is a temporary file, fsync, rename.
"""
import argparse
import contextlib
import datetime
import fcntl
import hashlib
import io
import math
import os
import platform
import random
import shlex
import socket
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

HERE = os.path.dirname(os.path.abspath(__file__))
STANDINS = os.path.join(HERE, "standins")

AUTHORS_COMMIT = "0034aa6f9c4753044eb7aa1b6189ec2f1524d969"
GYMNASIUM_COMMIT = "3f0476a8cc224dcce2167cc4b6971ae0f04d5cfc"
THEIR_FILES = ["cascade_mirror_rl_fqi.py", "cascade_mirror_rl_brm.py", "cascade_nn.py", "rl_tools.py",
               "msc_tools.py", "pendulum_discrete.py"]
HEADER = "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds"
CHECKPOINT_FORMAT = 2
# Only for tests/authors (negative controls: the test must see a broken resume differ).
FAULT = os.environ.get("AUTHORS_RUN_FAULT", "")


class StopRun(Exception):
    pass


def die(message, code=2):
    print(f"authors-run: {message}", file=sys.stderr)
    sys.exit(code)


def sha256_files(paths, root):
    h = hashlib.sha256()
    for p in paths:
        h.update(os.path.relpath(p, root).encode() + b"\0")
        with open(p, "rb") as f:
            h.update(f.read())
        h.update(b"\0")
    return h.hexdigest()


def tree_py_files(root):
    out = []
    for d, dirs, files in os.walk(root):
        dirs[:] = sorted(x for x in dirs if x != "__pycache__")
        out += [os.path.join(d, f) for f in sorted(files) if f.endswith(".py")]
    return out


def harness_sha256():
    return sha256_files([os.path.abspath(__file__)] + tree_py_files(STANDINS), HERE)


def fsync_dir(path):
    fd = os.open(os.path.dirname(os.path.abspath(path)) or ".", os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def atomic_write(path, data: bytes):
    tmp = f"{path}.tmp.{os.getpid()}"
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
    fsync_dir(path)


def fmt(x, digits=9):
    x = float(x)
    if not math.isfinite(x):
        return "nan"
    s = f"{x:.{digits}g}"
    return "0" if s == "-0" else s


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--code", required=True, help="the authors' MirrorRL checkout (make variable AUTHORS_CODE)")
    p.add_argument("--gymnasium", required=True, help="Gymnasium's source folder, holding gymnasium/ (make variable GYMNASIUM)")
    p.add_argument("--out", required=True, help="the CSV to write, e.g. results/authors/CONFIG/seedK.csv")
    p.add_argument("--env", required=True, help="CartPole-v1, Acrobot-v1, MountainCar-v0 or DiscretePendulum")
    p.add_argument("--n", type=int, required=True, help="nb_add_neurone_per_iter")
    p.add_argument("--eta", type=float, required=True)
    p.add_argument("--seed", type=int, required=True)
    p.add_argument("--max-epoch", type=int, default=100, help="their max_epoch: the run's number of iterations (100)")
    p.add_argument("--iterations", type=int, default=None,
                   help="stop after this many iterations (a complete run of that many rows; default: max-epoch)")
    p.add_argument("--samples", type=int, default=10000, help="nb_samp_per_iter (10000)")
    p.add_argument("--grad-steps", type=int, default=10000, help="min_grad_steps_per_iter (10000)")
    p.add_argument("--batch", type=int, default=64)
    p.add_argument("--lr", type=float, default=1e-3)
    p.add_argument("--memory", type=int, default=10000, help="max_replay_memory_size (10000)")
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--authors-commit", default=AUTHORS_COMMIT, help="the commit of --code, for the provenance")
    p.add_argument("--gymnasium-commit", default=GYMNASIUM_COMMIT, help="the commit of --gymnasium, for the provenance")
    p.add_argument("--stop-after", type=int, default=None,
                   help="(tests) exit with status 3 after writing the checkpoint of this iteration")
    p.add_argument("--status", action="store_true", help="print how far the run is and exit")
    a = p.parse_args(argv)
    if a.iterations is None:
        a.iterations = a.max_epoch
    if not 1 <= a.iterations <= a.max_epoch:
        p.error("--iterations must be in 1..--max-epoch")
    return a


def settings_tag(a, their_sha, stack):
    """What decides the numbers: a checkpoint written under another tag is refused. (The
    iteration cap is not in it: a run's first k iterations do not depend on it.) `stack`: torch's
    and NumPy's versions and the BLAS libraries (their roundings differ)."""
    return {"format": CHECKPOINT_FORMAT, "stack": stack, "env_id": a.env, "nb_add_neurone_per_iter": a.n, "eta": a.eta,
            "seed": a.seed, "nb_samp_per_iter": a.samples, "min_grad_steps_per_iter": a.grad_steps,
            "batch_size": a.batch, "lr_model": a.lr, "max_replay_memory_size": a.memory, "gamma": a.gamma,
            "authors_code_sha256": their_sha}


def model_sha256(model):
    h = hashlib.sha256()
    for k, v in model.state_dict().items():
        h.update(k.encode() + b"\0")
        h.update(v.detach().contiguous().numpy().tobytes())
    return h.hexdigest()


def main(argv):
    a = parse_args(argv)
    code, gym_dir = os.path.abspath(a.code), os.path.abspath(a.gymnasium)
    missing = [f for f in THEIR_FILES if not os.path.isfile(os.path.join(code, f))]
    out = os.path.abspath(a.out)
    base = out[:-4] if out.endswith(".csv") else out
    # How far a run is needs neither their code nor Gymnasium: its CSV, or its progress file
    # (without their code, the checkpoint's settings cannot be compared with this command's).
    if a.status and (os.path.exists(out) or not os.path.exists(base + ".checkpoint")):
        print(f"{a.out}: " + ("stored" if os.path.exists(out) else "not started"))
        return 0
    if a.status and (missing or not os.path.isfile(os.path.join(gym_dir, "gymnasium", "__init__.py"))):
        progress = base + ".progress"
        if os.path.exists(progress):
            kv = dict(l.split(" = ", 1) for l in open(progress).read().splitlines() if " = " in l)
            print(f"{a.out}: checkpoint at iteration {kv.get('iterations_reached', '?')} of {a.iterations} "
                  "(from its progress file; without AUTHORS_CODE and GYMNASIUM its settings are not compared)")
        else:
            print(f"{a.out}: checkpoint, no progress file (pass AUTHORS_CODE and GYMNASIUM to read it)")
        return 0
    if missing:
        die(f"AUTHORS_CODE={a.code}: not the authors' MirrorRL checkout (missing {', '.join(missing)}); "
            "`make authors-code` fetches it, or pass AUTHORS_CODE=DIR")
    if not os.path.isfile(os.path.join(gym_dir, "gymnasium", "__init__.py")):
        die(f"GYMNASIUM={a.gymnasium}: no gymnasium/__init__.py there; `make authors-code` fetches it, "
            "or pass GYMNASIUM=DIR (the folder that holds gymnasium/)")
    if os.path.isdir(os.path.join(code, ".git")):
        import subprocess
        head = subprocess.run(["git", "-C", code, "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
        if head != a.authors_commit:
            die(f"AUTHORS_CODE={a.code} is a checkout of {head}, not of {a.authors_commit} (AUTHORS_COMMIT)")
    try:
        import numpy as np
        import torch
    except ImportError as e:
        die(f"{sys.executable} cannot import {e.name}: install python3-torch python3-numpy python3-pandas")

    # Their folder, our stand-ins and Gymnasium, for this process only.
    sys.path[:0] = [code, STANDINS, gym_dir]
    torch.set_num_threads(1)

    ckpt_path, prov_path, lock_path = base + ".checkpoint", base + ".provenance", base + ".lock"
    progress_path = base + ".progress"
    their_sha = sha256_files([os.path.join(code, f) for f in THEIR_FILES], code)
    stack = f"torch {torch.__version__}, numpy {np.__version__}, blas: {blas_library()}"
    tag = settings_tag(a, their_sha, stack)

    def tag_difference(other):
        other = other or {}
        return "; ".join(f"{k}: checkpoint {other.get(k)!r}, this command {tag.get(k)!r}"
                         for k in sorted(set(tag) | set(other)) if tag.get(k) != other.get(k))

    def load_checkpoint(for_status=False):
        if not os.path.exists(ckpt_path):
            return None
        ck = torch.load(ckpt_path)
        if ck.get("tag") != tag and not for_status:
            die(f"{ckpt_path} was written by another command or software stack, so it is not resumed:\n  "
                + tag_difference(ck.get("tag")).replace("; ", "\n  ") +
                "\nrun the command it was written by (the same settings, AUTHORS_BLAS, torch), "
                "or remove it to start this run over")
        return ck

    if a.status:
        if os.path.exists(out):
            print(f"{a.out}: stored")
        else:
            ck = load_checkpoint(for_status=True)
            print(f"{a.out}: " + ("not started" if ck is None else
                  f"checkpoint at iteration {ck['iteration']} of {a.iterations}, "
                  f"{ck['wall_seconds']:.0f} s so far, {len(ck['processes'])} process(es)"
                  + ("" if ck.get("tag") == tag else
                     f" (written by another command or stack: {tag_difference(ck.get('tag'))})")))
        return 0
    if os.path.exists(out):
        print(f"authors-run: {a.out} is stored; nothing to do")
        return 0

    os.makedirs(os.path.dirname(out), exist_ok=True)
    lock = open(lock_path, "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        die(f"{a.out} is being run by another process ({lock_path} is locked)", 1)

    ck = load_checkpoint()
    import cascade_mirror_rl_fqi as fqi  # their module (imports gym, ray.tune, matplotlib: our stand-ins)
    import rl_tools
    from ray import tune

    me = {"harness_sha256": harness_sha256(), "package": package_commit(), "started": now(), "pid": os.getpid(),
          "host": socket.gethostname(), "start_iteration": 0 if ck is None else ck["iteration"]}
    state = {"rows": [] if ck is None else ck["rows"], "iteration": 0 if ck is None else ck["iteration"],
             "wall_seconds": 0.0 if ck is None else ck["wall_seconds"],
             "processes": ([] if ck is None else ck["processes"]) + [me]}
    if ck is not None:
        print(f"authors-run: resuming {a.out} from its checkpoint at iteration {ck['iteration']}")
    if state["iteration"] > a.iterations:
        die(f"{ckpt_path} is at iteration {state['iteration']}, past --iterations {a.iterations}: its network is "
            f"not that of iteration {a.iterations}; run with --iterations >= {state['iteration']}")
    if state["iteration"] == a.iterations:
        finish(a, out, prov_path, ckpt_path, state, ck["model_sha256"], their_sha)
        return 0

    pending = {"network": ck is not None, "counters": ck is not None, "sampler": ck is not None}

    class ResumableSampler(rl_tools.Sampler):
        """Their Sampler, noting the last transition its episode generator yielded."""
        def __init__(self, env):
            super().__init__(env)
            self.last_transition = None

        def _rollout(self, render=False, device=None):
            return self._track(super()._rollout(render, device))

        def _track(self, gen):
            for t in gen:
                self.last_transition = t
                yield t
            self.last_transition = None

        def _resumed_rollout(self, t, render, device):
            nobs, nact = t[5], t[6]
            env = self.env

            def reset_once():
                del env.reset          # one shot: the instance attribute goes, the class method is back
                return nobs
            real_policy = self.policy

            def policy_once(x):
                self.policy = real_policy
                return nact
            env.reset, self.policy = reset_once, policy_once
            yield from self._track(rl_tools.Sampler._rollout(self, render, device))

        def rollouts(self, policy, min_trans, max_trans, render=False, device=None):
            if pending["sampler"]:
                pending["sampler"] = False
                restore_into_run(self, sys._getframe(1), policy, render, device)
                if self.last_transition is not None:
                    # A generator's body runs at its first next(), inside their rollouts(), after
                    # it has set self.policy: the one-shot overrides are installed only then.
                    self.curr_rollout = self._resumed_rollout(self.last_transition, render, device)
            return super().rollouts(policy, min_trans, max_trans, render, device)

    def restore_into_run(sampler, frame, policy, render, device):
        data = frame.f_locals.get("data")
        if not isinstance(data, dict) or data:
            die("internal: their run() has no empty `data` dict at its first rollouts() (code changed?)")
        data.update(ck["data"])
        sampler.env = ck["env"]
        t = ck["last_transition"]
        sampler.last_transition = t if (t is not None and not bool(t[3])) else None
        sampler.curr_rollout = []
        if FAULT == "skip-episode":      # tests/authors: a resume that forgets the episode in progress
            sampler.last_transition = None
        if FAULT != "skip-rng":          # tests/authors: a resume that forgets torch's random stream
            torch.set_rng_state(ck["rng_torch"])
        np.random.set_state(ck["rng_numpy"])
        random.setstate(ck["rng_python"])

    real_cascade_q = fqi.CascadeQ

    def cascade_q(dim_s, nb_act):
        if pending["network"]:
            pending["network"] = False
            net = ck["network"]
            if (net.dim_input, net.dim_output) != (dim_s, nb_act):
                die("internal: the checkpoint's network has other dimensions")
            return net
        return real_cascade_q(dim_s, nb_act)

    real_update = fqi.update_logging_stats

    def update_logging_stats(rwds, dones, curr_cum_rwd, returns_list, total_ts):
        if pending["counters"]:
            pending["counters"] = False
            curr_cum_rwd, returns_list, total_ts = ck["curr_cum_rwd"], ck["returns_list"], ck["total_ts"]
        return real_update(rwds, dones, curr_cum_rwd, returns_list, total_ts)

    fqi.Sampler, fqi.CascadeQ, fqi.update_logging_stats = ResumableSampler, cascade_q, update_logging_stats

    clock = {"t": time.time(), "cpu": time.process_time()}

    def on_report(metrics, frame):
        seconds = time.time() - clock["t"]
        cpu_seconds = time.process_time() - clock["cpu"]
        loc = frame.f_locals
        sampler, net = loc["env_sampler"], loc["cascade_qfunc"]
        nb_act = int(loc["nb_act"])
        state["iteration"] += 1
        it = state["iteration"]
        row = {"iteration": it, "steps": int(loc["total_ts"]), "reward": float(metrics["average_reward"]),
               "eval_reward": float("nan"), "loss": float(metrics["q_error_train"]),
               "entropy": float(metrics["entropy"]), "kl": float(metrics["kl"]) * nb_act,
               "kl_theirs": float(metrics["kl"]), "hidden": int(net.nb_hidden), "seconds": seconds, "cpu_seconds": cpu_seconds,
               "episodes": len(loc["returns_list"])}
        state["rows"].append(row)
        state["wall_seconds"] += seconds
        env = sampler.env
        for attr in ("reset",):           # a one-shot override not consumed (cannot happen): refuse
            if attr in vars(env):
                die("internal: a one-shot override is still installed at the checkpoint")
        msha = model_sha256(net)
        ckpt = {"tag": tag, "iteration": it, "rows": state["rows"], "wall_seconds": state["wall_seconds"],
                "processes": state["processes"], "network": net, "data": loc["data"],
                "total_ts": loc["total_ts"], "curr_cum_rwd": loc["curr_cum_rwd"],
                "returns_list": loc["returns_list"], "env": env, "last_transition": sampler.last_transition,
                "rng_torch": torch.get_rng_state(), "rng_numpy": np.random.get_state(),
                "rng_python": random.getstate(), "model_sha256": msha}
        buf = io.BytesIO()
        torch.save(ckpt, buf)
        atomic_write(ckpt_path, buf.getvalue())
        # The run so far, readable without torch (the report's "in progress" column): key = value
        # lines, the settings and each logged column as a list; not a .csv, so that nothing takes
        # a run in progress for a stored one.
        atomic_write(progress_path, progress_text(a, state["rows"]).encode())
        print(f"authors-run: {a.out}: iteration {it}/{a.iterations} done in {seconds:.1f} s ({cpu_seconds:.1f} s CPU) "
              f"(reward {row['reward']:.4g}, hidden {row['hidden']}); checkpoint written, "
              + ("an episode in progress" if sampler.last_transition is not None and not bool(sampler.last_transition[3])
                 else "at an episode's end"), flush=True)
        if it >= a.iterations:
            state["model_sha256"] = msha
            raise StopRun()
        if a.stop_after is not None and it >= a.stop_after:
            print(f"authors-run: --stop-after {a.stop_after}: stopping with the checkpoint of iteration {it}")
            sys.stdout.flush()
            os._exit(3)
        clock["t"], clock["cpu"] = time.time(), time.process_time()

    tune.set_report_hook(on_report)
    config = {"env_id": a.env, "max_epoch": a.max_epoch - state["iteration"], "nb_samp_per_iter": a.samples,
              "min_grad_steps_per_iter": a.grad_steps, "nb_add_neurone_per_iter": a.n, "batch_size": a.batch,
              "lr_model": a.lr, "max_replay_memory_size": a.memory, "eta": a.eta, "gamma": a.gamma,
              "seed": a.seed}
    try:
        fqi.run(config)
    except StopRun:
        pass
    if state["iteration"] < a.iterations:
        die(f"their run() returned after {state['iteration']} iterations, expected {a.iterations}", 1)
    finish(a, out, prov_path, ckpt_path, state, state["model_sha256"], their_sha)
    return 0


def command_line():
    """The harness's command, with the third-party folders as the make variables that give them
    (their contents are identified by commit and sha256 above, not by where they were here)."""
    args, out, i = sys.argv[1:], [], 0
    names = {"--code": "$AUTHORS_CODE", "--gymnasium": "$GYMNASIUM"}
    while i < len(args):
        x = args[i]
        key = x.split("=", 1)[0]
        if key in names:
            out.append(f"{key} {names[key]}")
            i += 1 if "=" in x else 2
            continue
        out.append(shlex.quote(x))
        i += 1
    env = "OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 " + ("LD_LIBRARY_PATH=$AUTHORS_BLAS " if os.environ.get("LD_LIBRARY_PATH") else "")
    return env + " ".join([sys.executable, "scripts/authors/run.py"] + out)


def package_commit():
    """This package's commit (git HEAD) and whether scripts/authors/ differs from it, or 'unknown'."""
    import subprocess
    root = os.path.dirname(os.path.dirname(HERE))
    try:
        head = subprocess.run(["git", "-C", root, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=30)
        dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--", "scripts/authors"],
                               capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if head.returncode != 0:
        return "unknown (not a git checkout)"
    return head.stdout.strip() + (" with uncommitted changes in scripts/authors" if dirty.stdout.strip() else "")


def blas_library():
    """The BLAS libraries this process has mapped (after importing torch), each with the sha256
    of its file: Debian's libblas3 is the reference BLAS; OpenBLAS gives other roundings (and is
    faster), so a run's BLAS is part of its checkpoint's tag."""
    try:
        libs = sorted({os.path.realpath(l.split()[-1]) for l in open("/proc/self/maps")
                       if "/" in l and "blas" in os.path.basename(l.split()[-1]).lower()})
    except OSError:
        return "unknown"
    out = []
    for x in libs:
        with open(x, "rb") as f:
            out.append(f"{os.path.basename(x)} sha256 {hashlib.sha256(f.read()).hexdigest()[:16]}")
    return "; ".join(out) or "unknown"


def cpu_model():
    """The first core's model name with its family and model numbers and the core count, as
    build/micarl's provenance gives them ("AMD EPYC (family 26, model 2; 2 cores)")."""
    return describe_cpu()[0]


def describe_cpu(path="/proc/cpuinfo"):
    """(model, vector extensions) of the first core in PATH, as src/io/provenance.cpp's describe_cpu."""
    fields, flags = {}, []
    try:
        for l in open(path):
            if not l.strip():
                if fields:
                    break
                continue
            k, _, v = l.partition(":")
            k, v = k.strip(), v.strip()
            if k == "flags":
                flags = v.split()
            elif k in ("model name", "cpu family", "model"):
                fields[k] = v
    except OSError:
        pass
    model = fields.get("model name") or platform.processor() or "unknown"
    numbers = (f"family {fields['cpu family']}, model {fields['model']}; "
               if "cpu family" in fields and "model" in fields else "")
    model += f" ({numbers}{os.cpu_count()} cores)"
    ext = [x for x in ("fma", "avx2", "avx512f", "avx512bw", "avx512vl", "avx512_bf16") if x in flags]
    return model, " ".join(ext) or "none of fma avx2 avx512f avx512bw avx512vl avx512_bf16"


def now():
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def progress_text(a, rows):
    """A run in progress: its settings, the iterations reached and its logged columns so far."""
    lines = [f"env_id = {a.env}", f"nb_add_neurone_per_iter = {a.n}", f"eta = {a.eta!r}", f"seed = {a.seed}",
             f"iterations = {a.iterations}", f"iterations_reached = {len(rows)}"]
    lines += [f"{k} = " + " ".join(fmt(r[k]) for r in rows) for k in ("steps", "reward", "loss", "entropy", "seconds")]
    return "\n".join(lines) + "\n"


def rows_csv(rows):
    """The logged rows in this package's CSV schema (HEADER)."""
    lines = [HEADER]
    for r in rows:
        lines.append(",".join([str(r["iteration"]), str(r["steps"]), fmt(r["reward"]), "nan", fmt(r["loss"]),
                               fmt(r["entropy"]), fmt(r["kl"]), str(r["hidden"]), f"{r['seconds']:.3f}"]))
    return "\n".join(lines) + "\n"


def finish(a, out, prov_path, ckpt_path, state, msha, their_sha):
    import numpy as np
    import pandas
    import torch
    rows = state["rows"][:a.iterations]
    csv = rows_csv(rows)
    non_finite = sum(1 for r in rows for k in ("loss", "entropy", "kl") if not math.isfinite(r[k]))
    procs = state["processes"]
    shas = sorted({p["harness_sha256"] for p in procs})
    no_return = [r["iteration"] for r in rows if not math.isfinite(r["reward"])]
    prov = [
        ("stored_as", a.out),
        ("what", "the authors' own code: run(config) of cascade_mirror_rl_fqi.py, called by scripts/authors/run.py "
                 "through our stand-ins for gym (old API over Gymnasium's classic-control environments) and ray.tune"),
        ("authors_code", "github.com/riccardodv/MirrorRL"),
        ("authors_code_commit", a.authors_commit),
        ("authors_code_sha256", f"{their_sha} (of {' '.join(THEIR_FILES)})"),
        ("gymnasium_commit", a.gymnasium_commit),
        ("gymnasium_sha256", sha256_files(tree_py_files(os.path.join(os.path.abspath(a.gymnasium), "gymnasium")),
                                          os.path.abspath(a.gymnasium)) + " (of gymnasium/**/*.py)"),
        ("package_commit", " ; ".join(sorted({p.get("package", "unknown") for p in procs}))
                           + " (this package's git HEAD when each process of the run started)"),
        ("harness_sha256", " ".join(shas) + " (scripts/authors/run.py and scripts/authors/standins/**/*.py"
                           + ("; CHANGED between the processes of this run" if len(shas) > 1 else "") + ")"),
        ("python", platform.python_version()),
        ("torch", torch.__version__),
        ("numpy", np.__version__),
        ("pandas", pandas.__version__),
        ("threads", f"1 (torch.set_num_threads(1), OMP_NUM_THREADS={os.environ.get('OMP_NUM_THREADS')})"),
        ("blas", blas_library() + (" (LD_LIBRARY_PATH=$AUTHORS_BLAS)" if os.environ.get("LD_LIBRARY_PATH")
                                   else " (the system's)")),
        ("blas_threads", f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS', 'unset')}"),
        ("cpu", cpu_model()),
        ("cpu_vector_extensions", describe_cpu()[1]),
        ("env_id", a.env),
        ("nb_add_neurone_per_iter", a.n),
        ("eta", repr(a.eta)),
        ("seed", a.seed),
        ("nb_samp_per_iter", a.samples),
        ("min_grad_steps_per_iter", a.grad_steps),
        ("batch_size", a.batch),
        ("lr_model", repr(a.lr)),
        ("max_replay_memory_size", a.memory),
        ("gamma", repr(a.gamma)),
        ("max_epoch", a.max_epoch),
        ("iterations_reached", len(rows)),
        ("stopped_early", (f"yes: --iterations {a.iterations} of max_epoch {a.max_epoch}; a complete run of "
                           f"{len(rows)} iterations (their first iterations do not depend on max_epoch)")
                          if a.iterations < a.max_epoch else "no"),
        ("resumed_from_checkpoint", "no" if len(procs) == 1 else
                    "yes, at iteration " + ", ".join(str(p["start_iteration"]) for p in procs[1:])),
        ("processes", "; ".join(f"{p['started']} pid {p['pid']} on {p['host']} from iteration {p['start_iteration']}"
                                for p in procs)),
        ("wall_seconds", fmt(state["wall_seconds"], 6) + " (sum of the iterations' seconds column; an iteration "
                          "interrupted and redone counts once)"),
        ("cpu_seconds", (fmt(sum(r["cpu_seconds"] for r in rows), 6) + " (this process's CPU time summed over the "
                         "iterations: what the run costs on one core, whatever else ran beside it)")
                        if all("cpu_seconds" in r for r in rows) else
                        f"{fmt(sum(r.get('cpu_seconds', 0.0) for r in rows), 6)} for the "
                        f"{sum('cpu_seconds' in r for r in rows)} iterations that measured it; not known for "
                        f"{sum('cpu_seconds' not in r for r in rows)} iterations run by an earlier harness"),
        ("finished", now()),
        ("command", command_line()),
        ("final_model_sha256", msha),
        ("iterations_without_a_finished_episode", " ".join(map(str, no_return)) if no_return else "none"),
        ("non_finite_values_stored_as_nan", non_finite),
        ("columns", "reward = their average_reward (mean return of the last 20 finished training episodes, "
                    "nan before the first); loss = their q_error_train (mean squared TD residual of the last epoch); "
                    "entropy = their entropy (of the new policy, mean over the replay memory's states, divided by log|A|); "
                    "kl = their kl times |A|: KL(new || old) = sum_a new(a) log(new(a)/old(a)) summed over actions, "
                    "mean over the replay memory's states, 1e-12 added to both distributions as theirs does "
                    "(their kl is that averaged over actions); steps = their total_ts; "
                    "hidden = cascade_qfunc.nb_hidden; seconds = wall time of the iteration; eval_reward = nan "
                    "(their code has no evaluation)"),
    ]
    text = "".join(f"{k} = {v}\n" for k, v in prov)
    atomic_write(prov_path, text.encode())
    atomic_write(out, csv.encode())
    for p in (ckpt_path, os.path.splitext(ckpt_path)[0] + ".lock", os.path.splitext(ckpt_path)[0] + ".progress"):
        with contextlib.suppress(FileNotFoundError):
            os.remove(p)
    fsync_dir(out)
    print(f"authors-run: {a.out}: stored, {len(rows)} iterations, {state['wall_seconds']:.0f} s")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
