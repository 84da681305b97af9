#!/bin/sh
# The C examples' build and QEMU command lines, the ones `cargo xtask fw-checks` and
# `cargo xtask qemu` run (firmware-core/README.md, "The C examples"). Needs the C library built
# first (the README's `cargo rustc ... --crate-type staticlib` lines).
#
#   commands.sh cortex-m main        main.c for the Cortex-M4F -> TARGET/thumbv7em-none-eabihf/firmware/c_example.elf
#   commands.sh cortex-m isr         isr.c (Cortex-M only)     -> TARGET/thumbv7em-none-eabihf/firmware/c_isr.elf
#   commands.sh host                 main.c for this PC        -> TARGET/firmware/c_example_host
#   commands.sh qemu ELF MACHINE CPU run a Cortex-M image: mps2-an386 cortex-m4 or mps2-an500 cortex-m7
#
# TARGET is $CARGO_TARGET_DIR, else the workspace's target/. Prints the image it writes.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
case "${CARGO_TARGET_DIR:-}" in
    "") target="$root/target" ;;
    /*) target="$CARGO_TARGET_DIR" ;;
    *) target="$root/$CARGO_TARGET_DIR" ;;
esac
# No FMA contraction (the Rust code never contracts), warnings as errors, the header, and the
# golden vectors golden.S embeds.
common="-std=c11 -O2 -ffp-contract=off -Wall -Wextra -Werror -I$root/firmware-core/include -DGOLDEN_DIR=$root/tests/golden"

case "${1:-}" in
cortex-m)
    case "${2:-}" in
    main) out="$target/thumbv7em-none-eabihf/firmware/c_example.elf" ;;
    isr) out="$target/thumbv7em-none-eabihf/firmware/c_isr.elf" ;;
    *) echo "usage: $0 cortex-m main|isr" >&2; exit 2 ;;
    esac
    # Bare metal: startup.c (vector table, FPU on, semihosting exit) and link.ld, no C library.
    # shellcheck disable=SC2086
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 $common \
        -ffreestanding -nostdlib -Wl,--gc-sections -Wl,-z,noexecstack -T "$here/link.ld" \
        -o "$out" "$here/startup.c" "$here/$2.c" "$here/golden.S" \
        "$target/thumbv7em-none-eabihf/firmware/libfirmware_core.a" -lgcc
    echo "$out"
    ;;
host)
    out="$target/firmware/c_example_host"
    # What std needs (`--print native-static-libs`).
    # shellcheck disable=SC2086
    gcc $common -o "$out" "$here/main.c" "$here/golden.S" "$target/firmware/libfirmware_core.a" \
        -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc
    echo "$out"
    ;;
qemu)
    [ $# -eq 4 ] || { echo "usage: $0 qemu ELF MACHINE CPU" >&2; exit 2; }
    # Deterministic virtual time (1 instruction = 1 ns): the interrupt-driven firmware sees its
    # SysTick at the same instruction every run. The output is semihosting text.
    exec qemu-system-arm -machine "$3" -cpu "$4" -nographic -icount shift=0 \
        -semihosting-config enable=on,target=native -kernel "$2"
    ;;
*)
    echo "usage: $0 cortex-m main|isr | host | qemu ELF MACHINE CPU" >&2
    exit 2
    ;;
esac
