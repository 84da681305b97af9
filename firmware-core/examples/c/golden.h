/* The golden vectors (the .bin files of tests/golden, embedded by golden.S) and the output format both C
 * examples share with the Rust firmware: "golden NAME frames N", then one "stream=hash" line
 * per output stream (`cargo xtask qemu` compares them with the host's). */
#ifndef GOLDEN_H
#define GOLDEN_H

#include <stddef.h>
#include <stdint.h>
#include "firmware_core.h"
#include "semihosting.h"

extern const uint8_t engine5_start[], engine5_end[];
extern const uint8_t golden5_start[], golden5_end[];
extern const uint8_t golden3_start[], golden3_end[];

#define GOLDEN_HEADER_BYTES 16u
#define GOLDEN_RECORD_BYTES 32u

static inline uint32_t le32(const uint8_t *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static inline void print_u32(uint32_t v) {
    char buf[11];
    int i = 10;
    buf[i] = 0;
    do {
        buf[--i] = (char)('0' + v % 10);
        v /= 10;
    } while (v && i > 0);
    sh_write0(&buf[i]);
}

/* Checks a golden file's header; writes its sensor and frame counts. Returns 0 if valid. */
static inline int golden_parse(const uint8_t *data, const uint8_t *end, uint32_t *sensors,
                               uint32_t *count) {
    if (end - data < (ptrdiff_t)GOLDEN_HEADER_BYTES || data[0] != 'T' || data[1] != 'S' ||
        data[2] != 'D' || data[3] != 'G' || le32(data + 4) != 1) {
        sh_write0("bad golden file\n");
        return 1;
    }
    *sensors = le32(data + 8);
    *count = le32(data + 12);
    if ((size_t)(end - data) < GOLDEN_HEADER_BYTES + (size_t)*count * GOLDEN_RECORD_BYTES) {
        sh_write0("truncated golden file\n");
        return 1;
    }
    return 0;
}

/* Frame k of a parsed golden file. */
static inline void golden_frame(const uint8_t *data, uint32_t k, TsdFrame *frame) {
    const uint8_t *r = data + GOLDEN_HEADER_BYTES + (size_t)k * GOLDEN_RECORD_BYTES;
    frame->seq = le32(r);
    for (int i = 0; i < TSD_MAX_SENSORS; i++) frame->h_counts[i] = (int32_t)le32(r + 4 + 4 * i);
    frame->pitch_counts = (int32_t)le32(r + 24);
    frame->odometer_counts = (int32_t)le32(r + 28);
}

/* Prints one vector's result in the format the Rust firmware prints. */
static inline void print_golden(const char *name, uint32_t frames, const TsdStreamHashes *hashes) {
    static char text[TSD_STREAMS * 48 + 1];
    size_t used = tsd_hashes_render(hashes, (uint8_t *)text, sizeof text - 1);
    text[used] = 0;
    sh_write0("golden ");
    sh_write0(name);
    sh_write0(" frames ");
    print_u32(frames);
    sh_write0("\n");
    sh_write0(text);
}

#endif
