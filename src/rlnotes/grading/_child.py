"""The sandboxed side of :mod:`rlnotes.grading.sandbox` (run as a script, not imported).

``python -I -B _child.py SUBMISSION CMD_FD REPLY_FD CPU_S MEMORY_B OUTPUT_B``: set
the resource limits, import the submission, then answer one JSON command per line
read from CMD_FD with one JSON reply per line on REPLY_FD, until the pipe closes.
The submission's own output (fds 1 and 2) goes to the file the parent opened.
Replies: ``{"ok": value}``, or ``{"error": message}`` when the submission raised.

Function projects (``function``, ``call``): arguments and results are plain data
only, numbers, lists and arrays, an array sent as ``{"array": nested list}``;
anything else the submission returns is described (``{"bad": ...}``), never sent.
Class projects (``class_api``, ``make``, ``invoke``) keep the instances here and
exchange the same plain data with their methods and attributes.
"""

import importlib.util
import inspect
import json
import os
import resource
import sys
import traceback
from numbers import Integral, Real

EXTRAS = ("n_actions", "epsilon", "seed")
SIGNATURES = {
    "__init__": ("lr", "discount"),
    "learn": ("s", "a", "r", "s1", "t"),
    "predict": ("s",),
}
EXPLORATION_LIKE = ("eps", "exploration", "explore", "greedy")


def set_limits(cpu: int, memory: int, output: int) -> None:
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 2))
    if memory > 0:
        resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
    resource.setrlimit(resource.RLIMIT_FSIZE, (output, output))


def describe(err: BaseException, path: str, memory: int, output: int) -> str:
    """``TypeName: message (line N: code)`` for an exception of the submission."""
    where = ""
    for frame in reversed(traceback.extract_tb(err.__traceback__)):
        if frame.filename == path:
            where = f" (line {frame.lineno}: {(frame.line or '').strip()})"
            break
    message = str(err)
    if isinstance(err, SyntaxError):
        message = err.msg
        if err.lineno is not None:
            where = f" (line {err.lineno})"
    text = f"{type(err).__name__}: {message}"[:300] + where
    if isinstance(err, MemoryError):
        text += f" [the memory limit is {memory >> 20} MB]"
    if isinstance(err, OSError) and err.errno == 27:  # EFBIG: RLIMIT_FSIZE
        text += f" [the output limit is {output >> 10} kB]"
    return text


def state(value):
    return tuple(value) if isinstance(value, list) else value


def action(value):
    if isinstance(value, bool) or not isinstance(value, Integral):
        return {"illegal": repr(value)[:80]}
    return int(value)


def decode(value):
    """An argument of ``call``: ``{"array": ...}`` becomes a float numpy array,
    ``{"dict": ...}`` a dict whose lists are tuples (``options={"start": (r, c)}``)."""
    if isinstance(value, dict) and "dict" in value:
        return {k: tuples(decode(v)) for k, v in value["dict"].items()}
    if isinstance(value, dict):
        import numpy as np

        return np.array(value["array"], dtype=float)
    return value


def tuples(value):
    return tuple(tuples(v) for v in value) if isinstance(value, list) else value


def method_call(obj, name, args, keywords):
    """``obj.name(*args, **keywords)``, or the attribute ``name`` if args is None."""
    value = getattr(obj, name)
    if args is None:
        return value
    kwargs = decode(keywords[0]) if keywords else {}
    return value(*[decode(a) for a in args], **kwargs)


def encode(value, depth: int = 0):
    """A result as plain data: arrays ``{"array": list}``, numbers, lists of them
    (nested up to 4 deep: a pair of 3-d tables)."""
    numpy = sys.modules.get("numpy")
    if numpy is not None and isinstance(value, numpy.ndarray):
        if value.dtype.kind not in "biuf":
            return {"bad": f"an array of dtype {value.dtype}"}
        return {"array": value.tolist()}
    if numpy is not None and isinstance(value, numpy.generic):
        value = value.item()
    if isinstance(value, bool | Integral):
        return int(value)
    if isinstance(value, Real):
        return float(value)
    if isinstance(value, list | tuple) and depth < 4:
        return [encode(v, depth + 1) for v in value]
    if isinstance(value, dict) and depth < 3 and all(isinstance(k, str) for k in value):
        return {"dict": {k: encode(v, depth + 1) for k, v in value.items()}}
    return {"bad": f"{type(value).__name__} {repr(value)[:60]}"}


def kind(value, depth: int = 0) -> str:
    """The type of a result, for the grader's API checks: ``tuple[int, int]``,
    ``numpy.int64``, ``dict``; a gymnasium object (a space) as its repr."""
    cls = type(value)
    if isinstance(value, list | tuple) and depth < 2:
        return f"{cls.__name__}[{', '.join(kind(v, depth + 1) for v in value)}]"
    if cls.__module__.startswith("gymnasium"):
        return repr(value)[:80]
    return f"numpy.{cls.__name__}" if cls.__module__ == "numpy" else cls.__name__


