"""A single-node SLURM cluster (munged, slurmctld, slurmd) started on this machine with its
configuration, keys, state and logs in a scratch directory, and the tiny study run on it
through profiles/slurm, for tests/test_slurm.py.

The run starts with the test session (tests/conftest.py, ``slurm_study``) and goes on in the
background while the other tests run: its jobs spend most of their time waiting for the
executor's status checks, and one of the machine's two cores is free under a one-process test
run. Needs root (the test cluster runs its daemons and jobs as root), SLURM with munge
(Debian: apt-get install slurm-wlm munge) and the executor plugin (the `test` extra);
:data:`SKIP` says why not where any of them is missing.
"""

import contextlib
import importlib.util
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).parents[1]
PROFILE = ROOT / "profiles" / "slurm"
BIN = Path(sys.executable).parent
# the daemons are in sbin, which a non-login root shell need not have on its PATH
SEARCH = os.pathsep.join([os.environ.get("PATH", ""), "/usr/sbin", "/usr/local/sbin", "/sbin"])
DAEMONS = ("munged", "slurmctld", "slurmd")
CLIENTS = ("sbatch", "srun", "squeue", "sinfo", "scontrol", "scancel")
PARTITION = "elastokin"
ACCOUNT = "elastokin"
START_TIMEOUT = 60  # s, for the node to be idle


def which(name):
    return shutil.which(name, path=SEARCH)


def _skip_reason():
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "snakemake-executor-plugin-slurm is not installed (pip install -e '.[test]')"
    if os.geteuid() != 0:
        return "the test SLURM cluster runs its daemons and jobs as root; not root"
    missing = [name for name in (*DAEMONS, *CLIENTS) if which(name) is None]
    if missing:
        return (f"SLURM is not installed ({', '.join(missing)} not found; "
                "apt-get install slurm-wlm munge)")
    return None


SKIP = _skip_reason()


class ClusterError(RuntimeError):
    """The test cluster did not start, or the study failed on it."""


@dataclass
class Cluster:
    env: dict        # the environment of a client of this cluster (SLURM_CONF, PATH)
    node: str
    base: Path       # its configuration, state and logs

    def run(self, *cmd, check=True, timeout=60):
        return subprocess.run(cmd, env=self.env, capture_output=True, text=True, check=check,
                              timeout=timeout)

    def logs(self):
        text = []
        for path in sorted((self.base / "log").glob("*.log")):
            lines = path.read_text(errors="replace").splitlines()[-30:]
            text.append(f"--- {path.name}\n" + "\n".join(lines))
        return "\n".join(text)


def _free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _node_hardware(slurmd):
    """This machine as slurmd sees it (CPUs, sockets, cores, threads, RealMemory): a node line
    that claims more than slurmd finds would leave the node drained."""
    proc = subprocess.run([slurmd, "-C"], capture_output=True, text=True, check=False)
    first = proc.stdout.splitlines()[0] if proc.returncode == 0 and proc.stdout else ""
    fields = [f for f in first.split() if not f.startswith("NodeName=")]
    return " ".join(fields) or f"CPUs={os.cpu_count()}"


def _slurm_conf(base, node, munge_socket):
    run, log = base / "run", base / "log"
    return f"""\
ClusterName=elastokintest
# the node's address given, so that the cluster does not depend on how the host name resolves
SlurmctldHost={node}(127.0.0.1)
# ports of their own: a SLURM of this machine may already listen on 6817/6818
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={munge_socket}
SlurmUser=root
SlurmdUser=root
StateSaveLocation={base / "state"}
SlurmdSpoolDir={base / "spool"}
SlurmctldPidFile={run / "slurmctld.pid"}
SlurmdPidFile={run / "slurmd.pid"}
SlurmctldLogFile={log / "slurmctld.log"}
SlurmdLogFile={log / "slurmd.log"}
# no cgroups: processes tracked through /proc, no task binding
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# no accounting database: the executor plugin asks squeue for its jobs' states, which squeue
# knows only until MinJobAge after their end; a day also keeps them for `scontrol show job`
AccountingStorageType=accounting_storage/none
MinJobAge=86400
ReturnToService=2
SlurmdTimeout=300
NodeName={node} NodeAddr=127.0.0.1 {_node_hardware(which("slurmd"))} State=UNKNOWN
PartitionName={PARTITION} Nodes={node} Default=YES MaxTime=INFINITE State=UP
"""


def _start(cmd, log, **popen):
    with open(log, "ab") as out:
        return subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, **popen)


def _stop(proc):
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def _cancel_all(cl):
    """Cancel the jobs still queued or running (those of a failed or interrupted run), and wait
    until they are gone: slurmstepd outlives a stopped slurmd."""
    try:
        cl.run(which("scancel"), "--user", "root", check=False)
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            proc = cl.run(which("squeue"), "-h", "-t", "PD,R,CG", "-o", "%i", check=False)
            if proc.returncode != 0 or not proc.stdout.strip():
                break
            time.sleep(1)
    except subprocess.SubprocessError:
        pass  # the daemons are stopped all the same


