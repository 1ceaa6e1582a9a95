# Find or fetch the LAMMPS sources and stage a copy of them under the build
# directory, with LAMMPS' own superellipsoid pair style removed and our
# src/ASPHERE files linked in. Sets LAMMPS_STAGE_DIR.
#
# The staged tree is rebuilt only when its origin changes (a stamp file), so
# that an incremental build recompiles only what our edits touch.

set(LAMMPS_DEBIAN_PACKAGE "lammps")
set(LAMMPS_DEBIAN_VERSION "20260704+dfsg-2")
set(LAMMPS_ORIG_TARBALL "lammps_20260704+dfsg.orig.tar.gz")
set(LAMMPS_TARBALL_SHA256 "cddbc45a047416bd48a4a0b87f24a5b61b3446982b74d18cafe619c22b17eb62"
    CACHE STRING "sha256 of the pinned LAMMPS orig tarball")
set(LAMMPS_SOURCE_DIR "" CACHE PATH "Use this LAMMPS tree (>= 30Mar2026) instead of the pinned Debian source")
if(DEFINED ENV{XDG_CACHE_HOME})
  set(_cache_default "$ENV{XDG_CACHE_HOME}/lammps-superellipsoid")
else()
  set(_cache_default "$ENV{HOME}/.cache/lammps-superellipsoid")
endif()
set(LAMMPS_CACHE_DIR "${_cache_default}" CACHE PATH "Per-user cache for the LAMMPS source tarball")
find_program(APT_GET_EXECUTABLE apt-get)

# the parts of a LAMMPS tree our build uses
set(_lammps_parts cmake src unittest doc/lammps.1)
# LAMMPS' own implementation of our pair style: never staged (clean room)
set(_lammps_excluded
    "*pair_granular_superellipsoid.*" "*math_extra_superellipsoids.*"
    "*test_math_extra_superellipsoids.cpp" "*dem05-superellipsoid-3d.yaml")

set(LAMMPS_STAGE_DIR "${CMAKE_BINARY_DIR}/lammps")

if(LAMMPS_SOURCE_DIR)
  get_filename_component(_tree "${LAMMPS_SOURCE_DIR}" ABSOLUTE)
  foreach(_f cmake/CMakeLists.txt src/version.h src/atom_vec_ellipsoid.h)
    if(NOT EXISTS "${_tree}/${_f}")
      message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${_tree} is not a LAMMPS source tree: ${_f} is missing")
    endif()
  endforeach()
  file(STRINGS "${_tree}/src/atom_vec_ellipsoid.h" _super REGEX "BonusSuper")
  if(NOT _super)
    message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${_tree} is too old: it has no 'atom_style ellipsoid "
                        "superellipsoid' (needs LAMMPS 30Mar2026 or later)")
  endif()
  set(_origin "tree:${_tree}")
else()
  if(NOT APT_GET_EXECUTABLE)
    message(FATAL_ERROR "apt-get not found: cannot fetch the LAMMPS source package "
                        "${LAMMPS_DEBIAN_PACKAGE}=${LAMMPS_DEBIAN_VERSION}. On Debian install apt; "
                        "elsewhere configure with -D LAMMPS_SOURCE_DIR=<a LAMMPS >= 30Mar2026 tree>")
  endif()
  execute_process(
    COMMAND bash "${CMAKE_CURRENT_LIST_DIR}/fetch-lammps-source.sh" "${LAMMPS_CACHE_DIR}"
            "${LAMMPS_DEBIAN_PACKAGE}" "${LAMMPS_DEBIAN_VERSION}" "${LAMMPS_ORIG_TARBALL}"
            "${LAMMPS_TARBALL_SHA256}" "${APT_GET_EXECUTABLE}"
    OUTPUT_VARIABLE _tarball ERROR_VARIABLE _fetch_log RESULT_VARIABLE _rc
    OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "Could not get the LAMMPS source package:\n${_fetch_log}")
  endif()
  set(_origin "tarball:${LAMMPS_TARBALL_SHA256}")
endif()

set(_stamp "${LAMMPS_STAGE_DIR}/.staged-from")
set(_old_origin "")
if(EXISTS "${_stamp}")
  file(READ "${_stamp}" _old_origin)
endif()
if(NOT _old_origin STREQUAL _origin)
  message(STATUS "Staging LAMMPS (${_origin}) in ${LAMMPS_STAGE_DIR}")
  file(REMOVE_RECURSE "${LAMMPS_STAGE_DIR}")
  file(MAKE_DIRECTORY "${LAMMPS_STAGE_DIR}")
  if(LAMMPS_SOURCE_DIR)
    foreach(_part ${_lammps_parts})
      if(EXISTS "${_tree}/${_part}")
        get_filename_component(_dest "${LAMMPS_STAGE_DIR}/${_part}" DIRECTORY)
        file(COPY "${_tree}/${_part}" DESTINATION "${_dest}")
      endif()
    endforeach()
  else()
    set(_excl)
    foreach(_pattern ${_lammps_excluded})
      list(APPEND _excl "--exclude=${_pattern}")
    endforeach()
    execute_process(COMMAND tar -xzf "${_tarball}" -C "${LAMMPS_STAGE_DIR}" ${_excl} ${_lammps_parts}
                    RESULT_VARIABLE _rc ERROR_VARIABLE _tar_log)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "Extracting ${_tarball} failed:\n${_tar_log}")
    endif()
  endif()
  # a copied tree may still hold them; a tarball extraction never does
  foreach(_pattern ${_lammps_excluded})
    file(GLOB_RECURSE _found "${LAMMPS_STAGE_DIR}/${_pattern}")
    if(_found)
      file(REMOVE ${_found})
    endif()
  endforeach()
  file(WRITE "${_stamp}" "${_origin}")
endif()

# link our files into the staged packages (src/ASPHERE: the pair style, its kernel and
# models; src/OPENMP: the /omp variant, picked up by OPENMP's RegisterStylesExt when
# ASPHERE is on); a new file of ours re-runs this configuration step
set(_our_packages ASPHERE OPENMP)
foreach(_pkg ${_our_packages})
  file(GLOB _ours CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${_pkg}/*.h"
       "${PROJECT_SOURCE_DIR}/src/${_pkg}/*.cpp")
  foreach(_file ${_ours})
    get_filename_component(_name "${_file}" NAME)
    set(_link "${LAMMPS_STAGE_DIR}/src/${_pkg}/${_name}")
    set(_target "")
    if(IS_SYMLINK "${_link}")
      file(READ_SYMLINK "${_link}" _target)
    endif()
    if(NOT _target STREQUAL _file)
      file(REMOVE "${_link}")
      file(CREATE_LINK "${_file}" "${_link}" SYMBOLIC)
    endif()
  endforeach()
  # drop links to files of ours that were deleted or renamed
  file(GLOB _links "${LAMMPS_STAGE_DIR}/src/${_pkg}/*")
  foreach(_link ${_links})
    if(IS_SYMLINK "${_link}" AND NOT EXISTS "${_link}")
      file(REMOVE "${_link}")
    endif()
  endforeach()
endforeach()