def plain(value):
    """:func:`encode` with what is not plain data left out (None)."""
    if isinstance(value, list):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        if "bad" in value:
            return None
        if "dict" in value:
            return {"dict": {k: plain(v) for k, v in value["dict"].items()}}
    return value


def check_api(cls, injected=()) -> list:
    problems = []
    for method, params in SIGNATURES.items():
        function = inspect.getattr_static(cls, method, None)
        if method == "__init__" and function is object.__init__:
            problems.append("__init__(self, lr, discount) is not defined")
            continue
        if function is None or not callable(getattr(cls, method, None)):
            problems.append(f"{method}(self, {', '.join(params)}) is not defined")
            continue
        if isinstance(function, staticmethod | classmethod):
            problems.append(f"{method} must be a plain method (with self)")
            continue
        try:
            signature = inspect.signature(function)
        except (TypeError, ValueError):
            continue  # a builtin or C function: trust it
        extra = {k: None for k in injected} if method == "__init__" else {}
        try:
            signature.bind(None, *params, **extra)
        except TypeError:
            hint = ""
            names = list(signature.parameters)
            if names[:1] != ["self"] and len(names) == len(params):
                hint = " (missing self?)"
            problems.append(
                f"{method}{signature} cannot be called as "
                f"{method}(self, {', '.join(params)}){hint}"
            )
    return problems


def _signature(function):
    try:
        return inspect.signature(function)
    except (TypeError, ValueError):
        return None  # a builtin or C function: trust it


def _binds(signature, params, keywords) -> bool:
    try:
        signature.bind(*params, **{k: None for k in keywords})
    except TypeError:
        return False
    return True


def call_text(context) -> str:
    """``[agent 3] learn((0, 1), 2, 0, (0, 2), False)`` for ``("learn", call, 3)``."""
    name, value, key = context
    if name == "invoke":
        method, args = value
        if args is None:
            return f"[object {key}] reading .{method}"
        return f"[object {key}] {method}({', '.join(map(repr, args))})"
    if name == "learn":
        s0, a, r, s1, t = value
        text = f"learn({tuple(s0)}, {a}, {r:g}, {tuple(s1)}, {t})"
    elif name == "predict":
        text = f"predict({tuple(value)})"
    else:
        text = "end_episode()"
    return f"[agent {key}] {text}"


