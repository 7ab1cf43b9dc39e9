#!/usr/bin/python3
"""make test-authors: the harness that runs the authors' code (scripts/authors/run.py).

Tiny runs (a few hundred samples and gradient steps per iteration, seconds each) check that a
run stopped after iteration 1 (--stop-after, and a SIGKILL in the middle of iteration 2) and
resumed gives exactly the numbers of one uninterrupted run (every column but seconds, and the
final network's sha256); that a resume which forgets torch's random stream or the episode in
progress is caught (negative controls: the comparison can fail); that a checkpoint of another
command is refused; that an interrupted run leaves no CSV; that a missing AUTHORS_CODE is named.

Usage: test_authors_runs.py AUTHORS_CODE GYMNASIUM [--required]
Without --required (make: neither variable given), missing paths or torch are a skip; with it,
a failure. The last line is `authors: N passed, N failed`.
"""
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
HARNESS = os.path.join(ROOT, "scripts", "authors", "run.py")
PY = sys.executable
HEADER = "iteration,steps,reward,eval_reward,loss,entropy,kl,hidden,seconds"

results = {"passed": 0, "failed": 0}


def check(name, ok, detail=""):
    results["passed" if ok else "failed"] += 1
    print(f"{'PASS' if ok else 'FAIL'}: {name}" + (f" ({detail})" if detail and not ok else ""), flush=True)
    return ok


def finish():
    print(f"authors: {results['passed']} passed, {results['failed']} failed")
    sys.exit(0 if results["failed"] == 0 else 1)


def main():
    args = [a for a in sys.argv[1:] if a != "--required"]
    required = "--required" in sys.argv[1:]
    if len(args) != 2:
        print(__doc__)
        sys.exit(2)
    code, gym = args
    problems = []
    if not os.path.isfile(os.path.join(code, "cascade_mirror_rl_fqi.py")):
        problems.append(f"AUTHORS_CODE={code} has no cascade_mirror_rl_fqi.py (make authors-code fetches it)")
    if not os.path.isfile(os.path.join(gym, "gymnasium", "__init__.py")):
        problems.append(f"GYMNASIUM={gym} has no gymnasium/__init__.py (make authors-code fetches it)")
    if subprocess.run([PY, "-c", "import torch, numpy, pandas"], capture_output=True).returncode != 0:
        problems.append(f"{PY} cannot import torch, numpy and pandas (apt-get install python3-torch python3-numpy python3-pandas)")
    if problems:
        for p in problems:
            print(f"authors: cannot run: {p}")
        if not required:
            print("authors: 0 passed, 0 failed (SKIPPED: pass AUTHORS_CODE=DIR GYMNASIUM=DIR to run these tests)")
            sys.exit(0)
        check("the authors' code, Gymnasium and torch are available", False, "; ".join(problems))
        finish()

    tmp = tempfile.mkdtemp(prefix="authors-test-")
    t0 = time.time()
    try:
        run_tests(code, gym, tmp)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"authors: took {time.time() - t0:.1f} s")
    finish()


def harness(code, gym, out, *extra, env=None, settings=None):
    s = settings or ["--env", "CartPole-v1", "--n", "2", "--eta", "0.1", "--seed", "1", "--max-epoch", "3",
                     "--samples", "500", "--grad-steps", "200", "--memory", "1000"]
    e = dict(os.environ, OMP_NUM_THREADS="1")
    e.pop("AUTHORS_RUN_FAULT", None)
    e.update(env or {})
    return [PY, HARNESS, "--code", code, "--gymnasium", gym, "--out", out] + s + list(extra), e


def run(cmd_env, log):
    cmd, e = cmd_env
    with open(log, "w") as f:
        return subprocess.run(cmd, stdout=f, stderr=subprocess.STDOUT, env=e, cwd=ROOT).returncode


def read_csv(path):
    with open(path) as f:
        text = f.read()
    return text


def numbers(path):
    """The CSV less its seconds column, and the final network's sha256 from the provenance."""
    lines = read_csv(path).splitlines()
    rows = [",".join(l.split(",")[:8]) for l in lines]
    prov = dict(l.split(" = ", 1) for l in open(path[:-4] + ".provenance").read().splitlines())
    return rows, prov.get("final_model_sha256"), prov


