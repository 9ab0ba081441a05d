"""Start parsph (or another Python program) on N ranks with Open MPI: the one
place that knows mpirun's options and environment.

    python -m parsph.launch -n 2 cases/sloshing.yaml --output sloshing.h5

runs ``mpirun -n 2 --oversubscribe -x NUMBA_NUM_THREADS=1 python -m parsph ...``
with what Open MPI needs as root. One numba thread per rank by default (ranks
share the cores); set ``NUMBA_NUM_THREADS`` to change it. The tests, the study
and the scaling scripts launch their runs through :func:`command` and
:func:`run`.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys

#: Open MPI refuses to run as root without these; more ranks than cores need
#: oversubscription.
MPI_ENV = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def environment(base=None) -> dict:
    """``base`` (default: this process's environment) with Open MPI's settings
    and ``NUMBA_NUM_THREADS`` (1 unless set)."""
    env = dict(os.environ if base is None else base)
    for k, v in MPI_ENV.items():
        env.setdefault(k, v)
    env.setdefault("NUMBA_NUM_THREADS", "1")
    return env


def command(args, ranks: int = 1, python: str = None, oversubscribe: bool = True) -> list:
    """The command line that runs ``python ARGS`` on ``ranks`` ranks (plain
    ``python ARGS`` for one rank: no mpirun)."""
    cmd = [python or sys.executable, *map(str, args)]
    if ranks <= 1:
        return cmd
    return (["mpirun", "-n", str(ranks)] + (["--oversubscribe"] if oversubscribe else [])
            + ["-x", "NUMBA_NUM_THREADS"] + cmd)


def run(args, ranks: int = 1, timeout: float = None, env=None, oversubscribe: bool = True,
        cwd=None) -> subprocess.CompletedProcess:
    """Run ``python ARGS`` on ``ranks`` ranks, capturing its output as text; on
    timeout the whole job (mpirun and every rank: its own process group) is
    killed and ``returncode`` is None."""
    cmd = command(args, ranks, oversubscribe=oversubscribe)
    env = environment(env)
    if not oversubscribe:
        env["OMPI_MCA_rmaps_base_oversubscribe"] = "0"
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env, start_new_session=True, cwd=cwd)
    try:
        out, err = proc.communicate(timeout=timeout)
        return subprocess.CompletedProcess(cmd, proc.returncode, out, err)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        return subprocess.CompletedProcess(cmd, None, out, err)


def _children(pid: int) -> list:
    """Process ids whose parent is ``pid`` (from /proc)."""
    out = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    # the command name is in parentheses and may hold spaces
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry))
    return out


def main(argv=None) -> int:
    """Run parsph on N ranks. SIGTERM and SIGINT are passed on to the ranks
    themselves, which finish their step, write a checkpoint and exit with 143
    or 130, the status this returns (mpirun signalled itself would end the job
    with status 1)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    ranks = 2
    if len(argv) >= 2 and argv[0] in ("-n", "--ranks"):
        ranks = int(argv[1])
        argv = argv[2:]
    cmd = command(["-m", "parsph", *argv], ranks)
    proc = subprocess.Popen(cmd, env=environment())

    def forward(signum, frame):
        targets = _children(proc.pid) if ranks > 1 else [proc.pid]
        for pid in targets or [proc.pid]:
            try:
                os.kill(pid, signum)
            except ProcessLookupError:
                pass

    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, forward)
    status = proc.wait()
    return 128 - status if status < 0 else status


if __name__ == "__main__":
    sys.exit(main())
