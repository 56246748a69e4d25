#!/usr/bin/python3
"""scripts/sweep_slurm.sh against a real one-node Slurm (Debian's slurm-wlm and munge).

The test starts munged (with a key it generates), slurmctld and slurmd as its own processes, each
in a session of its own, from a slurm.conf it writes under its folder (DEXMPC_SLURM_TEST_DIR,
build/<type>/slurm_test from ctest); nothing of the system's Slurm or munge is used or touched.
It submits a three-run sweep of a 0.3 s experiment (tiny_lift.toml) with scripts/sweep_slurm.sh,
waits for the gather job, and checks that the gathered table is byte for byte the one
`dexmpc sweep` (GNU parallel) gives for the same spec: lockstep runs give the same bits. At its end, also on failure,
it cancels the cluster's jobs and stops the three daemons (their process groups), and fails when
a process is left that names its folder or has its slurm.conf in its environment (slurmstepd and
the jobs' programs too). Every wait is bounded. Needs root (slurmd starts the jobs as their user).

    DEXMPC_BINARY=build/release/dexmpc /usr/bin/python3 -m unittest discover -s tests/slurm -v
    ctest --test-dir build/release -L slurm      # ctest -LE slurm skips it
"""

import ctypes
import os
import re
import shutil
import signal
import socket
import subprocess
import tempfile
import time
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "scripts", "sweep_slurm.sh")
TINY_EXPERIMENT = os.path.join(ROOT, "tests", "slurm", "tiny_lift.toml")
DEXMPC = os.environ.get("DEXMPC_BINARY", os.path.join(ROOT, "build", "release", "dexmpc"))
RUNS = 3
# Slurm's daemons are in /usr/sbin, which a user's PATH may lack.
SEARCH_PATH = os.environ.get("PATH", "") + ":/usr/sbin:/sbin"
# Unix sockets (munge's, slurmd's per job step) hold at most 107 bytes of path: a folder longer
# than this is replaced by a short one under the system's temporary folder.
LONGEST_FOLDER = 60
TERMINAL_JOB_STATES = ("COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY",
                       "PREEMPTED", "BOOT_FAIL", "DEADLINE")


def program(name):
    path = shutil.which(name, path=SEARCH_PATH)
    if path is None:
        raise AssertionError(f"{name} not found (Debian's slurm-wlm and munge: scripts/install_deps.sh)")
    return path


def free_ports(n):
    """n different TCP ports nothing listens on now (the kernel's choice, bound together so that
    they differ; free again once closed)."""
    sockets = [socket.socket() for _ in range(n)]
    try:
        for s in sockets:
            s.bind(("127.0.0.1", 0))
        return [s.getsockname()[1] for s in sockets]
    finally:
        for s in sockets:
            s.close()


def wait_until(what, condition, timeout_s, period_s=0.2):
    """Calls condition() until it returns a true value (returned) or timeout_s pass (AssertionError)."""
    deadline = time.monotonic() + timeout_s
    while True:
        value = condition()
        if value:
            return value
        if time.monotonic() > deadline:
            raise AssertionError(f"{what}: not within {timeout_s} s")
        time.sleep(period_s)


def die_with_parent():
    """In a child before its exec: the kernel kills it when the test's process ends, however it
    ends (ctest's timeout kills the test, and a stop_cluster never runs)."""
    PR_SET_PDEATHSIG = 1
    if ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL) != 0:
        os._exit(127)


def tail(path, lines=15):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-lines:])
    except OSError as e:
        return f"({e})\n"


