# `stickslip --version` of a build without git metadata: the exported commit when `git archive`
# recorded it (common/commit.txt), otherwise a version that says the commit is unknown
# (it said "0.1.0+unknown"). Run as: cmake -DSRC=<source dir> -DWORK=<scratch dir> -P this file.
set(tree ${WORK}/exported_tree)
file(REMOVE_RECURSE ${tree})
file(MAKE_DIRECTORY ${tree}/common)
file(COPY ${SRC}/common/gen_version.cmake ${SRC}/common/version.hpp.in DESTINATION ${tree}/common)
function(version_of commit_text out)
  file(WRITE ${tree}/common/commit.txt "${commit_text}\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -DSRC=${tree} -DOUT=${tree}/version.hpp -DBASE=9.8.7
                          -P ${tree}/common/gen_version.cmake RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "gen_version.cmake failed: ${rc}")
  endif()
  file(READ ${tree}/version.hpp header)
  set(${out} "${header}" PARENT_SCOPE)
endfunction()
version_of("0123456789abcdef0123456789abcdef01234567" exported)
if(NOT exported MATCHES "\"9\\.8\\.7\\+g0123456789ab \\(exported tree\\)\"")
  message(FATAL_ERROR "exported tree: ${exported}")
endif()
version_of("\$Format:%H\$" plain)  # a copy not made by git archive
if(NOT plain MATCHES "\"9\\.8\\.7 \\(commit unknown: built from a tree without git metadata\\)\"")
  message(FATAL_ERROR "tree without git metadata: ${plain}")
endif()
file(REMOVE_RECURSE ${tree})
