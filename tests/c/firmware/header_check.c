/* Compile test of firmware-core/include/firmware_core.h: uses every macro, enum constant, type
 * and function the header declares (`cargo xtask fw-checks` checks that list against the
 * header) and pins the C layouts, which must equal the #[repr(C)] Rust structs' (the Rust side
 * asserts the same numbers in firmware-core/src/ffi.rs).
 *
 * fw-checks compiles it with gcc for the host (x86-64) and with arm-none-eabi-gcc for the
 * Cortex-M4F (-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16), each as
 * -std=c99 -pedantic, as -std=c11 and as -std=c++11, all with -Wall -Wextra -Werror: the sizes
 * below hold on both targets. */
#include <stddef.h>
#include <stdint.h>
#include "firmware_core.h"

#if defined(__cplusplus)
#define STATIC_ASSERT(c, msg) static_assert(c, msg)
#elif defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L
#define STATIC_ASSERT(c, msg) _Static_assert(c, msg)
#else
/* C99: a negative array size fails the build. */
#define STATIC_ASSERT_NAME2(line) static_assert_line_##line
#define STATIC_ASSERT_NAME(line) STATIC_ASSERT_NAME2(line)
#define STATIC_ASSERT(c, msg) typedef char STATIC_ASSERT_NAME(__LINE__)[(c) ? 1 : -1]
#endif

/* Layouts (bytes), the same on x86-64 and thumbv7em (8-byte double and uint64_t alignment on
 * both ABIs), except the enum types: arm-none-eabi-gcc gives them the smallest integer type
 * (AAPCS short enums, __ARM_SIZEOF_MINIMAL_ENUM 1), as Rust's #[repr(C)] does on thumbv7em; no
 * struct field or function parameter of the API has an enum type. */
#if defined(__ARM_SIZEOF_MINIMAL_ENUM)
#define ENUM_BYTES __ARM_SIZEOF_MINIMAL_ENUM
#else
#define ENUM_BYTES 4
#endif
STATIC_ASSERT(sizeof(TsdFrame) == 32, "TsdFrame: seq, 5 readings, pitch, odometer");
STATIC_ASSERT(offsetof(TsdFrame, h_counts) == 4 && offsetof(TsdFrame, pitch_counts) == 24, "TsdFrame");
STATIC_ASSERT(offsetof(TsdFrame, odometer_counts) == 28, "TsdFrame layout");
STATIC_ASSERT(sizeof(TsdOutput) == 64, "TsdOutput layout");
STATIC_ASSERT(offsetof(TsdOutput, raw_q14) == 12 && offsetof(TsdOutput, filtered_fixed_q14) == 24, "TsdOutput");
STATIC_ASSERT(offsetof(TsdOutput, filtered_float_m) == 36, "TsdOutput layout");
STATIC_ASSERT(offsetof(TsdOutput, indicator_lsb_m) == 48, "TsdOutput layout");
STATIC_ASSERT(offsetof(TsdOutput, odometer_resolution_m) == 56, "TsdOutput layout");
STATIC_ASSERT(sizeof(TsdConfig) == 96, "TsdConfig layout");
STATIC_ASSERT(offsetof(TsdConfig, sensor_spacing_m) == 8 && offsetof(TsdConfig, max_gap_frames) == 80, "TsdConfig");
STATIC_ASSERT(offsetof(TsdConfig, shift_mode) == 84 && offsetof(TsdConfig, nominal_speed_m_s) == 88, "TsdConfig layout");
STATIC_ASSERT(sizeof(TsdStreamHashes) == 80 && sizeof(TsdStreamHashes) == 8 * TSD_STREAMS, "TsdStreamHashes");
STATIC_ASSERT(sizeof(TsdProcessor) == 3720 && sizeof(TsdProcessor) == 8 + 8 * TSD_PROCESSOR_WORDS, "TsdProcessor");
STATIC_ASSERT(sizeof(TsdConfigField) == ENUM_BYTES && sizeof(TsdIndicator) == ENUM_BYTES, "enums");
STATIC_ASSERT(sizeof(TsdShiftMode) == ENUM_BYTES, "enums");
#if defined(__arm__)
STATIC_ASSERT(ENUM_BYTES == 1, "short enums on arm-none-eabi");
#endif

