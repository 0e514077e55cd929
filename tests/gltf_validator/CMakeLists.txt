# package.gltf_validator.*: the .glb files that `gait` writes pass the Khronos
# glTF validator with zero errors (warnings are printed). The validator (npm
# package gltf-validator, pinned in package-lock.json) is installed into
# <build>/node at test time when missing; see run_validator.cmake.
find_program(GAIT_NODE_EXECUTABLE NAMES node nodejs DOC "Node.js, for the glTF validator tests")
find_program(GAIT_NPM_EXECUTABLE NAMES npm DOC "npm, to install the glTF validator for its tests")

set(_gait_validator_cases builtin cesiumman follow follow_asset)
foreach(case IN LISTS _gait_validator_cases)
  add_test(NAME package.gltf_validator.${case}
    COMMAND ${CMAKE_COMMAND}
      -DCASE=${case}
      -DGAIT=$<TARGET_FILE:gait_cli>
      -DNODE=${GAIT_NODE_EXECUTABLE}
      -DNPM=${GAIT_NPM_EXECUTABLE}
      -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
      -DNODE_DIR=${PROJECT_BINARY_DIR}/node
      -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/out
      -DDATA_DIR=${PROJECT_SOURCE_DIR}/../shared/data
      -P ${CMAKE_CURRENT_SOURCE_DIR}/run_validator.cmake)
  # The first case to run also installs the validator (a few seconds).
  set_tests_properties(package.gltf_validator.${case} PROPERTIES
    LABELS package
    TIMEOUT 300
    SKIP_REGULAR_EXPRESSION "GAIT_TEST_SKIPPED")
endforeach()
