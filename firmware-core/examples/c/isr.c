/* The acquisition split of a vehicle build, in C (the C counterpart of
 * firmware-core/qemu-test/src/bin/isr.rs): the SysTick interrupt plays the sensor interface,
 * taking the next frame of the recorded engine crossing every tick and enqueueing it in a
 * single-producer single-consumer ring; the main loop dequeues and calls tsd_processor_push.
 * Prints the same "golden engine5 ..." block as main.c (`cargo xtask qemu` compares it with the
 * host's hashes; QEMU runs with -icount shift=0, so the interrupt timing is deterministic).
 *
 * The processor is touched by the main loop only: tsd_processor_push mutates its
 * TsdProcessor and is not reentrant for one processor, so the interrupt never calls it (or
 * anything else of the API) on the processor the main loop pushes to. The ISR does integer
 * copies only, so with the M4F's lazy FP stacking it costs no FP context save. */
#include <stdint.h>
#include <stddef.h>
#include "firmware_core.h"
#include "golden.h"

/* SysTick period in core clock ticks (25 MHz on mps2: 10 us of emulated time, ~10 000
 * instructions at -icount shift=0, well above the ~1 500 a frame needs). */
#define TICKS_PER_FRAME 250u
#define QUEUE_LEN 16u /* a power of two: the indices wrap through it */

#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)

static TsdProcessor processor; /* caller-provided storage: no heap */

/* The ring: `head` is written by the interrupt only, `tail` by the main loop only; each side
 * reads the other's index. The data memory barrier orders the frame's bytes against the index
 * that hands it over. */
static TsdFrame queue[QUEUE_LEN];
static volatile uint32_t head, tail;
static volatile uint32_t source_done;
static uint32_t next_frame, frame_count;

static inline void dmb(void) { __asm__ volatile("dmb" ::: "memory"); }

/* The producer, in handler mode (the vector table entry of startup.c). */
void systick_handler(void) {
    if (source_done) return;
    if (next_frame == frame_count) {
        source_done = 1;
        return;
    }
    uint32_t h = head;
    if (h - tail != QUEUE_LEN) { /* a full queue drops the frame, as a real interface would */
        golden_frame(engine5_start, next_frame, &queue[h % QUEUE_LEN]);
        dmb();
        head = h + 1;
    }
    next_frame++;
}

int main(void) {
    uint32_t sensors;
    if (golden_parse(engine5_start, engine5_end, &sensors, &frame_count) != 0) return 1;
    TsdConfig config;
    if (tsd_config_default(sensors, &config) != TSD_OK ||
        tsd_processor_init(&processor, &config) != TSD_OK)
        return 1;
    TsdStreamHashes hashes;
    tsd_hashes_init(&hashes);
    uint32_t n = 0;
    SYST_RVR = TICKS_PER_FRAME - 1;
    SYST_CVR = 0;
    SYST_CSR = 7; /* core clock, interrupt, enable */
    for (;;) {
        uint32_t t = tail;
        if (t != head) {
            dmb();
            TsdFrame frame = queue[t % QUEUE_LEN];
            dmb();
            tail = t + 1;
            TsdOutput out;
            if (tsd_processor_push(&processor, &frame, &out) != TSD_OK) return 1;
            tsd_hashes_update(&hashes, &out);
            n++;
        } else if (source_done) {
            /* done is set a tick after the last frame was enqueued: empty now means finished. */
            dmb();
            if (tail == head) break;
        }
    }
    SYST_CSR = 0;
    print_golden("engine5", n, &hashes);
    return n == frame_count ? 0 : 1;
}
