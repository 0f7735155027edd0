"""What compiled (numba) kernels need beyond numba itself: a call of a C function at an address,
the fused multiply-add of the BLAS kernels numpy's products run on, and a kernel compiled ahead
of its first call.

Both are LLVM instructions emitted inline, so that the kernels that use them are cached on disk
(a ctypes function inside a kernel would make its code depend on this process's addresses).
"""
import numba
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic


def precompile(dispatcher, *arguments):
    """Compiles ``dispatcher`` (a numba kernel) for the types of ``arguments``, or loads that
    specialization from the disk cache, without calling it: a kernel first called inside the
    loop then costs the loop nothing (a first compile takes seconds)."""
    dispatcher.compile(tuple(numba.typeof(argument) for argument in arguments))


def foreign_call(restype):
    """A compiled call of a C function at an address (uint64) with a tuple of arguments, each of
    the numba type the C parameter is (uint64 for pointers, int32 or int64, float64), returning
    ``restype`` (``types.void`` for none)."""
    @intrinsic
    def call(typingctx, address, arguments):
        def codegen(context, builder, signature, values):
            types_in = signature.args[1].types
            returns = ir.VoidType() if restype is types.void else context.get_value_type(restype)
            function = ir.FunctionType(returns, [context.get_value_type(t) for t in types_in])
            pointer = builder.inttoptr(values[0], function.as_pointer())
            result = builder.call(pointer, [builder.extract_value(values[1], i) for i in range(len(types_in))])
            return context.get_dummy_value() if restype is types.void else result
        return restype(address, arguments), codegen
    return call


@intrinsic
def fused_multiply_add(typingctx, a, b, c):
    """a * b + c rounded once (float64): what the BLAS kernels' accumulation does on a CPU with
    FMA, through LLVM's llvm.fma (in software where the CPU has none)."""
    def codegen(context, builder, signature, values):
        double = ir.DoubleType()
        function = builder.module.declare_intrinsic('llvm.fma', [double], ir.FunctionType(double, [double] * 3))
        return builder.call(function, values)
    return types.float64(types.float64, types.float64, types.float64), codegen
