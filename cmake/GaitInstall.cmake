# Install rules and the CMake/pkg-config packages of Gait.
#
# Included once, at the end of the top-level CMakeLists.txt, so every target
# (sdk/, bindings_c/, tools) exists when it runs. It installs
#   include/gait/**            the SDK's public C++ headers
#   include/gait.h             the C API header          (when the C API is built)
#   lib/libgait_{core,runtime,offline}.a
#   lib/libgait_c.so, libgait_c.a                         (when the C API is built)
#   bin/gait                   the command-line program
#   lib/cmake/gait/            gaitConfig.cmake, gaitConfigVersion.cmake,
#                              gaitTargets.cmake: gait::core, gait::runtime,
#                              gait::offline, gait::c, gait::c_static
#   lib/pkgconfig/gait.pc      the C library               (when the C API is built)
# (lib is CMAKE_INSTALL_LIBDIR.) Everything is relocatable: `cmake --install
# BUILD --prefix ANYWHERE` gives a working package.
#
# The C API is installed only if bindings_c/ defines the targets gait_c_shared
# (SHARED, OUTPUT_NAME gait_c) and/or gait_c_static (STATIC, OUTPUT_NAME
# gait_c), so this file works before, while and after the C API is written.
# bindings_c/ needs no install() lines of its own; see gait_install_c_api().

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GAIT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/gait"
    CACHE STRING "Where gaitConfig.cmake is installed, relative to the prefix")
set(GAIT_INSTALL_PKGCONFIGDIR "${CMAKE_INSTALL_LIBDIR}/pkgconfig"
    CACHE STRING "Where gait.pc is installed, relative to the prefix")

# ---- the C++ SDK ------------------------------------------------------------

