# The core on a Cortex-M4F: cross build with gcc-arm-none-eabi, run under qemu-system-arm, and
# compare with the host float build.
#
# The host build of the program (the surface and salient PMSM models, the interrupt split, the
# mechanical, chirp and timevarying models, in float, built with -fno-exceptions -fno-rtti as the
# target is) is built in any case: it is also the PMSM model's check without exceptions or RTTI,
# whose exit code is 0 when its estimates are finite and the split agrees with update() bit for
# bit.
add_executable(drem_embedded_record record_samples.cpp)
target_link_libraries(drem_embedded_record PRIVATE drem::sim drem_warnings)

set(samples_inc ${CMAKE_CURRENT_BINARY_DIR}/host_samples.inc)
add_custom_command(OUTPUT ${samples_inc} COMMAND drem_embedded_record ${samples_inc}
  DEPENDS drem_embedded_record)
add_executable(drem_embedded_host host_program.cpp ${samples_inc})
target_link_libraries(drem_embedded_host PRIVATE drem::drem drem_warnings)
target_include_directories(drem_embedded_host PRIVATE ${PROJECT_SOURCE_DIR}/embedded)
target_compile_definitions(drem_embedded_host PRIVATE DREM_SAMPLES_INC="${samples_inc}")
target_compile_options(drem_embedded_host PRIVATE -fno-exceptions -fno-rtti -ffp-contract=off)
# The pmsm area's check, registered beside the program it runs.
drem_add_program_test(pmsm.compiles_and_runs_without_exceptions_or_rtti drem_embedded_host
  AREA pmsm)

# The target's run, registered only when both tools are installed (scripts/install-deps installs
# them).
find_program(DREM_ARM_GXX arm-none-eabi-g++)
find_program(DREM_QEMU_ARM qemu-system-arm)
if(NOT DREM_ARM_GXX OR NOT DREM_QEMU_ARM)
  message(STATUS "drem: no arm-none-eabi-g++ or qemu-system-arm; the embedded test is not registered")
  return()
endif()

# The cross build (every model, one unit) and the qemu run take about 80 s: started first.
drem_add_program_test(embedded.cortex_m4_float_estimates_match_the_host_float_build
  bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_SOURCE_DIR}
  ${CMAKE_CURRENT_BINARY_DIR}/m4 $<TARGET_FILE:drem_embedded_record>
  $<TARGET_FILE:drem_embedded_host>
  TIMEOUT 900 COST 80)
