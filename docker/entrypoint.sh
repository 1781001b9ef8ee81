#!/bin/sh
# Container entry point: removes shared-memory segments that Fast DDS processes killed earlier
# left in the (host's) /dev/shm, then runs the service given as the command.
set -e
fastdds shm clean >/dev/null 2>&1 || true
exec "$@"
