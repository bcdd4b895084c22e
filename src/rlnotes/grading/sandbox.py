"""Run a submission in a child process that can only answer questions.

The parent (the grader) keeps the environment and every expectation; the child
imports the student's file and answers one command at a time over a pipe (JSON
lines): build an agent, ``predict(s)``, ``learn(...)``, read ``Q[s]``. The child
never sees the grader's objects, and what it prints goes to a file that the report
does not show, so it cannot fake a result.

Limits of the child (:class:`Limits`): CPU time, address space and output size by
``resource.setrlimit``; a wall-clock limit per call and for the whole run, enforced
by the parent, which kills the child's process group. The child starts in an empty
temporary directory with a clean environment (``python -I``: no ``PYTHON*``
variables, no user site, the current directory not on ``sys.path``). When the
grader runs as root and ``setpriv`` exists, the child runs as ``nobody`` with only
the capability to read files (``CAP_DAC_READ_SEARCH``, so that it can import
numpy and rlnotes from wherever they are installed): it cannot write the project
or anything else outside its directory. Not as root, the child runs as the user
who grades, with the same rights to the files as that user.
"""

from __future__ import annotations

import json
import os
import pwd
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "Limits",
    "Sandbox",
    "SandboxError",
    "Stopped",
    "SubmissionError",
    "privileges",
]

CHILD = Path(__file__).with_name("_child.py")


@dataclass(frozen=True)
class Limits:
    """Resource limits of one sandboxed run.

    ``total`` seconds of wall-clock time (and of CPU time) for the whole run,
    ``call`` seconds for any one answer (importing the file included), ``memory``
    MB of address space, ``output`` kB that the submission may print.
    """

    total: float = 60.0
    call: float = 10.0
    memory: int = 1024
    output: int = 1024

    def __post_init__(self):
        for name in ("total", "call", "memory", "output"):
            value = getattr(self, name)
            if isinstance(value, bool) or not value > 0:
                raise ValueError(f"Limits.{name} must be > 0, got {value!r}")


class SandboxError(Exception):
    """Base class: what went wrong, in a sentence for the report."""


class SubmissionError(SandboxError):
    """The submission raised an exception (the child is still running)."""


class Stopped(SandboxError):
    """The child is gone: it ended, was killed by a limit, or stopped answering."""


def privileges() -> tuple[list[str], str]:
    """The command prefix that drops root to nobody, and what the child may do."""
    if os.geteuid() != 0:
        return [], "runs as the grading user"
    setpriv = shutil.which("setpriv")
    try:
        nobody = pwd.getpwnam("nobody")
    except KeyError:
        nobody = None
    if setpriv is None or nobody is None:
        return [], "runs as root (no setpriv or no user nobody)"
    prefix = [
        setpriv,
        f"--reuid={nobody.pw_uid}",
        f"--regid={nobody.pw_gid}",
        "--clear-groups",
        "--inh-caps=+dac_read_search",
        "--ambient-caps=+dac_read_search",
        "--no-new-privs",
        "--",
    ]
    return prefix, "runs as nobody: reads files, writes only its own directory"


