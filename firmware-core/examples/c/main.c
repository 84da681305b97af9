/* C example of the firmware-core API (run on bare-metal Cortex-M4F / M7 under QEMU and on the
 * PC by `cargo xtask qemu`): feeds every golden vector through the processor and prints, per
 * vector, "golden NAME frames N" and the output-stream hashes, which must equal the Rust
 * host's and the Rust firmware's. It first prints the sizeof of every C type of the API; on
 * the Cortex-M it measures the stack every tsd_processor_push call needs (stack painting) and
 * prints the largest. Built with -ffp-contract=off. */
#include <stdint.h>
#include <stddef.h>
#include "firmware_core.h"
#include "golden.h"

static TsdProcessor processor; /* caller-provided storage: no heap */

#if defined(__arm__)
/* Stack painting: before each push, the 4 KiB below the stack pointer are filled with a
 * pattern; after it, the deepest overwritten word gives the bytes the call used (its own
 * frame, its callees', the return address: everything below the caller's stack pointer). */
#define PAINT_WORDS 1024u
#define PAINT 0x5441434bu
static uint32_t push_stack_max;

__attribute__((noinline)) static int32_t push(TsdProcessor *p, const TsdFrame *f, TsdOutput *o) {
    volatile uint32_t *sp;
    __asm__ volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t i = 1; i <= PAINT_WORDS; i++) sp[-(int32_t)i] = PAINT;
    int32_t rc = tsd_processor_push(p, f, o);
    uint32_t deepest = PAINT_WORDS;
    while (deepest > 0 && sp[-(int32_t)deepest] == PAINT) deepest--;
    if (4 * deepest > push_stack_max) push_stack_max = 4 * deepest;
    return rc;
}
#else
#define push tsd_processor_push
#endif

/* Runs one golden file; returns 0 on success. */
static int run(const char *name, const uint8_t *data, const uint8_t *end) {
    uint32_t sensors, count;
    if (golden_parse(data, end, &sensors, &count) != 0) return 1;
    TsdConfig config;
    if (tsd_config_default(sensors, &config) != TSD_OK) {
        sh_write0("bad sensor count\n");
        return 1;
    }
    int32_t rc = tsd_processor_init(&processor, &config);
    if (rc != TSD_OK) {
        sh_write0("invalid config field: ");
        sh_write0(tsd_error_field_name(rc));
        sh_write0("\n");
        return 1;
    }
    TsdStreamHashes hashes;
    tsd_hashes_init(&hashes);
    uint32_t n = 0;
    for (uint32_t k = 0; k < count; k++) {
        TsdFrame frame;
        golden_frame(data, k, &frame);
        TsdOutput out;
        if (push(&processor, &frame, &out) != TSD_OK) return 1;
        tsd_hashes_update(&hashes, &out);
        n++;
    }
    print_golden(name, n, &hashes);
    return 0;
}

/* The error path: an invalid field is named. Returns 0 if the API behaves as documented. */
static int check_config_errors(void) {
    TsdConfig config;
    tsd_config_default(5, &config);
    config.sensor_spacing_m = 0.0;
    int32_t rc = tsd_processor_init(&processor, &config);
    const char *name = tsd_error_field_name(rc);
    const char *want = "sensor_spacing_m";
    int i = 0;
    while (name[i] && name[i] == want[i]) i++;
    int ok = rc == -(TSD_CONFIG_FIELD_SENSOR_SPACING + 1) && name[i] == 0 && want[i] == 0;
    TsdOutput out;
    TsdFrame frame = {0};
    ok = ok && tsd_processor_push(&processor, &frame, &out) == TSD_ERR_NOT_INITIALISED;
    ok = ok && tsd_config_default(4, &config) == TSD_ERR_SENSOR_COUNT;
    sh_write0(ok ? "config errors: ok\n" : "config errors: WRONG\n");
    return ok ? 0 : 1;
}

static void print_size(const char *type, size_t size) {
    sh_write0("sizeof ");
    sh_write0(type);
    sh_write0(" ");
    print_u32((uint32_t)size);
    sh_write0("\n");
}

int main(void) {
    print_size("TsdProcessor", sizeof(TsdProcessor));
    print_size("TsdConfig", sizeof(TsdConfig));
    print_size("TsdFrame", sizeof(TsdFrame));
    print_size("TsdOutput", sizeof(TsdOutput));
    print_size("TsdStreamHashes", sizeof(TsdStreamHashes));
    print_size("TsdConfigField", sizeof(TsdConfigField));
    print_size("TsdIndicator", sizeof(TsdIndicator));
    print_size("TsdShiftMode", sizeof(TsdShiftMode));
    int fails = check_config_errors();
    fails += run("engine5", engine5_start, engine5_end);
    fails += run("crossing5", golden5_start, golden5_end);
    fails += run("crossing3", golden3_start, golden3_end);
#if defined(__arm__)
    sh_write0("stack tsd_processor_push ");
    print_u32(push_stack_max);
    sh_write0(push_stack_max >= 4 * PAINT_WORDS ? " B or more (painted region overrun)\n" : " B\n");
    fails += push_stack_max >= 4 * PAINT_WORDS;
#endif
    return fails;
}
