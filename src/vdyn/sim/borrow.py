"""Non-owning array views for the compiled hot loops (no reference counting per use).

numba counts references to arrays with atomic increments and decrements. Inside the RK4 loop
every inlined helper that takes an array argument adds such a pair, and LLVM cannot remove all
of them from a function as large as the right-hand side: measured with ``perf``, the two atomic
instructions took about 15 % of a 10 s run (the linear-tyre case). :func:`borrow` returns the
same array with its memory-info pointer and parent set to null, which numba's reference
counting skips (``NRT_incref(NULL)`` returns at once). The owner must outlive the view: numba
frees an array right after its variable's last use, so a function that borrows must call
:func:`keep_alive` on the owners after its last use of the views, and must never return a
borrowed array.

Uncompiled (``NUMBA_DISABLE_JIT=1`` or a ``py_func``) :func:`borrow` is the identity.
"""

from __future__ import annotations

from typing import Any

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic, overload


def borrow(arr: Any) -> Any:
    """The array itself in Python; a view without reference counting in compiled code."""
    return arr


def keep_alive(*owners: Any) -> None:
    """A use of ``owners`` that keeps them (and so their borrowed views) alive up to here."""


@intrinsic
def _borrow(typingctx, arr):
    if not isinstance(arr, types.Array):
        return None

    def codegen(context, builder, signature, args):
        view = context.make_array(arr)(context, builder, value=args[0])
        null = cgutils.get_null_value(view.meminfo.type)
        view.meminfo = null
        view.parent = cgutils.get_null_value(view.parent.type)
        return view._getvalue()

    return arr(arr), codegen


@overload(borrow, jit_options={"cache": True})
def _borrow_overload(arr):
    if isinstance(arr, types.Array):
        return lambda arr: _borrow(arr)
    return None


@overload(keep_alive, jit_options={"cache": True})
def _keep_alive_overload(*owners):
    def impl(*owners):
        pass

    return impl
