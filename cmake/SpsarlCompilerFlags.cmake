# Compiler flags shared by every spsarl target, as an interface library so the choice is
# made in exactly one place.
#
# Floating point: -ffp-contract=off everywhere. Gymnasium's dynamics are reproduced bit for bit
# (tests/data, `spsarl gym-check`) and that needs every product and sum rounded separately, as
# NumPy does. It also keeps θ bit-identical between ranks built for different CPUs. We never use
# -ffast-math or -march=native: the only wider ISA is the ESN's AVX2 kernel clones
# (src/policy/esn.cpp), which give the same bits as the baseline ISA by construction.
add_library(spsarl_flags INTERFACE)
target_compile_options(spsarl_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -ffp-contract=off
  $<$<CONFIG:Release>:-O3>
  $<$<CONFIG:RelWithDebInfo>:-O3>)
# Eigen's assertions are worth their cost in debug builds only.
target_compile_definitions(spsarl_flags INTERFACE $<$<CONFIG:Release>:EIGEN_NO_DEBUG>)

if(SPSARL_SANITIZE)
  target_compile_options(spsarl_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(spsarl_flags INTERFACE -fsanitize=address,undefined)
endif()
# The fuzz build (tests/fuzz) instruments every library for libFuzzer's coverage and checks it
# with ASan + UBSan; only the fuzz targets themselves link libFuzzer's main (-fsanitize=fuzzer).
if(SPSARL_FUZZ)
  target_compile_options(spsarl_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                                                -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(spsarl_flags INTERFACE -fsanitize=address,undefined)
endif()
