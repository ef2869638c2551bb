# Writes OUTPUT, the C++ source of skipframe::git_commit(), from the checkout in SOURCE_DIR: the
# short commit, "-dirty" when tracked files differ from it, "unknown" without git. Run at every
# build (not at configure time), and the file is rewritten only when its text changes, so a
# binary always names the commit it was built from and nothing else recompiles.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR NOT commit)
  set(commit "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE changes ERROR_QUIET)
  if(changes)
    string(APPEND commit "-dirty")
  endif()
endif()
set(text "// Generated at build time by cmake/write_git_commit.cmake.\n#include \"core/util/version.h\"\n\nnamespace skipframe {\n\nconst char* git_commit() { return \"${commit}\"; }\n\n}  // namespace skipframe\n")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
