# Run at every build: writes the version header only when the version changed.
# In a git checkout: BASE+<git describe>. In a tree exported with `git archive`, common/commit.txt
# holds the commit (export-subst, .gitattributes): BASE+g<commit> (exported tree). Otherwise the
# commit is unknown and the version says so.
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(describe)
  set(STICKSLIP_VERSION_STRING "${BASE}+${describe}")
else()
  set(commit "")
  if(EXISTS ${SRC}/common/commit.txt)
    file(READ ${SRC}/common/commit.txt commit)
    string(STRIP "${commit}" commit)
  endif()
  if(commit MATCHES "^[0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f][0-9a-f]+$")
    string(SUBSTRING "${commit}" 0 12 short)
    set(STICKSLIP_VERSION_STRING "${BASE}+g${short} (exported tree)")
  else()
    set(STICKSLIP_VERSION_STRING "${BASE} (commit unknown: built from a tree without git metadata)")
  endif()
endif()
configure_file(${SRC}/common/version.hpp.in ${OUT}.tmp @ONLY)
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
