"""`make portable`: the environment that makes this machine compute like an older CPU.

The notebooks' stored outputs and the unit tests' reference values were recorded on
one CPU; a student's laptop or a CI runner has another. What differs between them,
in the last bits of a float:

* numpy picks a SIMD kernel per function at run time (``X86_V3``, AVX2 and FMA3;
  ``X86_V4`` and ``AVX512_*``; ``ASIMD`` ...), and the kernels round differently;
* glibc picks FMA/AVX2 variants of ``exp``, ``log``, ``pow``, ``sin`` ... the same way.

``--env`` prints shell ``export`` lines that switch both off:
``NPY_DISABLE_CPU_FEATURES`` names every target numpy dispatches to on this
machine, so it runs its baseline kernels, and on x86-64 Linux ``GLIBC_TUNABLES``
hides AVX2 and FMA from glibc's libm. ``--check``, run in that environment, fails
unless numpy really runs only baseline kernels. ``make portable`` then runs the
unit tests and nbval in it: every printed number must be the same there
(``OPENBLAS_CORETYPE`` is left as it is: some machines set it on purpose).
"""

from __future__ import annotations

import argparse
import os
import platform
import shlex
import sys

BASELINE = "baseline"


def dispatched_targets() -> list[str]:
    """The SIMD targets numpy's dispatched functions run on now, baseline excluded."""
    from numpy.lib.introspect import opt_func_info

    targets = set()
    for signatures in opt_func_info().values():
        for info in signatures.values():
            current = info["current"]
            if not current.startswith(BASELINE):
                targets.add(current)
    return sorted(targets)


def environment() -> dict[str, str]:
    """``NPY_DISABLE_CPU_FEATURES`` (and ``GLIBC_TUNABLES`` on x86-64 glibc) to set."""
    env = {}
    targets = dispatched_targets()
    if targets:
        env["NPY_DISABLE_CPU_FEATURES"] = " ".join(targets)
    if (
        sys.platform == "linux"
        and platform.machine() in ("x86_64", "AMD64")
        and platform.libc_ver()[0] == "glibc"
    ):
        tunables = [os.environ.get("GLIBC_TUNABLES", ""), "glibc.cpu.hwcaps=-AVX2,-FMA"]
        env["GLIBC_TUNABLES"] = ":".join(t for t in tunables if t)
    return env


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--env", action="store_true", help="print export lines")
    group.add_argument("--check", action="store_true", help="fail unless reduced")
    args = parser.parse_args(argv)
    if args.env:
        for name, value in environment().items():
            print(f"export {name}={shlex.quote(value)}")
        return 0
    left = dispatched_targets()
    names = ("NPY_DISABLE_CPU_FEATURES", "GLIBC_TUNABLES")
    shown = ", ".join(f"{n}={os.environ.get(n, '')!r}" for n in names)
    if left:
        print(f"portable: numpy still dispatches to {' '.join(left)} ({shown})")
        return 1
    print(f"portable: numpy runs its baseline kernels only ({shown})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