class Sandbox:
    r"""A submission's child process; use as a context manager.

    ``Sandbox(path, limits).open()`` imports the file in the child and returns the
    names of the classes it defines; :meth:`call` sends one command and returns
    the answer, raising :class:`SubmissionError` (the submission raised) or
    :class:`Stopped` (the child is gone, with why).

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "a.py"
    >>> _ = path.write_text("class A:\n    pass\n")
    >>> with Sandbox(path, Limits(total=10)) as box:
    ...     print(box.open())
    ...     print(box.call("api", "A", what="A")["problems"][0])
    ...     try:
    ...         box.call("new", "A", 0.5, 0.9, {}, what="A(0.5, 0.9)")
    ...     except SubmissionError as err:
    ...         print(err)
    ['A']
    __init__(self, lr, discount) is not defined
    A(0.5, 0.9): TypeError: A() takes no arguments
    """

    def __init__(self, path, limits: Limits = Limits()):
        self.path = Path(path)
        self.limits = limits
        self.process = None
        self.stopped: str | None = None
        self.calls = 0
        #: (seconds, what) of the slowest answer so far (wall clock)
        self.slowest: tuple[float, str] = (0.0, "")
        self._buffer = b""
        self.privileges = privileges()[1]

    # -- start and stop ----------------------------------------------------------
    def open(self) -> list[str]:
        limits = self.limits
        self._root = Path(tempfile.mkdtemp(prefix="rlnotes-grade-"))
        work, code = self._root / "work", self._root / "code"
        work.mkdir()
        code.mkdir()
        os.chmod(self._root, 0o755)
        os.chmod(code, 0o755)
        source = code / "submission.py"
        shutil.copyfile(self.path, source)
        os.chmod(source, 0o644)
        prefix, self.privileges = privileges()
        if prefix:
            nobody = pwd.getpwnam("nobody")
            os.chown(work, nobody.pw_uid, nobody.pw_gid)
        self.output = open(self._root / "output.txt", "w+b")  # noqa: SIM115
        cmd_read, self._cmd = os.pipe()
        self._reply, reply_write = os.pipe()
        env = {
            "PATH": os.defpath,
            "HOME": str(work),
            "TMPDIR": str(work),
            "LANG": "C.UTF-8",
            "OPENBLAS_NUM_THREADS": "1",
            "OMP_NUM_THREADS": "1",
            "MKL_NUM_THREADS": "1",
            "MPLBACKEND": "Agg",
        }
        cpu = int(limits.total) + 1
        command = [
            *prefix,
            sys.executable,
            "-I",
            "-B",
            str(CHILD),
            str(source),
            str(cmd_read),
            str(reply_write),
            str(cpu),
            str(limits.memory << 20),
            str(limits.output << 10),
        ]
        self._deadline = time.monotonic() + limits.total
        try:
            self.process = subprocess.Popen(
                command,
                stdin=subprocess.DEVNULL,
                stdout=self.output,
                stderr=subprocess.STDOUT,
                cwd=work,
                env=env,
                pass_fds=(cmd_read, reply_write),
                start_new_session=True,
            )
        finally:
            os.close(cmd_read)
            os.close(reply_write)
        return self._read("importing the file")

    def close(self) -> None:
        if self.process is not None:
            for fd in (self._cmd, self._reply):
                try:
                    os.close(fd)
                except OSError:
                    pass
            self._kill()
            self.process = None
        if getattr(self, "output", None) is not None:
            self.output.close()
            self.output = None
        if getattr(self, "_root", None) is not None:
            shutil.rmtree(self._root, ignore_errors=True)
            self._root = None

    def __enter__(self) -> Sandbox:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _kill(self) -> None:
        try:
            os.killpg(self.process.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
        try:
            self.process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass

    def printed(self) -> int:
        """How many bytes the submission has printed so far."""
        return 0 if self.output is None else os.fstat(self.output.fileno()).st_size

    # -- talking -----------------------------------------------------------------
    def call(self, name: str, *args, what: str):
        """Send ``[name, *args]``; the answer, or raise with ``what`` in the message."""
        if self.stopped is not None:
            raise Stopped(self.stopped)
        data = (json.dumps([name, *args]) + "\n").encode()
        try:
            while data:
                data = data[os.write(self._cmd, data) :]
        except OSError:
            self._gone(what)
        self.calls += 1
        return self._read(what)

    def _read(self, what: str):
        start = time.monotonic()
        while b"\n" not in self._buffer:
            now = time.monotonic()
            left = min(self.limits.call, self._deadline - now)
            ready = left > 0 and select.select([self._reply], [], [], left)[0]
            if not ready:
                total = self._deadline - now <= self.limits.call
                limit = self.limits.total if total else self.limits.call
                scope = "the whole run" if total else "one call"
                self._kill()
                self._stop(
                    f"{what}: no answer within {limit:g} s (the limit for {scope}); "
                    "the process was stopped (a loop that never ends, or a call that "
                    "blocks?)"
                )
            chunk = os.read(self._reply, 1 << 16)
            if not chunk:
                self._gone(what)
            self._buffer += chunk
            if len(self._buffer) > 1 << 20:
                self._kill()
                self._stop(
                    f"{what}: an answer longer than 1 MB; the process was stopped"
                )
        line, self._buffer = self._buffer.split(b"\n", 1)
        self.slowest = max(self.slowest, (time.monotonic() - start, what))
        try:
            message = json.loads(line)
            if not isinstance(message, dict) or len(message) != 1:
                raise ValueError(message)
        except ValueError:
            self._kill()
            self._stop(f"{what}: the process wrote something that is not an answer")
        if "error" in message:
            raise SubmissionError(f"{what}: {message['error']}")
        return message.get("ok")

    def _gone(self, what: str):
        try:
            code = self.process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            self._kill()
            code = self.process.returncode
        if code is not None and code < 0:
            name = signal.Signals(-code).name
            why = {
                "SIGXCPU": f"it used up its CPU time ({int(self.limits.total) + 1} s)",
                "SIGKILL": "it was killed (out of memory, or its CPU time was over)",
                "SIGXFSZ": f"it printed more than {self.limits.output} kB",
                "SIGSEGV": "it crashed (segmentation fault)",
            }.get(name, f"it was killed by {name}")
        else:
            why = f"it ended itself (exit code {code}: sys.exit or os._exit?)"
        self._stop(f"{what}: the submission's process ended: {why}")

    def _stop(self, message: str):
        self.stopped = message
        raise Stopped(message)
