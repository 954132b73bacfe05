// The baseline copy of the Kriging kernels (kernels.hpp); its flags are set in engine/CMakeLists.txt.
#define EGOMPC_KERNEL_NS baseline
#define EGOMPC_KERNEL_NAME "baseline"
#include "engine/gp/kernels_impl.inc"