def strict_schema(path, nrows):
    text = read_csv(path)
    if not text.endswith("\n"):
        return "no final newline"
    lines = text[:-1].split("\n")
    if lines[0] != HEADER:
        return f"header {lines[0]!r}"
    if len(lines) != nrows + 1:
        return f"{len(lines) - 1} rows, expected {nrows}"
    for i, l in enumerate(lines[1:], 1):
        f = l.split(",")
        if len(f) != 9:
            return f"row {i}: {len(f)} fields"
        for x in f:
            if x != "nan":
                try:
                    v = float(x)
                except ValueError:
                    return f"row {i}: {x!r} is not a number"
                if not math.isfinite(v) or x.strip() != x:
                    return f"row {i}: {x!r}"
        if int(f[0]) != i:
            return f"row {i}: iteration {f[0]}"
    return None


def log_text(p):
    with open(p) as f:
        return f.read()


def test_time_left(tmp):
    """scripts/authors/time-left (make authors-status): the time left from a progress file."""
    tool = os.path.join(ROOT, "scripts", "authors", "time-left")

    def progress(name, total, seconds, keys=("iterations", "iterations_reached", "seconds")):
        path = os.path.join(tmp, name)
        values = {"iterations": total, "iterations_reached": len(seconds), "seconds": " ".join(map(str, seconds))}
        with open(path, "w") as f:
            f.write("env_id = CartPole-v1\n" + "".join(f"{k} = {values[k]}\n" for k in keys))
        return path

    def told(path):
        p = subprocess.run([PY, tool, path], capture_output=True, text=True)
        return p.returncode, p.stdout.strip(), p.stderr.strip()

    linear = progress("linear.progress", 20, [10 * i for i in range(1, 11)])
    rc, out, _ = told(linear)
    check("time-left: seconds growing by 10 each, 10 of 20 done: the rest of the line, 10 x (11 + ... + 20) s",
          rc == 0 and out == f"{linear}: about 26 min left (iteration 10 of 20; iterations 6-10 took 60-100 s, "
          "each about 10.0 s longer than the one before)", out)
    slowed = progress("slowed.progress", 20, [10 * i if i != 8 else 800 for i in range(1, 11)])
    rc, out, _ = told(slowed)
    check("time-left: one iteration slowed tenfold does not tilt the line", rc == 0 and "about 26 min left" in out, out)
    done = progress("done.progress", 3, [5, 6, 7])
    check("time-left: a run at its last iteration", told(done)[1] == f"{done}: every iteration done (3 of 3)", told(done)[1])
    broken = progress("broken.progress", 20, [1, 2], keys=("iterations", "iterations_reached"))
    rc, _, err = told(broken)
    check("time-left: a progress file without seconds is an error naming it (exit 2)", rc == 2 and broken in err, err)


def harness_module():
    import importlib.util
    spec = importlib.util.spec_from_file_location("authors_run", HARNESS)
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_cpu_description(tmp):
    """The provenance's CPU, as build/micarl's (tests/test_cpu_check.cpp reads the same text): the
    first core's model name with family and model, "model" not taken for "model name"."""
    path = os.path.join(tmp, "cpuinfo")
    with open(path, "w") as f:
        f.write("processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 1\n"
                "model name\t: AMD EPYC Test\nflags\t\t: fpu sse2 fma avx2 avx512vl bmi2\n\n"
                "processor\t: 1\ncpu family\t: 99\nmodel\t\t: 9\nmodel name\t: Other\n"
                "flags\t\t: avx512f avx512_bf16\n\n")
    got = harness_module().describe_cpu(path)
    check("the provenance's CPU: model name (family, model; cores) and the vector extensions of the first core",
          got == (f"AMD EPYC Test (family 25, model 1; {os.cpu_count()} cores)", "fma avx2 avx512vl"), str(got))


