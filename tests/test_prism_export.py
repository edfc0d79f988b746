"""PRISM-games explicit export: a tiny product checked byte for byte against files written
by hand from the format (tests/data/prism_tiny), and consistency on random games."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given

from symsg import explicit
from symsg.io.prism import PROPERTIES, export_prism, identifier

from games import HUMAN, ROBOT, explicit_game, ir_games

DATA = Path(__file__).parent / "data" / "prism_tiny"


def test_tiny_model_byte_for_byte(tmp_path):
    # robot in s0: "go" (cost 2) reaches s1 w.p. 0.9, else stays; s1 (human) is a deadlock
    # and the target. Product: (s0, q0) and (s1, q1) with q1 accepting.
    game = explicit_game([ROBOT, HUMAN], [[("go", [(0.9, 1), (0.1, 0)], 2.0)], []], targets=[1])
    paths = export_prism(game, tmp_path)
    for ext in ("sta", "tra", "lab", "trew"):
        assert paths[ext].read_bytes() == (DATA / f"model.{ext}").read_bytes(), ext
    assert paths["props"].read_text() == PROPERTIES


def test_identifiers_are_prism_identifiers():
    assert identifier("(at red l2)") == "at_red_l2"
    assert identifier("move robot1 l-3") == "move_robot1_l_3"
    assert identifier("2nd") == "_2nd"


@given(ir_games(max_vars=2))
def test_export_counts_and_distributions(tmp_path_factory, game):
    out = tmp_path_factory.mktemp("prism")
    product = explicit.build(game)
    paths = export_prism(game, out, product=product)
    lines = paths["tra"].read_text().splitlines()
    head = lines[0].split()
    assert head == [f"{product.num_states}:2", str(product.num_choices),
                    str(product.num_transitions)]
    sums: dict[tuple[int, int], float] = {}
    for line in lines[1:]:
        f = line.split()
        s, owner = map(int, f[0].split(":"))
        sums[(s, int(f[1]))] = sums.get((s, int(f[1])), 0.0) + float(f[3])
        assert owner in (0, 1)
    assert len(sums) == product.num_choices
    assert all(abs(v - 1.0) < 1e-9 for v in sums.values())
    lab = paths["lab"].read_text().splitlines()
    init_states = [int(l.split(":")[0]) for l in lab[1:] if "0" in l.split(":")[1].split()]
    assert init_states == [0]
