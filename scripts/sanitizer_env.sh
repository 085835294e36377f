# Sourced: the runtime settings of the AddressSanitizer / UndefinedBehaviorSanitizer build
# (scripts/test_sanitizers.sh) for every process run from it, its tests and, in .ci/run, the
# container test's host tools.
# new_delete_type_mismatch=0: Debian's libfastrtps 2.9 itself deletes its StatisticsWriterImpl
# through a base of another size (reported inside the library on every Fast DDS participant
# teardown); everything else stays fatal.
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