def run_tests(code, gym, tmp):
    test_time_left(tmp)
    test_cpu_description(tmp)
    j = lambda *p: os.path.join(tmp, *p)

    # 1. One uninterrupted run: the reference.
    ref = j("ref", "seed1.csv")
    rc = run(harness(code, gym, ref), j("ref.log"))
    if not check("an uninterrupted tiny run (CartPole-v1, n = 2, 3 iterations) finishes", rc == 0 and os.path.exists(ref),
                 f"exit {rc}: {log_text(j('ref.log'))[-2000:]}"):
        return
    bad = strict_schema(ref, 3)
    check("its CSV has our schema: header, 3 rows, finite numbers or nan, a final newline", bad is None, bad)
    ref_rows, ref_sha, prov = numbers(ref)
    check("its provenance names the commits, versions, resumed_from_checkpoint = no, 3 iterations",
          prov.get("resumed_from_checkpoint") == "no" and prov.get("iterations_reached") == "3" and "torch" in prov
          and len(prov.get("authors_code_commit", "")) == 40 and ref_sha is not None, str(prov)[:300])
    text = open(ref[:-4] + ".provenance").read()
    here = harness_module().describe_cpu()
    check("its provenance names this CPU's family and model and its vector extensions",
          prov.get("cpu") == here[0] and prov.get("cpu_vector_extensions") == here[1] and "(family " in here[0],
          f"{prov.get('cpu')!r} / {prov.get('cpu_vector_extensions')!r}")
    check("the provenance names the third-party folders by variable, not by where they are here",
          code not in text and gym not in text and "$AUTHORS_CODE" in text, text[-400:])
    check("no checkpoint, progress file or lock is left beside a finished run",
          not any(os.path.exists(j("ref", "seed1" + x)) for x in (".checkpoint", ".progress", ".lock")))

    # 2. Stopped after iteration 1, resumed by the same command.
    out = j("stop", "seed1.csv")
    rc = run(harness(code, gym, out, "--stop-after", "1"), j("stop1.log"))
    first = log_text(j("stop1.log"))
    check("--stop-after 1 exits 3 with a checkpoint and no CSV or provenance",
          rc == 3 and os.path.exists(j("stop", "seed1.checkpoint")) and not os.path.exists(out)
          and not os.path.exists(j("stop", "seed1.provenance")), f"exit {rc}")
    check("the checkpoint of iteration 1 falls in the middle of an episode (the resumed episode is exercised)",
          "iteration 1/3 done" in first and "an episode in progress" in first.split("iteration 1/3 done")[1].split("\n")[0])
    progress = j("stop", "seed1.progress")
    kv = dict(l.split(" = ", 1) for l in open(progress).read().splitlines()) if os.path.exists(progress) else {}
    check("beside the checkpoint, the run so far (.progress): its settings, 1 iteration of 3, the reward of the stored run's row 1",
          kv.get("env_id") == "CartPole-v1" and kv.get("iterations_reached") == "1" and kv.get("iterations") == "3"
          and kv.get("reward", "").split() == [ref_rows[1].split(",")[2]]
          and kv.get("steps", "").split() == [ref_rows[1].split(",")[1]], f"{kv} vs {ref_rows[:2]}")
    # make authors-status without their code or Gymnasium (a clone that has only results/): how far
    # each run is, from its CSV or its progress file, exit 0.
    nowhere = j("no-such-folder")
    for path, want in ((ref, "stored"), (out, "checkpoint at iteration 1 of 3"), (j("none", "seed1.csv"), "not started")):
        cmd, e = harness(nowhere, nowhere, path, "--status")
        p = subprocess.run(cmd, capture_output=True, text=True, env=e, cwd=ROOT)
        check(f"--status without AUTHORS_CODE or GYMNASIUM says \"{want}\"", p.returncode == 0 and want in p.stdout,
              f"exit {p.returncode}: {p.stdout}{p.stderr}")
    saved = j("checkpoint-of-iteration-1")
    if os.path.exists(j("stop", "seed1.checkpoint")):
        shutil.copyfile(j("stop", "seed1.checkpoint"), saved)
    rc = run(harness(code, gym, out), j("stop2.log"))
    second = log_text(j("stop2.log"))
    ok = rc == 0 and os.path.exists(out)
    check("running the same command again resumes from iteration 1 and finishes",
          ok and "resuming" in second and "at iteration 1" in second, f"exit {rc}: {second[-1500:]}")
    if ok:
        rows, sha, prov = numbers(out)
        check("stopped + resumed = uninterrupted: every column but seconds", rows == ref_rows,
              f"\n  ref {ref_rows}\n  got {rows}")
        check("stopped + resumed = uninterrupted: the final network's sha256", sha == ref_sha, f"{sha} vs {ref_sha}")
        r = prov.get("resumed_from_checkpoint", "")
        check("its provenance says it resumed at iteration 1", r.startswith("yes") and "iteration 1" in r, r)

    # 3. SIGKILL in the middle of iteration 2 (after the checkpoint of iteration 1), then resume.
    out = j("kill", "seed1.csv")
    ck = j("kill", "seed1.checkpoint")
    cmd, e = harness(code, gym, out)
    with open(j("kill1.log"), "w") as f:
        p = subprocess.Popen(cmd, stdout=f, stderr=subprocess.STDOUT, env=e, cwd=ROOT)
        deadline = time.time() + 60
        while not os.path.exists(ck) and p.poll() is None and time.time() < deadline:
            time.sleep(0.01)
        time.sleep(0.1)
        killed = p.poll() is None
        if killed:
            p.send_signal(signal.SIGKILL)
        p.wait()
    check("a run killed (SIGKILL) during iteration 2 leaves its checkpoint and no CSV",
          killed and os.path.exists(ck) and not os.path.exists(out), f"killed={killed}")
    rc = run(harness(code, gym, out), j("kill2.log"))
    if check("the killed run resumes and finishes", rc == 0 and os.path.exists(out), f"exit {rc}"):
        rows, sha, _ = numbers(out)
        check("killed + resumed = uninterrupted (columns but seconds, final network)",
              rows == ref_rows and sha == ref_sha, f"\n  ref {ref_rows}\n  got {rows}")

    # 4. Negative controls: a resume that forgets a piece of state must be seen to differ.
    for fault, what in (("skip-rng", "torch's random stream"), ("skip-episode", "the episode in progress")):
        out = j(fault, "seed1.csv")
        os.makedirs(j(fault))
        rc1 = 3 if os.path.exists(saved) else -1
        if rc1 == 3:
            shutil.copyfile(saved, j(fault, "seed1.checkpoint"))
        rc2 = run(harness(code, gym, out, env={"AUTHORS_RUN_FAULT": fault}), j(fault + "2.log"))
        if rc1 == 3 and rc2 == 0:
            rows, sha, _ = numbers(out)
            check(f"negative control: a resume that forgets {what} differs from the uninterrupted run",
                  rows != ref_rows and sha != ref_sha)
        else:
            check(f"negative control ({fault}) runs", False, f"exit {rc1}, {rc2}")

    # 5. A checkpoint of another command is refused (and left alone).
    out = j("other", "seed1.csv")
    os.makedirs(j("other"))
    if os.path.exists(saved):
        shutil.copyfile(saved, j("other", "seed1.checkpoint"))
    other = ["--env", "CartPole-v1", "--n", "2", "--eta", "0.5", "--seed", "1", "--max-epoch", "3",
             "--samples", "500", "--grad-steps", "200", "--memory", "1000"]
    rc = run(harness(code, gym, out, settings=other), j("other2.log"))
    check("a checkpoint written with another eta is refused (exit 2), not resumed",
          rc == 2 and "another command" in log_text(j("other2.log")) and "eta" in log_text(j("other2.log")) and not os.path.exists(out)
          and os.path.exists(j("other", "seed1.checkpoint")), f"exit {rc}")

    # 6. The other environments of the plan: their env classes pickle and resume (1 of 2 iterations).
    for env_id, n in (("MountainCar-v0", "3"), ("Acrobot-v1", "3"), ("DiscretePendulum", "3")):
        s = ["--env", env_id, "--n", n, "--eta", "1", "--seed", "11", "--max-epoch", "2",
             "--samples", "300", "--grad-steps", "100", "--memory", "600"]
        a, b = j(env_id, "a", "seed11.csv"), j(env_id, "b", "seed11.csv")
        rc_a = run(harness(code, gym, a, settings=s), j(env_id + "a.log"))
        rc_b1 = run(harness(code, gym, b, "--stop-after", "1", settings=s), j(env_id + "b1.log"))
        rc_b2 = run(harness(code, gym, b, settings=s), j(env_id + "b2.log"))
        if rc_a == 0 and rc_b1 == 3 and rc_b2 == 0:
            (ra, sa, _), (rb, sb, _) = numbers(a), numbers(b)
            check(f"{env_id}: stopped after 1 of 2 iterations + resumed = uninterrupted", ra == rb and sa == sb,
                  f"\n  {ra}\n  {rb}")
        else:
            check(f"{env_id}: tiny runs finish", False, f"exits {rc_a} {rc_b1} {rc_b2}: "
                  + log_text(j(env_id + "a.log"))[-1500:])

    # 7. A missing AUTHORS_CODE is named, exit 2.
    cmd, e = harness(os.path.join(tmp, "no-such-dir"), gym, j("missing", "seed1.csv"))
    r = subprocess.run(cmd, capture_output=True, text=True, env=e, cwd=ROOT)
    check("a missing AUTHORS_CODE exits 2 naming the variable", r.returncode == 2 and "AUTHORS_CODE=" in r.stderr,
          f"exit {r.returncode}: {r.stderr[-300:]}")


if __name__ == "__main__":
    main()
