/* Text output and exit for the C examples: ARM semihosting on the Cortex-M (QEMU
 * -semihosting-config enable=on, no libc needed), stdio on a PC (the host build of the C
 * library runs main.c too). */
#ifndef SEMIHOSTING_H
#define SEMIHOSTING_H

#if defined(__arm__)
static inline int sh_call(int op, const void *arg) {
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

/* SYS_WRITE0: NUL-terminated string to the host's stdout. */
static inline void sh_write0(const char *s) { sh_call(0x04, s); }

/* SYS_EXIT with ADP_Stopped_ApplicationExit and an exit code (semihosting v2 extended form is
 * not needed: QEMU maps reason 0x20026 to exit status 0, anything else to 1). */
static inline void sh_exit(int ok) {
    sh_call(0x18, (const void *)(ok ? 0x20026 : 0x20023));
    for (;;) {
    }
}
#else
#include <stdio.h>
static inline void sh_write0(const char *s) { fputs(s, stdout); }
#endif

#endif
