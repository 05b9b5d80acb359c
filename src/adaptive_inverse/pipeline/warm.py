"""A warm worker for the workflow's jobs: imports paid once per run, not once per job.

Every Snakemake job is a fresh Python process, and before its own work a simulating job pays
about 0.4 s of imports (numpy, SciPy, pandas, the package) and a drawing job about 1 s
(matplotlib), numba's start another 0.6 s where it runs (``docs/costs.md``, "Start-up").  The
warm worker is one process, started by the Snakefile for a local run (``onstart``), that
imports all of it once and then forks a child for each job (a "zygote", as a fork server does):
the child is a copy of a process that has imported everything, so a job's own work starts at
once.  The job process that Snakemake starts (the rule's ``script:``) is then only a client: it
hands its script, working directory, environment, arguments and its standard streams to the
worker, waits for the child, and exits with its exit status.

The child runs the same file the job process would (the script Snakemake wrote, its preamble
included) with the job's environment, working directory and streams, so a job gives the same
bytes either way (a clean run's tables and per-seek CSVs are compared in the tests and the
benchmark).  What can differ is what a library reads from the environment when it is
*imported*, which happened in the worker: a job whose value of one of those variables
(:data:`IMPORT_TIME`, e.g. a rule with ``threads: 2`` has ``OPENBLAS_NUM_THREADS=2``) is not
the worker's is declined and runs as before, in its own process.

* :func:`delegate` is the client: every rule script calls it first; it returns at once where no
  worker is up (a cluster job, a script run by hand, :data:`ENV_MODE` ``never``) or inside the
  worker's child, and otherwise exits with the child's status.
* :func:`start` / :func:`stop` are the Snakefile's: ``start`` launches ``python -m
  adaptive_inverse.pipeline.warm`` and puts its address in this process's environment, which
  the jobs inherit; the worker also exits by itself when the process that started it does.
* :class:`Server` is the worker: one thread, a selector over its socket and its jobs'
  connections (so forking is safe), a Linux abstract socket that accepts only this user's
  processes holding the run's random token; a job whose client goes away (Snakemake killed
  it) is killed.

This module imports only the standard library at the top: the client pays nothing else.
"""

from __future__ import annotations

import json
import os
import secrets
import selectors
import signal
import socket
import struct
import sys
import time

__all__ = [
    "ENV_ADDRESS",
    "ENV_MODE",
    "IMPORT_TIME",
    "MODES",
    "Server",
    "delegate",
    "in_worker",
    "mode",
    "start",
    "stop",
]

#: The environment variable that turns the worker off: ``auto`` (default: a local run starts
#: one) or ``never``.
ENV_MODE = "ADAPTIVE_INVERSE_WARM"
#: Its allowed values.
MODES = ("auto", "never")
#: Where the jobs find the worker: ``"<abstract socket name> <token>"``, set by :func:`start`.
ENV_ADDRESS = "ADAPTIVE_INVERSE_WARM_ADDRESS"
#: Variables that libraries read when they are imported (thread pools, hash seed, import
#: path, plotting back-end): a job whose value differs from the worker's runs in its own
#: process.  Any ``NUMBA_*`` variable counts too.
#: The thread counts Snakemake sets for a job from its rule's ``threads:``.
THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "GOTO_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)
IMPORT_TIME = THREAD_VARIABLES + (
    "PYTHONPATH",
    "PYTHONHOME",
    "PYTHONHASHSEED",
    "PYTHONWARNINGS",
    "MPLBACKEND",
    "MPLCONFIGDIR",
)
#: The jobs' thread variables as Snakemake sets them for a rule without ``threads:``.
JOB_THREADS = {name: "1" for name in THREAD_VARIABLES}

#: Most jobs the worker runs at once (more than any local run's ``--cores``; the rest are
#: declined and run in their own processes).
MAX_JOBS = 64

_HEADER = struct.Struct("!Q")  # a request's length, before its JSON
_IN_WORKER = False  # true in a child the worker forked for a job
_STARTED_TIMEOUT = 300.0  # s a job waits for the worker to take it (its imports, at start)


