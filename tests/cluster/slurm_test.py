#!/usr/bin/python3
"""A real Slurm cluster on this host, and docs/cluster.md's batch script run on it.

Starts munge (its own key), slurmctld and N slurmd (one per simulated node:
`NodeName=nK NodeHostname=localhost Port=...`, each started with `slurmd -N nK`)
with every file under one temporary directory and every socket on loopback,
then runs the jobs asked for (--jobs, default all of CI's) and stops the
cluster however it ends (normal exit, exception, SIGTERM/SIGINT, its own
--timeout). Each job is one function in JOBS: adding a job is one function.

The batch scripts are the fenced blocks after "### Slurm" in docs/cluster.md
(the sweep's and the tune's), submitted as they stand with `sbatch`; only
sbatch options (which override their #SBATCH lines) and the environment
(SWEEP or TUNE, OUT, PATH) differ from the doc.

Jobs:
  sweep      the script's sweep on 2 nodes equals the threaded `flocksim sweep`
             (sweep.csv, sweep.json and every cell file, but wall_time_s)
  lost-node  node n2 dies mid-job (its slurmd and every process of the job on
             it, SIGKILL): the job fails, no table; resubmitted, it resumes
             from the cell store to the same table
  lock       a second job into the DIR of a running one is refused naming it;
             the first is cancelled (scancel) and leaves no stale lock
  tune       the tune script's tune on 2 nodes equals the threaded `flocksim tune`
             (trials.csv, best_set.txt and best.yaml but its command line)
  tune-lost-node  node n2 dies once the first batch is in DIR/evals: the job
             fails, no best.yaml; resubmitted, it resumes to the same files
  scaling    (not in CI) one sweep on 1 node and on 2: wall times, for docs/cluster.md

Needs root (slurmd runs jobs as their user through setuid); exits 77 (skipped)
otherwise or when Slurm/munge/mpirun are not installed, or 1 with CI=true
(CI must run it). Usage:
  slurm_test.py --build BUILD_DIR --source SOURCE_DIR [--jobs sweep,lost-node,lock,...] [--timeout S]
"""
import argparse
import ctypes
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SKIP = 77
PR_SET_PDEATHSIG = 1
PR_SET_CHILD_SUBREAPER = 36

# The test's sweep: small enough for CI (a few seconds of CPU), long enough
# that a node can be killed after its first cell and before its last.
# Cells run in product order; the 40-robot ones, last, take most of the time.
SMALL_SWEEP = ("--set time.max_steps=400 --param swarm.count=10,40 "
               "--param swarm.process_noise_sigma=0.1,0.5 --runs 6")
# Big enough that a job is still running seconds later (it is cancelled).
LONG_SWEEP = ("--param swarm.count=40,80 --param swarm.process_noise_sigma=0.1,0.3,0.5 --runs 40")
# docs/cluster.md's measured scaling: that of scripts/mpi_scaling.sh.
SCALING_SWEEP = ("--param swarm.count=5,10,20,40,80 --param swarm.process_noise_sigma=0.1,0.5 --runs 12")
# The test's tune (TUNE): the open-migration compare world, two keys, 8
# trials of 3 runs and 2 held-out runs: 10 batches, about a second of CPU,
# long enough that a node can be killed after the first batch is saved.
SMALL_TUNE = ("scenarios/baselines/compare/open_migration.yaml --method vasarhelyi "
              "--param vasarhelyi.p_rep=0.005:2:log --param vasarhelyi.r0_rep=0.5:6 "
              "--budget 8 --runs 3 --holdout 2")


class Failure(Exception):
    pass


def log(msg):
    print(f"slurm_test: {msg}", flush=True)


def libc():
    return ctypes.CDLL(None, use_errno=True)


