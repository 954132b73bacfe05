// The x86-64-v4 copy of the Kriging kernels (kernels.hpp); its flags are set in engine/CMakeLists.txt.
#define EGOMPC_KERNEL_NS v4
#define EGOMPC_KERNEL_NAME "x86-64-v4"
#include "engine/gp/kernels_impl.inc"
