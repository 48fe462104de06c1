# The PMSM model (Pyrkin, Vedyakov, Golubev 2023; two stages). The experiments drive the motor
# with the simulator (drem::sim). Its stage 2 as a model of its own: tests/models/mechanical.
if(TARGET drem::sim)
  set(drem_pmsm_sources test_config.cpp test_paper.cpp test_motors.cpp test_salient.cpp
      test_no_allocation.cpp test_split.cpp)
  if(TARGET drem)
    drem_add_test(drem_pmsm_tests ${drem_pmsm_sources} test_cli.cpp LIBS drem::sim UNITY RUNS_DREM)
  else()
    drem_add_test(drem_pmsm_tests ${drem_pmsm_sources} LIBS drem::sim UNITY)
  endif()

  # Prints the figures quoted in docs/pmsm.md (not a test; built only when named, as the page
  # says: scripts/test does not compile it).
  add_executable(drem_pmsm_figures EXCLUDE_FROM_ALL figures.cpp)
  target_link_libraries(drem_pmsm_figures PRIVATE drem::sim drem_warnings)
endif()

# pmsm.compiles_and_runs_without_exceptions_or_rtti is the host build of the embedded program
# (tests/embedded: the surface and salient models and the interrupt split, in float, the
# embedded target's type, built with -fno-exceptions -fno-rtti).
