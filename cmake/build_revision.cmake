# SPDX-License-Identifier: Apache-2.0
# Run at every build (cmake -P): writes OUT, a source file whose
# driftlab_revision() returns the git revision the build is made from, with
# "-dirty" when tracked files differ from it, or "unknown" outside a git
# checkout. configure_file rewrites OUT only when the text changes, so an
# unchanged revision rebuilds nothing.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD
                OUTPUT_VARIABLE revision OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE failed ERROR_QUIET)
if(failed OR revision STREQUAL "")
  set(revision "unknown")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" diff --quiet HEAD --
                  RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty)
    set(revision "${revision}-dirty")
  endif()
endif()
set(DRIFTLAB_REVISION "${revision}")
configure_file("${SOURCE_DIR}/sim/config/build_revision.cpp.in" "${OUT}" @ONLY)
