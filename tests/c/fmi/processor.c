/* TsdProcessor.fmu through the standard FMI 2.0 header (fmpy's copy of fmi2Functions.h),
 * linked directly against binaries/linux64/TsdProcessor.so: the exported functions must have
 * the standard's types, or this does not compile or link.
 *
 * Usage: processor GUID.  Prints "c-fmi-processor: N passed, M failed", exits non-zero on a
 * failure.
 *
 * The frames are firmware-core's Processor::push example: a 5-sensor TSD (sensors at +2 .. -2
 * m, 1 m apart) at 20 m/s (20 000 odometer counts of 1 um per 1 ms frame) on a flat road; at
 * frame 200 the body pitches nose-up by 1e-4 rad and stays there. The curvature (eq. 11)
 * compares the half 1 m (50 frames) back with the current one: -100 um for exactly frames
 * 200..249, 0 from frame 50 on otherwise; curvature without pitch and kurtosis stay 0.
 * Also: status bits of the first frame, frame_count and travelled after 1-frame and 10-frame
 * steps, the constant filter_group_delay, a step that is not whole frames refused with a
 * logged reason (error state), fmi2SetFMUstate / serialized states, a bad parameter refused
 * naming its range. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmi_test.h"



/* The inputs of frame k (h1..h5, pitch, odometer). */
static void frame(int k, fmi2Integer in[7]) {
    const double offsets[5] = {2.0, 1.0, 0.0, -1.0, -2.0};
    const double pitch = k >= 200 ? 1e-4 : 0.0;
    for (int i = 0; i < 5; i++) in[i] = (fmi2Integer)lround((0.5 + offsets[i] * pitch) / 1e-6);
    in[5] = (fmi2Integer)lround(pitch / 1e-8);
    in[6] = (fmi2Integer)(k * 20000);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s GUID\n", argv[0]);
        return 2;
    }
    const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};
    fmi2Component c = fmi2Instantiate("c-processor", fmi2CoSimulation, argv[1], NULL,
                                      &callbacks, fmi2False, fmi2False);
    check(c != NULL, "fmi2Instantiate");
    if (!c) return 1;
    check(fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) == fmi2OK, "setup");
    check(fmi2EnterInitializationMode(c) == fmi2OK, "enter initialization");
    check(fmi2ExitInitializationMode(c) == fmi2OK, "exit initialization");

    fmi2ValueReference in_vr[7];
    const char *in_names[7] = {"h1_counts", "h2_counts", "h3_counts", "h4_counts",
                               "h5_counts", "pitch_counts", "odometer_counts"};
    for (int i = 0; i < 7; i++) in_vr[i] = vr_of(in_names[i]);
    fmi2ValueReference real_vr[4] = {vr_of("curvature_raw"), vr_of("curvature_no_pitch_raw"),
                                     vr_of("kurtosis_raw"), vr_of("travelled")};
    fmi2ValueReference int_vr[2] = {vr_of("status"), vr_of("frame_count")};

    const double h = 1e-3;
    int ok = 1, first_status = -1, count_ok = 1;
    double worst_curvature = 0.0, worst_zero = 0.0, worst_travelled = 0.0;
    for (int k = 0; k < 400 && ok; k++) {
        fmi2Integer in[7];
        frame(k, in);
        double v[4];
        fmi2Integer s[2];
        ok = fmi2SetInteger(c, in_vr, 7, in) == fmi2OK && fmi2DoStep(c, k * h, h, fmi2True) == fmi2OK
             && fmi2GetReal(c, real_vr, 4, v) == fmi2OK && fmi2GetInteger(c, int_vr, 2, s) == fmi2OK;
        if (!ok) break;
        if (k == 0) first_status = s[0];
        count_ok &= s[1] == k + 1;
        worst_travelled = fmax(worst_travelled, fabs(v[3] - 0.02 * k));
        if (k >= 50) {
            double want = (k >= 200 && k < 250) ? -100e-6 : 0.0;
            worst_curvature = fmax(worst_curvature, fabs(v[0] - want));
            worst_zero = fmax(worst_zero, fabs(v[1]));
        }
        if (k >= 100) worst_zero = fmax(worst_zero, fabs(v[2]));
    }
    check(ok, "400 steps of one frame");
    check(first_status == (32 | 4), "frame 0: RESTARTED | WARMING_UP (status 36)");
    check(count_ok, "frame_count = frames pushed");
    check(worst_travelled < 1e-12, "travelled = 0.02 m per frame");
    check(worst_curvature < 1e-12, "curvature -100 um for frames 200..249, else 0");
    check(worst_zero < 1e-12, "curvature without pitch and kurtosis 0");

    /* A 10-frame step with the inputs held: 10 frames more. */
    fmi2Integer count = 0;
    check(fmi2DoStep(c, 400 * h, 10 * h, fmi2True) == fmi2OK
              && fmi2GetInteger(c, &int_vr[1], 1, &count) == fmi2OK && count == 410,
          "a 10 ms step pushes 10 frames");
    double delay = 0.0;
    fmi2ValueReference delay_vr = vr_of("filter_group_delay");
    check(fmi2GetReal(c, &delay_vr, 1, &delay) == fmi2OK && delay > 0.04576 && delay < 0.04578,
          "filter_group_delay = 45.77 ms");
    fmi2ValueReference filter_vr = vr_of("filter");
    fmi2String filter = NULL;
    check(fmi2GetString(c, &filter_vr, 1, &filter) == fmi2OK && strcmp(filter, "q31") == 0,
          "filter = \"q31\"");

    fmi2FMUstate before = NULL;
    check(fmi2GetFMUstate(c, &before) == fmi2OK, "fmi2GetFMUstate");
    size_t size = 0;
    check(fmi2SerializedFMUstateSize(c, before, &size) == fmi2OK && size > 3576,
          "serialized size holds the processor state");
    char *bytes = malloc(size);
    check(bytes && fmi2SerializeFMUstate(c, before, bytes, size) == fmi2OK, "serialize");
    last_message[0] = 0;
    check(fmi2DoStep(c, 0.41, 1.5e-3, fmi2True) == fmi2Error, "a 1.5 ms step is an error");
    check(strstr(last_message, "fmi2DoStep") && strstr(last_message, "h = 0.0015 s"),
          "the error names the step size");
    check(fmi2DoStep(c, 0.41, h, fmi2True) == fmi2Error, "error state: the next step refused");
    fmi2FMUstate read = NULL;
    check(fmi2DeSerializeFMUstate(c, bytes, size, &read) == fmi2OK
              && fmi2SetFMUstate(c, read) == fmi2OK && fmi2DoStep(c, 0.41, h, fmi2True) == fmi2OK
              && fmi2GetInteger(c, &int_vr[1], 1, &count) == fmi2OK && count == 411,
          "a deserialized state recovers and continues");
    fmi2FreeFMUstate(c, &read);
    fmi2FreeFMUstate(c, &before);
    free(bytes);
    check(fmi2Terminate(c) == fmi2OK, "terminate");
    fmi2FreeInstance(c);

    fmi2Component d = fmi2Instantiate("c-processor-bad", fmi2CoSimulation, argv[1], NULL,
                                      &callbacks, fmi2False, fmi2False);
    fmi2ValueReference spacing = vr_of("sensor_spacing_m");
    double twenty = 20.0;
    last_message[0] = 0;
    check(d && fmi2SetReal(d, &spacing, 1, &twenty) == fmi2Error
              && strstr(last_message, "sensor_spacing_m = 20: must be in [0.1, 10] m"),
          "sensor_spacing_m = 20 refused naming its range");
    if (d) fmi2FreeInstance(d);

    printf("c-fmi-processor: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
