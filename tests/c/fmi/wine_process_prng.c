/* Test-only stand-in for Windows 10's bcryptprimitives.dll, which Wine 8 (Debian 12) lacks.
 * Rust's std for x86_64-pc-windows-gnu imports ProcessPrng from it (random HashMap keys), so
 * without it the FMU's DLL does not load under Wine; real Windows 10+ has the DLL. This file is
 * built next to the Windows C importer test only (cargo xtask test) and never packaged. */
#include <windows.h>
#include <ntsecapi.h>

BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len) {
    return RtlGenRandom(data, (ULONG)len);
}
