# One folder per model (tests/models/NAME/CMakeLists.txt), mirroring include/drem/models/; the
# model's name is the label of its tests.
file(GLOB drem_model_test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir IN LISTS drem_model_test_dirs)
  get_filename_component(name ${dir} NAME)
  if(DREM_MODEL_TEST_DIRS AND NOT name IN_LIST DREM_MODEL_TEST_DIRS)
    continue()  # a developer's build of some models only: -DDREM_MODEL_TEST_DIRS=chirp
  endif()
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    set(drem_test_area ${name})
    add_subdirectory(${dir})
  endif()
endforeach()
