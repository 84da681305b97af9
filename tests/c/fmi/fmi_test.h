/* What the C importer tests share: the pass/fail count, the logger (it keeps the last message
 * for the checks and echoes every message to stderr) and value references by name, looked up
 * in variable_names.h (the variables in value-reference order, generated from the FMU's
 * variable table by cargo xtask into the test's build directory). Include after
 * fmi2Functions.h. */
#ifndef FMI_TEST_H
#define FMI_TEST_H

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static int passed, failed;
static char last_message[1024];

static void check(int ok, const char *what) {
    if (ok) {
        passed++;
    } else {
        failed++;
        fprintf(stderr, "FAILED: %s\n", what);
    }
}

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env;
    va_list args;
    va_start(args, message);
    vsnprintf(last_message, sizeof last_message, message, args);
    va_end(args);
    fprintf(stderr, "[%s %s %d] %s\n", name, category, (int)status, last_message);
}

static const char *const names[] = {
#include "variable_names.h"
};

static fmi2ValueReference vr_of(const char *name) {
    for (unsigned i = 0; i < sizeof names / sizeof names[0]; i++)
        if (strcmp(names[i], name) == 0) return i;
    fprintf(stderr, "no variable %s\n", name);
    failed++;
    return 0xffffffffu;
}

#endif
