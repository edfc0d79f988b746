"""Strategy files: the robot's memoryless strategy on the product, as JSON, DOT or a DD.

The formats are documented for users in docs/strategy-format.md; in short:

- ``symsg-strategy/2`` (JSON): a header (``task``, ``fingerprint``, ``objective``,
  ``value``, ``variables``) and ``entries``, one per product state where the robot
  moves, has more than one enabled action and the task is not yet accepted:
  ``{"state": [value names in the order of "variables"], "q": automaton state,
  "action": name, "lower": .., "upper": ..}``. A robot state without an entry has
  exactly one enabled action, which is what the strategy plays there. The header's
  ``state_values`` says whether the entries' values are certified ``bounds``
  (``lower``/``upper``) or plain iteration's ``estimates`` (``value``).
- ``symsg-strategy-dd/2``: the same header, and the choice ADD as node arrays
  (``var``, ``low``, ``high``, ``value``, ``root``; ``var = -1`` at a leaf), the
  binary encoding (the DD variable of each bit of each IR variable and of the
  automaton state, most significant first) and ``actions`` (leaf ``k`` means
  ``actions[k-1]``, leaf 0 no choice). ``overrides`` lists states (value
  indices, then ``q``) with the index of their action, which take precedence
  over the diagram: the hybrid engine's explicitly solved states, or every
  robot state of an explicit strategy (whose diagram is then a constant). A
  symbolic strategy's file has the size of its diagram, not of the state space.
  The values are diagrams too (``values``: ``lower``, ``upper``, ``known``), and
  ``override_values`` one ``[lower, upper]`` per override.
- DOT: a picture of a small strategy, not read back.

``task`` names what the strategy was computed for (problem, domain, spec, turn
model, objective) and ``fingerprint`` is a digest of the ground game (variables,
initial state, actions with their guards and outcomes, automaton): a strategy
is only ever read back for the game with the same fingerprint, so that
``simulate`` never plays a strategy of another problem, task or turn model.

Files are written to a temporary file beside the target and renamed over it
when complete: an interrupted write never leaves a truncated strategy.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from pathlib import Path

from symsg.errors import InputError
from symsg.model.ir import DEADLOCK, ROBOT, Game, evaluate

FORMAT = "symsg-strategy/2"
DD_FORMAT = "symsg-strategy-dd/2"
FORMATS = ("json", "dot", "dd")


def fingerprint(game: Game) -> str:
    """A digest of the ground game: equal for the same problem, task and turn model."""
    parts = (game.variables, game.initial, game.turn_var, game.actions, game.automaton.num_states,
             game.automaton.initial, sorted(game.automaton.accepting), game.automaton.transitions)
    return hashlib.sha256(repr(parts).encode("utf-8")).hexdigest()[:32]


def _header(game: Game, fmt: str, *, objective: str, value, task: dict | None) -> dict:
    return {"format": fmt, "game": game.name, "task": dict(task or {}, objective=objective),
            "fingerprint": fingerprint(game), "objective": objective, "value": value,
            "variables": [v.name for v in game.variables]}


# ---------------------------------------------------------------- writing

def check_target(path: str | os.PathLike, flag: str = "--strategy") -> None:
    """Raise InputError now (before a long solve) if ``path`` cannot be written later."""
    p = Path(path)
    if str(path) == "" or p.is_dir():
        raise InputError(f"{flag} {path}: is a folder; give a file name")
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InputError(f"{flag} {path}: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK | os.X_OK) or (p.exists() and not os.access(p, os.W_OK)):
        raise InputError(f"{flag} {path}: not writable")


def _mode_for(path: Path) -> int:
    """The permissions a plain ``open(path, "w")`` would give (mkstemp's are private)."""
    try:
        return path.stat().st_mode & 0o777
    except OSError:
        mask = os.umask(0)
        os.umask(mask)
        return 0o666 & ~mask


def write_atomic(path: str | os.PathLike, chunks) -> None:
    """Write the text ``chunks`` to ``path`` through a temporary file renamed over it."""
    p = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=str(p.parent or "."))
    try:
        os.chmod(tmp, _mode_for(p))
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            for chunk in chunks:
                fh.write(chunk)
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def write_strategy(game: Game, strategy, path: str | os.PathLike, fmt: str = "json", *,
                   objective: str, value, task: dict | None = None, state_values=None) -> None:
    """Write ``strategy`` to ``path`` in ``fmt`` (json, dot or dd), atomically; the JSON
    listing records each entry's value from ``state_values`` (``StateValues``)."""
    if strategy is None:
        raise InputError("there is no strategy to write")
    if fmt == "json":
        chunks = json_chunks(game, strategy, objective=objective, value=value, task=task,
                             state_values=state_values)
    elif fmt == "dd":
        chunks = [json.dumps(strategy_to_dd(game, strategy, objective=objective, value=value,
                                            task=task, state_values=state_values))]
    elif fmt == "dot":
        chunks = [strategy_to_dot(game, strategy)]
    else:
        raise InputError(f"unknown strategy format '{fmt}': expected one of {', '.join(FORMATS)}")
    try:
        write_atomic(path, chunks)
    except OSError as e:
        raise InputError(f"cannot write the strategy to {path}: {e.strerror or e}") from None


