"""Tic-tac-toe with trembling hands (docs/semantics.md 5.3), built in Python without PDDL.

A mark aimed at cell c lands there with probability 1 - 0.05k, where k is the
number of empty orthogonal neighbours of c, and on each of those with 0.05.
Run it: ``python -m symsg.examples.tictactoe_builder`` (prints Pmax[F RobotWin]).
"""

from itertools import chain, combinations

from symsg import GameBuilder

LINES = [(0, 1, 2), (3, 4, 5), (6, 7, 8), (0, 3, 6), (1, 4, 7), (2, 5, 8), (0, 4, 8), (2, 4, 6)]


def neighbours(c: int) -> list[int]:
    r, k = divmod(c, 3)
    return [3 * rr + kk for rr, kk in ((r - 1, k), (r + 1, k), (r, k - 1), (r, k + 1))
            if 0 <= rr < 3 and 0 <= kk < 3]


def build(goal: str = "robot"):
    b = GameBuilder("tictactoe")
    cell = [b.variable(f"c{i}", ["empty", "robot", "human"]) for i in range(9)]
    wins = {p: [cell[x].eq(p) & cell[y].eq(p) & cell[z].eq(p) for x, y, z in LINES]
            for p in ("robot", "human")}
    won = {p: wins[p][0] for p in wins}
    for p in wins:
        for w in wins[p][1:]:
            won[p] = won[p] | w
    playing = ~(won["robot"] | won["human"])
    for player in ("robot", "human"):
        for c in range(9):
            nb = neighbours(c)
            for empty in chain.from_iterable(combinations(nb, r) for r in range(len(nb) + 1)):
                guard = playing & cell[c].eq("empty")
                for n in nb:
                    guard = guard & (cell[n].eq("empty") if n in empty else ~cell[n].eq("empty"))
                outcomes = [(1 - 0.05 * len(empty), {cell[c]: player})]
                outcomes += [(0.05, {cell[n]: player}) for n in empty]
                b.action(player, f"mark {c}", guard, outcomes)
    b.label("RobotWin", won["robot"])
    b.label("HumanWin", won["human"])
    return b.build(target=won[goal])


if __name__ == "__main__":
    import symsg.explicit

    print(symsg.explicit.solve(build(), "pmax").value)
