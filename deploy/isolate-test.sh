#!/usr/bin/env bash
# Runs one test (or a test binary's --gtest_list_tests) in a network namespace of its own,
# with only loopback (up) and a private /dev/shm, so that tests that CTest runs side by side
# cannot see each other's DDS participants, UDP ports, multicast or shared-memory segments
# (docs/build.md, "Test isolation"). Where namespaces are not permitted it runs the command
# as it is. ANTISWING_TEST_ISOLATION=0 switches it off.
if [[ "${ANTISWING_TEST_ISOLATION:-1}" == 1 ]] && unshare -n -m --propagation private true 2>/dev/null; then
  exec unshare -n -m --propagation private bash -c \
    'mount -t tmpfs -o size=512m tmpfs /dev/shm 2>/dev/null; ip link set lo up && exec "$@"' _ "$@"
fi
exec "$@"
