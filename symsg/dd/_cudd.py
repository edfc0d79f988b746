"""ctypes bindings to the CUDD C library inside dd 0.6.0's compiled extension.

dd's released Python API wraps CUDD's BDDs only, but its extension module
(``dd.cudd``'s shared object) contains all of CUDD 3 and exports the whole C API,
the ADD (MTBDD) functions included. This module loads that object with ctypes,
declares ``restype``/``argtypes`` for every function symsg uses, and checks at
import that each symbol is present; otherwise it raises ImportError naming the
dd version we need. Nothing outside ``symsg.dd`` may import this module.

Handles are plain ints (``c_void_p``): a ``DdManager *`` or a ``DdNode *``;
ADDs have no complemented edges, so a node pointer is the node itself.
"""

from __future__ import annotations

import ctypes
from ctypes import POINTER, c_double, c_int, c_long, c_size_t, c_uint, c_void_p

REQUIRED_DD = "dd==0.6.0"

from symsg.deps import import_dd

try:  # pragma: no cover - exercised only on broken installs
    _dd_cudd = import_dd("dd.cudd")
except ImportError as exc:  # pragma: no cover
    raise ImportError(
        f"symsg.dd needs {REQUIRED_DD} with its compiled CUDD extension (dd.cudd), because "
        f"symsg loads CUDD's ADD functions from that shared object: {exc}") from exc

# PyDLL keeps the GIL during calls: CUDD is not thread-safe, and with the GIL
# released another thread could drop an Add (Cudd_RecursiveDeref) in the middle
# of an operation on the same manager. It also makes each call slightly cheaper.
lib = ctypes.PyDLL(_dd_cudd.__file__)

P = c_void_p          # DdManager *, DdNode *, MtrNode *, function pointers
PP = POINTER(c_void_p)  # DdNode **
IP = POINTER(c_int)     # int *

#: name -> (restype, argtypes) of every C function symsg.dd calls
SIGNATURES: dict[str, tuple[object, list[object]]] = {
    "Cudd_Init": (P, [c_uint, c_uint, c_uint, c_uint, c_size_t]),
    "Cudd_Quit": (None, [P]),
    "Cudd_Ref": (None, [P]),
    "Cudd_RecursiveDeref": (None, [P, P]),
    "Cudd_addIthVar": (P, [P, c_int]),
    "Cudd_addConst": (P, [P, c_double]),
    "Cudd_ReadOne": (P, [P]),
    "Cudd_ReadZero": (P, [P]),
    "Cudd_addApply": (P, [P, P, P, P]),
    "Cudd_addMonadicApply": (P, [P, P, P]),
    "Cudd_addCmpl": (P, [P, P]),
    "Cudd_addNegate": (P, [P, P]),
    "Cudd_addIte": (P, [P, P, P, P]),
    "Cudd_addExistAbstract": (P, [P, P, P]),
    "Cudd_addUnivAbstract": (P, [P, P, P]),
    "Cudd_addOrAbstract": (P, [P, P, P]),
    "Cudd_addPermute": (P, [P, P, IP]),
    "Cudd_addSwapVariables": (P, [P, P, PP, PP, c_int]),
    "Cudd_addCompose": (P, [P, P, P, c_int]),
    "Cudd_addVectorCompose": (P, [P, P, PP]),
    "Cudd_Cofactor": (P, [P, P, P]),
    "Cudd_addComputeCube": (P, [P, PP, IP, c_int]),
    "Cudd_DagSize": (c_int, [P]),
    "Cudd_SharingSize": (c_int, [PP, c_int]),
    "Cudd_CountMinterm": (c_double, [P, P, c_int]),
    "Cudd_CountLeaves": (c_int, [P]),
    "Cudd_EqualSupNorm": (c_int, [P, P, P, c_double, c_int]),
    "Cudd_Eval": (P, [P, P, IP]),
    "Cudd_ReduceHeap": (c_int, [P, c_int, c_int]),
    "Cudd_ShuffleHeap": (c_int, [P, IP]),
    "Cudd_AutodynEnable": (None, [P, c_int]),
    "Cudd_AutodynDisable": (None, [P]),
    "Cudd_MakeTreeNode": (P, [P, c_uint, c_uint, c_uint]),
    "Cudd_ReadMemoryInUse": (c_size_t, [P]),
    "Cudd_ReadPeakNodeCount": (c_long, [P]),
    "Cudd_ReadPeakLiveNodeCount": (c_int, [P]),
    "Cudd_ReadNodeCount": (c_long, [P]),
    "Cudd_ReadKeys": (c_uint, [P]),
    "Cudd_ReadDead": (c_uint, [P]),
    "Cudd_CheckZeroRef": (c_int, [P]),
    "Cudd_DebugCheck": (c_int, [P]),
    "Cudd_SetMaxMemory": (c_size_t, [P, c_size_t]),
    "Cudd_ReadMaxMemory": (c_size_t, [P]),
    "Cudd_ReadErrorCode": (c_int, [P]),
    "Cudd_ClearErrorCode": (None, [P]),
    "Cudd_SetEpsilon": (None, [P, c_double]),
    "Cudd_ReadEpsilon": (c_double, [P]),
    "Cudd_ReadSize": (c_int, [P]),
    "Cudd_ReadPerm": (c_int, [P, c_int]),
    "Cudd_ReadInvPerm": (c_int, [P, c_int]),
    "Cudd_SupportIndices": (c_int, [P, P, POINTER(IP)]),
    "Cudd_NodeReadIndex": (c_uint, [P]),
    "Cudd_T": (P, [P]),
    "Cudd_E": (P, [P]),
    "Cudd_V": (c_double, [P]),
    "Cudd_IsConstant": (c_int, [P]),
    "Cudd_ReadReorderings": (c_uint, [P]),
    "Cudd_ReadReorderingTime": (c_long, [P]),
    "Cudd_ReadGarbageCollections": (c_int, [P]),
    "Cudd_ReadGarbageCollectionTime": (c_long, [P]),
    "Cudd_ReadCacheSlots": (c_uint, [P]),
    "Cudd_ReadCacheHits": (c_double, [P]),
    "Cudd_ReadCacheLookUps": (c_double, [P]),
    "Cudd_InstallOutOfMemoryHandler": (P, [P]),
    "cuddGarbageCollect": (c_int, [P, c_int]),
    "cuddCacheFlush": (None, [P]),
}

