/* C example of the firmware-core API on bare-metal Cortex-M (run under QEMU by
 * `cargo xtask qemu`): feeds every golden vector through the processor and prints, per
 * vector, "golden NAME frames N" and the output-stream hashes, which must equal the Rust
 * host's and the Rust firmware's. Built with arm-none-eabi-gcc -ffp-contract=off. */
#include <stdint.h>
#include <stddef.h>
#include "firmware_core.h"
#include "semihosting.h"

/* The golden files, embedded by golden.S (.incbin). */
extern const uint8_t engine5_start[], engine5_end[];
extern const uint8_t golden5_start[], golden5_end[];
extern const uint8_t golden3_start[], golden3_end[];

static TsdProcessor processor; /* caller-provided storage: no heap */

static uint32_t le32(const uint8_t *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void print_u32(uint32_t v) {
    char buf[11];
    int i = 10;
    buf[i] = 0;
    do {
        buf[--i] = (char)('0' + v % 10);
        v /= 10;
    } while (v && i > 0);
    sh_write0(&buf[i]);
}

/* Runs one golden file; returns 0 on success. */
static int run(const char *name, const uint8_t *data, const uint8_t *end) {
    const size_t header = 16, record = 32;
    if (end - data < (ptrdiff_t)header || data[0] != 'T' || data[1] != 'S' || data[2] != 'D' ||
        data[3] != 'G' || le32(data + 4) != 1) {
        sh_write0("bad golden file\n");
        return 1;
    }
    uint32_t sensors = le32(data + 8), count = le32(data + 12);
    if ((size_t)(end - data) < header + (size_t)count * record) {
        sh_write0("truncated golden file\n");
        return 1;
    }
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
        const uint8_t *r = data + header + (size_t)k * record;
        TsdFrame frame;
        frame.seq = le32(r);
        for (int i = 0; i < TSD_MAX_SENSORS; i++) frame.h_counts[i] = (int32_t)le32(r + 4 + 4 * i);
        frame.pitch_counts = (int32_t)le32(r + 24);
        frame.odometer_counts = (int32_t)le32(r + 28);
        TsdOutput out;
        if (tsd_processor_push(&processor, &frame, &out) != TSD_OK) return 1;
        tsd_hashes_update(&hashes, &out);
        n++;
    }
    static char text[TSD_STREAMS * 48 + 1];
    size_t used = tsd_hashes_render(&hashes, (uint8_t *)text, sizeof text - 1);
    text[used] = 0;
    sh_write0("golden ");
    sh_write0(name);
    sh_write0(" frames ");
    print_u32(n);
    sh_write0("\n");
    sh_write0(text);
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

int main(void) {
    int fails = check_config_errors();
    fails += run("engine5", engine5_start, engine5_end);
    fails += run("crossing5", golden5_start, golden5_end);
    fails += run("crossing3", golden3_start, golden3_end);
    return fails;
}
