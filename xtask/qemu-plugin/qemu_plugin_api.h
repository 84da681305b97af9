/* The part of QEMU's TCG plugin API (version 1: QEMU 4.2 to 8.1) that insn_ranges.c uses.
 *
 * Debian 12's qemu-system-arm 7.2 loads plugins (-plugin) but ships no qemu-plugin.h, so these
 * declarations restate QEMU's public API (include/qemu/qemu-plugin.h, QEMU_PLUGIN_VERSION 1).
 * The functions are resolved against the QEMU binary when it loads the plugin. */
#ifndef INSN_RANGES_QEMU_PLUGIN_API_H
#define INSN_RANGES_QEMU_PLUGIN_API_H

#include <stddef.h>
#include <stdint.h>

#define QEMU_PLUGIN_VERSION 1
#define QEMU_PLUGIN_EXPORT __attribute__((visibility("default")))

typedef uint64_t qemu_plugin_id_t;
/* Host and guest description passed to qemu_plugin_install; not read here, so opaque. */
typedef struct qemu_info_t qemu_info_t;
/* A translation block and one of its instructions, valid during the translation callback. */
struct qemu_plugin_tb;
struct qemu_plugin_insn;

/* Inline operations: QEMU emits the operation into the translated code, no callback. */
enum qemu_plugin_op {
    QEMU_PLUGIN_INLINE_ADD_U64, /* *ptr += imm, not atomic */
};

typedef void (*qemu_plugin_vcpu_tb_trans_cb_t)(qemu_plugin_id_t id, struct qemu_plugin_tb *tb);
typedef void (*qemu_plugin_udata_cb_t)(qemu_plugin_id_t id, void *userdata);

/* Every plugin exports these two: the API version it was built for, and its entry point
 * (argv holds the plugin's KEY=VALUE arguments; a non-zero return refuses the load). */
extern QEMU_PLUGIN_EXPORT int qemu_plugin_version;
QEMU_PLUGIN_EXPORT int qemu_plugin_install(qemu_plugin_id_t id, const qemu_info_t *info, int argc,
                                           char **argv);

/* Called whenever QEMU translates a block of guest code (before it first runs). */
void qemu_plugin_register_vcpu_tb_trans_cb(qemu_plugin_id_t id, qemu_plugin_vcpu_tb_trans_cb_t cb);
size_t qemu_plugin_tb_n_insns(const struct qemu_plugin_tb *tb);
struct qemu_plugin_insn *qemu_plugin_tb_get_insn(const struct qemu_plugin_tb *tb, size_t idx);
/* The guest virtual address of the instruction. */
uint64_t qemu_plugin_insn_vaddr(const struct qemu_plugin_insn *insn);
/* Apply op(ptr, imm) each time the block / the instruction executes. */
void qemu_plugin_register_vcpu_tb_exec_inline(struct qemu_plugin_tb *tb, enum qemu_plugin_op op,
                                              void *ptr, uint64_t imm);
void qemu_plugin_register_vcpu_insn_exec_inline(struct qemu_plugin_insn *insn,
                                                enum qemu_plugin_op op, void *ptr, uint64_t imm);
/* Called once when the guest ends (QEMU exits). */
void qemu_plugin_register_atexit_cb(qemu_plugin_id_t id, qemu_plugin_udata_cb_t cb, void *userdata);
/* Writes to QEMU's log (stderr with -d plugin, or the -D file). */
void qemu_plugin_outs(const char *string);

#endif
