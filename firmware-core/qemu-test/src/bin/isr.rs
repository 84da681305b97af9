//! The acquisition path as on the vehicle: the SysTick interrupt plays the sensor interface,
//! taking the next frame of the recorded engine crossing every tick and enqueueing it in the
//! lock-free SPSC [`FrameQueue`]; the main loop dequeues and processes. Prints the same
//! `golden engine5 ...` block as the batch firmware (`cargo xtask qemu` compares it with the
//! host's hashes; run under `-icount shift=0`, so the interrupt timing is deterministic).
#![no_std]
#![no_main]

use core::cell::RefCell;
use core::sync::atomic::{AtomicBool, Ordering};
use cortex_m::interrupt::Mutex;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m_rt::{entry, exception};
use firmware_core::golden::Golden;
use firmware_core::hash::StreamHashes;
use firmware_core::{Frame, FrameQueue, Processor};
use firmware_core_qemu_test::{exit, print_golden_hashes, GOLDEN};
use heapless::spsc::Producer;

/// SysTick period in core clock ticks (25 MHz on mps2: 10 us of emulated time, ~10 000
/// instructions at `-icount shift=0`, well above the ~1 500 a frame needs).
const TICKS_PER_FRAME: u32 = 250;

struct Source {
    producer: Producer<'static, Frame, 16>,
    next: usize,
}

static SOURCE: Mutex<RefCell<Option<Source>>> = Mutex::new(RefCell::new(None));
static DONE: AtomicBool = AtomicBool::new(false);

fn golden() -> Option<Golden<'static>> {
    Golden::parse(GOLDEN[0].1).ok()
}

#[exception]
fn SysTick() {
    cortex_m::interrupt::free(|cs| {
        // try_borrow_mut: no panic path (the main loop never holds the borrow).
        let Ok(mut slot) = SOURCE.borrow(cs).try_borrow_mut() else {
            return;
        };
        if let Some(src) = slot.as_mut() {
            match golden().and_then(|g| g.frame(src.next)) {
                Some(frame) => {
                    // A full queue drops the frame, as a real interface would.
                    let _ = src.producer.enqueue(frame);
                    src.next += 1;
                }
                None => DONE.store(true, Ordering::Release),
            }
        }
    });
}

#[entry]
fn main() -> ! {
    let (Some(g), Some(cp)) = (golden(), cortex_m::Peripherals::take()) else {
        exit(false)
    };
    let Some(queue) = cortex_m::singleton!(: FrameQueue = FrameQueue::new()) else {
        exit(false)
    };
    let (producer, mut consumer) = queue.split();
    cortex_m::interrupt::free(|cs| {
        if let Ok(mut slot) = SOURCE.borrow(cs).try_borrow_mut() {
            *slot = Some(Source { producer, next: 0 });
        }
    });
    let Ok(mut p) = Processor::new(&g.config()) else {
        exit(false)
    };
    let mut hashes = StreamHashes::new();
    let mut n = 0u32;
    let mut syst = cp.SYST;
    syst.set_clock_source(SystClkSource::Core);
    syst.set_reload(TICKS_PER_FRAME - 1);
    syst.clear_current();
    syst.enable_interrupt();
    syst.enable_counter();
    loop {
        if let Some(frame) = consumer.dequeue() {
            hashes.update(&p.push(&frame));
            n += 1;
        } else if DONE.load(Ordering::Acquire) {
            break;
        }
    }
    syst.disable_counter();
    print_golden_hashes(GOLDEN[0].0, n, &hashes);
    exit(n as usize == g.len());
}
