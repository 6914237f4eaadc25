"""Low-level helpers the kernel needs and Numba does not provide.

``prefetch_row(a, i)`` asks the CPU to bring row i of a 2D array into the cache
(LLVM's ``llvm.prefetch``, read, high locality): issued a few hundred cycles before the
row is needed, it hides a cache miss. A hint only: it changes no value.

``load_relaxed(a, i)`` reads item i of a 1D int64 array as an atomic load (LLVM's
``monotonic`` ordering), so that a loop that polls a value another thread writes reads
it afresh each time instead of once (a plain load may be hoisted out of the loop).
"""
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


def _item_pointer(context, builder, sig, args, *more):
    """The address of item (args[1], *more) of the array args[0] (no wraparound)."""
    aryty = sig.args[0]
    ary = context.make_array(aryty)(context, builder, args[0])
    idx = context.cast(builder, args[1], sig.args[1], types.intp)
    return cgutils.get_item_pointer2(context, builder, data=ary.data,
                                     shape=cgutils.unpack_tuple(builder, ary.shape),
                                     strides=cgutils.unpack_tuple(builder, ary.strides),
                                     layout=aryty.layout, inds=[idx, *more],
                                     wraparound=False)


@intrinsic
def prefetch_row(typingctx, arr, row):
    if not (isinstance(arr, types.Array) and arr.ndim == 2 and
            isinstance(row, types.Integer)):
        return None

    def codegen(context, builder, sig, args):
        zero = context.get_constant(types.intp, 0)
        ptr = _item_pointer(context, builder, sig, args, zero)
        i8p = ir.IntType(8).as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [i8p, ir.IntType(32), ir.IntType(32),
                                               ir.IntType(32)])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0i8")
        builder.call(fn, [builder.bitcast(ptr, i8p), ir.Constant(ir.IntType(32), 0),
                          ir.Constant(ir.IntType(32), 3), ir.Constant(ir.IntType(32), 1)])
        return context.get_dummy_value()

    return types.void(arr, row), codegen


@intrinsic
def load_relaxed(typingctx, arr, index):
    if not (isinstance(arr, types.Array) and arr.ndim == 1 and arr.dtype == types.int64
            and isinstance(index, types.Integer)):
        return None

    def codegen(context, builder, sig, args):
        return builder.load_atomic(_item_pointer(context, builder, sig, args), "monotonic",
                                   8)

    return types.int64(arr, index), codegen
