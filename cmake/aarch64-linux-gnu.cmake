# Cross-compiling propice's core and unit tests for 64-bit Arm Linux on an x86-64 Debian host
# (scripts/check-arm.sh), with Debian's cross compiler (g++-aarch64-linux-gnu) and the arm64
# multiarch libraries (libhwy-dev:arm64, libgtest-dev:arm64, ...). The binaries run under
# qemu-aarch64 with the sysroot /usr/aarch64-linux-gnu.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# Libraries and CMake packages come from the sysroot and the arm64 multiarch paths under
# /usr; programs (git, pkg-config) from the host. Header-only packages of architecture "all"
# (Eigen, nlohmann-json, CLI11) are found under /usr/share and /usr/include as on the host.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# pkg-config (toml++) reads the arm64 .pc files, not the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)

# Test discovery (gtest_discover_tests) and other try-runs go through the emulator.
# The guest's C and C++ runtime from the sysroot, as scripts/check-arm.sh gives it.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu -E
                                  LD_LIBRARY_PATH=/usr/aarch64-linux-gnu/lib)
