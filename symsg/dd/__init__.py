"""symsg.dd: algebraic decision diagrams (ADDs, MTBDDs) over CUDD, the only code
that touches CUDD.

CUDD comes from dd 0.6.0's compiled extension, loaded with ctypes
(``_cudd.py``); dd's own Python API has BDDs only. Sets and relations are 0/1
ADDs. The API::

    from symsg.dd import Manager
    m = Manager()                          # explicit; several managers may coexist
    x = m.var(0); y = m.var(1)             # 0/1 ADD of a variable, by index
    c = m.const(0.3)
    f = m.ite(x, c, m.const(0.5)) + y      # + - * / with ADDs or floats; f.max(g), f.min(g)
    f.sum_abstract([x, y])                 # also max_abstract, min_abstract, or_abstract, and_abstract
    f.restrict({0: 1})                     # cofactor by an assignment {var index: 0/1}
    f.permute({0: 1, 1: 0})                # rename variables
    f.eval({0: 1, 1: 0})                   # float value at a full assignment
    f.threshold_ge(0.5)                    # 0/1 ADD; also gt, eq, ne (ge, le, lt) of two ADDs
    f.node_count(); f.leaves(); f.count_minterms(nvars); f.equal_sup_norm(g, 1e-9)
    s = x & ~y | y.implies(x)              # boolean operators on 0/1 ADDs
    q == q_old                             # node identity = equality of functions

See :mod:`symsg.dd.add` for every operation on ADDs, :mod:`symsg.dd.manager`
for variables, groups, order, limits and statistics, and
:mod:`symsg.dd.groups` for integer-valued variable groups.
"""

from symsg.dd.add import Add
from symsg.dd.groups import VarGroup
from symsg.dd.manager import EXACT, Manager

__all__ = ["Add", "Manager", "VarGroup", "EXACT"]
