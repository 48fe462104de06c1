# The mechanical model ([Pyrkin2023]'s stage 2 on its own, include/drem/models/mechanical/): the
# regression and estimates from exact data in closed form, angles, bad samples, configuration,
# and no allocation. Its end-to-end runs on measured data are tests/real (the HSM150 rig); its
# compile-and-run check without exceptions or RTTI is pmsm's, which builds both models.
drem_add_test(drem_mechanical_tests test_mechanical.cpp test_friction.cpp test_direction.cpp
  test_no_allocation.cpp test_cli.cpp test_error_bars.cpp UNITY RUNS_DREM
  LIBS drem_sim)
