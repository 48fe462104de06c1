# Cross build of the drem core for a Cortex-M4F (Arm MPS2 AN386 under qemu-system-arm).
# Configure with -DCMAKE_TOOLCHAIN_FILE=../cmake/arm-none-eabi.cmake; tests/embedded drives it.
cmake_minimum_required(VERSION 3.25)
project(drem_embedded LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(DREM_SAMPLES_INC "" CACHE FILEPATH "Recorded samples (a C++ include written by the host)")
find_path(EIGEN3_INCLUDE_DIR Eigen/Core PATHS /usr/include/eigen3 NO_CMAKE_FIND_ROOT_PATH REQUIRED)

# DREM_PROFILE_PART (0..4, empty: the comparison program): the profile program of one part
# (profile.cpp) over DREM_PROFILE_SAMPLES samples, counted from DREM_PROFILE_FROM, for
# tests/embedded/profile.sh.
set(DREM_PROFILE_PART "" CACHE STRING "Build profile.cpp for this part instead of main.cpp")
set(DREM_PROFILE_SAMPLES 300 CACHE STRING "Samples the profile program runs")
set(DREM_PROFILE_FROM 100 CACHE STRING "The sample from which the profile counts")
if(DREM_PROFILE_PART STREQUAL "")
  add_executable(drem_m4 startup.cpp main.cpp)
else()
  add_executable(drem_m4 startup.cpp profile.cpp)
  target_compile_definitions(drem_m4 PRIVATE DREM_PROFILE_PART=${DREM_PROFILE_PART}
    DREM_PROFILE_SAMPLES=${DREM_PROFILE_SAMPLES} DREM_PROFILE_FROM=${DREM_PROFILE_FROM})
  target_compile_options(drem_m4 PRIVATE -g)  # for the trace's source lines; the code is the same
endif()
target_include_directories(drem_m4 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../include ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(drem_m4 SYSTEM PRIVATE ${EIGEN3_INCLUDE_DIR})
target_compile_definitions(drem_m4 PRIVATE NDEBUG EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE
  DREM_SAMPLES_INC="${DREM_SAMPLES_INC}")
target_compile_options(drem_m4 PRIVATE -O2 -fno-exceptions -fno-rtti -ffunction-sections
  -fdata-sections -fno-threadsafe-statics -ffp-contract=off -Wall -Wextra -Wpedantic -fstack-usage)
# No heap: any reference to malloc and friends becomes an undefined __wrap_ symbol, so the link
# fails if the program (or anything it pulls from newlib) would allocate.
target_link_options(drem_m4 PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld -nostartfiles
  --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections -Wl,--print-memory-usage
  -Wl,--wrap=malloc -Wl,--wrap=_malloc_r -Wl,--wrap=calloc -Wl,--wrap=_calloc_r
  -Wl,--wrap=realloc -Wl,--wrap=_realloc_r -Wl,--wrap=free -Wl,--wrap=_free_r)
target_link_libraries(drem_m4 PRIVATE m)
