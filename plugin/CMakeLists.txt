# granularsuperellipsoidplugin.so: every style of our src/ folders as a LAMMPS plugin
# ("plugin load"), compiled against the headers of the LAMMPS source tree it will be loaded
# into. A project of its own, so that it builds against any LAMMPS source:
#
#   cmake -S plugin -B build-plugin -D LAMMPS_SOURCE_DIR=/path/to/lammps
#   cmake --build build-plugin -j 4
#
# The superbuild runs exactly this against its staged tree (cmake/Plugin.cmake).
#
# Two files come out, to be kept side by side:
#  - granularsuperellipsoidplugin.so, the file "plugin load" opens: it needs nothing of the
#    host but LAMMPS' C library interface (and Error::all to stop with a message), checks the
#    host's version and packages, and only then opens
#  - granularsuperellipsoidplugin-styles.so, our styles, which need the host's C++ classes
#    of exactly the version they were compiled against.
# Which styles are registered is read from the *Style(...) macros of our headers at build
# time (generate_style_lists.cmake): a new style is a new header, nothing else.
cmake_minimum_required(VERSION 3.21)
project(granularsuperellipsoidplugin LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

get_filename_component(_default_sources "${CMAKE_CURRENT_SOURCE_DIR}/../src" ABSOLUTE)
set(SUPERELLIPSOID_SOURCE_DIR "${_default_sources}" CACHE PATH
    "Our src/ folder (one sub-folder per LAMMPS package: ASPHERE, ...)")
set(LAMMPS_SOURCE_DIR "" CACHE PATH
    "The LAMMPS source tree (its top folder, or its src/) of the LAMMPS the plugin is loaded into")
option(PLUGIN_TEST_LOADERS "Also build the loaders the tests need (a wrong-version one)" OFF)

# the host's packages every style of ours needs, besides the ones named by our src/ folders;
# and our folders whose package the host may lack (their styles are left out then)
set(PLUGIN_EXTRA_HOST_PACKAGES GRANULAR)
set(PLUGIN_OPTIONAL_PACKAGES OPENMP)

# ---- the LAMMPS tree: its top folder or its src/ (as LAMMPS' own plugin examples take it)
if(NOT LAMMPS_SOURCE_DIR)
  message(FATAL_ERROR "Set -D LAMMPS_SOURCE_DIR=<the LAMMPS source tree of the LAMMPS the plugin "
                      "will be loaded into> (the same version: the plugin is compiled against its headers)")
endif()
get_filename_component(_tree "${LAMMPS_SOURCE_DIR}" ABSOLUTE)
if(EXISTS "${_tree}/src/version.h")
  set(_lammps_src "${_tree}/src")
elseif(EXISTS "${_tree}/version.h")
  set(_lammps_src "${_tree}")
  get_filename_component(_tree "${_tree}/.." ABSOLUTE)
else()
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree "
                      "(neither src/version.h nor version.h in it)")
endif()
foreach(_f lammpsplugin.h library.h PLUGIN/plugin.h GRANULAR/granular_model.h atom_vec_ellipsoid.h)
  if(NOT EXISTS "${_lammps_src}/${_f}")
    message(FATAL_ERROR "${_lammps_src} has no ${_f}: not a LAMMPS tree this plugin can be built "
                        "against (it needs LAMMPS 30Mar2026 or later)")
  endif()
endforeach()
file(STRINGS "${_lammps_src}/version.h" _version_line REGEX "LAMMPS_VERSION")
string(REGEX REPLACE ".*\"(.*)\".*" "\\1" PLUGIN_LAMMPS_VERSION "${_version_line}")
message(STATUS "Building the plugin against LAMMPS ${PLUGIN_LAMMPS_VERSION} in ${_lammps_src}")