def mode() -> str:
    """The worker's mode from :data:`ENV_MODE`.

    Returns
    -------
    str
        One of :data:`MODES`.

    Raises
    ------
    ValueError
        If :data:`ENV_MODE` has another value (naming it and the allowed ones).
    """
    choice = os.environ.get(ENV_MODE, "auto").strip().lower() or "auto"
    if choice not in MODES:
        raise ValueError(f"{ENV_MODE}={os.environ[ENV_MODE]!r}: allowed values are auto, never")
    return choice


def in_worker() -> bool:
    """Whether this process is a child the warm worker forked for a job."""
    return _IN_WORKER


def supported() -> bool:
    """Whether this platform has what the worker uses (fork, abstract Unix sockets: Linux)."""
    return sys.platform.startswith("linux") and hasattr(socket, "send_fds")


def _differences(env: dict, own: dict) -> list[str]:
    """The :data:`IMPORT_TIME` and ``NUMBA_*`` variables on which ``env`` and ``own`` differ."""
    names = set(IMPORT_TIME) | {k for k in (*env, *own) if k.startswith("NUMBA_")}
    return sorted(n for n in names if env.get(n) != own.get(n))


# -- the client ------------------------------------------------------------------------------


def _send(sock: socket.socket, message: dict, fds=()) -> None:
    body = json.dumps(message).encode()
    socket.send_fds(sock, [_HEADER.pack(len(body)) + body], list(fds))


def _lines(sock: socket.socket):
    """The worker's replies, one line each (``started PID``, ``exit RC``, ``declined WHY``)."""
    buffer = b""
    while True:
        chunk = sock.recv(4096)
        if not chunk:
            return
        buffer += chunk
        while b"\n" in buffer:
            line, buffer = buffer.split(b"\n", 1)
            yield line.decode()


def delegate() -> None:
    """Run this job's script in the warm worker, if one is up, and exit with its status.

    Called first by every rule script.  Returns (the script then goes on in this process)
    inside the worker's child, where no worker is up or reachable, where :data:`ENV_MODE` is
    ``never``, or where the worker declines the job (an :data:`IMPORT_TIME` variable differs;
    said on standard error).  Otherwise it does not return: it raises ``SystemExit`` with the
    child's exit status (1 if the worker went away during the job).
    """
    address = os.environ.get(ENV_ADDRESS, "")
    if _IN_WORKER or not address or not supported() or mode() == "never":
        return
    name, _, token = address.partition(" ")
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.settimeout(5.0)
        sock.connect("\0" + name)
        sock.settimeout(_STARTED_TIMEOUT)
        request = {
            "token": token,
            "script": os.path.abspath(sys.argv[0]),
            "argv": sys.argv,
            "cwd": os.getcwd(),
            "env": dict(os.environ),
            "executable": sys.executable,
        }
        sys.stdout.flush()
        sys.stderr.flush()
        _send(sock, request, fds=(0, 1, 2))
        replies = _lines(sock)
        first = next(replies, "")
    except OSError:  # no worker (it stopped, or this is another host): run here
        sock.close()
        return
    if not first.startswith("started "):
        sock.close()
        if first.startswith("declined "):
            print(f"warm worker: {first[9:]}; running in this process", file=sys.stderr)
        return
    sock.settimeout(None)
    try:
        last = next(replies, "")
    except OSError:
        last = ""
    sock.close()
    if not last.startswith("exit "):
        print("warm worker: it went away during this job", file=sys.stderr)
        raise SystemExit(1)
    raise SystemExit(int(last[5:]))


# -- the worker ------------------------------------------------------------------------------


def _kill_and_reap(pid: int) -> None:
    """SIGKILL a child of this process and wait for it (gone already: nothing)."""
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass


def _exit_status(status: int) -> int:
    """A child's wait status as a shell gives it: its code, or 128 + the signal."""
    code = os.waitstatus_to_exitcode(status)
    return code if code >= 0 else 128 - code