@contextlib.contextmanager
def running_cluster():
    """Start the cluster, yield it (:class:`Cluster`), stop it and remove its directory."""
    # Not under pytest's tmp_path: munged wants every directory above its socket to be
    # searchable by all, and pytest's base directory is private (0700).
    base = Path(tempfile.mkdtemp(prefix="elastokin-slurm-"))
    base.chmod(0o755)
    for sub, mode in (("munge", 0o700), ("run", 0o755), ("state", 0o755), ("spool", 0o755),
                      ("log", 0o755), ("bin", 0o755)):
        (base / sub).mkdir(mode=mode)
        (base / sub).chmod(mode)
    key = base / "munge" / "munge.key"
    key.write_bytes(os.urandom(1024))
    key.chmod(0o400)
    munge_socket = base / "run" / "munge.socket"
    node = socket.gethostname().split(".")[0]
    conf = base / "slurm.conf"
    conf.write_text(_slurm_conf(base, node, munge_socket))
    # The jobstep executor (inside each job) starts its srun with every SLURM_* variable but
    # the job's identity removed, SLURM_CONF too; where slurm.conf is not in /etc that srun
    # would find no cluster. A wrapper first on PATH gives it this cluster's configuration.
    srun = base / "bin" / "srun"
    srun.write_text(f'#!/bin/sh\nSLURM_CONF="{conf}" exec "{which("srun")}" "$@"\n')
    srun.chmod(0o755)
    # a client of this cluster only: nothing of an enclosing SLURM job or of another cluster
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("SLURM_", "SBATCH_", "SRUN_", "SQUEUE_", "SINFO_"))}
    env["SLURM_CONF"] = str(conf)
    # the jobs run `python -m snakemake` and the rules' scripts from this virtual environment
    env["PATH"] = os.pathsep.join([str(base / "bin"), str(BIN), env.get("PATH", "")])
    cl = Cluster(env=env, node=node, base=base)

    procs = []
    try:
        # foreground daemons (-F, -D): their pids are those of the processes started here
        procs.append(_start([which("munged"), "-F", f"--key-file={key}",
                             f"--socket={munge_socket}",
                             f"--pid-file={base / 'run' / 'munged.pid'}",
                             f"--seed-file={base / 'munge' / 'munged.seed'}",
                             f"--log-file={base / 'log' / 'munged.log'}"],
                            base / "log" / "munged.out.log"))
        deadline = time.monotonic() + 10
        while not munge_socket.exists():
            if procs[0].poll() is not None or time.monotonic() > deadline:
                raise ClusterError(f"munged did not start:\n{cl.logs()}")
            time.sleep(0.1)
        procs.append(_start([which("slurmctld"), "-D", "-f", str(conf)],
                            base / "log" / "slurmctld.out.log"))
        procs.append(_start([which("slurmd"), "-D", "-f", str(conf), "-N", node],
                            base / "log" / "slurmd.out.log"))
        deadline = time.monotonic() + START_TIMEOUT
        state = ""
        while state != "idle":
            dead = [p.args[0] for p in procs if p.poll() is not None]
            if dead:
                raise ClusterError(f"{', '.join(dead)} exited at start:\n{cl.logs()}")
            if time.monotonic() > deadline:
                raise ClusterError(f"the SLURM node is not idle after {START_TIMEOUT} s "
                                   f"(state {state!r}):\n{cl.logs()}")
            time.sleep(0.5)
            proc = cl.run(which("sinfo"), "-h", "-n", node, "-o", "%T", check=False)
            state = proc.stdout.strip()
        yield cl
    finally:
        if len(procs) == 3 and procs[1].poll() is None:
            _cancel_all(cl)
        for proc in reversed(procs):  # slurmd, slurmctld, munged
            _stop(proc)
        shutil.rmtree(base, ignore_errors=True)


def slurm_args():
    """What profiles/slurm leaves to the cluster: its account and partition (the rest of its
    default resources as they are), and job states from squeue, there being no accounting
    database; the first status check after 2 s instead of 40 s, as the tiny study's jobs take
    about 10 s each."""
    profile = yaml.safe_load((PROFILE / "config.yaml").read_text())
    resources = {**profile["default-resources"], "slurm_account": ACCOUNT,
                 "slurm_partition": PARTITION}
    return ["--profile", str(PROFILE), "--jobs", "4",
            "--slurm-status-command", "squeue",
            "--slurm-init-seconds-before-status-checks", "2",
            "--default-resources", *(f"{k}={v}" for k, v in resources.items())]


class StudyRun:
    """``cmd``, a Snakemake run with :func:`slurm_args` on ``cluster`` in ``workdir``, started
    in the background; :meth:`wait` for its log."""

    def __init__(self, cluster: Cluster, workdir: Path, cmd: list[str]):
        self.cluster, self.workdir = cluster, workdir
        self._log = workdir.parent / f"{workdir.name}.snakemake.log"
        self._start = time.monotonic()
        self._proc = _start(cmd, self._log, cwd=ROOT, env=cluster.env)
        self.seconds = None

    def wait(self, timeout: float = 1800) -> str:
        """The run's output (stdout and stderr) once it has ended; ClusterError if it failed."""
        try:
            code = self._proc.wait(timeout=max(timeout - (time.monotonic() - self._start), 1))
        except subprocess.TimeoutExpired:
            self.stop()
            raise ClusterError(f"the study on SLURM did not end in {timeout:.0f} s") from None
        if self.seconds is None:
            self.seconds = time.monotonic() - self._start
        log = self._log.read_text(errors="replace")
        if code != 0:
            # a failed SLURM job keeps its log in .snakemake/slurm_logs/ of the working directory
            raise ClusterError(f"snakemake failed ({code}):\n{log[-8000:]}\n"
                               f"{self.cluster.logs()}")
        return log

    def stop(self):
        _stop(self._proc)
