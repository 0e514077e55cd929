# One ctest package.gltf_validator.<CASE> (cmake -P): make a .glb with the
# `gait` program, then check it with the Khronos glTF validator
# (validate.js). The validator is installed on first use, pinned by
# package-lock.json, into NODE_DIR inside the build tree, so a fresh CI build
# directory gets it too.
#
# -D inputs: CASE (builtin | cesiumman | follow | follow_asset), GAIT (the program), NODE,
# NPM (may be empty if not found at configure time), SOURCE_DIR (this folder),
# NODE_DIR, OUT_DIR, DATA_DIR (default test data folder; $GAIT_TEST_DATA wins).
# A skipped case prints GAIT_TEST_SKIPPED (the test's SKIP_REGULAR_EXPRESSION).
cmake_minimum_required(VERSION 3.25)

set(under_ci FALSE)
if("$ENV{CI}" STREQUAL "true")
  set(under_ci TRUE)
endif()

# Skips (exit 0 with the skip marker), or fails under CI=true.
macro(skip_or_fail reason)
  if(under_ci)
    message(FATAL_ERROR "${reason}; it is required under CI=true")
  endif()
  message(STATUS "GAIT_TEST_SKIPPED: ${reason}")
  return()
endmacro()

function(run step)
  string(JOIN " " shown ${ARGN})
  message(STATUS "[${step}] ${shown}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "[${step}] failed with exit code ${rc}")
  endif()
endfunction()

if(NOT EXISTS "${GAIT}")
  message(FATAL_ERROR "the gait program ${GAIT} does not exist: build the target gait_cli first")
endif()
if(NOT NODE OR NOT EXISTS "${NODE}" OR NOT NPM OR NOT EXISTS "${NPM}")
  skip_or_fail("Node.js and npm were not found at configure time (scripts/install-deps.sh installs them)")
endif()

# ---- the validator, installed once per build tree ------------------------------
# Several cases may start at once (ctest -j): one installs, the others wait.
# (GUARD PROCESS: GUARD FILE crashes CMake 3.25 in script mode.)
file(MAKE_DIRECTORY "${NODE_DIR}")
file(LOCK "${NODE_DIR}/install.lock" GUARD PROCESS TIMEOUT 600 RESULT_VARIABLE lock_rc)
if(NOT lock_rc EQUAL 0)
  message(FATAL_ERROR "cannot lock ${NODE_DIR}/install.lock: ${lock_rc}")
endif()
file(READ "${SOURCE_DIR}/package-lock.json" lock_json)
string(JSON pinned GET "${lock_json}" packages "node_modules/gltf-validator" version)
set(installed_json "${NODE_DIR}/node_modules/gltf-validator/package.json")
set(installed "")
if(EXISTS "${installed_json}")
  file(READ "${installed_json}" pkg_json)
  string(JSON installed ERROR_VARIABLE json_err GET "${pkg_json}" version)
endif()
if(NOT installed STREQUAL pinned)
  message(STATUS "installing gltf-validator ${pinned} into ${NODE_DIR} (found '${installed}')")
  file(COPY "${SOURCE_DIR}/package.json" "${SOURCE_DIR}/package-lock.json" DESTINATION "${NODE_DIR}")
  # npm ci installs exactly the lock file (integrity-checked) and nothing else.
  run(npm "${NPM}" ci --prefix "${NODE_DIR}" --no-audit --no-fund --loglevel=error)
endif()
file(LOCK "${NODE_DIR}/install.lock" RELEASE)

# ---- the case --------------------------------------------------------------------
file(MAKE_DIRECTORY "${OUT_DIR}")
set(expect --expect-animations 1 --expect-skins --expect-mesh)
if(CASE STREQUAL "builtin")
  set(glb "${OUT_DIR}/builtin.glb")
  file(REMOVE "${glb}")
  run(export "${GAIT}" export --builtin -o "${glb}")
elseif(CASE STREQUAL "cesiumman")
  if(NOT "$ENV{GAIT_TEST_DATA}" STREQUAL "")
    set(DATA_DIR "$ENV{GAIT_TEST_DATA}")
  endif()
  set(source "${DATA_DIR}/gltf/CesiumMan.glb")
  if(NOT EXISTS "${source}")
    skip_or_fail("test data not found: ${source} (put the data at ../shared/data beside the project root or set GAIT_TEST_DATA)")
  endif()
  set(glb "${OUT_DIR}/cesiumman.glb")
  file(REMOVE "${glb}")
  run(export "${GAIT}" export "${source}" -o "${glb}")
elseif(CASE STREQUAL "follow")
  set(glb "${OUT_DIR}/follow.glb")
  file(REMOVE "${glb}")
  # Bakes the built-in walker first (5-10 s on 2 cores).
  run(follow "${GAIT}" follow --builtin --path "${SOURCE_DIR}/path.json" --export "${glb}")
elseif(CASE STREQUAL "follow_asset")
  # A .gait keeps no mesh: --mesh takes it from the file the asset was baked
  # from (here the walker's own export). A small grid keeps the bake short.
  set(glb "${OUT_DIR}/follow_asset.glb")
  file(REMOVE "${glb}")
  run(export "${GAIT}" export --builtin -o "${OUT_DIR}/walker_source.glb")
  run(bake "${GAIT}" bake "${OUT_DIR}/walker_source.glb" -o "${OUT_DIR}/walker.gait"
      --grid 9 9 5 3 --refine 0)
  run(follow "${GAIT}" follow "${OUT_DIR}/walker.gait" --path "${SOURCE_DIR}/path.json"
      --export "${glb}" --mesh "${OUT_DIR}/walker_source.glb")
else()
  message(FATAL_ERROR "unknown CASE '${CASE}' (builtin, cesiumman, follow or follow_asset)")
endif()
if(NOT EXISTS "${glb}")
  message(FATAL_ERROR "gait reported success but wrote no ${glb}")
endif()
run(validate "${NODE}" "${SOURCE_DIR}/validate.js" --modules "${NODE_DIR}/node_modules" ${expect} "${glb}")