def die_with_parent():
    # A daemon of ours dies with this script even if it is SIGKILLed (ctest's timeout).
    libc().prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def batch_script(source, command):
    """The first ```sh block from docs/cluster.md's "### Slurm" on that is a batch script running
    `flocksim-mpi COMMAND`."""
    text = (source / "docs" / "cluster.md").read_text()
    section = text.split("\n### Slurm\n", 1)
    if len(section) != 2:
        raise Failure("docs/cluster.md has no '### Slurm' section")
    for block in re.findall(r"```sh\n(.*?)```", section[1], re.S):
        if block.startswith("#!/bin/bash\n#SBATCH") and f"flocksim-mpi {command} " in block:
            return block
    raise Failure(f"docs/cluster.md has no ```sh block after '### Slurm' starting with #!/bin/bash and #SBATCH "
                  f"that runs flocksim-mpi {command}")


def free_ports(count):
    """`count` consecutive TCP ports free on loopback (another test's cluster may be running)."""
    import random
    rng = random.Random(os.getpid() ^ int(time.time()))
    for _ in range(200):
        base = rng.randrange(20000, 60000 - count)
        socks = []
        try:
            for p in range(base, base + count):
                s = socket.socket()
                s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
                s.bind(("127.0.0.1", p))
                socks.append(s)
            return base
        except OSError:
            continue
        finally:
            for s in socks:
                s.close()
    raise Failure("no free block of ports on 127.0.0.1")


