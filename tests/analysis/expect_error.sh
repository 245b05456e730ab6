#!/bin/sh
# expect_error.sh REGEX COMMAND ARGS...: passes iff COMMAND exits non-zero and its stderr
# matches REGEX (grep -E). Prints stderr for the ctest log.
pattern="$1"
shift
err=$("$@" 2>&1 >/dev/null)
rc=$?
printf '%s\n(exit status %s)\n' "$err" "$rc"
[ "$rc" -ne 0 ] && printf '%s\n' "$err" | grep -q -E -- "$pattern"
