/* Compile-time ABI check of firmware-core/include/firmware_core.h against the Rust layout
 * (cargo xtask fw-checks builds it as C99 and as C++ for thumbv7em and fails on any error).
 * The sizes are those of the #[repr(C)] Rust structs on thumbv7em-none-eabihf. */
#include <stddef.h>
#include "firmware_core.h"

#ifdef __cplusplus
#define STATIC_ASSERT static_assert
#else
#define STATIC_ASSERT _Static_assert
#endif

STATIC_ASSERT(sizeof(TsdFrame) == 32, "TsdFrame: seq, 5 readings, pitch, odometer");
STATIC_ASSERT(offsetof(TsdFrame, odometer_counts) == 28, "TsdFrame layout");
STATIC_ASSERT(sizeof(TsdOutput) == 64, "TsdOutput layout");
STATIC_ASSERT(offsetof(TsdOutput, filtered_float_m) == 36, "TsdOutput layout");
STATIC_ASSERT(offsetof(TsdOutput, indicator_lsb_m) == 48, "TsdOutput layout");
STATIC_ASSERT(sizeof(TsdConfig) == 96, "TsdConfig layout");
STATIC_ASSERT(offsetof(TsdConfig, shift_mode) == 84 && offsetof(TsdConfig, nominal_speed_m_s) == 88, "TsdConfig layout");
STATIC_ASSERT(TSD_SHIFT_MODE_DISTANCE == 0 && TSD_SHIFT_MODE_FIXED_FRAMES == 1, "shift modes");
STATIC_ASSERT(sizeof(TsdStreamHashes) == 8 * TSD_STREAMS, "TsdStreamHashes layout");
STATIC_ASSERT(sizeof(TsdProcessor) == 8 + 8 * TSD_PROCESSOR_WORDS, "TsdProcessor layout");
STATIC_ASSERT(TSD_INDICATOR_CURVATURE == 0 && TSD_INDICATOR_KURTOSIS == 2, "indicator order");

int header_check_status_bits(void) {
    return TSD_CURVATURE_VALID | TSD_KURTOSIS_VALID | TSD_WARMING_UP | TSD_DROPPED |
           TSD_INVALID_INPUT | TSD_RESTARTED | TSD_SATURATED;
}
