"""The warm worker (adaptive_inverse.pipeline.warm): a job forked from it is the job process
it replaces -- its environment, directory, arguments, streams and exit status -- and a job it
cannot run that way runs in its own process, as before."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from adaptive_inverse.errors import ConfigError
from adaptive_inverse.pipeline import warm
from adaptive_inverse.pipeline.validation import check_environment

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.skipif(not warm.supported(), reason="the worker needs Linux")

JOB = """\
import os, sys, json
from adaptive_inverse.pipeline import warm
warm.delegate()
print(json.dumps({
    "in_worker": warm.in_worker(), "cwd": os.getcwd(), "argv": sys.argv[1:],
    "x": os.environ.get("X"), "address": os.environ.get(warm.ENV_ADDRESS),
    "path0": sys.path[0], "file": __file__, "name": __name__,
}))
print("to stderr", file=sys.stderr)
if os.environ.get("FAIL"):
    raise RuntimeError("boom")
if os.environ.get("SLEEP"):
    open("job.pid", "w").write(str(os.getpid()))
    import time; time.sleep(60)
sys.exit(int(os.environ.get("RC", "0")))
"""


def _env(address, **extra):
    env = {k: v for k, v in os.environ.items() if k != warm.ENV_MODE}
    env.update(warm.JOB_THREADS, PYTHONPATH=str(ROOT / "src"), **extra)
    env[warm.ENV_ADDRESS] = address
    return env


@pytest.fixture
def worker(tmp_path):
    """A worker (no kernels, nothing to preload) and its address; stopped after the test."""
    address = f"adaptive_inverse-test-{os.getpid()}-{time.monotonic_ns()} t0ken"
    log = tmp_path / "worker.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "adaptive_inverse.pipeline.warm", "--no-compiled"],
            env=_env(address),
            stdout=out,
            stderr=subprocess.STDOUT,
        )
    for _ in range(200):
        if "taking jobs" in log.read_text():
            break
        time.sleep(0.05)
    yield address, log
    proc.terminate()
    proc.wait(10)


def _run(tmp_path, address, *args, **env):
    import json

    script = tmp_path / "job.py"
    script.write_text(JOB)
    proc = subprocess.run(
        [sys.executable, str(script), *args],
        cwd=tmp_path,
        env=_env(address, **env),
        capture_output=True,
        text=True,
        timeout=60,
    )
    lines = [line for line in proc.stdout.splitlines() if line.startswith("{")]
    return proc, (json.loads(lines[0]) if lines else None)


def test_a_job_runs_in_the_worker_as_its_own_process_would(worker, tmp_path):
    address, log = worker
    proc, seen = _run(tmp_path, address, "a", "b c", X="hello")
    assert proc.returncode == 0, proc.stderr
    assert seen["in_worker"] is True
    assert seen["cwd"] == str(tmp_path) and seen["argv"] == ["a", "b c"] and seen["x"] == "hello"
    assert seen["file"] == str(tmp_path / "job.py") and seen["name"] == "__main__"
    assert seen["path0"] == str(tmp_path)  # the script's directory, as `python job.py` has it
    assert seen["address"] is None  # the job's own subprocesses do not come back to it
    assert proc.stderr == "to stderr\n"  # the job's own streams, nothing of the worker's
    assert "ran job.py" in log.read_text()


def test_the_jobs_exit_status_and_traceback_are_its_own(worker, tmp_path):
    address, _ = worker
    proc, seen = _run(tmp_path, address, RC="3")
    assert seen["in_worker"] and proc.returncode == 3
    proc, seen = _run(tmp_path, address, FAIL="1")
    assert seen["in_worker"] and proc.returncode == 1
    trace = proc.stderr.split("to stderr\n", 1)[1]
    assert trace.startswith("Traceback") and trace.rstrip().endswith("RuntimeError: boom")
    assert "runpy" not in trace and "warm.py" not in trace  # from the script's frame on


@pytest.mark.parametrize(
    "env, why",
    [
        ({"OPENBLAS_NUM_THREADS": "2"}, "OPENBLAS_NUM_THREADS"),  # a rule with threads: 2
        ({"NUMBA_OPT": "1"}, "NUMBA_OPT"),
        ({"PYTHONHASHSEED": "7"}, "PYTHONHASHSEED"),
    ],
)
def test_a_job_whose_import_time_settings_differ_runs_in_its_own_process(
    worker, tmp_path, env, why
):
    address, log = worker
    proc, seen = _run(tmp_path, address, **env)
    assert proc.returncode == 0 and seen["in_worker"] is False
    assert why in proc.stderr and "running in this process" in proc.stderr
    assert "declined" in log.read_text()


def test_a_wrong_token_is_declined(worker, tmp_path):
    address, _ = worker
    proc, seen = _run(tmp_path, address.split()[0] + " not-the-token")
    assert proc.returncode == 0 and seen["in_worker"] is False
    assert "wrong token" in proc.stderr


def test_without_a_reachable_worker_or_with_never_the_job_runs_here(worker, tmp_path):
    address, log = worker
    proc, seen = _run(tmp_path, "nobody-listens-here tok")
    assert proc.returncode == 0 and seen["in_worker"] is False and proc.stderr == "to stderr\n"
    proc, seen = _run(tmp_path, address, **{warm.ENV_MODE: "never"})
    assert proc.returncode == 0 and seen["in_worker"] is False
    assert "ran job.py" not in log.read_text()


def test_killing_the_job_process_kills_its_job_in_the_worker(worker, tmp_path):
    address, log = worker
    (tmp_path / "job.py").write_text(JOB)
    client = subprocess.Popen(
        [sys.executable, str(tmp_path / "job.py")], cwd=tmp_path, env=_env(address, SLEEP="1")
    )
    pid_file = tmp_path / "job.pid"
    for _ in range(200):
        if pid_file.exists() and pid_file.read_text():
            break
        time.sleep(0.05)
    job = int(pid_file.read_text())
    assert job != client.pid
    client.send_signal(signal.SIGKILL)  # as Snakemake stops a job
    client.wait(10)
    for _ in range(100):
        if "exit 137" in log.read_text():  # killed, then reaped
            break
        time.sleep(0.05)
    assert "killed job.py" in log.read_text() and "exit 137" in log.read_text()
    with pytest.raises(ProcessLookupError):
        os.kill(job, 0)


def test_the_worker_stops_with_the_process_that_started_it(tmp_path):
    starter = tmp_path / "starter.py"
    starter.write_text(
        textwrap.dedent(
            f"""
            import os, sys
            from adaptive_inverse.pipeline import warm
            handle = warm.start({str(tmp_path)!r}, {str(tmp_path / "w.log")!r})
            print(handle.process.pid, flush=True)
            os._exit(0)  # gone without stopping it (a killed Snakemake)
            """
        )
    )
    env = {k: v for k, v in os.environ.items() if k != warm.ENV_MODE}
    env.update(PYTHONPATH=str(ROOT / "src"), ADAPTIVE_INVERSE_COMPILED="never")
    out = subprocess.run(
        [sys.executable, str(starter)], env=env, capture_output=True, text=True, check=True
    )
    pid = int(out.stdout.split()[0])
    for _ in range(200):  # it notices within its select timeout, once its imports are done
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.05)
    else:
        os.kill(pid, signal.SIGKILL)
        pytest.fail("the worker outlived the process that started it")
    assert "is gone: stopping" in (tmp_path / "w.log").read_text()


def test_start_and_stop_set_and_forget_the_address(tmp_path, monkeypatch):
    monkeypatch.delenv(warm.ENV_MODE, raising=False)
    monkeypatch.setenv("ADAPTIVE_INVERSE_COMPILED", "never")
    monkeypatch.setenv("PYTHONPATH", str(ROOT / "src"))
    handle = warm.start(tmp_path, tmp_path / "w.log")
    try:
        assert os.environ[warm.ENV_ADDRESS] == handle.address
    finally:
        warm.stop(handle)
    assert warm.ENV_ADDRESS not in os.environ and handle.process.returncode is not None
    monkeypatch.setenv(warm.ENV_MODE, "never")
    assert warm.start(tmp_path, tmp_path / "w.log") is None


def test_the_mode_is_checked_before_any_work(monkeypatch):
    monkeypatch.setenv(warm.ENV_MODE, "sometimes")
    with pytest.raises(ValueError, match="ADAPTIVE_INVERSE_WARM='sometimes'.*auto, never"):
        warm.mode()
    with pytest.raises(ConfigError, match="ADAPTIVE_INVERSE_WARM"):
        check_environment()
    monkeypatch.setenv(warm.ENV_MODE, " Never ")
    assert warm.mode() == "never"


def test_differences_are_the_import_time_variables_only():
    own = {"OPENBLAS_NUM_THREADS": "1", "HOME": "/a", "NUMBA_CACHE_DIR": "/c"}
    assert warm._differences(dict(own, HOME="/b", TMPDIR="/t"), own) == []
    assert warm._differences({"HOME": "/a"}, own) == ["NUMBA_CACHE_DIR", "OPENBLAS_NUM_THREADS"]


def test_preload_imports_what_the_rule_scripts_import():
    done = warm.preload(ROOT / "workflow" / "scripts")
    assert {"adaptive_inverse.stw.many", "pandas", "snakemake.script"} <= set(done)
    assert all(name in sys.modules for name in done)


def test_a_malformed_request_is_refused_and_the_worker_goes_on(worker, tmp_path):
    import socket

    address, log = worker
    name, _, token = address.partition(" ")
    with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as sock:
        sock.connect("\0" + name)
        warm._send(sock, {"token": token}, fds=(1,))  # one stream, not three
        assert sock.recv(100) == b""  # closed without a job
    for _ in range(100):
        if "a request failed" in log.read_text():
            break
        time.sleep(0.05)
    assert "1 standard streams received, not 3" in log.read_text()
    proc, seen = _run(tmp_path, address)
    assert proc.returncode == 0 and seen["in_worker"] is True
