#!/usr/bin/env bash
# Fails if an object file compiled for a wider instruction set defines a weak (COMDAT) or unique
# symbol: the linker keeps one copy of such a function for every caller, possibly this unit's, and
# a CPU without the set would then fault in code that never asked for it (dem/lanes.h); an inline
# variable's guarded initialiser may likewise run from this unit at start-up.
#   check_weak_symbols.sh OBJECT...
set -euo pipefail
status=0
for o in "$@"; do
  # DW.ref.__gxx_personality_v0 is the exception tables' pointer to the C++ personality routine:
  # data, the same in every unit, never code.
  bad=$(nm -C --defined-only "$o" | awk '$2 ~ /^[WVu]$/ && $3 !~ /^DW\.ref\./')
  if [[ -n "$bad" ]]; then
    echo "$o defines weak symbols:" >&2
    echo "$bad" >&2
    status=1
  else
    echo "$o: no weak symbols ($(nm --defined-only "$o" | wc -l) defined)"
  fi
done
exit $status