class Server:
    def __init__(self, module):
        self.module = module
        self.agents = {}
        self.context = None  # the call of a step that is running, for messages

    def classes(self):
        return sorted(
            k
            for k, v in vars(self.module).items()
            if inspect.isclass(v) and getattr(v, "__module__", "") == "submission"
        )

    def functions(self):
        return sorted(
            k
            for k, v in vars(self.module).items()
            if inspect.isfunction(v) and getattr(v, "__module__", "") == "submission"
        )

    def function(self, name, params, keywords):
        """Whether ``name(*params, **keywords)`` is a call the file's function takes."""
        function = getattr(self.module, name, None)
        if not callable(function) or inspect.isclass(function):
            return {"missing": True, "functions": self.functions()}
        try:
            signature = inspect.signature(function)
        except (TypeError, ValueError):
            return {"problems": []}
        try:
            signature.bind(*params, **{k: None for k in keywords})
        except TypeError:
            call = ", ".join([*params, *(f"{k}=..." for k in keywords)])
            return {
                "problems": [f"{name}{signature} cannot be called as {name}({call})"]
            }
        return {"problems": []}

    def class_api(self, name, params, keywords, methods):
        """Problems of the file's class ``name`` as ``name(*params, **keywords)``
        with the plain ``methods`` (``{method: its parameters after self}``)."""
        cls = getattr(self.module, name, None)
        if not inspect.isclass(cls):
            return {"missing": True, "classes": self.classes()}
        problems = []
        call = ", ".join([*params, *(f"{k}=..." for k in keywords)])
        signature = _signature(cls)
        if signature is not None and not _binds(signature, params, keywords):
            problems.append(f"{name}{signature} cannot be called as {name}({call})")
        for method, args in methods.items():
            function = inspect.getattr_static(cls, method, None)
            wanted = f"{method}(self{''.join(', ' + a for a in args)})"
            if function is None or not callable(getattr(cls, method, None)):
                problems.append(f"{wanted} is not defined")
            elif isinstance(function, staticmethod | classmethod):
                problems.append(f"{method} must be a plain method (with self)")
            else:
                found = _signature(function)
                if found is not None and not _binds(found, ["self", *args], ()):
                    problems.append(f"{method}{found} cannot be called as {wanted}")
        return {"problems": problems}

    def make(self, name, args, kwargs):
        """A new instance of the file's class ``name``; its key."""
        args = [decode(a) for a in args]
        kwargs = {k: decode(v) for k, v in kwargs.items()}
        key = len(self.agents)
        self.agents[key] = getattr(self.module, name)(*args, **kwargs)
        return key

    def invoke(self, calls):
        """``[key, method, args]`` (or ``[key, method, args, kwargs]``) in turn,
        ``args`` None: read the attribute; the results as plain data."""
        out = []
        for key, name, args, *keywords in calls:
            self.context = ("invoke", (name, args), key)
            value = method_call(self.agents[key], name, args, keywords)
            out.append(None if value is None else encode(value))
        return out

    def typed(self, calls):
        """:meth:`invoke`, each result as ``[its kind, its plain data]``."""
        out = []
        for key, name, args, *keywords in calls:
            self.context = ("invoke", (name, args), key)
            value = method_call(self.agents[key], name, args, keywords)
            out.append([kind(value), plain(encode(value))])
        return out

    def modules(self, names):
        """Which of the packages ``names`` the submission has imported."""
        return [n for n in names if n in sys.modules]

    def call(self, name, args, kwargs):
        """``name(*args, **kwargs)`` with arrays decoded; the result as plain data."""
        args = [decode(a) for a in args]
        kwargs = {k: decode(v) for k, v in kwargs.items()}
        return encode(getattr(self.module, name)(*args, **kwargs))

    def api(self, name):
        cls = getattr(self.module, name, None)
        if not inspect.isclass(cls):
            return {"missing": True, "classes": self.classes()}
        try:
            parameters = inspect.signature(cls).parameters
        except (TypeError, ValueError):
            parameters = {}
        any_kw = any(p.kind is p.VAR_KEYWORD for p in parameters.values())
        named = [k for k in EXTRAS if k in parameters]
        injected = list(EXTRAS) if any_kw else named
        return {"problems": check_api(cls, injected), "injected": injected}

    def new(self, name, lr, discount, kwargs):
        agent = getattr(self.module, name)(lr, discount, **kwargs)
        key = len(self.agents)
        self.agents[key] = agent
        names = [n for n in dir(agent) if not n.startswith("__")]
        like = [
            n
            for n in names
            if n != "epsilon" and any(w in n.lower() for w in EXPLORATION_LIKE)
        ]
        return {
            "id": key,
            "epsilon": hasattr(agent, "epsilon"),
            "like": like[:5],
            "Q": hasattr(agent, "Q"),
            "end_episode": callable(getattr(agent, "end_episode", None)),
        }

    def set_epsilon(self, key, value):
        agent = self.agents[key]
        agent.epsilon = value
        return agent.epsilon == value

    def predict(self, key, s):
        return action(self.agents[key].predict(state(s)))

    def learn(self, key, s, a, r, s1, t):
        self.agents[key].learn(state(s), a, r, state(s1), t)

    def step(self, key, learn, s):
        """The buffered ``learn`` calls, in order, then ``predict(s)`` (None: none)."""
        agent = self.agents[key]
        for call in learn:
            if call is None:
                end_episode = getattr(agent, "end_episode", None)
                if callable(end_episode):
                    self.context = ("end_episode", None, key)
                    end_episode()
            else:
                s0, a, r, s1, t = call
                self.context = ("learn", call, key)
                agent.learn(state(s0), a, r, state(s1), t)
        if s is None:
            return None
        self.context = ("predict", s, key)
        return action(agent.predict(state(s)))

    def steps(self, calls):
        """``step`` for several agents at once: one answer per ``[key, learn, s]``."""
        return [self.step(key, learn, s) for key, learn, s in calls]

    def set_epsilons(self, keys, value):
        return [self.set_epsilon(key, value) for key in keys]

    def q(self, key, s, n_actions):
        row = self.agents[key].Q[state(s)]
        values = []
        for a in range(n_actions):
            v = row[a]
            if isinstance(v, bool) or not isinstance(v, Real):
                try:
                    v = float(v)  # numpy scalars and 0-d arrays
                except (TypeError, ValueError):
                    return {"bad": repr(v)[:80]}
            values.append(float(v))
        return values

    def drop(self, key):
        self.agents.pop(key, None)


def main() -> None:
    path, cmd_fd, reply_fd = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    cpu, memory, output = (int(x) for x in sys.argv[4:7])
    commands = os.fdopen(cmd_fd, "r", encoding="utf-8")

    def reply(message):
        data = (json.dumps(message) + "\n").encode()
        while data:
            data = data[os.write(reply_fd, data) :]

    set_limits(cpu, memory, output)
    sys.argv = [path]
    spec = importlib.util.spec_from_file_location("submission", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["submission"] = module
    try:
        spec.loader.exec_module(module)
    except BaseException as err:  # noqa: BLE001 - every failure is the submission's
        reply({"error": describe(err, path, memory, output)})
        return
    server = Server(module)
    reply({"ok": server.classes()})
    for line in commands:
        name, *args = json.loads(line)
        server.context = None
        try:
            result = {"ok": getattr(server, name)(*args)}
        except BaseException as err:  # noqa: BLE001
            where = f"{call_text(server.context)}: " if server.context else ""
            result = {"error": where + describe(err, path, memory, output)}
        try:
            reply(result)
        except (TypeError, ValueError):
            reply({"error": f"the reply to {name} is not plain data"})
        except OSError:
            return


if __name__ == "__main__":
    main()
