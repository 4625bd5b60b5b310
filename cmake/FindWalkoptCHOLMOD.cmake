# Finds SuiteSparse's CHOLMOD (and the libraries it links against) and
# defines the IMPORTED target walkopt::cholmod.
#
# SuiteSparse 5.12 (Debian bookworm) ships no CMake package configuration, so
# the header and libraries are located directly. The target name is our own:
# Ceres's FindSuiteSparse module already defines SuiteSparse::CHOLMOD.
#
# Result variables: WalkoptCHOLMOD_FOUND, WalkoptCHOLMOD_INCLUDE_DIR,
# WalkoptCHOLMOD_LIBRARIES.

find_path(WalkoptCHOLMOD_INCLUDE_DIR cholmod.h
          PATH_SUFFIXES suitesparse include/suitesparse)
find_library(WalkoptCHOLMOD_LIBRARY cholmod)
find_library(WalkoptCHOLMOD_AMD_LIBRARY amd)
find_library(WalkoptCHOLMOD_COLAMD_LIBRARY colamd)
find_library(WalkoptCHOLMOD_CONFIG_LIBRARY suitesparseconfig)

include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(WalkoptCHOLMOD
  REQUIRED_VARS WalkoptCHOLMOD_LIBRARY WalkoptCHOLMOD_INCLUDE_DIR
                WalkoptCHOLMOD_AMD_LIBRARY WalkoptCHOLMOD_COLAMD_LIBRARY
                WalkoptCHOLMOD_CONFIG_LIBRARY)

if(WalkoptCHOLMOD_FOUND)
  set(WalkoptCHOLMOD_LIBRARIES
      ${WalkoptCHOLMOD_LIBRARY} ${WalkoptCHOLMOD_AMD_LIBRARY}
      ${WalkoptCHOLMOD_COLAMD_LIBRARY} ${WalkoptCHOLMOD_CONFIG_LIBRARY})
  if(NOT TARGET walkopt::cholmod)
    add_library(walkopt::cholmod UNKNOWN IMPORTED)
    set_target_properties(walkopt::cholmod PROPERTIES
      IMPORTED_LOCATION "${WalkoptCHOLMOD_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${WalkoptCHOLMOD_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES
        "${WalkoptCHOLMOD_AMD_LIBRARY};${WalkoptCHOLMOD_COLAMD_LIBRARY};${WalkoptCHOLMOD_CONFIG_LIBRARY}")
  endif()
endif()
mark_as_advanced(WalkoptCHOLMOD_INCLUDE_DIR WalkoptCHOLMOD_LIBRARY
                 WalkoptCHOLMOD_AMD_LIBRARY WalkoptCHOLMOD_COLAMD_LIBRARY
                 WalkoptCHOLMOD_CONFIG_LIBRARY)
