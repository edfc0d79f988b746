"""LTLf: parsing (``grammar/ltlf.lark``), spec files with named propositions,
simplification and printing, and our own LTLf -> minimal DFA construction."""

from symsg.logic.dfa import DFA, ltlf_to_dfa
from symsg.logic.dfa_export import dfa_to_dot, dfa_to_json
from symsg.logic.ltlf_parser import parse_ltlf
from symsg.logic.printer import to_text
from symsg.logic.simplify import nnf, simplify
from symsg.logic.spec import Spec, parse_spec, read_spec

__all__ = ["DFA", "Spec", "dfa_to_dot", "dfa_to_json", "ltlf_to_dfa",
           "nnf", "parse_ltlf", "parse_spec", "read_spec", "simplify", "to_text"]
