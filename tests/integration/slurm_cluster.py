"""A one-node Slurm cluster that a test starts and stops itself (issue 13):
munged with a generated key, slurmctld and slurmd with a generated slurm.conf,
every file and socket in a private directory, non-default ports, as root."""
import os
import pathlib
import shutil
import socket
import subprocess
import time

DAEMONS = ("munged", "slurmctld", "slurmd")


def _free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def _binary(name):
    """The daemons live in /usr/sbin, which a non-login PATH may lack."""
    return shutil.which(name, path=os.environ.get("PATH", "") + ":/usr/sbin:/sbin")


def cannot_start():
    """Why the cluster cannot start here, or None."""
    if os.geteuid() != 0:
        return "the Slurm test cluster runs its daemons as root (SlurmUser=root); this is not root"
    missing = [name for name in (*DAEMONS, "sbatch", "squeue", "scontrol", "sinfo") if not _binary(name)]
    if missing:
        return "missing " + ", ".join(missing) + " (deploy/install-deps.sh installs slurm-wlm and munge)"
    return None


class SlurmCluster:
    def __init__(self, base: pathlib.Path):
        self.base = pathlib.Path(base)
        self.conf = self.base / "slurm.conf"
        self.env = dict(os.environ, SLURM_CONF=str(self.conf))

    def _write_config(self):
        host = subprocess.run(["hostname", "-s"], capture_output=True, text=True, check=True).stdout.strip()
        b = self.base
        self.conf.write_text("\n".join([
            "ClusterName=cratertest", f"SlurmctldHost={host}", "SlurmUser=root", "SlurmdUser=root",
            "AuthType=auth/munge", f"AuthInfo=socket={b}/munge/munge.socket", "CredType=cred/munge",
            f"SlurmctldPort={_free_port()}", f"SlurmdPort={_free_port()}",
            f"StateSaveLocation={b}/state", f"SlurmdSpoolDir={b}/spool",
            f"SlurmctldPidFile={b}/slurmctld.pid", f"SlurmdPidFile={b}/slurmd.pid",
            f"SlurmctldLogFile={b}/log/slurmctld.log", f"SlurmdLogFile={b}/log/slurmd.log",
            "ProctrackType=proctrack/linuxproc", "TaskPlugin=task/none", "JobAcctGatherType=jobacct_gather/none",
            "AccountingStorageType=accounting_storage/none", "SelectType=select/cons_tres",
            "SelectTypeParameters=CR_Core", "ReturnToService=2", "MpiDefault=none",
            f"NodeName={host} CPUs={os.cpu_count()} State=UNKNOWN",
            f"PartitionName=main Nodes={host} Default=YES MaxTime=INFINITE State=UP", ""]))

    def start(self, timeout=30.0):
        for sub in ("munge", "state", "spool", "log"):
            (self.base / sub).mkdir(parents=True, exist_ok=True)
        (self.base / "munge").chmod(0o700)
        key = self.base / "munge" / "munge.key"
        key.write_bytes(os.urandom(1024))
        key.chmod(0o400)
        m = self.base / "munge"
        subprocess.run([_binary("munged"), "--force", f"--key-file={key}", f"--socket={m}/munge.socket",
                        f"--pid-file={m}/munged.pid", f"--log-file={m}/munged.log", f"--seed-file={m}/munged.seed"],
                       check=True, env=self.env)
        self._write_config()
        subprocess.run([_binary("slurmctld"), "-f", str(self.conf)], check=True, env=self.env)
        subprocess.run([_binary("slurmd"), "-f", str(self.conf)], check=True, env=self.env)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            state = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True, env=self.env)
            if state.returncode == 0 and state.stdout.strip() == "idle":
                return self
            time.sleep(0.2)
        raise TimeoutError("the Slurm node is not idle after %.0f s:\n%s" % (timeout, self.logs()))

    def logs(self):
        text = []
        for path in sorted((self.base / "log").glob("*.log")) + [self.base / "munge" / "munged.log"]:
            if path.exists():
                text.append(f"--- {path}\n" + path.read_text(errors="replace")[-3000:])
        return "\n".join(text)

    def stop(self):
        subprocess.run(["scontrol", "shutdown"], capture_output=True, env=self.env)
        for name in ("slurmd.pid", "slurmctld.pid", "munge/munged.pid"):
            path = self.base / name
            try:
                pid = int(path.read_text().strip())
            except (OSError, ValueError):
                continue
            deadline = time.monotonic() + 10.0
            while time.monotonic() < deadline:
                try:
                    os.kill(pid, 15)
                except ProcessLookupError:
                    break
                time.sleep(0.1)
