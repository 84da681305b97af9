/* One healthy crossing of TsdBridge.fmu on a smooth road through the standard FMI 2.0 header
 * (fmpy's copy of fmi2Functions.h), linked directly against binaries/linux64/TsdBridge.so: the
 * exported functions must have the standard's types, or this does not compile or link.
 *
 * Usage: crossing GUID.  Prints "c-fmi: N passed, M failed" and exits non-zero on a failure.
 *        crossing GUID --bench: times one paper crossing (ISO road, damage 0.3, seed 7,
 *        SNR 75) with fmpy's call pattern (doStep, then every Real and Integer output, at 1 ms)
 *        natively, instantiation to free, median of 5; prints "fmu-seconds: X".
 *
 * Checks (numbers from docs/facts.md, Crossings): midspan minimum about -2.78 mm near t = 5.62 s;
 * x_front = -100 + 20 t; every count is the sensor reading rounded to the 1 um resolution; the run
 * ends exactly at the stop time; a misplaced step is rejected with a logged reason and leaves
 * the instance in the error state (fmi2Terminate refused), from which fmi2SetFMUstate of a
 * state taken before brings it back. */
#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"
#include "fmi_test.h"


static int bench(const char *guid);

int main(int argc, char **argv) {
    if (argc == 3 && strcmp(argv[2], "--bench") == 0) return bench(argv[1]);
    if (argc != 2) {
        fprintf(stderr, "usage: %s GUID [--bench]\n", argv[0]);
        return 2;
    }
    check(strcmp(fmi2GetVersion(), fmi2Version) == 0, "fmi2GetVersion is \"2.0\"");
    check(strcmp(fmi2GetTypesPlatform(), fmi2TypesPlatform) == 0, "types platform");

    const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate("c-test", fmi2CoSimulation, argv[1], NULL, &callbacks,
                                      fmi2False, fmi2False);
    check(c != NULL, "fmi2Instantiate");
    if (!c) return 1;

    fmi2ValueReference road = vr_of("road");
    fmi2String smooth = "smooth";
    check(fmi2SetString(c, &road, 1, &smooth) == fmi2OK, "set road = smooth");
    const double stop = 6.2, h = 1e-3;
    check(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop) == fmi2OK, "setup");
    check(fmi2EnterInitializationMode(c) == fmi2OK, "enter initialization");
    check(fmi2ExitInitializationMode(c) == fmi2OK, "exit initialization");

    fmi2ValueReference reals[3] = {vr_of("x_front"), vr_of("w_mid"), vr_of("h1")};
    fmi2ValueReference ints[2] = {vr_of("h1_counts"), vr_of("odometer_counts")};
    double w_min = 0.0, t_min = 0.0, worst_count_error = 0.0, worst_x_error = 0.0;
    int steps_ok = 1;
    const int n = (int)lround(stop / h);
    for (int k = 0; k < n; k++) {
        double t = k * h;
        double step = (k == n - 1) ? stop - t : h;
        if (fmi2DoStep(c, t, step, fmi2True) != fmi2OK) {
            steps_ok = 0;
            break;
        }
        double v[3];
        fmi2Integer counts[2];
        if (fmi2GetReal(c, reals, 3, v) != fmi2OK || fmi2GetInteger(c, ints, 2, counts) != fmi2OK) {
            steps_ok = 0;
            break;
        }
        if (v[1] < w_min) {
            w_min = v[1];
            t_min = t + step;
        }
        worst_count_error = fmax(worst_count_error, fabs(v[2] - counts[0] * 1e-6));
        worst_x_error = fmax(worst_x_error, fabs(v[0] - (-100.0 + 20.0 * (t + step))));
    }
    check(steps_ok, "6200 steps of 1 ms");
    printf("w_mid minimum %.4f mm at t = %.3f s\n", w_min * 1e3, t_min);
    check(w_min > -2.80e-3 && w_min < -2.76e-3, "midspan minimum -2.78 mm (docs/facts.md)");
    check(t_min > 5.55 && t_min < 5.70, "midspan minimum near t = 5.62 s");
    check(worst_count_error <= 0.5e-6 * (1 + 1e-9), "h1_counts = round(h1 / 1 um)");
    check(worst_x_error < 1e-9, "x_front = -100 + 20 t");

    fmi2Real t_end = -1.0;
    check(fmi2GetRealStatus(c, fmi2LastSuccessfulTime, &t_end) == fmi2OK && t_end == stop,
          "ends exactly at the stop time");

    fmi2FMUstate before = NULL;
    const fmi2Status got_state = fmi2GetFMUstate(c, &before);
    last_message[0] = 0;
    check(fmi2DoStep(c, 1.0, h, fmi2True) == fmi2Error, "a step from the wrong time is an error");
    check(strstr(last_message, "fmi2DoStep") && strstr(last_message, "currentCommunicationPoint"),
          "the error is logged with the function and the reason");

    const fmi2Status refused = fmi2Terminate(c);
    check(got_state == fmi2OK && refused == fmi2Error && strstr(last_message, "phase Error") &&
              fmi2SetFMUstate(c, before) == fmi2OK && fmi2Terminate(c) == fmi2OK,
          "error state: terminate refused, fmi2SetFMUstate recovers, terminate");
    fmi2FreeFMUstate(c, &before);
    fmi2FreeInstance(c);
    printf("c-fmi: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

/* The value references of the outputs (generated from the variable table by cargo xtask). */
#include "output_refs.h"

static void silent(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    (void)env, (void)name, (void)status, (void)category, (void)message;
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int compare(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int bench(const char *guid) {
    enum { RUNS = 5, NR = sizeof real_outputs / sizeof real_outputs[0],
           NI = sizeof int_outputs / sizeof int_outputs[0] };
    double seconds[RUNS], values[NR];
    fmi2Integer counts[NI];
    const fmi2CallbackFunctions callbacks = {silent, NULL, NULL, NULL, NULL};
    for (int run = 0; run < RUNS; run++) {
        double t0 = now();
        fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, guid, NULL, &callbacks,
                                          fmi2False, fmi2False);
        if (!c) return 1;
        fmi2ValueReference vr[3] = {vr_of("damage"), vr_of("snr"), vr_of("seed")};
        double reals[2] = {0.3, 75.0};
        fmi2Integer seed = 7;
        int ok = fmi2SetReal(c, vr, 2, reals) == fmi2OK && fmi2SetInteger(c, vr + 2, 1, &seed) == fmi2OK
              && fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, 6.2) == fmi2OK
              && fmi2EnterInitializationMode(c) == fmi2OK && fmi2ExitInitializationMode(c) == fmi2OK;
        for (int k = 0; ok && k < 6200; k++) {
            ok = fmi2DoStep(c, k * 1e-3, 1e-3, fmi2True) == fmi2OK
              && fmi2GetReal(c, real_outputs, NR, values) == fmi2OK
              && fmi2GetInteger(c, int_outputs, NI, counts) == fmi2OK;
        }
        fmi2FreeInstance(c);
        if (!ok) return 1;
        seconds[run] = now() - t0;
    }
    qsort(seconds, RUNS, sizeof seconds[0], compare);
    printf("fmu-seconds: %.6f\n", seconds[RUNS / 2]);
    return 0;
}