def _choice_counter(game: Game):
    """``f(cols) -> int array``: how many robot actions are enabled in each of a batch of
    states (``cols[v]`` holds variable ``v``'s values), evaluated with numpy."""
    from symsg.explicit.statespace import compile_expr

    guards = [compile_expr(a.guard) for a in game.actions if a.player == ROBOT]

    def count(cols):
        import numpy as np

        n = np.zeros(cols.shape[1], dtype=np.int32)
        for g in guards:
            n += g(cols)
        return n
    return count


def json_entries(game: Game, strategy, block: int = 1 << 15, state_values=None):
    """``(value names, q, action, lower, upper)`` of every state where the robot has a real
    choice; ``lower``/``upper`` from ``state_values`` (``StateValues``), NaN without."""
    import numpy as np

    count = _choice_counter(game)
    values = [v.values for v in game.variables]
    batch: list = []

    def flush():
        cols = np.array([s for s, _, _ in batch], dtype=np.int64).T
        keep = count(cols) > 1
        sel = np.flatnonzero(keep)
        lo = up = np.full(len(sel), np.nan)
        if state_values is not None and len(sel):
            qs = np.array([batch[i][1] for i in sel.tolist()], dtype=np.int64)
            lo, up = state_values.bounds(cols[:, sel], qs)
        for i, a, b in zip(sel.tolist(), lo.tolist(), up.tolist()):
            state, q, action = batch[i]
            yield [vals[x] for vals, x in zip(values, state)], int(q), action, a, b
        batch.clear()

    for item in strategy.items():
        batch.append(item)
        if len(batch) >= block:
            yield from flush()
    if batch:
        yield from flush()


def _number(x: float):
    """A JSON number, or ``"inf"`` (JSON has no infinity)."""
    return x if x == x and abs(x) != float("inf") else str(x)


def _values_label(state_values) -> str:
    """The files' ``state_values``: what their per-state values are."""
    if state_values is None:
        return "none"
    return "bounds" if state_values.certified else "estimates"


def _entry(names, q: int, action: str, lo: float, up: float, certified: bool) -> dict:
    e = {"state": names, "q": q, "action": action}
    if lo == lo and up == up:                     # NaN: the engine did not compute it
        if certified:
            e["lower"], e["upper"] = _number(lo), _number(up)
        else:
            e["value"] = _number(lo)
    return e


def json_chunks(game: Game, strategy, *, objective: str, value, task: dict | None = None,
                state_values=None):
    """The JSON file as text pieces, one line per entry (big strategies never sit in memory)."""
    header = _header(game, FORMAT, objective=objective, value=value, task=task)
    certified = bool(state_values is not None and state_values.certified)
    header["state_values"] = _values_label(state_values)
    head = json.dumps(header)
    yield head[:-1] + ',\n "entries": ['
    sep = "\n  "
    for names, q, action, lo, up in json_entries(game, strategy, state_values=state_values):
        yield sep + json.dumps(_entry(names, q, action, lo, up, certified))
        sep = ",\n  "
    yield "\n ]}\n"


def strategy_to_json(game: Game, strategy, *, objective: str, value, task: dict | None = None,
                     state_values=None) -> dict:
    """The JSON file's content as a dict (see the module docstring)."""
    return json.loads("".join(json_chunks(game, strategy, objective=objective, value=value,
                                          task=task, state_values=state_values)))


