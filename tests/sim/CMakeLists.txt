# Simulators (host only): the PMSM plant, the digital FOC, the closed-loop drive runner, and the
# drive's real-time path without allocation.
if(TARGET drem::sim)
  drem_add_test(drem_sim_tests
    test_pmsm_plant.cpp
    test_foc.cpp
    test_pmsm_drive.cpp
    test_paper_drive.cpp
    test_drive_no_allocation.cpp
    LIBS drem::sim UNITY)
endif()