/* Every macro. */
STATIC_ASSERT(TSD_INDICATOR_FRAC_BITS == 14, "Q14");
STATIC_ASSERT(TSD_INDICATOR_LIMIT_COUNTS == 131072, "2^17 counts");
STATIC_ASSERT(TSD_FIXED_INPUT_LIMIT == 1073741824, "2^30");
STATIC_ASSERT(TSD_PROCESSOR_WORDS == 464, "storage words");
STATIC_ASSERT(TSD_OK == 0 && TSD_ERR_NULL == -100 && TSD_ERR_NOT_INITIALISED == -101, "codes");
STATIC_ASSERT(TSD_ERR_SENSOR_COUNT == -102, "codes");
STATIC_ASSERT(TSD_MAX_SENSORS == 5 && TSD_INDICATORS == 3 && TSD_STREAMS == 10, "counts");
STATIC_ASSERT(TSD_SENSOR_INVALID == INT32_MIN, "invalid reading");
STATIC_ASSERT((TSD_CURVATURE_VALID | TSD_KURTOSIS_VALID | TSD_WARMING_UP | TSD_DROPPED |
               TSD_INVALID_INPUT | TSD_RESTARTED | TSD_SATURATED) == 0x7f, "status bits");

/* Every enum constant. */
STATIC_ASSERT(TSD_CONFIG_FIELD_SENSOR_COUNT == 0 && TSD_CONFIG_FIELD_SENSOR_SPACING == 1, "fields");
STATIC_ASSERT(TSD_CONFIG_FIELD_SAMPLE_RATE == 2 && TSD_CONFIG_FIELD_SENSOR_RESOLUTION == 3, "fields");
STATIC_ASSERT(TSD_CONFIG_FIELD_PITCH_RESOLUTION == 4 && TSD_CONFIG_FIELD_ODOMETER_RESOLUTION == 5, "fields");
STATIC_ASSERT(TSD_CONFIG_FIELD_READING_MIN == 6 && TSD_CONFIG_FIELD_READING_MAX == 7, "fields");
STATIC_ASSERT(TSD_CONFIG_FIELD_PITCH_MAX == 8 && TSD_CONFIG_FIELD_SPEED_MAX == 9, "fields");
STATIC_ASSERT(TSD_CONFIG_FIELD_MAX_GAP_FRAMES == 10 && TSD_CONFIG_FIELD_SHIFT_MODE == 11, "fields");
STATIC_ASSERT(TSD_CONFIG_FIELD_NOMINAL_SPEED == 12, "fields");
STATIC_ASSERT(TSD_INDICATOR_CURVATURE == 0 && TSD_INDICATOR_CURVATURE_NO_PITCH == 1, "indicators");
STATIC_ASSERT(TSD_INDICATOR_KURTOSIS == 2, "indicator order");
STATIC_ASSERT(TSD_SHIFT_MODE_DISTANCE == 0 && TSD_SHIFT_MODE_FIXED_FRAMES == 1, "shift modes");

/* Every function and type, called as an application would. */
int header_check_calls(TsdProcessor *processor);
int header_check_calls(TsdProcessor *processor) {
    struct TsdConfig config;
    TsdConfigField field = TSD_CONFIG_FIELD_SENSOR_SPACING;
    TsdIndicator kurtosis = TSD_INDICATOR_KURTOSIS;
    TsdShiftMode mode = TSD_SHIFT_MODE_DISTANCE;
    int32_t rc = tsd_config_default(5, &config);
    config.shift_mode = (uint32_t)mode;
    rc |= tsd_processor_init(processor, &config);
    TsdFrame frame = {0, {500000, 500000, 500000, 500000, 500000}, 0, 0};
    TsdOutput out;
    rc |= tsd_processor_push(processor, &frame, &out);
    TsdStreamHashes hashes;
    rc |= tsd_hashes_init(&hashes);
    rc |= tsd_hashes_update(&hashes, &out);
    uint8_t text[TSD_STREAMS * 48];
    size_t used = tsd_hashes_render(&hashes, text, sizeof text);
    const char *name = tsd_error_field_name(-((int32_t)field + 1));
    return (int)rc + (int)used + (int)name[0] + (int)out.raw_q14[kurtosis];
}
