# The mechanical model ([Pyrkin2023]'s stage 2 on its own, include/drem/models/mechanical/): the
# regression and estimates from exact data in closed form, angles, bad samples, configuration,
# and no allocation. Its end-to-end runs on measured data are tests/real (the HSM150 rig).
drem_add_test(drem_mechanical_tests test_mechanical.cpp test_friction.cpp test_direction.cpp
  test_no_allocation.cpp test_cli.cpp test_error_bars.cpp UNITY RUNS_DREM
  LIBS drem_sim)

# Each friction model compiles and runs without exceptions or RTTI (double; float: pmsm's check).
drem_add_no_exceptions_rtti_check(mechanical no_exceptions_rtti.cpp)

# The figures of docs/mechanical.md that the tests do not print (not a test): build
# drem_mechanical_figures and run it (built only when named: scripts/test does not compile it).
add_executable(drem_mechanical_figures EXCLUDE_FROM_ALL figures.cpp)
target_link_libraries(drem_mechanical_figures PRIVATE drem::drem drem::sim drem_warnings)
