"""Files shipped with symsg (grammars, examples) and the parsers built from the grammars.

The grammars live in the source tree's ``grammar/`` and the examples in
``examples/``; installation maps them to the packages ``symsg.grammar`` and
``symsg.examples``. A checkout imported directly (``python -m symsg`` or
``import symsg`` from the repository root, where ``./symsg`` shadows any
installed copy) has no such packages, so each folder is looked up as a
package first and then beside the ``symsg`` package.

A LALR parser takes a noticeable fraction of a second to build from its
grammar, so it is built once per process and its tables are cached in the
user's cache folder (``$SYMSG_CACHE_DIR``, else ``$XDG_CACHE_HOME/symsg``, else
``~/.cache/symsg``). The cache file's name carries a digest of the grammar
text, the parser options and the lark and Python versions, so an edited
grammar or an upgraded lark never meets a stale table. The file is written
to a temporary name and renamed into place; an unwritable cache folder or an
unreadable file only costs the build time. The tables are pickled (lark's
``Lark.save``), so the folder must be the user's own, as the default is.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import sys
import tempfile
from pathlib import Path


def _folder(package: str, checkout_name: str) -> Path:
    try:
        spec = importlib.util.find_spec(package)
    except ImportError:          # the parent package cannot be found either
        spec = None
    if spec is not None and spec.submodule_search_locations:
        return Path(next(iter(spec.submodule_search_locations)))
    here = Path(__file__).resolve().parent          # .../symsg
    return here.parent / checkout_name


def grammar_dir() -> Path:
    """The folder holding ``pddl.lark`` and ``ltlf.lark``."""
    return _folder("symsg.grammar", "grammar")


def examples_dir() -> Path:
    """The folder of the shipped examples (``arch/``, ``pickplace/``, ...)."""
    return _folder("symsg.examples", "examples")


def cache_dir() -> Path:
    """Where symsg keeps derived files (parser tables); see the module docstring."""
    env = os.environ.get("SYMSG_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "symsg"


@functools.lru_cache(maxsize=None)
def lark_parser(grammar: str, start: tuple[str, ...]):
    """The LALR parser of ``grammar`` (a file name in :func:`grammar_dir`), with positions."""
    from lark import Lark, __version__ as lark_version

    path = grammar_dir() / grammar
    text = path.read_text(encoding="utf-8")
    options = dict(parser="lalr", start=list(start), propagate_positions=True,
                   maybe_placeholders=False)
    key = hashlib.sha256(repr((text, sorted(options.items()), lark_version,
                               sys.version_info[:2])).encode()).hexdigest()[:20]
    target = cache_dir() / f"{path.stem}-{key}.lark"
    try:
        with open(target, "rb") as fh:
            return Lark.load(fh)
    except Exception:   # no cache yet, or an unreadable one: build (and cache) the tables
        pass
    parser = Lark(text, **options)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=target.name, suffix=".tmp", dir=target.parent)
        with os.fdopen(fd, "wb") as fh:
            parser.save(fh)
        os.replace(tmp, target)   # a concurrent run reads either no file or a whole one
    except OSError:
        pass
    return parser