#: binary ADD operators passed to Cudd_addApply (as C function pointers)
OPERATORS = ("Cudd_addPlus", "Cudd_addTimes", "Cudd_addMinus", "Cudd_addDivide",
             "Cudd_addMaximum", "Cudd_addMinimum", "Cudd_addOr", "Cudd_addNand",
             "Cudd_addNor", "Cudd_addXor", "Cudd_addXnor", "Cudd_addOneZeroMaximum",
             "Cudd_addThreshold", "Cudd_addSetNZ", "Cudd_addAgreement", "Cudd_addDiff")

#: other symbols whose address we need (out-of-memory handler)
OTHER_SYMBOLS = ("Cudd_OutOfMemSilent",)


def _load() -> dict[str, int]:
    missing = [name for name in (*SIGNATURES, *OPERATORS, *OTHER_SYMBOLS)
               if not hasattr(lib, name)]
    if missing:
        raise ImportError(
            f"symsg.dd needs {REQUIRED_DD}: its bundled CUDD must export the ADD API, but "
            f"{_dd_cudd.__file__} lacks {', '.join(missing)} (another dd version or platform?)")
    for name, (restype, argtypes) in SIGNATURES.items():
        fn = getattr(lib, name)
        fn.restype = restype
        fn.argtypes = argtypes
    return {name: ctypes.cast(getattr(lib, name), c_void_p).value
            for name in (*OPERATORS, *OTHER_SYMBOLS)}


ADDRESSES = _load()

# CUDD's error codes (cudd.h, Cudd_ErrorType)
CUDD_NO_ERROR = 0
CUDD_MEMORY_OUT = 1
CUDD_TOO_MANY_NODES = 2
CUDD_MAX_MEM_EXCEEDED = 3
CUDD_TIMEOUT_EXPIRED = 4
CUDD_TERMINATION = 5
CUDD_INVALID_ARG = 6
CUDD_INTERNAL_ERROR = 7

# Cudd_ReorderingType
REORDERING = {
    "same": 0, "none": 1, "random": 2, "random_pivot": 3, "sift": 4, "sift_converge": 5,
    "symm_sift": 6, "symm_sift_converge": 7, "window2": 8, "window3": 9, "window4": 10,
    "group_sift": 14, "group_sift_converge": 15, "annealing": 16, "genetic": 17,
    "linear": 18, "linear_converge": 19, "lazy_sift": 20, "exact": 21,
}

# Mtr group types (mtr.h)
MTR_DEFAULT = 0
MTR_FIXED = 4

CUDD_UNIQUE_SLOTS = 256
CUDD_CACHE_SLOTS = 262144