def strategy_to_dot(game: Game, strategy) -> str:
    """A DOT graph: one node per product state where the robot moves, labelled with its choice."""
    lines = ["digraph strategy {", "  node [shape=box, fontname=monospace];"]
    for i, (state, q, action) in enumerate(strategy.items()):
        desc = ", ".join(f"{k}={v}" for k, v in game.describe_state(state).items())
        label = f"{desc}\\nq={q}\\n=> {action}".replace('"', "'")
        lines.append(f'  s{i} [label="{label}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def _diagram(strategy):
    """The strategy's choice ADD (symbolic, or the symbolic part of a hybrid one), or None."""
    base = getattr(strategy, "symbolic", strategy)
    return base if hasattr(base, "add") and hasattr(base, "ctx") else None


def _nodes_json(f) -> dict:
    from symsg.dd.arrays import export

    nodes = export(f)
    return {"var": nodes.var.tolist(), "low": nodes.low.tolist(), "high": nodes.high.tolist(),
            "value": [_number(x) for x in nodes.value.tolist()], "root": int(nodes.root)}


def strategy_to_dd(game: Game, strategy, *, objective: str, value, task: dict | None = None,
                   state_values=None) -> dict:
    """The DD file of a strategy (see the module docstring).

    A symbolic strategy is its diagram; a hybrid one adds its explicitly solved states as
    overrides; an explicit one (a model small enough for arrays) is a constant diagram and
    every robot state as an override. ``state_values`` adds the values: as diagrams where
    the engine has them, and one ``[lower, upper]`` per override.
    """
    names = [a.name for a in game.actions] + [DEADLOCK]
    out = _header(game, DD_FORMAT, objective=objective, value=value, task=task)
    out["actions"] = names
    symbolic = _diagram(strategy)
    if symbolic is None:
        out["encoding"] = {"state_bits": [[] for _ in game.variables], "automaton_bits": []}
        out["nodes"] = {"var": [-1], "low": [0], "high": [0], "value": [0.0], "root": 0}
        local = strategy.items()
    else:
        enc = symbolic.ctx.enc
        out["encoding"] = {"state_bits": [list(enc.bits[i].cur) for i in range(len(game.variables))],
                           "automaton_bits": list(enc.qbits)}
        out["nodes"] = _nodes_json(symbolic.add)
        local = _hybrid_local(strategy) if symbolic is not strategy else ()
    index = {n: k for k, n in enumerate(names)}
    rows = [[*map(int, s), int(q), index[a]] for s, q, a in local]
    if rows:
        out["overrides"] = rows
    if state_values is not None:
        out.update(_dd_values(game, state_values, rows))
    return out


def _dd_values(game: Game, state_values, rows: list) -> dict:
    """The DD file's ``values`` (diagrams) and ``override_values`` (one pair per override)."""
    import numpy as np

    out: dict = {"state_values": _values_label(state_values)}
    adds = state_values.diagrams()
    if adds is not None:
        out["values"] = dict(zip(("lower", "upper", "known"), map(_nodes_json, adds)))
    if rows:
        nv = len(game.variables)
        arr = np.array(rows, dtype=np.int64)
        lo, up = state_values.bounds(arr[:, :nv].T, arr[:, nv])
        out["override_values"] = [[_number(a), _number(b)] for a, b in zip(lo.tolist(), up.tolist())]
    return out



def _hybrid_local(strategy):
    """(state, q, action) of the hybrid strategy's explicitly solved robot states."""
    import numpy as np

    local = strategy.local
    for i in np.flatnonzero(local.owner[:local.num_maybe] == strategy.player):
        state, q = strategy.space.state(int(i))
        yield state, q, local.action_name(int(strategy.choice[i]))


# ---------------------------------------------------------------- reading

class DDStrategy:
    """A strategy read from a DD file: evaluated by walking the node arrays."""

    def __init__(self, data: dict):
        self.state_bits = data["encoding"]["state_bits"]
        self.q_bits = data["encoding"]["automaton_bits"]
        self.actions = data["actions"]
        n = data["nodes"]
        self.var, self.low, self.high, self.value = n["var"], n["low"], n["high"], n["value"]
        self.root = n["root"]
        rows = data.get("overrides", [])
        self.overrides = {(tuple(r[:-2]), int(r[-2])): int(r[-1]) for r in rows}
        self.override_values = {(tuple(r[:-2]), int(r[-2])): tuple(map(float, b))
                                for r, b in zip(rows, data.get("override_values", []))}
        self.values = {k: (d["var"], d["low"], d["high"], list(map(float, d["value"])), d["root"])
                       for k, d in data.get("values", {}).items()}

    def _assignment(self, state, q) -> dict[int, int]:
        a: dict[int, int] = {}
        for bits, val in list(zip(self.state_bits, state)) + [(self.q_bits, q)]:
            for k, idx in enumerate(bits):
                a[idx] = (int(val) >> (len(bits) - 1 - k)) & 1
        return a

    @staticmethod
    def _walk(nodes, a: dict[int, int]) -> float:
        var, low, high, value, k = nodes
        while var[k] >= 0:
            k = high[k] if a.get(var[k], 0) else low[k]
        return value[k]

    def action(self, state, q):
        k = self.overrides.get((tuple(state), int(q)))
        if k is not None:
            return self.actions[k]
        idx = int(round(self._walk((self.var, self.low, self.high, self.value, self.root),
                                   self._assignment(state, q))))
        return self.actions[idx - 1] if 1 <= idx <= len(self.actions) else None

    def bounds(self, state, q) -> tuple[float, float] | None:
        """The file's ``(lower, upper)`` for a state, None where it records none."""
        b = self.override_values.get((tuple(state), int(q)))
        if b is not None or "known" not in self.values:
            return b
        a = self._assignment(state, q)
        if not self._walk(self.values["known"], a):
            return None
        return self._walk(self.values["lower"], a), self._walk(self.values["upper"], a)

    def items(self):
        raise InputError("a DD strategy file cannot be listed state by state; query it with action()")


class TableStrategy:
    """A strategy read from a JSON file: ``(state, q) -> action name``; where the robot has
    a single enabled action the file has no entry and that action is played."""

    def __init__(self, game: Game, table: dict[tuple[tuple[int, ...], int], str],
                 values: dict | None = None):
        self.table = table
        self.values = values or {}
        self._robot = [a for a in game.actions if a.player == ROBOT]

    def bounds(self, state, q) -> tuple[float, float] | None:
        """The file's ``(lower, upper)`` for a listed state (an estimate twice when the file's
        ``state_values`` are estimates), None for a state without an entry or value."""
        return self.values.get((tuple(state), int(q)))

    def action(self, state, q):
        name = self.table.get((tuple(state), int(q)))
        if name is not None:
            return name
        enabled = [a for a in self._robot if evaluate(a.guard, state)]
        return enabled[0].name if len(enabled) == 1 else None

    def items(self):
        for (s, q), a in self.table.items():
            yield s, q, a


def _read_json(path: str) -> dict:
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except IsADirectoryError:
        raise InputError(f"the strategy file {path} is a folder") from None
    except OSError as e:
        raise InputError(f"cannot read the strategy file {path}: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise InputError(f"{path} is not a symsg strategy file (not text: byte 0x{raw[e.start]:02x} "
                         f"at offset {e.start})").with_help(
            "write one with symsg solve ... --strategy FILE") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}:{e.colno}: not a symsg strategy file: {e.msg}") from None


def _check_task(game: Game, data: dict, path: str, task: dict | None) -> None:
    if data.get("fingerprint") == fingerprint(game):
        return
    theirs = data.get("task") or {}
    diffs = [f"{k} '{theirs.get(k)}' (here: '{v}')" for k, v in (task or {}).items()
             if k in theirs and theirs.get(k) != v]
    what = "; ".join(diffs) if diffs else "the ground game differs (domain, initial state, turn " \
                                         "model or task)"
    raise InputError(f"{path} holds a strategy for another task: {what}").with_help(
        "solve this problem again with --strategy FILE")


def load_strategy(game: Game, path: str, task: dict | None = None):
    """A strategy file read back for ``game`` (json or dd); InputError if it is for another game.

    ``task`` (the fields of the file's ``task`` to compare, e.g. problem and spec) only
    makes the message say what differs; the check itself is the fingerprint.
    """
    data = _read_json(path)
    fmt = data.get("format") if isinstance(data, dict) else None
    if fmt not in (FORMAT, DD_FORMAT):
        old = isinstance(fmt, str) and fmt.startswith("symsg-strategy")
        raise InputError(f"{path} is not a symsg strategy file of this version (expected "
                         f"\"format\": \"{FORMAT}\" or \"{DD_FORMAT}\", found {json.dumps(fmt)})"
                         ).with_help("solve the problem again with --strategy FILE" if old else
                                     "write one with symsg solve ... --strategy FILE")
    _check_task(game, data, path, task)
    try:
        if fmt == DD_FORMAT:
            return DDStrategy(data)
        index = [{val: i for i, val in enumerate(v.values)} for v in game.variables]
        table, values = {}, {}
        for e in data["entries"]:
            st = tuple(ix[name] for ix, name in zip(index, e["state"], strict=True))
            table[(st, int(e["q"]))] = str(e["action"])
            if "lower" in e:
                values[(st, int(e["q"]))] = (float(e["lower"]), float(e["upper"]))
            elif "value" in e:
                values[(st, int(e["q"]))] = (float(e["value"]),) * 2
    except (KeyError, TypeError, ValueError, IndexError):
        raise InputError(f"{path}: a damaged strategy file") from None
    return TableStrategy(game, table, values)