# Consumers see gait::core, not gait::gait_core (the same names as the
# in-tree ALIAS targets).
set_target_properties(gait_core PROPERTIES EXPORT_NAME core)
set_target_properties(gait_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(gait_offline PROPERTIES EXPORT_NAME offline)

# gait/offline/quality_report.h (a public header) includes
# <nlohmann/json.hpp>, but gait_offline links nlohmann_json PRIVATE. Make the
# dependency part of its interface so an installed consumer gets the include
# directory from gait::offline and not by luck from /usr/include.
target_link_libraries(gait_offline INTERFACE nlohmann_json::nlohmann_json)

install(DIRECTORY "${PROJECT_SOURCE_DIR}/sdk/include/gait"
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
        COMPONENT gait_development
        FILES_MATCHING PATTERN "*.h")

install(TARGETS gait_core gait_runtime gait_offline
        EXPORT gaitTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT gait_development
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")

install(TARGETS gait_cli
        RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT gait_runtime)

# ---- the C API ----------------------------------------------------------------

# Why a target of the C API cannot join the export set, or "" if it can.
# install(EXPORT) fails at generate time (breaking everyone's configure) when
# an exported target has a source- or build-tree include directory outside
# $<BUILD_INTERFACE:...>, or links a project target that is not exported; so
# check first and skip such a target with a warning instead.
function(_gait_export_problem target out_var)
  set(problem "")
  get_target_property(incs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(incs)
    foreach(inc IN LISTS incs)
      if(inc MATCHES "^\\$<")
        continue()  # a generator expression: BUILD_INTERFACE / INSTALL_INTERFACE
      endif()
      cmake_path(IS_PREFIX PROJECT_SOURCE_DIR "${inc}" NORMALIZE in_source)
      cmake_path(IS_PREFIX PROJECT_BINARY_DIR "${inc}" NORMALIZE in_binary)
      if(in_source OR in_binary)
        string(APPEND problem
          " its include directory '${inc}' is not wrapped in $<BUILD_INTERFACE:...>"
          " (use $<BUILD_INTERFACE:${inc}> $<INSTALL_INTERFACE:include>);")
      endif()
    endforeach()
  endif()
  # For a static library PRIVATE dependencies are part of the link interface
  # too ($<LINK_ONLY:...>), so look at LINK_LIBRARIES as well.
  set(deps "")
  get_target_property(type ${target} TYPE)
  get_target_property(iface ${target} INTERFACE_LINK_LIBRARIES)
  if(iface)
    list(APPEND deps ${iface})
  endif()
  if(type STREQUAL "STATIC_LIBRARY")
    get_target_property(link ${target} LINK_LIBRARIES)
    if(link)
      list(APPEND deps ${link})
    endif()
  endif()
  set(exported gait_core gait_runtime gait_offline gait::core gait::runtime gait::offline)
  foreach(dep IN LISTS deps)
    if(dep MATCHES "^\\$<" OR dep MATCHES "^::@" OR NOT TARGET "${dep}")
      continue()
    endif()
    get_target_property(imported "${dep}" IMPORTED)
    get_target_property(dep_type "${dep}" TYPE)
    if(imported OR dep IN_LIST exported)
      continue()
    endif()
    # A project INTERFACE library with no link-time content would still be
    # required by the export; only a shared library's PRIVATE deps are free.
    string(APPEND problem
      " it links the project target '${dep}' (${dep_type}), which is not exported"
      " (link it with $<BUILD_INTERFACE:${dep}> if it is build-only);")
  endforeach()
  set(${out_var} "${problem}" PARENT_SCOPE)
endfunction()

# Installs the C API: the library target(s), gait.h, and gait.pc, and adds
# them to the package as gait::c (shared) and gait::c_static.
#   gait_install_c_api([SHARED target] [STATIC target] [HEADER file])
# Called below with the default names (bindings_c/ is configured before this
# file, so its targets exist); if bindings_c/ renames its targets, change that
# call. A target is installed once however often this is called.
# Both must be targets this project builds: install(EXPORT) cannot take an
# IMPORTED target (e.g. one standing for an archive a custom command writes).
function(gait_install_c_api)
  cmake_parse_arguments(arg "" "SHARED;STATIC;HEADER" "" ${ARGN})
  if(NOT arg_HEADER)
    set(arg_HEADER "${PROJECT_SOURCE_DIR}/bindings_c/include/gait.h")
  endif()
  set(installed "")
  foreach(kind SHARED STATIC)
    set(target "${arg_${kind}}")
    if(NOT target OR NOT TARGET "${target}")
      continue()
    endif()
    get_property(done GLOBAL PROPERTY GAIT_C_INSTALLED_${target})
    if(done)
      list(APPEND installed ${target})
      continue()
    endif()
    get_target_property(imported ${target} IMPORTED)
    if(imported)
      message(WARNING "GaitInstall: not installing the C API target '${target}': it is IMPORTED;"
                      " install(EXPORT) needs a library this project builds (the test"
                      " package.install fails until then).")
      continue()
    endif()
    _gait_install_built_library(${target} ${kind} ok)
    if(ok)
      set_property(GLOBAL PROPERTY GAIT_C_INSTALLED_${target} TRUE)
      list(APPEND installed ${target})
    endif()
  endforeach()
  get_property(header_done GLOBAL PROPERTY GAIT_C_HEADER_INSTALLED)
  if(NOT installed OR header_done)
    return()
  endif()
  set_property(GLOBAL PROPERTY GAIT_C_HEADER_INSTALLED TRUE)
  install(FILES "${arg_HEADER}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
          COMPONENT gait_development)

  # gait.pc finds its prefix from its own location (${pcfiledir}), so it stays
  # right after `cmake --install --prefix` to another place.
  if(IS_ABSOLUTE "${GAIT_INSTALL_PKGCONFIGDIR}")
    set(GAIT_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  else()
    file(RELATIVE_PATH rel "/gait_prefix/${GAIT_INSTALL_PKGCONFIGDIR}" "/gait_prefix")
    string(REGEX REPLACE "/$" "" rel "${rel}")
    set(GAIT_PC_PREFIX "\${pcfiledir}/${rel}")
  endif()
  foreach(dir LIBDIR INCLUDEDIR)
    if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
      set(GAIT_PC_${dir} "${CMAKE_INSTALL_${dir}}")
    else()
      set(GAIT_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
    endif()
  endforeach()
  # What the static libgait_c.a needs besides itself (gait.h says the same).
  set(GAIT_PC_LIBS_PRIVATE "-lflann_cpp -ltinygltf -lstdc++ -lm -lpthread")
  configure_file("${PROJECT_SOURCE_DIR}/cmake/gait.pc.in" "${PROJECT_BINARY_DIR}/gait.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/gait.pc" DESTINATION "${GAIT_INSTALL_PKGCONFIGDIR}"
          COMPONENT gait_development)
endfunction()

# A library target built by this project: into the export set.
function(_gait_install_built_library target kind out_ok)
  set(${out_ok} FALSE PARENT_SCOPE)
  _gait_export_problem(${target} problem)
  if(problem)
    message(WARNING "GaitInstall: not installing the C API target '${target}':${problem}"
                    " fix bindings_c/CMakeLists.txt (the test package.install fails until then).")
    return()
  endif()
  if(kind STREQUAL "SHARED")
    set_target_properties(${target} PROPERTIES EXPORT_NAME c)
  else()
    set_target_properties(${target} PROPERTIES EXPORT_NAME c_static)
  endif()
  install(TARGETS ${target}
          EXPORT gaitTargets
          LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT gait_runtime
                  NAMELINK_COMPONENT gait_development
          ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}" COMPONENT gait_development
          RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}" COMPONENT gait_runtime
          INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  set(${out_ok} TRUE PARENT_SCOPE)
endfunction()

gait_install_c_api(SHARED gait_c_shared STATIC gait_c_static)

# ---- the CMake package --------------------------------------------------------

install(EXPORT gaitTargets
        NAMESPACE gait::
        FILE gaitTargets.cmake
        DESTINATION "${GAIT_INSTALL_CMAKEDIR}"
        COMPONENT gait_development)

configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/gaitConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/gaitConfig.cmake"
                              INSTALL_DESTINATION "${GAIT_INSTALL_CMAKEDIR}")
# 0.x: a new minor version may break the API, so only the same minor matches.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/gaitConfigVersion.cmake"
                                 VERSION "${PROJECT_VERSION}"
                                 COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/gaitConfig.cmake"
              "${PROJECT_BINARY_DIR}/gaitConfigVersion.cmake"
        DESTINATION "${GAIT_INSTALL_CMAKEDIR}"
        COMPONENT gait_development)
