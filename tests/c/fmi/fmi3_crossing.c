/* The FMI 3.0 TsdBridge.fmu through the standard FMI 3.0 header (fmpy's copy of
 * fmi3Functions.h), linked directly against binaries/x86_64-linux/TsdBridge.so: the exported
 * functions are called through the standard's prototypes.
 *
 * Usage: fmi3_crossing TOKEN.  Prints "c-fmi3-crossing: N passed, M failed", exits non-zero on
 * a failure.
 *
 * The paper crossing (damage 0.3) at 1 ms: fmi3DoStep's out-arguments (no event, no early
 * return, lastSuccessfulTime, terminateSimulation only after the last step), the UInt32
 * odometer (124 m at 1 um per count), the independent variable time, a state serialized at
 * half-way and deserialized into a second instance ending bit-identical (every Float64
 * output), and the refusals: a wrong instantiation token, an Int32 read of the UInt32
 * odometer, nValues other than the number of value references, a step in the wrong phase. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi3Functions.h"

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

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category,
                        fmi3String message) {
    (void)env;
    snprintf(last_message, sizeof last_message, "%s", message);
    if (status != fmi3OK) fprintf(stderr, "[%s %d] %s\n", category, (int)status, message);
}

static const char *const names[] = {
#include "variable_names.h"
};
#define N_ROWS (sizeof names / sizeof names[0])

static fmi3ValueReference vr_of(const char *name) {
    for (unsigned i = 0; i < N_ROWS; i++)
        if (strcmp(names[i], name) == 0) return i;
    fprintf(stderr, "no variable %s\n", name);
    failed++;
    return 0xffffffffu;
}

#include "output_refs.h"
#define N_REAL (sizeof real_outputs / sizeof real_outputs[0])
#define STEPS 6200
#define HALF 3100

static fmi3Instance instantiate(const char *token) {
    return fmi3InstantiateCoSimulation("c-fmi3", token, NULL, fmi3False, fmi3False, fmi3False,
                                       fmi3False, NULL, 0, NULL, log_message, NULL);
}

/* Steps from `from` to STEPS; the Float64 outputs at the end in `out`. */
static int run(fmi3Instance c, int from, double out[N_REAL]) {
    int ok = 1;
    for (int k = from; k < STEPS; k++) {
        fmi3Boolean event = fmi3True, terminate = fmi3True, early = fmi3True;
        fmi3Float64 last = -1.0;
        const double t = k * 1e-3;
        if (fmi3DoStep(c, t, 1e-3, fmi3True, &event, &terminate, &early, &last) != fmi3OK) {
            fprintf(stderr, "step %d: %s\n", k, last_message);
            return 0;
        }
        ok &= !event && !early && last == t + 1e-3 && terminate == (k == STEPS - 1);
    }
    check(ok, "fmi3DoStep out-arguments at every step");
    return fmi3GetFloat64(c, real_outputs, N_REAL, out, N_REAL) == fmi3OK;
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s TOKEN\n", argv[0]);
        return 2;
    }
    check(instantiate("{00000000-0000-0000-0000-000000000000}") == NULL,
          "a wrong token is refused");
    check(strstr(last_message, "does not match") != NULL, "the refusal names the token");
    check(fmi3InstantiateModelExchange("me", argv[1], NULL, fmi3False, fmi3False, NULL,
                                       log_message) == NULL,
          "Model Exchange is not provided");
    fmi3Instance c = instantiate(argv[1]);
    check(c != NULL, "fmi3InstantiateCoSimulation");
    if (!c) return 1;
    check(strcmp(fmi3GetVersion(), "3.0") == 0, "fmi3GetVersion");
    const fmi3ValueReference damage = vr_of("damage");
    const fmi3Float64 d = 0.3;
    check(fmi3SetFloat64(c, &damage, 1, &d, 1) == fmi3OK, "set damage");
    fmi3Boolean e, t, r;
    fmi3Float64 l;
    check(fmi3DoStep(c, 0.0, 1e-3, fmi3True, &e, &t, &r, &l) == fmi3Error,
          "fmi3DoStep before initialization is refused");
    check(strstr(last_message, "not allowed in phase Instantiated") != NULL, last_message);
    check(fmi3Reset(c) == fmi3OK, "fmi3Reset leaves the error state");
    check(fmi3SetFloat64(c, &damage, 1, &d, 1) == fmi3OK, "set damage again");
    check(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3True, 6.2) == fmi3OK,
          "enter initialization");
    check(fmi3ExitInitializationMode(c) == fmi3OK, "exit initialization");

    /* Half-way: a state, serialized. */
    for (int k = 0; k < HALF; k++) {
        if (fmi3DoStep(c, k * 1e-3, 1e-3, fmi3True, &e, &t, &r, &l) != fmi3OK) {
            check(0, "first half");
            break;
        }
    }
    fmi3FMUState half = NULL;
    check(fmi3GetFMUState(c, &half) == fmi3OK, "fmi3GetFMUState");
    size_t size = 0;
    check(fmi3SerializedFMUStateSize(c, half, &size) == fmi3OK && size > 0, "state size");
    fmi3Byte *bytes = malloc(size);
    check(fmi3SerializeFMUState(c, half, bytes, size) == fmi3OK, "fmi3SerializeFMUState");
    check(fmi3FreeFMUState(c, &half) == fmi3OK && half == NULL, "fmi3FreeFMUState");

    double end[N_REAL], again[N_REAL];
    check(run(c, HALF, end), "second half");
    const fmi3ValueReference odo = vr_of("odometer_counts");
    fmi3UInt32 counts = 0;
    check(fmi3GetUInt32(c, &odo, 1, &counts, 1) == fmi3OK && counts == 124000000u,
          "odometer_counts is the UInt32 124000000 at the end");
    fmi3ValueReference time_vr = (fmi3ValueReference)N_ROWS;
    fmi3Float64 now = 0.0;
    check(fmi3GetFloat64(c, &time_vr, 1, &now, 1) == fmi3OK && now == (STEPS - 1) * 1e-3 + 1e-3,
          "time (value reference = number of rows) is the end of the last step");
    fmi3Int32 wrong = 0;
    check(fmi3GetInt32(c, &odo, 1, &wrong, 1) == fmi3Error, "an Int32 read of a UInt32");
    check(strstr(last_message, "(odometer_counts) is a UInt32 variable") != NULL, last_message);
    check(fmi3Reset(c) == fmi3OK, "reset");
    check(fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) == fmi3OK,
          "enter initialization after reset");
    double two[2];
    check(fmi3GetFloat64(c, real_outputs, 1, two, 2) == fmi3Error, "nValues != nvr refused");
    check(strstr(last_message, "nValues = 2") != NULL, last_message);

    /* The serialized half-way state in a second instance ends bit-identical. */
    fmi3Instance c2 = instantiate(argv[1]);
    fmi3FMUState restored = NULL;
    check(fmi3DeserializeFMUState(c2, bytes, size, &restored) == fmi3OK,
          "fmi3DeserializeFMUState");
    check(fmi3SetFMUState(c2, restored) == fmi3OK, "fmi3SetFMUState");
    check(run(c2, HALF, again), "second half again");
    check(memcmp(end, again, sizeof end) == 0, "restored run ends bit-identical");
    bytes[size / 2] ^= 0x5a;
    fmi3FMUState bad = NULL;
    check(fmi3DeserializeFMUState(c2, bytes, size, &bad) == fmi3Error && bad == NULL,
          "a corrupt state is refused");
    check(strstr(last_message, "checksum") != NULL, last_message);
    free(bytes);
    check(fmi3FreeFMUState(c2, &restored) == fmi3OK, "free the restored state");
    fmi3FreeInstance(c2);
    fmi3FreeInstance(c);

    printf("c-fmi3-crossing: %d passed, %d failed\n", passed, failed);
    return failed != 0;
}
