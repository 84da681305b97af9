/* Embeds the golden vectors; GOLDEN_DIR is passed with -D by commands.sh. */
#define STR2(x) #x
#define STR(x) STR2(x)
    .section .rodata.golden, "a"
    .balign 4
    .global engine5_start, engine5_end, golden5_start, golden5_end, golden3_start, golden3_end
engine5_start:
    .incbin STR(GOLDEN_DIR/engine5.bin)
engine5_end:
    .balign 4
golden5_start:
    .incbin STR(GOLDEN_DIR/crossing5.bin)
golden5_end:
    .balign 4
golden3_start:
    .incbin STR(GOLDEN_DIR/crossing3.bin)
golden3_end:
    .section .note.GNU-stack, "", %progbits