class Server:
    """The warm worker: imports once, forks a child per job (see the module's doc).

    Parameters
    ----------
    name : str
        The abstract socket's name (without the leading NUL).
    token : str
        The secret a job's request must carry (the jobs have it from :data:`ENV_ADDRESS`).
    parent : int or None
        The pid of the process that started the worker: it exits when that one does.
    log : file, optional
        Where it writes one line per job (default: standard error).
    """

    def __init__(self, name: str, token: str, parent: int | None = None, log=None):
        self.name, self.token, self.parent = name, token, parent
        self.log = log or sys.stderr
        self.listener = None
        self.selector = None
        self.jobs = {}  # pid -> (connection, script, start time)
        self.wakeup = ()
        self.compiler = None  # the pid of the process compiling the kernels
        self.compiling_since = 0.0
        self.stopping = False

    def bind(self) -> None:
        """Listen on the socket (jobs that connect before :meth:`serve` wait in its queue)."""
        self.listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        self.listener.bind("\0" + self.name)
        self.listener.listen(64)

    def serve(self, kernels: bool = False) -> None:
        """Take jobs until stopped (SIGTERM), or until the parent process is gone.

        Parameters
        ----------
        kernels : bool
            Also load numba's compiled kernels: a separate process compiles them into
            numba's cache (seconds in a fresh clone) while jobs run, then the worker loads
            them from it, and the jobs forked from then on run them (the same bits: the
            jobs before ran numpy).
        """
        signal.signal(signal.SIGTERM, self._on_term)
        # a job's end (SIGCHLD) wakes the selector through a pipe, so it is answered at once
        self.wakeup = os.pipe()
        for fd in self.wakeup:
            os.set_blocking(fd, False)
        signal.set_wakeup_fd(self.wakeup[1])
        signal.signal(signal.SIGCHLD, lambda signum, frame: None)
        self.selector = selectors.DefaultSelector()
        self.selector.register(self.listener, selectors.EVENT_READ, None)
        self.selector.register(self.wakeup[0], selectors.EVENT_READ, "wakeup")
        if kernels:
            self.compiler = os.posix_spawn(
                sys.executable, [sys.executable, "-c", COMPILE_KERNELS], dict(os.environ)
            )
            self.compiling_since = time.monotonic()
        try:
            while not self.stopping:
                if self.parent is not None and os.getppid() != self.parent:
                    self._say("the process that started the worker is gone: stopping")
                    break
                for key, _ in self.selector.select(timeout=0.2):
                    if key.data is None:
                        self._accept()
                    elif key.data == "wakeup":
                        self._drain_wakeup()
                    else:
                        self._client_event(key.data)
                self._reap()
        finally:
            self._shutdown()

    def _drain_wakeup(self) -> None:
        """Empty the wakeup pipe (its bytes only woke the selector; :meth:`_reap` follows)."""
        try:
            while os.read(self.wakeup[0], 512):
                pass
        except BlockingIOError:
            pass

    def _on_term(self, signum, frame) -> None:
        self.stopping = True

    def _say(self, text: str) -> None:
        print(f"{time.strftime('%H:%M:%S')} {text}", file=self.log, flush=True)

    def _accept(self) -> None:
        conn, _ = self.listener.accept()
        fds = []
        try:
            conn.settimeout(10.0)
            request, fds = self._read_request(conn)
            why = self._refusal(conn, request)
            if why:
                conn.sendall(f"declined {why}\n".encode())
                self._say(f"declined {os.path.basename(str(request.get('script')))}: {why}")
                conn.close()
                return
            self._fork(conn, request, fds)
        except (OSError, ValueError, KeyError) as exc:
            self._say(f"a request failed: {exc!r}")
            conn.close()
        finally:
            for fd in fds:
                os.close(fd)

    @staticmethod
    def _read_request(conn: socket.socket):
        data, fds, _, _ = socket.recv_fds(conn, 1 << 16, 3)
        try:
            return Server._parse_request(conn, data, fds), fds
        except BaseException:
            for fd in fds:  # the caller has not got them: closed here
                os.close(fd)
            raise

    @staticmethod
    def _parse_request(conn: socket.socket, data: bytes, fds: list) -> dict:
        if len(data) < _HEADER.size:
            raise ValueError("short request")
        (length,) = _HEADER.unpack(data[: _HEADER.size])
        body = data[_HEADER.size :]
        while len(body) < length:
            chunk = conn.recv(min(1 << 16, length - len(body)))
            if not chunk:
                raise ValueError("request cut short")
            body += chunk
        if len(fds) != 3:
            raise ValueError(f"{len(fds)} standard streams received, not 3")
        return json.loads(body)

    def _refusal(self, conn: socket.socket, request: dict) -> str:
        """Why this request is not run here ('' if it is)."""
        creds = conn.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
        _, uid, _ = struct.unpack("3i", creds)
        if uid != os.getuid():
            return "another user"
        if not secrets.compare_digest(str(request.get("token", "")), self.token):
            return "wrong token"
        if request.get("executable") != sys.executable:
            return f"another interpreter ({request.get('executable')})"
        if len(self.jobs) >= MAX_JOBS:
            return f"{len(self.jobs)} jobs running already"
        differ = _differences(request["env"], dict(os.environ))
        if differ:
            return "the job's " + ", ".join(differ) + " differ from the worker's"
        return ""

    def _fork(self, conn: socket.socket, request: dict, fds: list) -> None:
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # the job
            try:
                signal.set_wakeup_fd(-1)
                signal.signal(signal.SIGCHLD, signal.SIG_DFL)
                for fd in self.wakeup:
                    os.close(fd)
                conn.close()
                self.listener.close()
                for other, _, _ in self.jobs.values():
                    other.close()
                self.selector.close()
            finally:
                _run_job(request, fds)  # never returns
        conn.sendall(f"started {pid}\n".encode())
        conn.settimeout(None)
        self.jobs[pid] = (conn, os.path.basename(request["script"]), time.monotonic())
        self.selector.register(conn, selectors.EVENT_READ, pid)

    def _client_event(self, pid: int) -> None:
        """A job's client sent something or went away: a client sends nothing after its
        request, so this is its end; the job is killed (Snakemake stopped it)."""
        conn = self.jobs[pid][0]
        try:
            gone = not conn.recv(1)
        except OSError:
            gone = True
        if gone:
            self.selector.unregister(conn)
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            self._say(f"killed {self.jobs[pid][1]} (pid {pid}): its job process went away")

    def _reap(self) -> None:
        while self.jobs or self.compiler is not None:
            try:
                pid, status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                return
            if pid == 0:
                return
            if pid == self.compiler:
                self._kernels_compiled(_exit_status(status))
                continue
            if pid not in self.jobs:
                continue
            conn, script, t0 = self.jobs.pop(pid)
            rc = _exit_status(status)
            try:
                self.selector.unregister(conn)
            except (KeyError, ValueError):
                pass
            try:
                conn.sendall(f"exit {rc}\n".encode())
            except OSError:
                pass
            conn.close()
            self._say(f"ran {script} (pid {pid}) in {time.monotonic() - t0:.2f} s: exit {rc}")

    def _kernels_compiled(self, rc: int) -> None:
        self.compiler = None
        took = time.monotonic() - self.compiling_since
        if rc != 0:
            self._say(f"compiling the kernels failed (exit {rc}, {took:.1f} s): jobs run numpy")
            return
        t0 = time.monotonic()
        loaded = load_kernels()
        _freeze()
        self._say(
            f"kernels compiled in {took:.1f} s, loaded in {time.monotonic() - t0:.2f} s: "
            + ("the jobs from now on run them" if loaded else "not usable here, jobs run numpy")
        )

    def _shutdown(self) -> None:
        for pid, (conn, _, _) in list(self.jobs.items()):
            _kill_and_reap(pid)
            conn.close()
        self.jobs.clear()
        if self.compiler is not None:
            _kill_and_reap(self.compiler)
            self.compiler = None
        if self.selector is not None:
            self.selector.close()
        if self.listener is not None:
            self.listener.close()
        if self.wakeup:
            signal.set_wakeup_fd(-1)
            for fd in self.wakeup:
                os.close(fd)
            self.wakeup = ()