class Cluster:
    def __init__(self, nodes, tmp):
        self.nodes = [f"n{i + 1}" for i in range(nodes)]
        self.tmp = tmp
        self.daemons = {}  # name -> Popen
        self.conf = tmp / "slurm.conf"
        self.munge_socket = tmp / "munge" / "munge.socket"
        self.env = dict(os.environ, SLURM_CONF=str(self.conf))
        for k in list(self.env):
            if k.startswith("SLURM_") and k != "SLURM_CONF":
                del self.env[k]  # not a job of some outer Slurm

    # --- daemons -------------------------------------------------------------
    def _start(self, name, argv, logfile):
        out = open(logfile, "ab")
        self.daemons[name] = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=self.env,
                                              preexec_fn=die_with_parent, cwd=self.tmp)
        out.close()

    def start(self):
        for d in ("munge", "state", "log", *(f"spool/{n}" for n in self.nodes)):
            (self.tmp / d).mkdir(parents=True, exist_ok=True)
        key = self.tmp / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        os.chmod(self.tmp / "munge", 0o700)
        m = self.tmp / "munge"
        self._start("munged", ["munged", "-F", "-f", f"--socket={self.munge_socket}", f"--key-file={key}",
                               f"--pid-file={m}/munged.pid", f"--log-file={m}/munged.log",
                               f"--seed-file={m}/munged.seed"], self.tmp / "log" / "munged.out")
        self._wait(lambda: self.munge_socket.exists(), 20, "munged's socket")

        base = free_ports(1 + len(self.nodes))
        user = "root"
        d = self.tmp
        lines = [
            "ClusterName=flocksimtest",
            "SlurmctldHost=localhost(127.0.0.1)",
            f"SlurmctldPort={base}",
            f"SlurmUser={user}", "SlurmdUser=root",
            "AuthType=auth/munge", "CredType=cred/munge", f"AuthInfo=socket={self.munge_socket}",
            f"StateSaveLocation={d}/state", f"SlurmdSpoolDir={d}/spool/%n",
            f"SlurmctldPidFile={d}/slurmctld.pid", f"SlurmdPidFile={d}/slurmd-%n.pid",
            f"SlurmctldLogFile={d}/log/slurmctld.log", f"SlurmdLogFile={d}/log/slurmd-%n.log",
            # linuxproc tracks a job's processes by parentage: no cgroups needed in a container.
            "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none",
            "SelectType=select/cons_tres", "SelectTypeParameters=CR_CPU",
            "MpiDefault=none", "SwitchType=switch/none",
            "JobAcctGatherType=jobacct_gather/none", "AccountingStorageType=accounting_storage/none",
            # A node that comes back (the lost-node job restarts its slurmd) is used again.
            "ReturnToService=2", "SlurmdTimeout=30", "SlurmctldTimeout=30", "InactiveLimit=0",
            "KillWait=2", "MinJobAge=600", "SchedulerParameters=sched_interval=1",
        ]
        for i, n in enumerate(self.nodes):
            lines.append(f"NodeName={n} NodeHostname=localhost NodeAddr=127.0.0.1 Port={base + 1 + i} "
                         "CPUs=1 State=UNKNOWN")
        lines.append(f"PartitionName=test Nodes={','.join(self.nodes)} Default=YES MaxTime=INFINITE State=UP")
        self.conf.write_text("\n".join(lines) + "\n")

        self._start("slurmctld", ["slurmctld", "-D", "-i", "-f", str(self.conf)], d / "log" / "slurmctld.out")
        for n in self.nodes:
            self.start_slurmd(n)
        self.wait_idle()

    def start_slurmd(self, node):
        self._start(f"slurmd-{node}", ["slurmd", "-D", "-N", node, "-f", str(self.conf)],
                    self.tmp / "log" / f"slurmd-{node}.out")

    def wait_idle(self, timeout=60):
        def idle():
            r = self.run(["sinfo", "-h", "-N", "-o", "%N %t"], check=False)
            states = dict(line.split() for line in r.stdout.splitlines() if line.strip())
            return all(states.get(n) == "idle" for n in self.nodes)
        self._wait(idle, timeout, f"nodes {','.join(self.nodes)} idle")

    def _wait(self, cond, timeout, what):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if cond():
                return
            for name, p in self.daemons.items():
                if p.poll() is not None:
                    raise Failure(f"{name} exited with {p.returncode} while waiting for {what}\n{self.logs()}")
            time.sleep(0.2)
        raise Failure(f"timed out after {timeout} s waiting for {what}\n{self.logs()}")

    def logs(self, tail=15):
        out = []
        for f in sorted((self.tmp / "log").glob("*")):
            lines = f.read_text(errors="replace").splitlines()[-tail:]
            out.append(f"--- {f.name}\n" + "\n".join(lines))
        return "\n".join(out)

    def run(self, argv, check=True, **kw):
        r = subprocess.run(argv, env=kw.pop("env", self.env), capture_output=True, text=True, **kw)
        if check and r.returncode != 0:
            raise Failure(f"{' '.join(argv)} exited with {r.returncode}:\n{r.stdout}{r.stderr}")
        return r

    def job_processes(self, node, job_id):
        """Pids of the processes Slurm started for `job_id` on `node` (their environment says so)."""
        pids = []
        for p in Path("/proc").iterdir():
            if not p.name.isdigit():
                continue
            try:
                env = (p / "environ").read_bytes().split(b"\0")
            except OSError:
                continue
            if f"SLURMD_NODENAME={node}".encode() in env and f"SLURM_JOB_ID={job_id}".encode() in env:
                pids.append(int(p.name))
        return pids

    def kill_node(self, node, job_id):
        """As if `node` lost power: its slurmd and the job's processes there, SIGKILL, at once."""
        victims = [self.daemons[f"slurmd-{node}"].pid] + self.job_processes(node, job_id)
        for pid in victims:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        self.daemons[f"slurmd-{node}"].wait()
        return victims

    def stop(self):
        for p in self.daemons.values():
            if p.poll() is None:
                p.terminate()
        deadline = time.monotonic() + 10
        for p in self.daemons.values():
            try:
                p.wait(max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        # Whatever the daemons left (slurmstepd and the jobs' processes): this
        # script is their subreaper, so they are its descendants.
        for pid in descendants(os.getpid()):
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        reap()


def descendants(root):
    children = {}
    for p in Path("/proc").iterdir():
        if p.name.isdigit():
            try:
                ppid = int((p / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except (OSError, IndexError, ValueError):
                continue
            children.setdefault(ppid, []).append(int(p.name))
    out, stack = [], [root]
    while stack:
        for c in children.get(stack.pop(), []):
            out.append(c)
            stack.append(c)
    return out


def reap():
    while True:
        try:
            pid, _ = os.waitpid(-1, os.WNOHANG)
        except ChildProcessError:
            return
        if pid == 0:
            return


# --- jobs and their checks ----------------------------------------------------

class Context:
    def __init__(self, cluster, args, tmp):
        self.cluster = cluster
        self.args = args
        self.tmp = tmp
        self.build = args.build.resolve()
        self.source = args.source.resolve()
        self.scripts = {}  # command -> the batch script of docs/cluster.md that runs it
        for command, name in (("sweep", "study.sh"), ("tune", "tune.sh")):
            self.scripts[command] = tmp / name
            self.scripts[command].write_text(batch_script(self.source, command))
            self.scripts[command].chmod(0o755)
        # The submit directory: a user's checkout, i.e. one that holds scenarios/.
        self.submit = tmp / "submit"
        self.submit.mkdir()
        (self.submit / "scenarios").symlink_to(self.source / "scenarios")
        self.references = {}
        self.tune_references = {}

    def job_env(self, sweep, out, command="sweep"):
        env = dict(self.cluster.env, OUT=str(out), PATH=f"{self.build}:{os.environ['PATH']}",
                   # mpirun's daemons and the ranks talk over loopback only (by default
                   # Open MPI prefers any other interface the host has).
                   OMPI_MCA_oob_tcp_if_include="lo", OMPI_MCA_btl_tcp_if_include="lo")
        env[command.upper()] = sweep  # SWEEP or TUNE: the script's arguments
        if os.geteuid() == 0:
            env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        return env

    def submit_job(self, sweep, out, nodes, extra=(), command="sweep"):
        r = self.cluster.run(["sbatch", "--parsable", f"--nodes={nodes}", "--cpus-per-task=1", "--time=00:10:00",
                              *extra, str(self.scripts[command])], env=self.job_env(sweep, out, command),
                             cwd=self.submit)
        job = r.stdout.strip().split(";")[0]
        log(f"submitted job {job} ({command}): {nodes} node(s), OUT={out.name}")
        return job

    def job_state(self, job):
        r = self.cluster.run(["scontrol", "-o", "show", "job", job], check=False)
        fields = dict(re.findall(r"(\w+)=(\S*)", r.stdout))
        return fields.get("JobState", "UNKNOWN"), fields.get("ExitCode", "")

    def wait_job(self, job, timeout=None):
        deadline = time.monotonic() + (timeout or self.args.job_timeout)
        while time.monotonic() < deadline:
            state, code = self.job_state(job)
            if state in ("COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY"):
                return state, code
            time.sleep(0.3)
        raise Failure(f"job {job} still {self.job_state(job)} after {timeout or self.args.job_timeout} s\n"
                      f"{self.job_log(job)}\n{self.cluster.logs()}")

    def wait_running(self, job, timeout=60):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            state, _ = self.job_state(job)
            if state == "RUNNING":
                return
            if state not in ("PENDING", "CONFIGURING"):
                raise Failure(f"job {job} is {state} before it ran\n{self.job_log(job)}")
            time.sleep(0.2)
        raise Failure(f"job {job} did not start within {timeout} s\n{self.cluster.logs()}")

    def job_log(self, job):
        # study-JOB.log or tune-JOB.log: each script's #SBATCH --output.
        logs = list(self.submit.glob(f"*-{job}.log"))
        return logs[0].read_text(errors="replace") if logs else f"(no log of job {job} in {self.submit})"

    def reference(self, sweep):
        """The threaded `flocksim sweep` of `sweep` (computed once per sweep)."""
        if sweep not in self.references:
            out = self.tmp / f"reference-{len(self.references)}"
            r = self.cluster.run([str(self.build / "flocksim"), "sweep", "scenarios/kim2023/scenario2.yaml",
                                  *sweep.split(), "--seed", "1", "--threads", "2", "--out", str(out)],
                                 cwd=self.submit, check=False)
            if r.returncode != 0:
                raise Failure(f"the threaded reference sweep failed ({r.returncode}):\n{r.stderr}")
            self.references[sweep] = out
        return self.references[sweep]

    def expect_same_as_reference(self, sweep, out):
        ref = self.reference(sweep)
        names = ["sweep.csv", "sweep.json"] + sorted("cells/" + p.name for p in (ref / "cells").glob("*.json"))
        got_cells = sorted("cells/" + p.name for p in (out / "cells").glob("*.json"))
        if got_cells != names[2:]:
            raise Failure(f"{out}/cells holds {got_cells}, the threaded sweep {names[2:]}")
        for name in names:
            a, b = without_wall_time(ref / name), without_wall_time(out / name)
            if a != b:
                raise Failure(f"{out / name} differs from the threaded sweep's {ref / name}")
        log(f"{out.name}: sweep.csv, sweep.json and {len(names) - 2} cell files equal the threaded sweep's "
            "(all but wall_time_s)")


    def tune_reference(self, tune):
        """The threaded `flocksim tune` of `tune` (the script's --seed 1), and how many batches it computed."""
        if tune not in self.tune_references:
            out = self.tmp / f"tune-reference-{len(self.tune_references)}"
            r = self.cluster.run([str(self.build / "flocksim"), "tune", *tune.split(), "--seed", "1",
                                  "--threads", "2", "--out", str(out)], cwd=self.submit, check=False)
            if r.returncode != 0:
                raise Failure(f"the threaded reference tune failed ({r.returncode}):\n{r.stdout}{r.stderr}")
            self.tune_references[tune] = (out, computed_now(r.stdout))
        return self.tune_references[tune]

    def expect_same_as_tune_reference(self, tune, out):
        ref, batches = self.tune_reference(tune)
        for name in ("trials.csv", "best_set.txt"):
            expect((out / name).exists(), f"{out / name} is missing")
            expect((out / name).read_bytes() == (ref / name).read_bytes(),
                   f"{out / name} differs from the threaded tune's {ref / name}")
        # best.yaml's comment line "# flocksim tune ARGS" records the command: the
        # job's --threads and --out differ from the reference's; every other byte is the same.
        a, b = (ref / "best.yaml").read_text().splitlines(), (out / "best.yaml").read_text().splitlines()
        differ = [i for i, (x, y) in enumerate(zip(a, b)) if x != y]
        expect(len(a) == len(b) and len(differ) == 1 and a[differ[0]].startswith("# flocksim tune ")
               and b[differ[0]].endswith(f"--threads 1 --out {out}"),
               f"{out}/best.yaml differs from the threaded tune's {ref}/best.yaml beyond the command line "
               f"(lines {[i + 1 for i in differ]})")
        log(f"{out.name}: trials.csv, best_set.txt and best.yaml equal the threaded tune's "
            f"({batches} batches; best.yaml but its command line)")


def computed_now(text):
    """N of tune's summary line '... (N computed now) ...'."""
    m = re.search(r"\((\d+) computed now\)", text)
    if not m:
        raise Failure(f"no '(N computed now)' in tune's output:\n{text[-2000:]}")
    return int(m.group(1))


def without_wall_time(path):
    """The file as text, wall_time_s (the one field timing changes) blanked."""
    text = path.read_text()
    if path.suffix == ".csv":
        return "\n".join(line.rsplit(",", 1)[0] for line in text.splitlines())
    return re.sub(r'"wall_time_s": [^,\n}]+', '"wall_time_s": -', text)


def cell_count(out):
    return len(list((out / "cells").glob("*.json"))) if (out / "cells").exists() else 0


def expect(cond, what, ctx=None, job=None):
    if not cond:
        raise Failure(what + (f"\n--- job log\n{ctx.job_log(job)}" if ctx and job else ""))


def job_sweep(ctx):
    """docs/cluster.md's script on every node equals the threaded sweep."""
    out = ctx.tmp / "runs-sweep"
    job = ctx.submit_job(SMALL_SWEEP, out, nodes=len(ctx.cluster.nodes))
    state, code = ctx.wait_job(job)
    expect(state == "COMPLETED", f"job {job} ended {state} (exit {code})", ctx, job)
    ranks = (out / "mpi_ranks.json").read_text()
    expect(f'"ranks": {len(ctx.cluster.nodes)}' in ranks, f"mpi_ranks.json: {ranks}")
    ctx.expect_same_as_reference(SMALL_SWEEP, out)


def job_lost_node(ctx):
    """A node dies mid-job: the job fails with no table; resubmitted, it resumes to the same table."""
    out = ctx.tmp / "runs-lost-node"
    cl = ctx.cluster
    node = cl.nodes[-1]
    job = ctx.submit_job(SMALL_SWEEP, out, nodes=len(cl.nodes))
    ctx.wait_running(job)
    total = 4  # cells of SMALL_SWEEP
    deadline = time.monotonic() + ctx.args.job_timeout
    while cell_count(out) == 0:
        expect(time.monotonic() < deadline, f"no cell file in {out} after {ctx.args.job_timeout} s", ctx, job)
        expect(ctx.job_state(job)[0] == "RUNNING", f"job {job} ended before its first cell", ctx, job)
        time.sleep(0.05)
    victims = cl.kill_node(node, job)
    log(f"job {job}: {cell_count(out)} of {total} cells done; killed node {node} (pids {victims})")
    expect(len(victims) >= 2, f"no process of job {job} was found on {node}: the rank ran elsewhere?", ctx, job)
    # The node comes back (ReturnToService=2) so that the job's end can be
    # acknowledged and the resubmission can use it.
    cl.start_slurmd(node)
    state, code = ctx.wait_job(job)
    text = ctx.job_log(job)
    expect(state == "FAILED", f"job {job} with a lost node ended {state} (exit {code})", ctx, job)
    expect(not (out / "sweep.csv").exists() and not (out / "sweep.json").exists(),
           f"job {job} failed but left a table in {out}", ctx, job)
    kept = cell_count(out)
    expect(1 <= kept < total, f"{kept} cells after the failure: the node was not lost mid-job", ctx, job)
    log(f"job {job}: {state}, exit {code}, no table, {kept} whole cell files; its log says: "
        + next((line.strip() for line in text.splitlines() if "mpirun" in line or "lost" in line), "?"))
    cl.wait_idle()

    again = ctx.submit_job(SMALL_SWEEP, out, nodes=len(cl.nodes))
    state, code = ctx.wait_job(again)
    expect(state == "COMPLETED", f"the resubmitted job {again} ended {state} (exit {code})", ctx, again)
    expect("(read from its cell file)" in ctx.job_log(again), "the resubmitted job recomputed every cell", ctx, again)
    ctx.expect_same_as_reference(SMALL_SWEEP, out)


def job_lock(ctx):
    """A second job into the DIR of a running one is refused; the first, cancelled, leaves no stale lock."""
    out = ctx.tmp / "runs-lock"
    first = ctx.submit_job(LONG_SWEEP, out, nodes=1)
    ctx.wait_running(first)
    lock = out / "sweep.lock"
    deadline = time.monotonic() + 60
    while not (lock.exists() and "pid" in lock.read_text()):
        expect(time.monotonic() < deadline, f"job {first} took no lock in 60 s", ctx, first)
        expect(ctx.job_state(first)[0] == "RUNNING", f"job {first} ended early", ctx, first)
        time.sleep(0.1)
    second = ctx.submit_job(LONG_SWEEP, out, nodes=1)
    state, code = ctx.wait_job(second, timeout=120)
    text = ctx.job_log(second)
    expect(state == "FAILED", f"the second job {second} into one DIR ended {state}", ctx, second)
    expect(f"{out} is in use by another sweep (pid " in text, "the refusal does not name the DIR and holder",
           ctx, second)
    expect(ctx.job_state(first)[0] == "RUNNING", f"job {first} did not survive the refused one", ctx, first)
    log(f"job {second}: refused: " + next(line for line in text.splitlines() if "in use" in line)[:160] + "...")

    ctx.cluster.run(["scancel", first])
    state, _ = ctx.wait_job(first)
    expect(state == "CANCELLED", f"scancel'd job {first} ended {state}", ctx, first)
    # Until its ranks are gone the lock may still be held; then it is free without anyone removing it.
    deadline = time.monotonic() + 60
    while subprocess.run(["flock", "-n", str(lock), "true"]).returncode != 0:
        expect(time.monotonic() < deadline, f"{lock} still held 60 s after job {first} was cancelled")
        time.sleep(0.2)
    expect(lock.exists() and not (out / "sweep.csv").exists(), "the cancelled job left a table")
    log(f"job {first}: cancelled with {cell_count(out)} cells; {lock.name} free again, still in place")


def job_tune(ctx):
    """docs/cluster.md's tune script on every node equals the threaded `flocksim tune`."""
    out = ctx.tmp / "runs-tune"
    job = ctx.submit_job(SMALL_TUNE, out, nodes=len(ctx.cluster.nodes), command="tune")
    state, code = ctx.wait_job(job)
    expect(state == "COMPLETED", f"job {job} ended {state} (exit {code})", ctx, job)
    ranks = (out / "mpi_ranks.json").read_text()
    expect(f'"ranks": {len(ctx.cluster.nodes)}' in ranks, f"mpi_ranks.json: {ranks}")
    ctx.expect_same_as_tune_reference(SMALL_TUNE, out)


def eval_count(out):
    return len(list((out / "evals").glob("*.json"))) if (out / "evals").exists() else 0


def job_tune_lost_node(ctx):
    """A node dies after the first saved batch: the job fails with no best.yaml; resubmitted, it
    resumes from DIR/evals to the threaded tune's files."""
    out = ctx.tmp / "runs-tune-lost-node"
    cl = ctx.cluster
    node = cl.nodes[-1]
    _, total = ctx.tune_reference(SMALL_TUNE)  # before the job: the reference's CPU is not the job's
    job = ctx.submit_job(SMALL_TUNE, out, nodes=len(cl.nodes), command="tune")
    ctx.wait_running(job)
    deadline = time.monotonic() + ctx.args.job_timeout
    while eval_count(out) == 0:
        expect(time.monotonic() < deadline, f"no batch in {out}/evals after {ctx.args.job_timeout} s", ctx, job)
        expect(ctx.job_state(job)[0] == "RUNNING", f"job {job} ended before its first batch", ctx, job)
        time.sleep(0.02)
    victims = cl.kill_node(node, job)
    log(f"job {job}: {eval_count(out)} of {total} batches saved; killed node {node} (pids {victims})")
    expect(len(victims) >= 2, f"no process of job {job} was found on {node}: the rank ran elsewhere?", ctx, job)
    cl.start_slurmd(node)
    state, code = ctx.wait_job(job)
    expect(state == "FAILED", f"job {job} with a lost node ended {state} (exit {code})", ctx, job)
    expect(not (out / "best.yaml").exists() and not (out / "best_set.txt").exists(),
           f"job {job} failed but left a best.yaml in {out}", ctx, job)
    kept = eval_count(out)
    expect(1 <= kept < total, f"{kept} of {total} batches after the failure: the node was not lost mid-job",
           ctx, job)
    log(f"job {job}: {state}, exit {code}, no best.yaml, {kept} whole batches in evals/")
    cl.wait_idle()

    again = ctx.submit_job(SMALL_TUNE, out, nodes=len(cl.nodes), command="tune")
    state, code = ctx.wait_job(again)
    expect(state == "COMPLETED", f"the resubmitted job {again} ended {state} (exit {code})", ctx, again)
    now = computed_now(ctx.job_log(again))
    expect(now == total - kept, f"the resubmitted job computed {now} batches, not the {total - kept} missing",
           ctx, again)
    log(f"job {again}: resumed, computed {now} of {total} batches")
    ctx.expect_same_as_tune_reference(SMALL_TUNE, out)


def job_scaling(ctx):
    """The same sweep on 1 node and on 2 (one thread each): wall and CPU times, for docs/cluster.md."""
    import json
    rows = {}
    for rep in range(ctx.args.reps):
        for nodes in (1, 2):
            out = ctx.tmp / f"runs-scaling-{rep}-{nodes}"
            load = Path("/proc/loadavg").read_text().split()[0]
            job = ctx.submit_job(SCALING_SWEEP, out, nodes=nodes)
            state, code = ctx.wait_job(job, timeout=3600)
            expect(state == "COMPLETED", f"job {job} ended {state} ({code})", ctx, job)
            ctx.expect_same_as_reference(SCALING_SWEEP, out)
            ranks = json.loads((out / "mpi_ranks.json").read_text())
            rows[rep, nodes] = (ranks["wall_time_s"], sum(r["cpu_s"] for r in ranks["per_rank"]),
                                [r["runs"] for r in ranks["per_rank"]], load)
            log(f"scaling rep {rep + 1}: {nodes} node(s): {rows[rep, nodes]}")
    print("| rep | 1 node wall | 2 nodes wall | speed-up | CPU 1 → 2 nodes | runs n1 / n2 | load before |")
    print("|---|---|---|---|---|---|---|")
    for rep in range(ctx.args.reps):
        (w1, c1, _, l1), (w2, c2, runs, l2) = rows[rep, 1], rows[rep, 2]
        print(f"| {rep + 1} | {w1:.2f} s | {w2:.2f} s | {w1 / w2:.2f} | {c1:.2f} s → {c2:.2f} s | "
              f"{' / '.join(map(str, runs))} | {l1}, {l2} |")


JOBS = {"sweep": job_sweep, "lost-node": job_lost_node, "lock": job_lock, "tune": job_tune,
        "tune-lost-node": job_tune_lost_node, "scaling": job_scaling}
CI_JOBS = ["sweep", "lost-node", "lock", "tune", "tune-lost-node"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", type=Path, required=True, help="build directory with flocksim and flocksim-mpi")
    ap.add_argument("--source", type=Path, default=Path(__file__).resolve().parents[2])
    ap.add_argument("--jobs", default=",".join(CI_JOBS), help=f"comma-separated, of {', '.join(JOBS)}")
    ap.add_argument("--nodes", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=600, help="s, the whole script; the cluster stops then")
    ap.add_argument("--job-timeout", type=float, default=240, help="s, one job")
    ap.add_argument("--reps", type=int, default=3, help="repetitions of the scaling job")
    ap.add_argument("--keep", action="store_true", help="keep the temporary directory (logs)")
    args = ap.parse_args()
    jobs = args.jobs.split(",")
    for j in jobs:
        if j not in JOBS:
            ap.error(f"unknown job '{j}' (jobs: {', '.join(JOBS)})")

    # CI must run it (scripts/test.sh's CI mode): there a reason to skip is a failure.
    ci = os.environ.get("CI") == "true"

    def cannot_run(why):
        if ci:
            print(f"slurm_test: FAILED: CI=true, and CI must run this test, but it cannot: {why}", file=sys.stderr)
            return 1
        log(f"skipped: {why}")
        return SKIP
    if os.geteuid() != 0:
        return cannot_run("it needs root (slurmd starts jobs as their user)")
    missing = [c for c in ("munged", "slurmctld", "slurmd", "sbatch", "mpirun", "flock") if not shutil.which(c)]
    if missing:
        return cannot_run(f"not installed: {', '.join(missing)} (scripts/deps.sh --test installs them)")
    for b in ("flocksim", "flocksim-mpi"):
        if not (args.build / b).exists():
            return cannot_run(f"{args.build / b} is not built")

    libc().prctl(PR_SET_CHILD_SUBREAPER, 1)
    tmp = Path(tempfile.mkdtemp(prefix="flocksim-slurm-"))
    cluster = Cluster(args.nodes, tmp)

    def on_signal(sig, _frame):
        raise Failure(f"stopped by signal {sig}" if sig != signal.SIGALRM else f"timed out after {args.timeout} s")
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGALRM):
        signal.signal(sig, on_signal)
    signal.alarm(int(args.timeout))
    t0 = time.monotonic()
    try:
        cluster.start()
        log(f"cluster up in {time.monotonic() - t0:.1f} s: slurmctld and {len(cluster.nodes)} slurmd "
            f"({','.join(cluster.nodes)}) in {tmp}")
        ctx = Context(cluster, args, tmp)
        for j in jobs:
            t = time.monotonic()
            JOBS[j](ctx)
            log(f"job '{j}' passed in {time.monotonic() - t:.1f} s")
        log(f"all passed in {time.monotonic() - t0:.1f} s")
        return 0
    except Failure as e:
        print(f"slurm_test: FAILED: {e}", file=sys.stderr, flush=True)
        return 1
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        cluster.stop()
        if args.keep:
            log(f"kept {tmp}")
        else:
            shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
