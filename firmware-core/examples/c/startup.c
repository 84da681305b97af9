/* Reset handler and vector table for QEMU mps2-an386 / mps2-an500: copies .data, clears .bss,
 * enables the FPU (CPACR; FPCCR keeps its reset value: automatic, lazy FP context stacking),
 * runs main and exits through semihosting with its result. */
#include <stdint.h>
#include "semihosting.h"

extern uint32_t _sidata[], _sdata[], _edata[], _sbss[], _ebss[], _estack[];
int main(void);

void reset_handler(void) {
    for (uint32_t *s = _sidata, *d = _sdata; d < _edata;) *d++ = *s++;
    for (uint32_t *d = _sbss; d < _ebss;) *d++ = 0;
    /* CPACR: full access to CP10/CP11 (the FPU). */
    *(volatile uint32_t *)0xE000ED88 |= 0xFu << 20;
    __asm__ volatile("dsb\n isb");
    sh_exit(main() == 0);
}

/* The SysTick exception; isr.c defines the handler of its acquisition interrupt. */
__attribute__((weak)) void systick_handler(void) {}

static void fault_handler(void) {
    sh_write0("fault\n");
    sh_exit(0);
}

__attribute__((section(".isr_vector"), used)) static const void *const vectors[16] = {
    _estack, (void *)reset_handler, (void *)fault_handler, (void *)fault_handler,
    (void *)fault_handler, (void *)fault_handler, (void *)fault_handler,
    [15] = (void *)systick_handler,
};
