# package.install: `cmake --install` this build tree into a scratch prefix,
# then build and run a consumer project (consumer/) against it.
set(_gait_expect_c OFF)
if(TARGET gait_c_shared OR TARGET gait_c_static)
  # The consumer needs both; GaitInstall.cmake installs whichever exist, and
  # the test says which file is missing.
  set(_gait_expect_c ON)
endif()
set(_gait_linker_flags "")
if(GAIT_SANITIZE)
  set(_gait_linker_flags "-fsanitize=address,undefined")
endif()
add_test(NAME package.install
  COMMAND ${CMAKE_COMMAND}
    -DGAIT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DGENERATOR=${CMAKE_GENERATOR}
    -DC_COMPILER=${CMAKE_C_COMPILER}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -DEXPECT_C=${_gait_expect_c}
    -DLINKER_FLAGS=${_gait_linker_flags}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
# Builds a small project against the static libraries: about 30 s on 2 cores.
set_tests_properties(package.install PROPERTIES LABELS package TIMEOUT 600)
