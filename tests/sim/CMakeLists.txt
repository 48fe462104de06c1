# Simulators (host only): the PMSM plant, the digital FOC and the closed-loop drive runner.
if(TARGET drem::sim)
  drem_add_test(drem_sim_tests
    test_pmsm_plant.cpp
    test_foc.cpp
    test_pmsm_drive.cpp
    test_paper_drive.cpp
    LIBS drem::sim)

  # Counts operator new, so it needs a binary of its own.
  drem_add_test(drem_sim_no_allocation_tests test_drive_no_allocation.cpp LIBS drem::sim)
endif()
