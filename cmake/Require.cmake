# rj_require(<find_package args...> DEBIAN <package>): find a dependency or stop the
# configure step with one line naming the Debian package that provides it.
macro(rj_require name)
  cmake_parse_arguments(_rj "" "DEBIAN" "" ${ARGN})
  find_package(${name} ${_rj_UNPARSED_ARGUMENTS} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "rockjoint: ${name} not found: install the Debian package ${_rj_DEBIAN} "
                        "(apt-get install --no-install-recommends ${_rj_DEBIAN}, or scripts/install-deps.sh)")
  endif()
endmacro()