# LAMMPS' own settings for plugins (MPI or its STUBS, OpenMP, LAMMPS_SIZES): an INTERFACE
# target "lammps" with the headers and nothing to link. BUILD_MPI, BUILD_OMP and LAMMPS_SIZES
# must be those of the LAMMPS the plugin is loaded into.
list(APPEND CMAKE_MODULE_PATH "${_tree}/cmake/Modules")
set(LAMMPS_SOURCE_DIR "${_lammps_src}")    # the module reads the src/ folder from this name
include(CheckIncludeFileCXX)
include(LAMMPSInterfacePlugin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- our folders: each is a LAMMPS package the host must have, but the optional ones
file(GLOB _folders LIST_DIRECTORIES true "${SUPERELLIPSOID_SOURCE_DIR}/*")
set(_required_dirs)
set(_optional_dirs)
set(PLUGIN_HOST_PACKAGES ${PLUGIN_EXTRA_HOST_PACKAGES})
set(_optional_present)
foreach(_dir ${_folders})
  if(IS_DIRECTORY "${_dir}")
    get_filename_component(_package "${_dir}" NAME)
    if(_package IN_LIST PLUGIN_OPTIONAL_PACKAGES)
      list(APPEND _optional_dirs "${_dir}")
      list(APPEND _optional_present ${_package})
    else()
      list(APPEND _required_dirs "${_dir}")
      list(APPEND PLUGIN_HOST_PACKAGES ${_package})
    endif()
  endif()
endforeach()
list(REMOVE_DUPLICATES PLUGIN_HOST_PACKAGES)
list(SORT PLUGIN_HOST_PACKAGES)
if(NOT _required_dirs)
  message(FATAL_ERROR "No package folders in SUPERELLIPSOID_SOURCE_DIR=${SUPERELLIPSOID_SOURCE_DIR}")
endif()

# ---- a styles library from some of our folders: our sources and the registration, nothing
# of LAMMPS' object code (the host provides it at load time); only the registration function
# is exported, so that the host's classes of the same names (its built-in
# granular/superellipsoid) and ours never mix. The list of our style headers (plugin_styles.h,
# plugin_styles.txt) and LAMMPS' style_gran_sub_mod.h (which a LAMMPS build generates in its
# build folder and a source tree lacks) are generated at build time from the headers.
function(add_styles_library target output_name generated)
  set(_dirs ${ARGN})
  set(_sources)
  set(_headers)
  set(_host_dirs)
  set(_packages ${PLUGIN_EXTRA_HOST_PACKAGES})
  foreach(_dir ${_dirs})
    file(GLOB _found_sources CONFIGURE_DEPENDS "${_dir}/*.cpp")
    file(GLOB _found_headers CONFIGURE_DEPENDS "${_dir}/*.h")
    list(APPEND _sources ${_found_sources})
    list(APPEND _headers ${_found_headers})
    get_filename_component(_package "${_dir}" NAME)
    list(APPEND _packages ${_package})
  endforeach()
  # the host's package folders, after ours: LAMMPS' own files of our names are never read
  list(REMOVE_DUPLICATES _packages)
  foreach(_package ${_packages})
    list(APPEND _host_dirs "${_lammps_src}/${_package}")
  endforeach()
  set(_stamp "${generated}/styles.stamp")
  string(REPLACE ";" "|" _dirs_arg "${_dirs}")
  string(REPLACE ";" "|" _host_dirs_arg "${_host_dirs}")
  add_custom_command(
    OUTPUT "${_stamp}"
    BYPRODUCTS "${generated}/plugin_styles.h" "${generated}/plugin_styles.txt"
               "${generated}/style_gran_sub_mod.h"
    COMMAND "${CMAKE_COMMAND}" "-DOUR_DIRS=${_dirs_arg}" "-DHOST_DIRS=${_host_dirs_arg}"
            "-DOUTPUT_DIR=${generated}" -P "${CMAKE_CURRENT_SOURCE_DIR}/generate_style_lists.cmake"
    COMMAND "${CMAKE_COMMAND}" -E touch "${_stamp}"
    DEPENDS ${_headers} "${CMAKE_CURRENT_SOURCE_DIR}/generate_style_lists.cmake"
    COMMENT "Listing the styles of ${output_name}"
    VERBATIM)
  add_library(${target} MODULE register_styles.cpp ${_sources} "${_stamp}")
  target_include_directories(${target} PRIVATE "${generated}" ${_dirs} ${_host_dirs})
  target_link_libraries(${target} PRIVATE lammps Eigen3::Eigen)
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME ${output_name} PREFIX "" SUFFIX ".so"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endfunction()

# the styles of the required folders, and (for a host with the optional packages) of all;
# generated/ lists all of them (what "plugin list" shows in a host that has every package)
set(_generated "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_styles_library(granularsuperellipsoid_styles granularsuperellipsoidplugin-styles
                   "${CMAKE_CURRENT_BINARY_DIR}/generated-required" ${_required_dirs})
set(_style_targets granularsuperellipsoid_styles)
set(_all_styles_library "")
if(_optional_dirs)
  add_styles_library(granularsuperellipsoid_styles_all granularsuperellipsoidplugin-styles-all
                     "${_generated}" ${_required_dirs} ${_optional_dirs})
  list(APPEND _style_targets granularsuperellipsoid_styles_all)
  set(_all_styles_library "granularsuperellipsoidplugin-styles-all.so")
else()
  set(_generated "${CMAKE_CURRENT_BINARY_DIR}/generated-required")
endif()

# ---- the loader, and for the tests one that claims to be built for another LAMMPS version
string(REPLACE ";" " " _packages_string "${PLUGIN_HOST_PACKAGES}")
string(REPLACE ";" " " _optional_string "${_optional_present}")
function(add_plugin_loader target output_name)
  add_library(${target} MODULE granularsuperellipsoidplugin.cpp)
  target_compile_definitions(${target} PRIVATE
    "PLUGIN_STYLES_LIBRARY=\"granularsuperellipsoidplugin-styles.so\""
    "PLUGIN_ALL_STYLES_LIBRARY=\"${_all_styles_library}\""
    "PLUGIN_HOST_PACKAGES=\"${_packages_string}\""
    "PLUGIN_OPTIONAL_PACKAGES=\"${_optional_string}\"" ${ARGN})
  target_link_libraries(${target} PRIVATE lammps ${CMAKE_DL_LIBS})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output_name} PREFIX "" SUFFIX ".so"
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  add_dependencies(${target} ${_style_targets})
endfunction()
add_plugin_loader(granularsuperellipsoidplugin granularsuperellipsoidplugin)
if(PLUGIN_TEST_LOADERS)
  # not "...plugin.so": LAMMPS_PLUGIN_PATH loads only files of that ending
  add_plugin_loader(granularsuperellipsoidplugin_wrongversion
                    granularsuperellipsoidplugin-wrongversion
                    "PLUGIN_BUILT_FOR_VERSION=\"1 Apr 2026\"")
endif()

include(GNUInstallDirs)
install(TARGETS granularsuperellipsoidplugin ${_style_targets}
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}/lammps/plugins")
