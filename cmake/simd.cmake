# SIMD instruction set, chosen once for every target through pollen_simd_flags.
#   portable (default): x86-64-v3 (AVX2 + FMA), present on x86-64 CPUs since about 2015; the
#                       reproducibility guarantee (bitwise equal results for any thread count)
#                       holds within one choice of this flag, not across choices.
#   baseline          : the compiler's default target (SSE2 on x86-64), runs anywhere
#   native            : -march=native, for benchmarks and production runs on one machine
set(POLLEN_SIMD "portable" CACHE STRING "SIMD target: portable | baseline | native")
set_property(CACHE POLLEN_SIMD PROPERTY STRINGS portable baseline native)

add_library(pollen_simd_flags INTERFACE)
if(POLLEN_SIMD STREQUAL "native")
  target_compile_options(pollen_simd_flags INTERFACE -march=native)
elseif(POLLEN_SIMD STREQUAL "portable")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    target_compile_options(pollen_simd_flags INTERFACE -march=x86-64-v3)
  endif()
elseif(NOT POLLEN_SIMD STREQUAL "baseline")
  message(FATAL_ERROR "POLLEN_SIMD must be portable, baseline or native, not '${POLLEN_SIMD}'")
endif()
# Contractions into FMA are allowed only where the code asks for them (xsimd::fma), so that the
# scalar tail and the vector body of a kernel round the same way.
target_compile_options(pollen_simd_flags INTERFACE -ffp-contract=off)
