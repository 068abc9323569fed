# Writes the version header with the git revision of the tree being built, at every build, so
# that a binary's `--version` and every result store's provenance name the commit it was built
# from (a revision read once at configure time went stale at the first commit after it).
# "-dirty" marks a build with uncommitted changes to tracked files. The header is rewritten only
# when its text changes, so an unchanged revision recompiles nothing.
#
# Inputs (-D): SOURCE_DIR, TEMPLATE (version.h.in), OUTPUT, PROJECT_VERSION.
execute_process(COMMAND git rev-parse --short HEAD
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE INTERLOCK_GIT_REVISION
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET
                RESULT_VARIABLE revision_status)
if(NOT revision_status EQUAL 0 OR NOT INTERLOCK_GIT_REVISION)
  set(INTERLOCK_GIT_REVISION "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE dirty_status ERROR_QUIET)
  if(NOT dirty_status EQUAL 0)
    string(APPEND INTERLOCK_GIT_REVISION "-dirty")
  endif()
endif()
configure_file(${TEMPLATE} ${OUTPUT}.new @ONLY)
file(COPY_FILE ${OUTPUT}.new ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.new)