def _run_job(request: dict, fds: list) -> None:
    """In the forked child: become the job process (streams, directory, environment,
    arguments) and run its script as ``python SCRIPT`` would; exit with its status."""
    global _IN_WORKER
    import runpy
    import tempfile
    import traceback

    rc = 1
    try:
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        for target, fd in enumerate(fds):
            os.dup2(fd, target)
            os.close(fd)
        os.chdir(request["cwd"])
        os.environ.clear()
        os.environ.update(request["env"])
        os.environ.pop(ENV_ADDRESS, None)  # a job's own subprocesses run where it runs
        tempfile.tempdir = None  # from the job's TMPDIR
        script = request["script"]
        sys.argv = list(request["argv"])
        sys.path[0] = os.path.dirname(script)
        _IN_WORKER = True
        try:
            runpy.run_path(script, run_name="__main__")
            rc = 0
        except SystemExit as exc:
            code = exc.code
            rc = code if isinstance(code, int) else (0 if code is None else 1)
            if code is not None and not isinstance(code, int):
                print(code, file=sys.stderr)
        except BaseException as exc:  # the traceback the job process would have printed
            tb = exc.__traceback__
            while tb is not None and tb.tb_frame.f_code.co_filename != script:
                tb = tb.tb_next  # from the script's own frame on, not runpy's
            traceback.print_exception(type(exc), exc, tb or exc.__traceback__)
            rc = 1
    finally:
        try:
            sys.stdout.flush()
            sys.stderr.flush()
        finally:
            os._exit(rc)


