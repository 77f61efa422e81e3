// Sanitizer options of the ODIBR_SANITIZE and ODIBR_TSAN builds, linked into odibr and
// odibr_tests: the runtimes read these hooks at start-up, so that every run (ctest, a test's own
// odibr processes, a run by hand) checks the same way without environment variables. Variables
// a user sets still come on top.

extern "C" {

const char* __asan_default_options() {
    return "detect_leaks=1:check_initialization_order=1:strict_init_order=1:"
           "detect_stack_use_after_return=1";
}

// Undefined behaviour stops the program with a stack, so that it fails the test it is in.
const char* __ubsan_default_options() {
    return "print_stacktrace=1:halt_on_error=1";
}

// ThreadSanitizer (make test-tsan): a data race fails the test it is in.
const char* __tsan_default_options() {
    return "halt_on_error=1:second_deadlock_stack=1:suppressions=" ODIBR_TSAN_SUPPRESSIONS;
}

const char* __lsan_default_options() {
    return "print_suppressions=0:suppressions=" ODIBR_LSAN_SUPPRESSIONS;
}

}  // extern "C"
