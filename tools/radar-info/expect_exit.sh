#!/bin/sh
# expect_exit.sh CODE PROGRAM [ARGS...]: passes when PROGRAM exits with exactly CODE.
want=$1; shift
"$@"
got=$?
[ "$got" -eq "$want" ] || { echo "expected exit code $want, got $got"; exit 1; }