class SweepOnRealSlurm(unittest.TestCase):
    def setUp(self):
        folder = os.path.abspath(os.environ.get("DEXMPC_SLURM_TEST_DIR", os.path.join(ROOT, "build", "slurm_test")))
        self.temporary = len(folder) > LONGEST_FOLDER
        self.assertEqual(os.geteuid(), 0, "slurmd runs as root to start jobs as their user: run as root, "
                         "or leave this test out (ctest -LE slurm)")
        if self.temporary:
            self.dir = tempfile.mkdtemp(prefix="dexmpc-slurm-")
        else:
            self.dir = folder
            shutil.rmtree(self.dir, ignore_errors=True)  # an earlier run's state, spool and sweeps
        self.daemons = {}  # name: Popen, each the leader of its own session
        self.addCleanup(self.stop_cluster)
        for sub in ("munge", "state", "spool", "log"):
            # munged refuses a socket or key folder others may write to, whatever the umask
            os.makedirs(self.path(sub), exist_ok=True)
            os.chmod(self.path(sub), 0o755)
        os.chmod(self.dir, 0o755)
        self.env = dict(os.environ, SLURM_CONF=self.path("slurm.conf"), PATH=SEARCH_PATH)
        self.start_munge()
        self.write_slurm_conf()
        self.start("slurmctld", [program("slurmctld"), "-D", "-f", self.path("slurm.conf")])
        self.start("slurmd", [program("slurmd"), "-D", "-N", "localhost", "-f", self.path("slurm.conf")])
        wait_until("the node idle (sinfo -n localhost)",
                   lambda: self.query(["sinfo", "-h", "-n", "localhost", "-o", "%T"]) == "idle", 30)

    def path(self, *parts):
        return os.path.join(self.dir, *parts)

    def start(self, name, argv):
        with open(self.path("log", name + ".out"), "w") as out:
            self.daemons[name] = subprocess.Popen(argv, stdout=out, stderr=subprocess.STDOUT, env=self.env,
                                                  cwd=self.dir, start_new_session=True, preexec_fn=die_with_parent)

    def start_munge(self):
        key = self.path("munge", "munge.key")
        subprocess.run([program("mungekey"), "--create", "--keyfile=" + key], check=True, timeout=30)
        # --force: the socket folder's parents need not be open to all (a checkout under /root)
        self.start("munged", [program("munged"), "--foreground", "--force", "--key-file=" + key,
                              "--socket=" + self.path("munge", "socket"),
                              "--pid-file=" + self.path("munge", "pid"),
                              "--log-file=" + self.path("log", "munged.log"),
                              "--seed-file=" + self.path("munge", "seed")])
        wait_until("munged's socket", lambda: os.path.exists(self.path("munge", "socket")) or self.exited("munged"), 10)
        self.assertFalse(self.exited("munged"), "munged exited:\n" + tail(self.path("log", "munged.out")))

    def write_slurm_conf(self):
        cpus = len(os.sched_getaffinity(0))  # fewer CPUs than slurmd finds is allowed, more drains the node
        # root's own daemons, no cgroups (linuxproc tracks a job's processes by parentage, task/none
        # binds nothing), no accounting database, no mail
        d = self.path
        controller_port, node_port = free_ports(2)
        conf = f"""ClusterName=dexmpctest
SlurmctldHost=localhost
SlurmctldPort={controller_port}
SlurmdPort={node_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={d("munge", "socket")}
StateSaveLocation={d("state")}
SlurmdSpoolDir={d("spool")}
SlurmctldPidFile={d("slurmctld.pid")}
SlurmdPidFile={d("slurmd.pid")}
SlurmctldLogFile={d("log", "slurmctld.log")}
SlurmdLogFile={d("log", "slurmd.log")}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
NodeName=localhost NodeAddr=127.0.0.1 CPUs={cpus} RealMemory=100 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
"""
        with open(d("slurm.conf"), "w") as f:
            f.write(conf)

    def exited(self, name):
        return self.daemons[name].poll() is not None

    def query(self, argv, timeout_s=15, daemons_up=True):
        """A Slurm client command's stripped stdout; "" when it fails (the daemons not up yet).
        With daemons_up, a daemon that has exited is an AssertionError with its last words."""
        try:
            r = subprocess.run(argv, env=self.env, capture_output=True, text=True, timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return ""
        for name in self.daemons if daemons_up else ():
            if self.exited(name):
                raise AssertionError(f"{name} exited ({self.daemons[name].returncode}):\n"
                                     + tail(self.path("log", name + ".out")))
        return r.stdout.strip() if r.returncode == 0 else ""

    def job_states(self, job):
        """JobState of each job of `job` (an array's tasks, or one job)."""
        return re.findall(r"\bJobState=(\S+)", self.query(["scontrol", "show", "job", "-o", job]))

    def stop_cluster(self):
        if self.daemons and not self.exited("slurmctld"):
            # jobs' processes are not the daemons' children: end them through Slurm first
            self.query(["scancel", "--full", "--user=root"], daemons_up=False)
            try:
                wait_until("the cluster's jobs ended",
                           lambda: self.query(["squeue", "-h", "-o", "%i"], daemons_up=False) == "", 20)
            except AssertionError:
                pass  # the check for leftovers below names them
        for name in ("slurmd", "slurmctld", "munged"):
            p = self.daemons.get(name)
            if p is None:
                continue
            try:
                os.killpg(p.pid, signal.SIGTERM)
                p.wait(timeout=15)
            except ProcessLookupError:
                pass
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(timeout=15)
        try:
            wait_until("no process of the cluster left", lambda: not self.leftovers(), 5)
        except AssertionError:
            pass
        left = self.leftovers()
        if self.temporary:
            shutil.rmtree(self.dir, ignore_errors=True)
        self.assertEqual(left, [], "processes left behind")

    def leftovers(self):
        """The processes (pid and command line) that name the test's folder on their command line or
        have its slurm.conf in their environment: the daemons, slurmstepd and the jobs' programs."""
        conf, folder = ("SLURM_CONF=" + self.path("slurm.conf")).encode(), self.dir.encode()
        found = []
        for pid in filter(str.isdigit, os.listdir("/proc")):
            if int(pid) == os.getpid():
                continue
            try:
                with open(f"/proc/{pid}/cmdline", "rb") as f:
                    cmdline = f.read()
                with open(f"/proc/{pid}/environ", "rb") as f:
                    environ = f.read().split(b"\0")
            except OSError:
                continue  # ended meanwhile
            if folder in cmdline or conf in environ:
                found.append(pid + " " + cmdline.replace(b"\0", b" ").decode(errors="replace"))
        return found

    def test_sweep_gathers_the_table_gnu_parallel_gives(self):
        spec = self.path("spec.toml")
        with open(spec, "w") as f:
            # a drawn mass: every row differs, so a row gathered from another run's files shows
            f.write(f'experiment = "{TINY_EXPERIMENT}"\nruns = {RUNS}\nseed = 3\ntimeout_s = 120\n'
                    'args = ["--threads", "1", "--hidden-errors", "none"]\n'
                    '[parameters]\nobject_mass_kg = [0.15, 0.3]\n')
        # a space and a non-ASCII letter in the C locale: the gather job's command (/bin/sh) quotes them
        on_slurm, on_parallel = self.path("on slurm \u00e9"), self.path("on_parallel")

        submitted = subprocess.run(["bash", SCRIPT, spec, on_slurm], env=dict(self.env, DEXMPC=DEXMPC, LC_ALL="C"),
                                   capture_output=True, text=True, timeout=60)
        self.assertEqual(submitted.returncode, 0, submitted.stderr)
        ids = re.search(rf"array job (\d+) \({RUNS} runs\) and gather job (\d+) submitted", submitted.stdout)
        self.assertIsNotNone(ids, submitted.stdout)
        array, gather = ids.groups()
        try:
            states = wait_until(f"gather job {gather} ended",
                                lambda: [s for s in self.job_states(gather) if s in TERMINAL_JOB_STATES], 90)
        except AssertionError as e:
            raise AssertionError(f"{e}\nsqueue:\n{self.query(['squeue'])}\n"
                                 + "slurmctld:\n" + tail(self.path("log", "slurmctld.log"))
                                 + "slurmd:\n" + tail(self.path("log", "slurmd.log")))
        gather_out = tail(os.path.join(on_slurm, "slurm", "gather.out"))
        self.assertEqual(states, ["COMPLETED"], gather_out)
        self.assertEqual(self.job_states(array), ["COMPLETED"] * RUNS)
        self.assertEqual(sorted(os.listdir(os.path.join(on_slurm, "slurm"))),
                         sorted([f"{array}_{i}.out" for i in range(1, RUNS + 1)] + ["gather.out"]))

        parallel = subprocess.run([DEXMPC, "sweep", spec, "--out", on_parallel, "--jobs", "2", "--no-plots"],
                                  capture_output=True, text=True, timeout=60)
        self.assertEqual(parallel.returncode, 0, parallel.stdout + parallel.stderr)
        # the tables hold no path and no wall-clock time: they compare whole
        for table in ("sweep.csv", "sweep.md"):
            with open(os.path.join(on_slurm, table)) as a, open(os.path.join(on_parallel, table)) as b:
                self.assertEqual(a.read(), b.read(), table)
        with open(os.path.join(on_slurm, "sweep.csv")) as f:
            rows = f.read().splitlines()[1:]
        self.assertEqual([r.split(",")[:3] for r in rows], [[str(i), str(3 + i), "passed"] for i in range(RUNS)])
        self.assertGreater(os.path.getsize(os.path.join(on_slurm, "sweep.png")), 1000, gather_out)


if __name__ == "__main__":
    unittest.main()
