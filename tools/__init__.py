"""The build and maintenance tools of the book (not part of the ``rlnotes`` package).

Each module is run from the repository root as ``python -m tools.NAME`` (what the
Makefile does), imported by the tests as ``from tools import NAME`` (pytest puts
the root on ``sys.path``: ``pythonpath`` in pyproject.toml), and the Sphinx
extension is found as ``tools.sphinx_offline`` (``local_extensions`` in
_config.yml). Nothing here edits ``sys.path``.
"""
