# CI's from-source fallback step (.ci/run) only: shaderc-sys builds shaderc, glslang and
# SPIRV-Tools as CMAKE_BUILD_TYPE=Release, whose -O3 is most of that step's time on 2 cores.
# The step checks that the fallback builds and that its compiler's SPIR-V draws the same
# pictures, not the compiler's speed, so its C++ is built at -O1. A toolchain file is read
# before the compiler's defaults are set, and those do not overwrite a cache entry.
set(CMAKE_C_FLAGS_RELEASE "-O1 -DNDEBUG" CACHE STRING "C flags (vkhair CI fallback)" FORCE)
set(CMAKE_CXX_FLAGS_RELEASE "-O1 -DNDEBUG" CACHE STRING "C++ flags (vkhair CI fallback)" FORCE)