def preload(scripts_dir=None) -> list[str]:
    """Import what the rule scripts import, in this process.

    Parameters
    ----------
    scripts_dir : path, optional
        The rule scripts (``workflow/scripts``): every module a script imports at its top
        level is imported (a module that fails to import is skipped: the job will say why),
        with the modules of Snakemake's script preamble, every module of the package but
        :data:`NUMBA_MODULES`, and the libraries it imports lazily (:data:`LAZY_LIBRARIES`).

    Returns
    -------
    list of str
        The modules imported.
    """
    import ast
    import importlib
    from pathlib import Path

    names = ["pickle", "snakemake.iocontainers", "snakemake.logging", "snakemake.script"]
    if scripts_dir is not None:
        for path in sorted(Path(scripts_dir).glob("*.py")):
            for node in ast.parse(path.read_text()).body:
                if isinstance(node, ast.Import):
                    names += [alias.name for alias in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
                    names.append(node.module)
    # and every module of the package (the scripts' functions import some at their first
    # call), but for numba's: they come with the kernels (:meth:`Server.serve`), so that no
    # job starts numba before they are loaded
    import pkgutil

    import adaptive_inverse

    for module in pkgutil.walk_packages(adaptive_inverse.__path__, "adaptive_inverse."):
        if module.name not in NUMBA_MODULES and not module.name.endswith("__main__"):
            names.append(module.name)
    done = []
    for name in dict.fromkeys(names):
        try:
            importlib.import_module(name)
            done.append(name)
        except Exception:  # noqa: BLE001 - the job imports it again and reports it
            pass
    # the SciPy and python-control modules the package imports at a function's first call
    from ..method import libraries

    for name, load in LAZY_LIBRARIES.items():
        try:
            load(libraries)
            done.append(name)
        except Exception:  # noqa: BLE001 - as above
            pass
    return done


#: The package's modules that import numba (loaded with the kernels, not before).
NUMBA_MODULES = {
    "adaptive_inverse.method.blas_kernels",
    "adaptive_inverse.method.fixed_point_compiled",
    "adaptive_inverse.method.rls_compiled",
}
#: What the package imports lazily, through :mod:`adaptive_inverse.method.libraries`.
LAZY_LIBRARIES = {
    "scipy.signal": lambda lib: lib.scipy_signal(),
    "scipy.signal._sigtools": lambda lib: lib._linear_filter(),
    "scipy.linalg": lambda lib: lib.scipy_module("linalg"),
    "scipy.linalg.lapack": lambda lib: lib.scipy_module("linalg.lapack"),
    "scipy.optimize": lambda lib: lib.scipy_module("optimize"),
    "control": lambda lib: lib.python_control(),
}


def _freeze() -> None:
    """Move every object the worker has into the collector's permanent generation
    (``gc.freeze``): a job's collections then neither walk the modules it inherited (more
    than a job of its own would import) nor write to their pages, which the fork shares."""
    import gc

    gc.collect()
    gc.freeze()


def kernels_wanted() -> bool:
    """Whether the worker loads numba's kernels: ``ADAPTIVE_INVERSE_COMPILED`` is not
    ``never`` and numba is installed."""
    import importlib.util

    from ..method.compiled import choice

    return choice() != "never" and importlib.util.find_spec("numba") is not None


def load_kernels() -> bool:
    """Load the compiled kernels into this process (:func:`.blas_kernels.warm_up`).

    Returns
    -------
    bool
        Whether they run here (false: numba's libraries were not found; numpy runs).
    """
    from ..method import blas_kernels, fixed_point_compiled, rls_compiled  # noqa: F401

    return blas_kernels.warm_up()


#: What the worker's compiling process runs: the kernels compiled into numba's cache.
COMPILE_KERNELS = "from adaptive_inverse.pipeline.warm import load_kernels; load_kernels()"


# -- the Snakefile's side ----------------------------------------------------------------------


class Handle:
    """A started worker: its process and address (:func:`start`)."""

    def __init__(self, process, address: str, log_path):
        self.process, self.address, self.log_path = process, address, log_path


def start(scripts_dir, log_path, python: str | None = None) -> Handle | None:
    """Start a warm worker for this process's jobs; None where none is wanted or possible.

    Sets :data:`ENV_ADDRESS` in ``os.environ``, so the jobs this process starts find it.

    Parameters
    ----------
    scripts_dir : path
        The rule scripts, whose imports the worker preloads.
    log_path : path
        The worker's log (one line per job; each run's lines appended).
    python : str, optional
        Its interpreter (default: this one, the jobs' too).

    Returns
    -------
    Handle or None
        None if :data:`ENV_MODE` is ``never`` or the platform lacks fork and abstract sockets.
    """
    import subprocess

    if mode() == "never" or not supported():
        os.environ.pop(ENV_ADDRESS, None)
        return None
    name = f"adaptive_inverse-warm-{os.getpid()}-{secrets.token_hex(8)}"
    address = f"{name} {secrets.token_hex(16)}"
    env = dict(os.environ, **JOB_THREADS)
    env[ENV_ADDRESS] = address
    os.makedirs(os.path.dirname(os.path.abspath(log_path)), exist_ok=True)
    with open(log_path, "a") as log:  # one section per run, each from its "imported" line
        process = subprocess.Popen(
            [python or sys.executable, "-m", __name__, "--scripts", str(scripts_dir)]
            + ["--parent", str(os.getpid())],
            env=env,
            stdin=subprocess.DEVNULL,
            stdout=log,
            stderr=subprocess.STDOUT,
            start_new_session=True,  # a Ctrl-C reaches the jobs through Snakemake, not here
        )
    os.environ[ENV_ADDRESS] = address
    return Handle(process, address, log_path)


def stop(handle: Handle | None, timeout: float = 10.0) -> None:
    """Stop a worker from :func:`start` (its running jobs are killed) and forget its address.

    Parameters
    ----------
    handle : Handle or None
        What :func:`start` returned.
    timeout : float
        Seconds to wait for it before killing it.
    """
    if os.environ.get(ENV_ADDRESS) == getattr(handle, "address", None):
        os.environ.pop(ENV_ADDRESS, None)
    if handle is None or handle.process.poll() is not None:
        return
    handle.process.terminate()
    try:
        handle.process.wait(timeout)
    except Exception:  # noqa: BLE001 - subprocess.TimeoutExpired
        handle.process.kill()
        handle.process.wait()


def main(argv=None) -> int:
    """``python -m adaptive_inverse.pipeline.warm --scripts DIR [--parent PID]``: the worker,
    at the address in :data:`ENV_ADDRESS`.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status.
    """
    import argparse

    parser = argparse.ArgumentParser(prog="python -m adaptive_inverse.pipeline.warm")
    parser.add_argument("--scripts", help="the rule scripts whose imports to preload")
    parser.add_argument("--parent", type=int, help="stop when this process is gone")
    parser.add_argument("--no-compiled", action="store_true", help="do not load numba")
    args = parser.parse_args(argv)
    name, _, token = os.environ.get(ENV_ADDRESS, "").partition(" ")
    if not name or not token:
        parser.error(f"{ENV_ADDRESS} is not set ('<name> <token>')")
    server = Server(name, token, parent=args.parent, log=sys.stdout)
    server.bind()  # first: jobs that come during the imports wait for them
    t0 = time.monotonic()
    done = preload(args.scripts)
    _freeze()
    server._say(f"imported {len(done)} modules in {time.monotonic() - t0:.2f} s; taking jobs")
    server.serve(kernels=not args.no_compiled and kernels_wanted())
    return 0


if __name__ == "__main__":  # run as the package's module, whose flag the jobs' scripts read
    from adaptive_inverse.pipeline import warm as _package_module

    raise SystemExit(_package_module.main())
